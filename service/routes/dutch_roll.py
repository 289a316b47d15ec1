"""``/v1/dutch-roll``: one aircraft, a batch, a sweep.

These routes read the raw body and validate it with a ``TypeAdapter`` in one pass from JSON,
and send drcore's dicts serialized by orjson with no response validation: the request and
report of a single aircraft cost a fraction of what FastAPI's default body parsing and
response-model round trip would. A body plainly of the contract's shape (one aircraft, a batch
of rows or of columns) is parsed by orjson instead and its values checked by drcore, all at
once; the schema reads any other body, and any whose values drcore refuses, so that a problem
reads the same whichever way the body came. The work of a batch or a sweep runs in the thread
pool of the compute bound (``service.compute``), so a large one does not stall the event loop
and one over the time limit is answered 503.
"""

from __future__ import annotations

from collections.abc import Callable, Coroutine, Iterator, Sequence
from typing import Any, cast

import numpy as np
import orjson
from fastapi import APIRouter, Request
from fastapi.routing import APIRoute
from pydantic import TypeAdapter, ValidationError
from starlette.datastructures import State
from starlette.responses import Response, StreamingResponse

import drcore
from drcore.report import DutchRollReport
from drcore.reporting import gc_paused
from service import schemas
from service.compute import evaluate_bounded
from service.errors import (
    ProblemException,
    input_error_loc,
    input_error_problem,
    too_large_problem,
    validation_problem,
)
from service.metrics import observe_batch
from service.openapi import PROBLEM_RESPONSES, request_body
from service.responses import JSONResponse, dumps
from service.svg import SVG_MEDIA_TYPE, sweep_chart

__all__ = ["router"]

try:  # the included route's context (its dependencies with the router's), FastAPI >= 0.16x
    from fastapi.routing import _effective_route_context_var as _route_context
except ImportError:  # pragma: no cover - then the direct route is never taken
    _route_context = None  # type: ignore[assignment]

router = APIRouter(prefix="/v1/dutch-roll", tags=["dutch-roll"])

STREAM_ABOVE = 1000
"""Batches of more aircraft than this are streamed a block at a time; smaller ones sent whole."""

_REQUEST = TypeAdapter(schemas.ValidDutchRollRequest)
_BATCH = TypeAdapter(schemas.ValidBatchEnvelope)
_AIRCRAFT = TypeAdapter(schemas.ValidAircraft)
_SWEEP = TypeAdapter(schemas.SweepRequest)


def _parse(adapter: TypeAdapter[Any], body: bytes) -> Any:
    try:
        return adapter.validate_json(body)
    except ValidationError as exc:
        raise ProblemException(validation_problem(exc)) from None


def _as_columns(rows: list[dict[str, Any]]) -> dict[str, list[Any]]:
    """Request rows turned into the columnar form (for the documentation's example)."""
    flat = [
        {k: v for k, v in row.items() if k not in ("name", "units", "derivatives")}
        | row["derivatives"]
        for row in rows
    ]
    return {key: [f[key] for f in flat] for key in flat[0]}


_EXAMPLES = drcore.examples()
_JET, _LIGHT = _EXAMPLES["jet-transport"], _EXAMPLES["light-airplane"]


class _DirectRoute(APIRoute):
    """A route whose endpoint takes the ``Request`` and returns a ``Response``, and is called
    with it directly.

    FastAPI's request handler prepares parameters, dependencies and the response model for each
    request: for an endpoint that reads its own body and makes its own response there is nothing
    to prepare, and skipping it saves some 20 us a request (of a p50 near 0.5 ms), still inside
    FastAPI's routing, body limit and exception handlers. With any dependency on the route or
    where it is included (read from FastAPI's included-route context), or on a FastAPI without
    that context, FastAPI's own handler runs instead, so that a dependency always runs.
    """

    def get_route_handler(self) -> Callable[[Request], Coroutine[Any, Any, Response]]:
        context = _route_context.get() if _route_context is not None else None
        dependant = (
            context.dependant if context is not None and context.original_route is self else None
        )
        if _route_context is None or (dependant or self.dependant).dependencies:
            return super().get_route_handler()
        return cast(Callable[[Request], Coroutine[Any, Any, Response]], self.endpoint)


async def evaluate_dutch_roll(request: Request) -> Response:
    """The Dutch-roll mode of one aircraft by each requested method, with the other lateral
    modes and the warnings that apply."""
    body = await request.body()
    report = _plain(body)
    if report is None:
        data = _parse(_REQUEST, body)
        methods = data.pop("methods")
        report = drcore.evaluate(data, methods)
    return JSONResponse(report)


def _plain(body: bytes) -> DutchRollReport | None:
    """The report of a plainly valid request, parsed by orjson and checked by drcore's fast
    path (stricter than the schema: it takes only what the schema takes); else None, and the
    schema's validation and messages decide. Schema validation is a fifth of a request."""
    plain = _plain_json(body)
    if plain is None:
        return None
    data, methods = plain
    return drcore.evaluate_plain(data, methods)


def _plain_json(body: bytes) -> tuple[dict[str, Any], Sequence[str]] | None:
    """An object parsed by orjson, and its methods (the default where it has none), when the
    body is plainly an object with valid methods; else None, for the schema to answer."""
    try:
        data = orjson.loads(body)
    except orjson.JSONDecodeError:
        return None
    if not isinstance(data, dict):
        return None
    methods = data.get("methods", schemas.DEFAULT_METHODS)
    if not isinstance(methods, list | tuple) or not methods:
        return None
    if not all(isinstance(m, str) and m in drcore.METHODS for m in methods):
        return None
    return data, methods


router.add_api_route(
    "",
    evaluate_dutch_roll,
    methods=["POST"],
    route_class_override=_DirectRoute,
    operation_id="evaluateDutchRoll",
    summary="Evaluate one aircraft",
    response_model=schemas.DutchRollReport,
    response_class=JSONResponse,
    responses=PROBLEM_RESPONSES,
    openapi_extra=request_body(
        "DutchRollRequest",
        {
            "jet-transport": ("The paper's jet transport at 35,000 ft", _JET),
            "light-airplane": ("The paper's light airplane", _LIGHT),
        },
    ),
)


@router.post(
    "/batch",
    operation_id="evaluateDutchRollBatch",
    summary="Evaluate many aircraft",
    response_model=schemas.BatchResponse | schemas.ColumnsResponse,
    response_class=JSONResponse,
    responses=PROBLEM_RESPONSES,
    openapi_extra=request_body(
        "BatchRequest",
        {
            "rows": ("Aircraft objects, one result each", {"aircraft": [_JET, _LIGHT]}),
            "columns": (
                "Columns, answered in columns",
                {"columns": _as_columns([_JET, _LIGHT]), "units": "imperial"},
            ),
        },
    ),
)
async def evaluate_dutch_roll_batch(request: Request) -> Response:
    """Many aircraft in one vectorized evaluation.

    ``aircraft``: one result per aircraft, in order; an aircraft that fails validation gets
    ``{"error": problem}`` in its place and does not fail the others. ``columns`` (with
    ``units``): one column per method and mode-result field, null where a quantity does not
    exist, complex columns as ``{"re": [...], "im": [...]}``.
    """
    body = await request.body()
    limit = request.app.state.settings.max_batch_items
    return await evaluate_bounded(request, _batch, body, limit, request.state)


_COLUMN_FIELDS = frozenset(schemas.Columns.__annotations__)


def _plain_envelope(body: bytes) -> dict[str, Any] | None:
    """The batch parsed by orjson when it is plainly one of the two shapes, else None (and the
    full schema validation answers, with its messages): ``{"aircraft": [...], "methods"}``, or
    ``{"columns": {field: [...]}, "units", "methods"}`` with known fields in lists of one length.
    The values themselves are checked by drcore, all at once."""
    with gc_paused():
        plain = _plain_json(body)
    if plain is None:
        return None
    data, _ = plain
    if isinstance(data.get("aircraft"), list) and data.keys() <= {"aircraft", "methods"}:
        return data
    columns = data.get("columns")
    if (
        type(columns) is dict
        and data.keys() <= {"columns", "units", "methods"}
        and data.get("units") in ("imperial", "si")
        and columns.keys() <= _COLUMN_FIELDS
        and set(map(type, columns.values())) == {list}
        and len(set(map(len, columns.values()))) == 1
    ):
        return data
    return None


def _batch(body: bytes, limit: int, state: State) -> Response:
    data = _plain_envelope(body)
    plain = data is not None
    if data is None:
        data = _parse(_BATCH, body)
    if "columns" in data:
        return _columns(data, limit, state, body if plain else None)
    methods = data.get("methods", schemas.DEFAULT_METHODS)
    items = data["aircraft"]
    if len(items) > limit:
        detail = f"A batch takes at most {limit} aircraft; got {len(items)}."
        raise ProblemException(too_large_problem(["body", "aircraft"], detail))
    n = len(items)
    observe_batch("rows", n)
    # One vectorized evaluation checks and solves every aircraft; the few it refuses are checked
    # again by the schema, so that a problem reads the same as for a single aircraft.
    out = drcore.evaluate_batch_json(items, methods, dumps=dumps)
    errors: dict[int, bytes] = {}
    for i, err in out.errors.items():
        try:
            _AIRCRAFT.validate_python(items[i])
        except ValidationError as exc:
            errors[i] = dumps({"error": validation_problem(exc, ("body", "aircraft", i))})
            continue
        exc = drcore.InputError(err.param, err.expected, err.got, index=i)
        errors[i] = dumps({"error": input_error_problem(exc, input_error_loc(exc, "batch"))})
    del items, data
    if n <= STREAM_ABOVE:
        # Written here, in the worker thread, and sent whole: streaming costs a thread hop
        # per chunk, which under load is most of a small batch's latency.
        return JSONResponse(b"".join(_results(out, errors)))
    return StreamingResponse(
        _results(out, errors),
        media_type="application/json",
    )


def _columns(data: dict[str, Any], limit: int, state: State, body: bytes | None) -> Response:
    """The columnar form: drcore's columns, encoded as JSON columns. ``body`` is given when
    ``data`` is its plain parse, which the schema has not seen."""
    columns = data["columns"]
    n = len(next(iter(columns.values())))
    if n > limit:
        detail = f"A batch takes at most {limit} aircraft; the columns have {n}."
        raise ProblemException(too_large_problem(["body", "columns"], detail))
    state.input_shape = "columns"
    observe_batch("columns", n)

    def evaluate(data: dict[str, Any]) -> dict[str, dict[str, Any]]:
        # The contract's columns hold numbers only: no null for a value not given.
        methods = data.get("methods", schemas.DEFAULT_METHODS)
        return drcore.evaluate_columns(data["columns"], data["units"], methods, nulls=False)

    try:
        result = evaluate(data)
    except drcore.InputError:
        if body is None:
            raise
        # A value drcore refuses: the schema's message where it has one, as for any other
        # body; else drcore's own, raised again.
        result = evaluate(_parse(_BATCH, body))
    return JSONResponse({"columns": _encode_columns(result)})


def _results(out: drcore.BatchText, errors: dict[int, bytes]) -> Iterator[bytes]:
    """``{"results": [...]}`` a block at a time: reports in order, problems in their places.

    Streaming keeps a 10,000-aircraft answer (some 55 MB) from ever being held whole, and lets
    the first bytes leave while the rest is being written.
    """
    yield b'{"results":['
    yield from out.items_json(errors)
    yield b"]}"


def _encode_columns(result: dict[str, dict[str, Any]]) -> dict[str, dict[str, Any]]:
    """drcore's column arrays as JSON columns: masked entries null, complex ones split in two."""
    out: dict[str, dict[str, Any]] = {}
    for method, fields in result.items():
        out[method] = {name: _encode_column(column) for name, column in fields.items()}
    return out


def _encode_column(column: Any) -> Any:
    data = np.ma.getdata(column)
    mask = np.ma.getmaskarray(column)
    if np.iscomplexobj(data):
        re, im = np.ascontiguousarray(data.real), np.ascontiguousarray(data.imag)
        if mask.any():
            re, im = np.where(mask, np.nan, re), np.where(mask, np.nan, im)
        return {"re": re, "im": im}
    if not mask.any():
        return np.ascontiguousarray(data)
    if data.dtype.kind == "f":
        # The response serializer writes NaN as null: masking costs no Python loop.
        return np.where(mask, np.nan, data)
    values = data.tolist()
    for i in np.flatnonzero(mask).tolist():
        values[i] = None
    return values


@router.post(
    "/sweep",
    operation_id="sweepDutchRoll",
    summary="Sweep one input of an aircraft",
    response_model=schemas.SweepResult,
    response_class=JSONResponse,
    responses={
        200: {
            "description": "The series as JSON, or with `Accept: image/svg+xml` a chart.",
            "content": {SVG_MEDIA_TYPE: {"schema": {"type": "string"}}},
        },
        **PROBLEM_RESPONSES,
    },
    openapi_extra=request_body(
        "SweepRequest",
        {
            "roll-damping": (
                "The jet's eigenvalue as its roll damping C_l,pbar varies",
                {
                    "aircraft": _JET,
                    "parameter": "Cl_pbar",
                    "values": {"start": -0.9, "stop": -0.05, "num": 35},
                },
            ),
            "ixx-doubled": (
                "The jet, and the jet with I_xx doubled",
                {"aircraft": _JET, "parameter": "ixx", "values": [115000.0, 230000.0]},
            ),
        },
    ),
)
async def sweep_dutch_roll(request: Request) -> Response:
    """Each method's Dutch-roll eigenvalue as one input of the aircraft varies over ``values``
    (a list, or ``{"start", "stop", "num"}``). With ``Accept: image/svg+xml``: a chart of the
    eigenvalue's real and imaginary parts against the input, a line per method."""
    body = await request.body()
    limit = request.app.state.settings.max_sweep_points
    svg = wants_svg(request.headers.get("accept", ""))
    request.state.input_shape = "sweep"
    return await evaluate_bounded(request, _sweep, body, limit, svg)


def _sweep(body: bytes, limit: int, svg: bool) -> Response:
    data = _parse(_SWEEP, body)
    values = data["values"]
    n = values["num"] if isinstance(values, dict) else len(values)
    if n > limit:
        detail = f"A sweep takes at most {limit} points; got {n}."
        raise ProblemException(too_large_problem(["body", "values"], detail))
    observe_batch("sweep", n)
    if isinstance(values, dict):
        values = np.linspace(values["start"], values["stop"], values["num"])
    aircraft = drcore.Aircraft.from_dict(data["aircraft"])
    methods = data.get("methods", schemas.DEFAULT_METHODS)
    result = drcore.sweep(aircraft, data["parameter"], values, methods)
    if svg:
        return Response(sweep_chart(result, aircraft.units), media_type=SVG_MEDIA_TYPE)
    return JSONResponse(result)


def wants_svg(accept: str) -> bool:
    """Whether an ``Accept`` header prefers ``image/svg+xml`` to JSON (q-values honoured;
    on a tie, and for ``*/*``, JSON)."""
    svg_q = json_q = 0.0
    for part in accept.split(","):
        media, _, params = part.strip().partition(";")
        q = 1.0
        for param in params.split(";"):
            key, _, value = param.strip().partition("=")
            if key == "q":
                try:
                    q = float(value)
                except ValueError:
                    q = 0.0
        media = media.strip().lower()
        if media == SVG_MEDIA_TYPE:
            svg_q = max(svg_q, q)
        elif media in ("application/json", "application/*", "*/*"):
            json_q = max(json_q, q)
    return svg_q > json_q
