"""Every error the service sends is an RFC 9457 problem (``application/problem+json``).

A problem carries ``type``, ``title``, ``status``, ``detail`` and ``errors``, a list of
``{"loc", "msg"}`` naming each bad field by its path in the request (``["body", "span"]``).
Nothing in a problem reveals a stack trace, a version or a file path.
"""

from __future__ import annotations

import math
import re
from collections.abc import Iterable, Sequence
from http import HTTPStatus
from typing import Any, Literal

from fastapi import FastAPI, Request
from fastapi.exceptions import RequestValidationError
from pydantic import ValidationError
from starlette.exceptions import HTTPException as StarletteHTTPException
from starlette.responses import Response

from drcore import InputError
from drcore.inputs import DERIVATIVES, suggest
from service import schemas
from service.responses import ProblemResponse

__all__ = [
    "ECHO_LIMIT",
    "LISTED_ERRORS",
    "InputShape",
    "ProblemException",
    "clip",
    "input_error_loc",
    "input_error_problem",
    "install_handlers",
    "internal_problem",
    "problem",
    "too_large_problem",
    "validation_problem",
]

Loc = Sequence[str | int]
InputShape = Literal["aircraft", "batch", "columns", "sweep"]
"""The request shape a drcore :class:`InputError` is placed into (see :func:`input_error_loc`)."""

_TYPE = "urn:drcore:problem:"

LISTED_ERRORS = 50
"""The most errors a validation problem lists; ``errors_not_listed`` counts the rest."""

ECHO_LIMIT = 300
"""The most characters of a problem's ``detail``, of an error's ``msg`` and of a ``loc`` part:
whatever of the request they echo (a path, a field name, a value) is cut to fit."""


def clip(text: str, limit: int = ECHO_LIMIT) -> str:
    """``text``, cut to ``limit`` characters (ending in ``...`` when cut)."""
    return text if len(text) <= limit else text[: limit - 3] + "..."


def _clip_error(error: dict[str, Any]) -> dict[str, Any]:
    msg, loc = error.get("msg"), error.get("loc")
    if isinstance(msg, str) and len(msg) > ECHO_LIMIT:
        error = {**error, "msg": clip(msg)}
    if isinstance(loc, list) and any(isinstance(p, str) and len(p) > ECHO_LIMIT for p in loc):
        error = {**error, "loc": [clip(p) if isinstance(p, str) else p for p in loc]}
    return error


def problem(
    status: int, kind: str, title: str, detail: str, errors: Iterable[dict[str, Any]] = ()
) -> dict[str, Any]:
    """A problem document; ``kind`` names its ``type`` (``about:blank`` for plain HTTP errors).
    Echoed input is cut to :data:`ECHO_LIMIT` characters wherever it appears."""
    return {
        "type": "about:blank" if kind == "about:blank" else _TYPE + kind,
        "title": title,
        "status": status,
        "detail": clip(detail),
        "errors": [_clip_error(e) for e in errors],
    }


class ProblemException(Exception):
    """Raised by a route to answer with ``problem`` (a dict from :func:`problem`)."""

    def __init__(self, problem: dict[str, Any], headers: dict[str, str] | None = None) -> None:
        super().__init__(problem["detail"])
        self.problem = problem
        self.headers = headers


def _summary(errors: list[dict[str, Any]], total: int) -> str:
    first = errors[0]
    where = ".".join(str(part) for part in first["loc"])
    more = total - 1
    tail = f" (and {more} more error{'s' if more > 1 else ''})" if more else ""
    return f"{where}: {first['msg']}{tail}"


def _describe(value: Any) -> str:
    """A short, safe rendering of a bad JSON value for a message."""
    if value is None:
        return "null"
    if isinstance(value, bool):
        return f"a boolean ({'true' if value else 'false'})"
    if isinstance(value, str):
        text = value if len(value) <= 32 else value[:29] + "..."
        return f"a string ({text!r})"
    if isinstance(value, float) and not math.isfinite(value):
        return "NaN" if math.isnan(value) else ("Infinity" if value > 0 else "-Infinity")
    if isinstance(value, int | float):
        text = repr(value)
        return text if len(text) <= 32 else "a number too large to represent"
    if isinstance(value, list):
        return "an array"
    if isinstance(value, dict):
        return "an object"
    return type(value).__name__


# Error types whose message is clearer with the value that was sent.
_SHOW_INPUT = frozenset(
    (
        "float_type",
        "finite_number",
        "int_type",
        "int_from_float",
        "string_type",
        "literal_error",
        "enum",
        "list_type",
        "dict_type",
        "model_type",
        "greater_than",
        "greater_than_equal",
    )
)
_MESSAGES = {"extra_forbidden": "Unknown field: not part of the contract, so not permitted."}


def _fields(tp: Any) -> frozenset[str]:
    return frozenset(tp.__annotations__)


# The names an unknown field may have been meant as, by the object it was found in.
_DERIVATIVE_FIELDS = _fields(schemas.Derivatives)
_COLUMN_FIELDS = _fields(schemas.Columns)
_REQUEST_FIELDS = frozenset().union(
    *(_fields(t) for t in (schemas.DutchRollRequest, schemas.BatchRequest, schemas.SweepRequest))
)


def _nearest(loc: Sequence[Any]) -> str:
    """`` (did you mean 'Cn_rbar'?)`` for an unknown field at ``loc``, or nothing."""
    name, parent = loc[-1], loc[-2] if len(loc) > 1 else None
    if parent == "derivatives":
        valid = _DERIVATIVE_FIELDS
    elif parent == "columns":
        valid = _COLUMN_FIELDS
    else:
        valid = _REQUEST_FIELDS | (_DERIVATIVE_FIELDS if parent != "values" else frozenset())
    return suggest(name, sorted(valid))


_QUOTED = re.compile(r"'([^']*)'")


def _choices(error: Any) -> str | None:
    """For a string not among many allowed values: a short message with the nearest one,
    instead of pydantic's list of them all."""
    expected = _QUOTED.findall(str((error.get("ctx") or {}).get("expected", "")))
    value = error.get("input")
    if len(expected) <= 8 or not isinstance(value, str):
        return None
    shown = value if len(value) <= 32 else value[:29] + "..."
    return (
        f"Input should be one of the {len(expected)} names the spec lists; got {shown!r}"
        + suggest(value, expected)
    )


def _message(error: Any) -> str:
    kind = error["type"]
    if kind in ("enum", "literal_error"):
        short = _choices(error)
        if short is not None:
            return short
    message = _MESSAGES.get(kind, error["msg"])
    if kind == "extra_forbidden" and error.get("loc"):
        message = message.replace("Unknown field", "Unknown field" + _nearest(error["loc"]), 1)
    if kind in _SHOW_INPUT:
        message = f"{message}; got {_describe(error.get('input'))}"
    if kind in ("enum", "literal_error") and isinstance(error.get("input"), str):
        expected = _QUOTED.findall(str((error.get("ctx") or {}).get("expected", "")))
        message += suggest(error["input"], expected)
    return message


def validation_problem(exc: ValidationError, prefix: Loc = ("body",)) -> dict[str, Any]:
    """The 422 problem for a pydantic ``ValidationError``, each location under ``prefix``."""
    raw = exc.errors(include_url=False)
    if any(e["type"] == "json_invalid" for e in raw):
        message = next(e["msg"] for e in raw if e["type"] == "json_invalid")
        errors = [{"loc": list(prefix), "msg": message}]
        return problem(422, "malformed-json", "Malformed JSON", message, errors)
    return _listed(raw, prefix)


def _listed(raw: Sequence[Any], prefix: Loc) -> dict[str, Any]:
    """The 422 problem of pydantic's ``raw`` errors: the first :data:`LISTED_ERRORS`, each with
    its message (and its did-you-mean search), the rest only counted, so that a body of
    100,000 unknown fields is not answered with 100,000 messages."""
    errors = [{"loc": [*prefix, *e["loc"]], "msg": _message(e)} for e in raw[:LISTED_ERRORS]]
    doc = problem(422, "invalid-input", "Invalid input", _summary(errors, len(raw)), errors)
    if len(raw) > len(errors):
        doc["errors_not_listed"] = len(raw) - len(errors)
    return doc


_FLEET_OPTIONS = frozenset(("gain", "target", "washout_s", "gain_range", "model", "locus_points",
                            "outputs", "inputs", "uncertain", "correlation", "samples", "seed",
                            "modes"))  # fmt: skip
"""The options of the yaw damper's, the transfer functions' and the uncertainty's columns beside
the columns (no column has these names)."""


def input_error_loc(exc: InputError, shape: InputShape = "aircraft") -> list[str | int]:
    """Where the parameter a drcore :class:`InputError` names sits in a request of ``shape``.

    ``aircraft``: one aircraft at the body's top level; ``batch``: the ``exc.index``-th of
    ``aircraft``; ``sweep``: an aircraft under ``aircraft`` beside ``parameter`` and ``values``;
    ``columns``: the columnar batch, with the row index last.
    """
    param = exc.param
    if shape == "columns":
        if param in ("units", "methods", "fields", "jacobian") or param.startswith(
            "handling_qualities"
        ):  # the envelope's, beside the columns
            return ["body", *_parts(param)]
        if param.split(".")[0].split("/")[0] in _FLEET_OPTIONS:  # the yaw damper's, per row
            return ["body", *_parts(param), *([] if exc.index is None else [exc.index])]
        if param in ("columns", "aircraft"):  # about a whole row, not one column
            return ["body", "columns"]
        return ["body", "columns", param, *([] if exc.index is None else [exc.index])]
    if shape == "sweep" and param in ("parameter", "values", "methods"):
        return ["body", param, *([] if exc.index is None else [exc.index])]
    if param == "methods":
        return ["body", "methods"]
    prefix: list[str | int] = ["body"]
    if shape == "sweep":
        prefix.append("aircraft")
    elif shape == "batch":
        prefix += ["aircraft"] if exc.index is None else ["aircraft", exc.index]
    if param == "aircraft":
        return prefix
    parts: list[str | int] = _parts(param)
    if param in DERIVATIVES:
        parts = ["derivatives", param]
    return [*prefix, *parts]


def _parts(param: str) -> list[str | int]:
    """A dotted parameter as a loc: ``rules[2].zeta`` is ``["rules", 2, "zeta"]``."""
    out: list[str | int] = []
    for part in param.split("."):
        name, bracket, rest = part.partition("[")
        out.append(name)
        while bracket:
            index, _, rest = rest.partition("]")
            out.append(int(index) if index.isdigit() else index)
            _, bracket, rest = rest.partition("[")
    return out


def input_error_problem(exc: InputError, loc: Loc) -> dict[str, Any]:
    """The 422 problem for a drcore :class:`InputError` whose parameter sits at ``loc``; an
    exactly-one rule (``weight/mass``) is an error at each of its two fields."""
    message = str(exc)
    *prefix, last = loc
    fields = last.split("/") if isinstance(last, str) and "/" in last else [last]
    errors = [{"loc": [*prefix, f], "msg": message} for f in fields]
    return problem(422, "invalid-input", "Invalid input", message, errors)


def too_large_problem(loc: Loc, detail: str) -> dict[str, Any]:
    """The 413 problem for a body, batch or sweep over its limit."""
    return problem(
        413, "too-large", "Content too large", detail, [{"loc": list(loc), "msg": detail}]
    )


def internal_problem() -> dict[str, Any]:
    """The 500 problem: deliberately says nothing about what failed."""
    return problem(
        500,
        "internal",
        "Internal server error",
        "The server failed to answer this request; the failure has been logged.",
    )


async def _problem_exception(request: Request, exc: Exception) -> Response:
    assert isinstance(exc, ProblemException)
    status = exc.problem["status"]
    return ProblemResponse(exc.problem, status_code=status, headers=exc.headers)


async def _input_error(request: Request, exc: Exception) -> Response:
    # The one place a drcore InputError becomes HTTP: the route says, through request.state,
    # which request shape the error's parameter belongs to.
    assert isinstance(exc, InputError)
    shape = getattr(request.state, "input_shape", "aircraft")
    return ProblemResponse(input_error_problem(exc, input_error_loc(exc, shape)), status_code=422)


async def _request_validation(request: Request, exc: Exception) -> Response:
    assert isinstance(exc, RequestValidationError)
    return ProblemResponse(_listed(exc.errors(), ()), status_code=422)


async def _http_exception(request: Request, exc: Exception) -> Response:
    assert isinstance(exc, StarletteHTTPException)
    status = exc.status_code
    title = HTTPStatus(status).phrase
    path = clip(request.url.path, 200)
    if status == 404:
        detail = f"Nothing at {path}."
        errors = [{"loc": ["path"], "msg": detail}]
    elif status == 405:
        method = request.scope.get("state", {}).get("drcore.method", request.method)
        detail = f"{method} is not allowed on {path}."
        errors = [{"loc": ["method"], "msg": detail}]
    else:
        detail = exc.detail if isinstance(exc.detail, str) else title
        errors = []
    headers = dict(exc.headers) if exc.headers else None
    return ProblemResponse(
        problem(status, "about:blank", title, detail, errors), status_code=status, headers=headers
    )


async def _unexpected(request: Request, exc: Exception) -> Response:
    # Starlette's outermost layer calls this for an exception that escaped every other (one
    # outside service.middleware's last line: in the API-key or CORS layer), then re-raises
    # it for the server to log.
    return ProblemResponse(internal_problem(), status_code=500)


def install_handlers(app: FastAPI) -> None:
    """Register the problem+json exception handlers on ``app``."""
    app.add_exception_handler(Exception, _unexpected)
    app.add_exception_handler(ProblemException, _problem_exception)
    app.add_exception_handler(InputError, _input_error)
    app.add_exception_handler(RequestValidationError, _request_validation)
    app.add_exception_handler(StarletteHTTPException, _http_exception)
