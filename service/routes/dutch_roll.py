"""``/v1/dutch-roll``: one aircraft, a batch, a sweep.

Every body is read by the schema (``service.schemas``, a pydantic ``TypeAdapter`` validating the
JSON in one pass) and handed to drcore as the plain dicts it yields; answers are drcore's dicts
or columns serialized by orjson. The work of a batch or a sweep runs in the thread pool of the
compute bound (``service.compute``), so a large one does not stall the event loop and one over
the time limit is answered 503.
"""

from __future__ import annotations

from collections.abc import Iterator
from typing import Any

import numpy as np
from fastapi import APIRouter, Request
from pydantic import TypeAdapter, ValidationError
from starlette.datastructures import State
from starlette.responses import Response, StreamingResponse

import drcore
from service import schemas
from service.compute import evaluate_bounded
from service.errors import (
    ProblemException,
    input_error_loc,
    input_error_problem,
    problem,
    too_large_problem,
    validation_problem,
)
from service.metrics import observe_batch
from service.openapi import PROBLEM_RESPONSES, request_body
from service.responses import JSONResponse, dumps
from service.svg import SVG_MEDIA_TYPE, sweep_chart

__all__ = ["router"]

router = APIRouter(prefix="/v1/dutch-roll", tags=["dutch-roll"])

BLOCK = 1000
"""Reports serialized at a time; a batch of more aircraft is streamed block by block."""

_REQUEST = TypeAdapter(schemas.ValidDutchRollRequest)
_BATCH = TypeAdapter(schemas.ValidBatchEnvelope)
_AIRCRAFT = TypeAdapter(schemas.ValidAircraft)
_AIRCRAFT_LIST = TypeAdapter(list[schemas.ValidAircraft])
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


@router.post(
    "",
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
async def evaluate_dutch_roll(request: Request) -> Response:
    """The Dutch-roll mode of one aircraft by each requested method, with the other lateral
    modes and the warnings that apply."""
    data = _parse(_REQUEST, await request.body())
    methods = data.pop("methods", schemas.DEFAULT_METHODS)
    return JSONResponse(drcore.evaluate(data, methods))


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
    """Many aircraft in one evaluation.

    ``aircraft``: one result per aircraft, in order; an aircraft that fails validation gets
    ``{"error": problem}`` in its place and does not fail the others. ``columns`` (with
    ``units``; a number instead of a list is every row's): one column per method and
    mode-result field, the same columns whatever the data, null where a quantity does not
    exist, complex columns as ``{"re": [...], "im": [...]}``; ``other_modes`` and ``ratios``
    as columns too; a row that cannot be evaluated is null throughout and listed in
    ``row_errors``. ``fields`` narrows either answer to the fields it names.
    """
    body = await request.body()
    limit = request.app.state.settings.max_batch_items
    return await evaluate_bounded(request, _batch, body, limit, request.state)


def _item_error(i: int, exc: ValidationError | drcore.InputError) -> dict[str, Any]:
    if isinstance(exc, ValidationError):
        return {"error": validation_problem(exc, ("body", "aircraft", i))}
    exc = drcore.InputError(exc.param, exc.expected, exc.got, index=i)
    return {"error": input_error_problem(exc, input_error_loc(exc, "batch"))}


def _valid_items(items: list[Any]) -> tuple[list[dict[str, Any]], list[int], dict[int, Any]]:
    """The aircraft the schema accepts, their positions, and the problem of each other one.

    The whole list is read at once; only when some aircraft fails is each read on its own, so
    that every problem names its aircraft and the others are still answered.
    """
    try:
        return _AIRCRAFT_LIST.validate_python(items), list(range(len(items))), {}
    except ValidationError:
        pass
    valid: list[dict[str, Any]] = []
    rows: list[int] = []
    errors: dict[int, Any] = {}
    for i, item in enumerate(items):
        try:
            valid.append(_AIRCRAFT.validate_python(item))
        except ValidationError as exc:
            errors[i] = _item_error(i, exc)
        else:
            rows.append(i)
    return valid, rows, errors


def _batch(body: bytes, limit: int, state: State) -> Response:
    data = _parse(_BATCH, body)
    methods = data.get("methods", schemas.DEFAULT_METHODS)
    if "columns" in data:
        return _columns(data, limit, state, methods)
    items = data["aircraft"]
    n = len(items)
    if n > limit:
        detail = f"A batch takes at most {limit} aircraft; got {n}."
        raise ProblemException(too_large_problem(["body", "aircraft"], detail))
    observe_batch("rows", n)
    valid, rows, errors = _valid_items(items)
    fields = data.get("fields")
    del items, data
    results: list[Any] = [None] * n
    for i, err in errors.items():
        results[i] = err
    if valid:
        for i, rep in zip(rows, drcore.evaluate_batch(valid, methods, errors="collect",
                                                    fields=fields),
                          strict=True):  # fmt: skip
            results[i] = _item_error(i, rep) if isinstance(rep, drcore.InputError) else rep
    if n <= BLOCK:
        return JSONResponse(dumps({"results": results}))
    return StreamingResponse(_blocks(results), media_type="application/json")


def _blocks(results: list[Any]) -> Iterator[bytes]:
    """``{"results": [...]}`` a block of reports at a time, each block's objects let go once
    written, so that a large answer is never held whole as text."""
    yield b'{"results":['
    for a in range(0, len(results), BLOCK):
        chunk = results[a : a + BLOCK]
        results[a : a + BLOCK] = [None] * len(chunk)
        block = dumps(chunk)
        del chunk
        yield (b"," if a else b"") + block[1:-1]
    yield b"]}"


def _columns(data: dict[str, Any], limit: int, state: State, methods: Any) -> Response:
    """The columnar form: drcore's columns, encoded as JSON columns; a row drcore refuses gets
    nulls and an entry in ``row_errors``, and the other rows are answered."""
    columns = data["columns"]
    lengths = [len(v) for v in columns.values() if isinstance(v, list)]
    n = lengths[0] if lengths else 1
    if n > limit:
        detail = f"A batch takes at most {limit} aircraft; the columns have {n}."
        raise ProblemException(too_large_problem(["body", "columns"], detail))
    state.input_shape = "columns"
    observe_batch("columns", n)
    # The contract's columns hold numbers only: no null for a value not given.
    result: dict[str, Any] = drcore.evaluate_columns(
        columns, data["units"], methods, nulls=False, fields=data.get("fields"), errors="collect"
    )
    errors: dict[int, drcore.InputError] = result.pop("errors")
    bad = np.fromiter(errors, dtype=np.intp, count=len(errors))
    groups = {g: _encode_group(cols, bad) for g, cols in result.items()}
    answer: dict[str, Any] = {
        "columns": {m: groups.pop(m) for m in list(groups) if m in drcore.METHODS},
        **groups,
        "row_errors": [_row_error(i, exc) for i, exc in errors.items()],
    }
    return JSONResponse(dumps(answer))


def _row_error(row: int, exc: drcore.InputError) -> dict[str, Any]:
    return {"row": row, "loc": input_error_loc(exc, "columns"), "msg": str(exc)}


def _encode_group(fields: dict[str, Any], bad: Any) -> dict[str, Any]:
    """drcore's column arrays as JSON columns: masked entries null, complex ones split in two,
    and a boolean null in the rows that could not be evaluated."""
    out: dict[str, Any] = {}
    for name, column in fields.items():
        if bad.size and not np.ma.isMaskedArray(column):
            listed: list[Any] = column.tolist()
            for i in bad.tolist():
                listed[i] = None
            out[name] = listed
        else:
            out[name] = _encode_column(column)
    return out


def _encode_column(column: Any) -> Any:
    data = np.ma.getdata(column)
    mask = np.ma.getmaskarray(column)
    if np.iscomplexobj(data):
        re, im = np.ascontiguousarray(data.real), np.ascontiguousarray(data.imag)
        if mask.any():
            re, im = np.where(mask, np.nan, re), np.where(mask, np.nan, im)
        return {"re": re, "im": im}
    if mask.any():
        # The response serializer writes NaN as null: masking costs no Python loop.
        return np.where(mask, np.nan, data)
    return np.ascontiguousarray(data)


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
        parameters=[
            {
                "name": "format",
                "in": "query",
                "required": False,
                "description": "svg: the chart (as Accept: image/svg+xml); json: the series "
                "(the default, whatever Accept says).",
                "schema": {"type": "string", "enum": ["json", "svg"]},
            }
        ],
        examples={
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
    """Each method's Dutch-roll mode as one input of the aircraft varies over ``values``
    (a list, or ``{"start", "stop", "num"}``): a series per scalar of the mode result
    (eigenvalue, natural frequency, damping ratio, period...), the other modes' and the
    ratios' (``fields`` narrows them). With ``?format=svg`` or ``Accept: image/svg+xml``: a
    chart of the eigenvalue's real and imaginary parts against the input, a line per method."""
    body = await request.body()
    limit = request.app.state.settings.max_sweep_points
    fmt = request.query_params.get("format")
    if fmt not in (None, "json", "svg"):
        detail = f"Query parameter 'format' must be 'json' or 'svg'; got {fmt[:32]!r}."
        errors = [{"loc": ["query", "format"], "msg": detail}]
        raise ProblemException(problem(422, "invalid-input", "Invalid input", detail, errors))
    svg = fmt == "svg" if fmt else wants_svg(request.headers.get("accept", ""))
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
    aircraft = data["aircraft"]
    methods = data.get("methods", schemas.DEFAULT_METHODS)
    fields = None if svg else data.get("fields")
    result = drcore.sweep(aircraft, data["parameter"], values, methods, fields=fields)
    if svg:
        return Response(sweep_chart(result, aircraft["units"]), media_type=SVG_MEDIA_TYPE)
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
