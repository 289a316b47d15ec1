"""``/v1/dutch-roll``: one aircraft, a batch, a sweep, and the pictures (``/svg``).

Every body is read by the schema (``service.schemas``, a pydantic ``TypeAdapter`` validating the
JSON in one pass) and handed to drcore as the plain dicts it yields. A report (the single
answer, a batch item) is written by drcore's JSON writer (``drcore.report.encoded``, msgspec),
so that both are the same text; columns and every other answer by orjson. The work of a batch
or a sweep runs in the thread pool of the compute bound (``service.compute``), so a large one
does not stall the event loop and one over the time limit is answered 503.
"""

from __future__ import annotations

import contextlib
import gc
from collections.abc import Iterator, Sequence
from typing import Annotated, Any, Literal

import numpy as np
from fastapi import APIRouter, Query, Request
from pydantic import TypeAdapter, ValidationError
from starlette.datastructures import State
from starlette.responses import Response, StreamingResponse

import drcore
import drcore.charts
from drcore.examples import CONTROL_DERIVATIVES
from drcore.report.encoded import encode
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
from service.pictures import phasor_chart, response_chart
from service.responses import JSONResponse, dumps
from service.routing import RequestRoute
from service.schemas.responses import LEVEL_COLUMNS
from service.svg import SVG_MEDIA_TYPE, SWEEP_Y, sweep_chart
from service.unique_keys import refuse_duplicate_keys

__all__ = ["fleet_size", "router"]

router = APIRouter(prefix="/v1/dutch-roll", tags=["dutch-roll"], route_class=RequestRoute)

BLOCK = 1000
"""Aircraft per piece of a streamed answer; a batch of more aircraft is streamed."""
BUILD = 20
"""Reports built, serialized and let go at a time: a few reports' objects stay in the
processor's cache between the three. For 10,000 aircraft on this machine (1 MB of L2 a core)
the route's work took 0.73 s so, 0.74 s by tens, 0.73 s by fifties, 0.79 s by hundreds (as
dicts, before they were Structs: 0.88, 0.91, 1.10 and 1.41 s)."""
SINGLE_AIRCRAFT_BYTES = 64 * 1024
"""The largest body of an operation on one aircraft (an aircraft is some 0.5 KB, 2 KB with the
longest name): a larger one is refused with 413 before it is read, whatever it holds. Reading
it to refuse it field by field took the event loop (pydantic holds the GIL: a worker thread
would not free it) for 2 s for 400,000 unknown fields."""
SINGLE_AIRCRAFT_PATHS = tuple(
    f"/v1/dutch-roll{p}"
    for p in ("", "/sensitivity", "/mode-shape", "/mode-shape/svg", "/response", "/response/svg")
)
"""The operations on one aircraft, each bounded by :data:`SINGLE_AIRCRAFT_BYTES`."""
INLINE_BYTES = 16384
"""A batch body this small (some 25 aircraft) is evaluated on the event loop, as a single
aircraft is: its work is too short for the compute pool's thread hop to pay."""

_REQUEST = TypeAdapter(schemas.DutchRollRequest)
_AIRCRAFT = TypeAdapter(schemas.Aircraft)
_AIRCRAFT_LIST = TypeAdapter(list[schemas.Aircraft])
_SWEEP = TypeAdapter(schemas.SweepRequest)
_SENSITIVITY = TypeAdapter(schemas.SensitivityRequest)
_MODE_SHAPE = TypeAdapter(schemas.ModeShapeRequest)
_RESPONSE = TypeAdapter(schemas.ResponseRequest)
# The JSON operations' negotiated picture (``?format=svg``, ``Accept: image/svg+xml``) still
# answers, for the clients that pinned it, but is left out of their documents: a 200 of one
# content type is what a generated client can parse. Each picture has its own operation.
Format = Annotated[schemas.PictureFormat | None, Query(include_in_schema=False)]
_Y_DOC = (
    "The chart's ordinate: eigenvalue (dimensionless, Re above, Im below), eigenvalue_per_s "
    "(the same in 1/s), damping_ratio, natural_frequency_rad_s or damping_rate_per_s."
)
ChartY = Annotated[Literal[SWEEP_Y], Query(description=_Y_DOC)]  # type: ignore[valid-type]
_HiddenY = Annotated[Literal[SWEEP_Y], Query(include_in_schema=False)]  # type: ignore[valid-type]
_SVG_RESPONSES: dict[int | str, dict[str, Any]] = {
    200: {
        "description": "The picture, an SVG document.",
        "content": {SVG_MEDIA_TYPE: {"schema": {"type": "string"}}},
    },
    **PROBLEM_RESPONSES,
}
"""The responses of a picture's own operation: SVG, or a problem."""


def _svg(request: Request, fmt: str | None) -> bool:
    if fmt is not None:
        return fmt == "svg"
    return wants_svg(request.headers.get("accept", ""))


def _parse(adapter: TypeAdapter[Any], body: bytes) -> Any:
    """The body read by ``adapter``; a 422 problem if it does not pass, or if a key repeats in
    one of its objects (checked once the schema has bounded what there is to check)."""
    try:
        data = adapter.validate_json(body)
    except ValidationError as exc:
        raise ProblemException(validation_problem(exc)) from None
    refuse_duplicate_keys(body)
    return data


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


def response_examples() -> dict[str, Any]:
    """An example answer of each operation, by operation id: the answers to the first example
    of its request (the jet), as drcore gives them. Made when the OpenAPI document is built,
    not at import: they need the compiled kernel."""
    return {
        "evaluateDutchRoll": drcore.evaluate(_JET),
        "evaluateDutchRollBatch": {"results": drcore.evaluate_batch([_JET, _LIGHT])},
        "sweepDutchRoll": drcore.sweep(_JET, "ixx", [115000.0, 230000.0]),
        "dutchRollSensitivity": drcore.sensitivity(_JET, ["Cn_beta", "ixx"]),
        "dutchRollModeShape": drcore.mode_shape(_JET),
        "dutchRollResponse": drcore.response(_JET, num=3, duration_s=10.0),
    }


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
    # drcore.evaluate's report, made for drcore's JSON writer as a batch's item is: the same
    # JSON, byte for byte.
    (report,) = next(drcore.evaluate_batch_blocks([data], methods, encodable=True))
    return JSONResponse(encode(report))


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
    # A few aircraft are a single request's work: answered on the event loop, without the hop
    # to the compute pool (most of a small batch's latency).
    inline = len(body) <= INLINE_BYTES
    return await evaluate_bounded(request, _batch, body, limit, request.state, inline=inline)


def _too_many(exc: ValidationError, limit: int) -> None:
    """The 413 of a batch over ``limit`` aircraft, refused by the schema before it read them."""
    for e in exc.errors(include_url=False, include_input=False):
        if e["type"] == "too_long" and tuple(e["loc"]) == ("aircraft",):
            got = (e.get("ctx") or {}).get("actual_length", "more")
            detail = f"A batch takes at most {limit} aircraft; got {got}."
            raise ProblemException(too_large_problem(["body", "aircraft"], detail))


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
    envelope, read = schemas.batch_readers(limit)
    try:
        # The envelope and every aircraft read in one pass: a batch whose aircraft are all
        # valid (the usual one) is read once. It makes a few containers per aircraft, all
        # acyclic and kept: the cyclic collector, paused, does not walk them again and again.
        with _collector_paused():
            data = read.validate_json(body)
        checked = True
        refuse_duplicate_keys(body)
    except ValidationError as exc:
        _too_many(exc, limit)
        # Something is wrong: read the envelope alone (its problems fail the request), then
        # each aircraft on its own (their problems go in their places).
        data = _parse(envelope, body)
        checked = False
    methods = data.get("methods", schemas.DEFAULT_METHODS)
    if "columns" in data:
        return _columns(data, limit, state, methods)
    items = data["aircraft"]
    n = len(items)
    if n > limit:
        detail = f"A batch takes at most {limit} aircraft; got {n}."
        raise ProblemException(too_large_problem(["body", "aircraft"], detail))
    observe_batch("rows", n)
    if checked:
        valid, rows, errors = items, range(n), {}
    else:
        valid, rows, errors = _valid_items(items)
    hq = data.get("handling_qualities")
    fields = data.get("fields")
    del items, data
    # drcore checks and solves every valid aircraft at once; its reports are built and written
    # a block at a time, so that a large answer is never held whole, as dicts or as text.
    with _collector_paused():  # the aircraft read into arrays: more acyclic containers
        blocks = drcore.evaluate_batch_blocks(
            valid, methods, errors="collect", handling_qualities=hq, fields=fields, block=BUILD,
            encodable=True,
        )  # fmt: skip
    parts = _results(n, rows, errors, blocks)
    if n <= BLOCK:
        return JSONResponse(b"".join(parts))
    return StreamingResponse(parts, media_type="application/json")


def _results(
    n: int, rows: Sequence[int], errors: dict[int, Any], blocks: Iterator[list[Any]]
) -> Iterator[bytes]:
    """``{"results": [...]}``: drcore's blocks of reports for the aircraft at ``rows``, and the
    schema's problems in their places, in request order, in pieces of some :data:`BLOCK`
    aircraft."""
    texts: list[Any] = [b'{"results":[']  # the piece being gathered
    held = 0  # the aircraft in it
    first = True  # no answer written yet
    pos = 0  # the next position of the request to write
    place = iter(rows)

    def gather(items: list[Any]) -> None:
        # A block's JSON array without its brackets (a view, not a copy), joined once a piece.
        nonlocal held, first
        if items:
            if not first:
                texts.append(b",")
            texts.append(memoryview(encode(items))[1:-1])
            held += len(items)
            first = False

    def write(block: list[Any]) -> None:
        nonlocal pos
        items: list[Any]
        if errors:
            items = []
            for rep in block:
                i = next(place)
                items += [errors[p] for p in range(pos, i)]
                items.append(_item_error(i, rep) if isinstance(rep, drcore.InputError) else rep)
                pos = i + 1
        else:  # every aircraft passed the schema: the block is the next aircraft's answers
            items = [
                _item_error(pos + k, rep) if isinstance(rep, drcore.InputError) else rep
                for k, rep in enumerate(block)
            ]
            pos += len(items)
        gather(items)

    each = iter(blocks)
    while True:
        # A block's reports are made, written and let go with the cyclic collector paused:
        # they are hundreds of acyclic containers each, which it would otherwise walk (and
        # move to older generations, and walk again) between their making and their freeing.
        with _collector_paused():
            block = next(each, None)
            if block is None:
                break
            write(block)
            del block
        if held >= BLOCK:
            yield b"".join(texts)
            texts.clear()
            held = 0
    gather([errors[p] for p in range(pos, n)])
    texts.append(b"]}")
    yield b"".join(texts)


@contextlib.contextmanager
def _collector_paused() -> Iterator[None]:
    """The cyclic garbage collector paused, then restored as it was."""
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


def _columns(data: dict[str, Any], limit: int, state: State, methods: Any) -> Response:
    """The columnar form: drcore's columns, encoded as JSON columns; a row drcore refuses gets
    nulls and an entry in ``row_errors``, and the other rows are answered."""
    columns = data["columns"]
    fleet_size(columns, limit)
    state.input_shape = "columns"
    # The contract's columns hold numbers only: no null for a value not given. Plain arrays,
    # NaN where a quantity does not exist, which the serializer writes as null (masked arrays
    # cost some 10 us each to make and read, more than a small batch's whole evaluation).
    result: dict[str, Any] = drcore.evaluate_columns(
        columns, data["units"], methods, nulls=False, fields=data.get("fields"),
        errors="collect", handling_qualities=data.get("handling_qualities"),
        jacobian=data.get("jacobian"), masked=False, complex_parts=True,
    )  # fmt: skip
    errors: dict[int, drcore.InputError] = result.pop("errors")
    bad = list(errors)
    groups = {g: _encode_group(cols, bad) for g, cols in result.items()}
    answer: dict[str, Any] = {
        "columns": {m: groups.pop(m) for m in list(groups) if m in drcore.METHODS},
        **groups,
        "row_errors": [_row_error(i, exc) for i, exc in errors.items()],
    }
    return JSONResponse(dumps(answer))


def fleet_size(columns: dict[str, Any], limit: int) -> int:
    """The rows of a fleet's ``columns`` (the schema has checked that its lists agree; a number
    is every row's, so numbers alone are one row), recorded in the batch-size metric; more than
    ``limit`` is the 413 naming ``columns``. Every operation that takes a fleet in columns
    bounds it here, as the columnar batch."""
    lengths = [len(v) for v in columns.values() if isinstance(v, list)]
    n = lengths[0] if lengths else 1
    if n > limit:
        detail = f"A batch takes at most {limit} aircraft; the columns have {n}."
        raise ProblemException(too_large_problem(["body", "columns"], detail))
    observe_batch("columns", n)
    return n


def _row_error(row: int, exc: drcore.InputError) -> dict[str, Any]:
    return {"row": row, "loc": input_error_loc(exc, "columns"), "msg": str(exc)}


def _encode_column(column: Any, bad: list[int]) -> Any:
    """A column as JSON: null where a quantity does not exist (NaN or infinite, which the
    serializer writes as null; drcore gives a complex one as its two parts, each NaN where the
    value does not exist); a boolean one null in the rows that could not be evaluated."""
    if type(column) is dict:  # a complex column's parts
        return column
    if column.dtype.kind == "b":
        if not bad:
            return column
        listed: list[Any] = column.tolist()
        for i in bad:
            listed[i] = None
        return listed
    return np.ascontiguousarray(column)


def _encode_group(fields: dict[str, Any], bad: list[int]) -> dict[str, Any]:
    """drcore's column arrays as JSON columns (:func:`_encode_column`); a column of Levels as
    integers (1, 2, 3) or null, as the reports have them (drcore gives them as floats, NaN
    where there is none)."""
    return {
        name: _levels(column) if name in LEVEL_COLUMNS else _encode_column(column, bad)
        for name, column in fields.items()
    }


def _levels(column: Any) -> list[int | None]:
    return [int(x) if x == x else None for x in column.tolist()]  # NaN != NaN: no Level


_SWEEP_EXAMPLES = {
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
}


@router.post(
    "/sweep",
    operation_id="sweepDutchRoll",
    summary="Sweep one input of an aircraft",
    response_model=schemas.SweepResult,
    response_class=JSONResponse,
    responses=PROBLEM_RESPONSES,
    openapi_extra=request_body("SweepRequest", examples=_SWEEP_EXAMPLES),
)
async def sweep_dutch_roll(
    request: Request, format: Format = None, y: _HiddenY = "eigenvalue"
) -> Response:
    """Each method's Dutch-roll eigenvalue as one input of the aircraft varies over ``values``
    (a list, or ``{"start", "stop", "num"}``). Its chart is ``POST /v1/dutch-roll/sweep/svg``
    (also answered here for ``Accept: image/svg+xml`` or ``?format=svg``)."""
    return await _sweep_route(request, _svg(request, format), y)


@router.post(
    "/sweep/svg",
    operation_id="sweepDutchRollSvg",
    summary="Sweep one input of an aircraft: the chart, as SVG",
    response_class=Response,
    responses=_SVG_RESPONSES,
    openapi_extra=request_body("SweepRequest", examples=_SWEEP_EXAMPLES),
)
async def sweep_dutch_roll_svg(request: Request, y: ChartY = "eigenvalue") -> Response:
    """The sweep's chart (the body of ``POST /v1/dutch-roll/sweep``) against the input, a line
    per method, of ``y``: the eigenvalue's real and imaginary parts like the paper's Figs. 2-7
    (dimensionless, or ``eigenvalue_per_s`` in 1/s), the damping ratio, the natural frequency
    or the damping rate."""
    return await _sweep_route(request, True, y)


async def _sweep_route(request: Request, svg: bool, y: str) -> Response:
    body = await request.body()
    limit = request.app.state.settings.max_sweep_points
    request.state.input_shape = "sweep"
    return await evaluate_bounded(request, _sweep, body, limit, svg, y)


def sweep_values(values: Any, limit: int) -> Any:
    """A sweep request's ``values`` (a list, or ``{"start", "stop", "num"}``) as drcore takes
    them: at most ``limit`` points (else the 413), a range over its even steps."""
    n = values["num"] if isinstance(values, dict) else len(values)
    if n > limit:
        detail = f"A sweep takes at most {limit} points; got {n}."
        raise ProblemException(too_large_problem(["body", "values"], detail))
    observe_batch("sweep", n)
    if isinstance(values, dict):
        start, stop = values["start"], values["stop"]
        if not np.isfinite(stop - start):
            detail = (
                f"values: the range from {start!r} to {stop!r} is wider than a float can hold; "
                "send a narrower range or a list."
            )
            errors = [{"loc": ["body", "values"], "msg": detail}]
            raise ProblemException(problem(422, "invalid-input", "Invalid input", detail, errors))
        values = np.linspace(start, stop, values["num"])
    return values


def _sweep(body: bytes, limit: int, svg: bool, y: str = "eigenvalue") -> Response:
    data = _parse(_SWEEP, body)
    # The aircraft checked by drcore first (its cross-field rules are drcore's), so that a bad
    # aircraft is a 422 whatever the number of points; the sweep takes it checked.
    aircraft = drcore.Aircraft.from_dict(data["aircraft"])
    values = sweep_values(data["values"], limit)
    methods = data.get("methods", schemas.DEFAULT_METHODS)
    fields = None if svg else data.get("fields")
    result = drcore.sweep(
        aircraft, data["parameter"], values, methods,
        handling_qualities=data.get("handling_qualities"), fields=fields,
    )  # fmt: skip
    if svg:
        shows = drcore.charts.condition(aircraft, [data["parameter"]])
        chart = sweep_chart(result, aircraft.units, y, shows)
        return Response(chart, media_type=SVG_MEDIA_TYPE)
    return JSONResponse(result)


@router.post(
    "/sensitivity",
    operation_id="dutchRollSensitivity",
    summary="Sensitivities of one aircraft's Dutch roll",
    response_model=schemas.SensitivityResult,
    response_class=JSONResponse,
    responses=PROBLEM_RESPONSES,
    openapi_extra=request_body(
        "SensitivityRequest",
        {
            "jet-transport": (
                "The jet's sensitivities to C_n,beta and C_l,pbar",
                {**_JET, "parameters": ["Cn_beta", "Cl_pbar"]},
            )
        },
    ),
)
async def dutch_roll_sensitivity(request: Request) -> Response:
    """Partial derivatives of the damping rate, damped and natural frequency and damping ratio
    with respect to each requested input: exact (left and right eigenvectors) beside the
    improved closed form (differentiated analytically), and the inputs ranked by their effect
    on the damping."""
    data = _parse(_SENSITIVITY, await request.body())
    methods = data.pop("methods", ["exact", "improved"])
    parameters = data.pop("parameters", None)
    return JSONResponse(drcore.sensitivity(data, parameters, methods))


_MODE_SHAPE_EXAMPLES = {"jet-transport": ("The jet's exact mode shape", _JET)}
_RESPONSE_EXAMPLES = {
    "jet-transport": ("The jet after 1 degree of sideslip", {**_JET, "duration_s": 30.0}),
    "rudder-doublet": (
        "The jet's response to a rudder doublet",
        {
            **_JET,
            "derivatives": {**_JET["derivatives"], **CONTROL_DERIVATIVES["jet-transport"]},
            "initial": {},
            "duration_s": 30.0,
            "input": {
                "control": "rudder",
                "shape": "doublet",
                "amplitude_deg": 2.0,
                "width_s": 2.0,
                "start_s": 1.0,
            },
        },
    ),
}


@router.post(
    "/mode-shape",
    operation_id="dutchRollModeShape",
    summary="The Dutch-roll mode shape, as phasors",
    response_model=schemas.ModeShape,
    response_class=JSONResponse,
    responses=PROBLEM_RESPONSES,
    openapi_extra=request_body("ModeShapeRequest", _MODE_SHAPE_EXAMPLES),
)
async def dutch_roll_mode_shape(request: Request, format: Format = None) -> Response:
    """The Dutch-roll eigenvector of ``method`` (default exact): each state's magnitude and
    phase. Its phasor diagram is ``POST /v1/dutch-roll/mode-shape/svg`` (also answered here
    for ``Accept: image/svg+xml`` or ``?format=svg``)."""
    return _mode_shape(await request.body(), _svg(request, format))


@router.post(
    "/mode-shape/svg",
    operation_id="dutchRollModeShapeSvg",
    summary="The Dutch-roll mode shape: the phasor diagram, as SVG",
    response_class=Response,
    responses=_SVG_RESPONSES,
    openapi_extra=request_body("ModeShapeRequest", _MODE_SHAPE_EXAMPLES),
)
async def dutch_roll_mode_shape_svg(request: Request) -> Response:
    """The phasor diagram of beta, pbar, rbar, phi and psi of ``method``'s eigenvector (the
    body of ``POST /v1/dutch-roll/mode-shape``), like the paper's Fig. 1."""
    return _mode_shape(await request.body(), True)


def _mode_shape(body: bytes, svg: bool) -> Response:
    data = _parse(_MODE_SHAPE, body)
    method = data.pop("method", "exact")
    shape = drcore.mode_shape(data, method)
    if svg:
        chart = phasor_chart(shape, data.get("name"), drcore.charts.condition(data))
        return Response(chart, media_type=SVG_MEDIA_TYPE)
    return JSONResponse(shape)


@router.post(
    "/response",
    operation_id="dutchRollResponse",
    summary="The response after an initial disturbance, or to an aileron or rudder input",
    response_model=schemas.FreeResponse,
    response_class=JSONResponse,
    responses=PROBLEM_RESPONSES,
    openapi_extra=request_body("ResponseRequest", _RESPONSE_EXAMPLES),
)
async def dutch_roll_response(request: Request, format: Format = None) -> Response:
    """x(t) = exp(A t) x0 of the exact (Eq. 1) or full linear model after ``initial`` (default
    1 degree of sideslip), forced by ``input`` if given (a step, pulse or doublet of aileron
    or rudder, exact for these piecewise-constant inputs; the aircraft needs that control's
    derivatives): beta, phi, psi in degrees and p, r in degrees per second at ``num`` even
    steps from 0 to ``duration_s``, with the input's series. Its chart is
    ``POST /v1/dutch-roll/response/svg`` (also answered here for ``Accept: image/svg+xml`` or
    ``?format=svg``)."""
    return _response(await request.body(), _svg(request, format))


@router.post(
    "/response/svg",
    operation_id="dutchRollResponseSvg",
    summary="The response after an initial disturbance or to a control input: the chart, as SVG",
    response_class=Response,
    responses=_SVG_RESPONSES,
    openapi_extra=request_body("ResponseRequest", _RESPONSE_EXAMPLES),
)
async def dutch_roll_response_svg(request: Request) -> Response:
    """The chart of beta, p, r, phi and psi against time, and of the input if one is given
    (the body of ``POST /v1/dutch-roll/response``)."""
    return _response(await request.body(), True)


def _response(body: bytes, svg: bool) -> Response:
    data = _parse(_RESPONSE, body)
    keys = ("initial", "duration_s", "num", "model", "input")
    options = {k: data.pop(k) for k in keys if k in data}
    result = drcore.response(data, **options)
    if svg:
        chart = response_chart(result, data.get("name"), drcore.charts.condition(data))
        return Response(chart, media_type=SVG_MEDIA_TYPE)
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
