"""``/v1/dutch-roll/yaw-damper``: one aircraft's yaw damper (``drcore.yaw_damper``), as JSON or,
at ``/svg``, as the root-locus chart (an operation of its own that answers only SVG); and at
``/columns`` a fleet's (``drcore.yaw_damper_columns``), in columns."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from fastapi import APIRouter, Request
from pydantic import TypeAdapter
from starlette.responses import Response

import drcore
from drcore.examples import CONTROL_DERIVATIVES
from drcore.physics.yaw_damper import Z_NAMES
from service import schemas
from service.compute import evaluate_bounded
from service.locus import locus_chart
from service.openapi import PROBLEM_RESPONSES, request_body
from service.responses import JSONResponse, dumps
from service.routes.dutch_roll import _as_columns, _parse, _row_error, fleet_size
from service.routing import RequestRoute
from service.svg import SVG_MEDIA_TYPE

__all__ = ["PATHS", "router"]

router = APIRouter(prefix="/v1/dutch-roll", tags=["dutch-roll"], route_class=RequestRoute)

PATHS = ("/v1/dutch-roll/yaw-damper", "/v1/dutch-roll/yaw-damper/svg")
"""The operations on one aircraft here (each bounded as the others on one aircraft); the
fleet's, ``/yaw-damper/columns``, is bounded as the columnar batch (``max_batch_items``)."""
INLINE_BYTES = 1024
"""A fleet's body this small (two rows at most) is answered on the event loop, as one
aircraft's yaw damper is; a larger one in the compute pool. Each row costs some 1 ms (on this
machine, loaded: 3.3 ms for one row's target, 26 ms for 25 rows, 134 ms for 100), beside which
the thread hop is nothing."""

_REQUEST = TypeAdapter(schemas.YawDamperRequest)
_COLUMNS_REQUEST = TypeAdapter(schemas.YawDamperColumnsRequest)
_OPTIONS = ("gain", "target", "washout_s", "gain_range", "model", "locus_points")

_JET = drcore.examples()["jet-transport"]
_JET["derivatives"] |= CONTROL_DERIVATIVES["jet-transport"]
_EXAMPLES = {
    "level-1": (
        "The paper's jet brought to Level 1 (Class III, Category B), 2 s washout",
        {**_JET, "handling_qualities": {"class": "III", "category": "B"},
         "target": {"level": 1}, "washout_s": 2.0, "gain_range": [0.0, 0.5]},
    ),
    "gain": ("The paper's jet with K = 0.5 s and a 2 s washout",
             {**_JET, "gain": 0.5, "washout_s": 2.0}),
    "damping-ratio": ("The smallest gain for a damping ratio of 0.3",
                      {**_JET, "target": {"damping_ratio": 0.3}, "washout_s": 2.0}),
}  # fmt: skip


class SvgResponse(Response):
    media_type = SVG_MEDIA_TYPE


def _answer(body: bytes) -> tuple[dict[str, Any], dict[str, Any]]:
    data = _parse(_REQUEST, body)
    options = {k: data.pop(k) for k in _OPTIONS if k in data}
    return drcore.yaw_damper(data, **options), data


@router.post(
    "/yaw-damper",
    operation_id="dutchRollYawDamper",
    summary="A yaw damper: the closed loop, the gain for a target, the root locus",
    response_model=schemas.YawDamperResult,
    response_class=JSONResponse,
    responses=PROBLEM_RESPONSES,
    openapi_extra=request_body("YawDamperRequest", _EXAMPLES),
)
async def dutch_roll_yaw_damper(request: Request) -> Response:
    """The rudder driven from the washed-out yaw rate, dr = -sgn(C_n,dr) K (tau s / (tau s +
    1)) r (SPEC section 10). Given ``gain``: the closed loop's Dutch roll, roll and spiral
    (and their Levels with ``handling_qualities``). Given ``target`` (``{"damping_ratio": z}``
    or ``{"level": n}``): the smallest gain in ``gain_range`` that meets it, or ``gain`` null
    with the ``reason`` (the rudder cannot reach it; the washout limits it). Always the open
    loop and the root locus over ``gain_range``. The aircraft needs ``derivatives.Cn_dr``
    (non-zero)."""
    result, _ = _answer(await request.body())
    return JSONResponse(result)


@router.post(
    "/yaw-damper/svg",
    operation_id="dutchRollYawDamperChart",
    summary="The yaw damper's root locus, as SVG",
    response_class=SvgResponse,
    responses={
        200: {
            "description": "The root locus in the complex plane (SVG).",
            "content": {SVG_MEDIA_TYPE: {"schema": {"type": "string"}}},
        },
        **PROBLEM_RESPONSES,
    },
    openapi_extra=request_body("YawDamperRequest", _EXAMPLES),
)
async def dutch_roll_yaw_damper_chart(request: Request) -> Response:
    """The request of ``/yaw-damper``, drawn: the closed loop's roots per s over the gain
    range, the open-loop roots (x), the roots at the gain asked or found (squares), and the
    Level 1 and 2 boundaries of MIL-F-8785C Table VI for the asked class and category (the
    damping-ratio rays, the zeta omega_n line, the omega_n arc)."""
    result, data = _answer(await request.body())
    return Response(locus_chart(result, data.get("name")), media_type=SVG_MEDIA_TYPE)


_FLEET = _as_columns([_JET, {**_JET, "derivatives": _JET["derivatives"] | {"Cn_dr": -0.05}}])
_COLUMNS_EXAMPLES = {
    "level-1": (
        "The paper's jet and the jet with half its rudder power, each brought to Level 1 "
        "(Class III, Category B), 2 s washout",
        {"columns": _FLEET, "units": "imperial", "target": {"level": 1}, "washout_s": 2.0,
         "handling_qualities": {"class": "III", "category": "B"}},
    ),
    "gains": (
        "The same two, each at its own gain, without washout",
        {"columns": _FLEET, "units": "imperial", "gain": [0.5, 1.0]},
    ),
}  # fmt: skip


@router.post(
    "/yaw-damper/columns",
    operation_id="dutchRollYawDamperColumns",
    summary="A fleet's yaw dampers, in columns: the gain each design needs",
    response_model=schemas.YawDamperColumnsResult,
    response_class=JSONResponse,
    responses=PROBLEM_RESPONSES,
    openapi_extra=request_body("YawDamperColumnsRequest", _COLUMNS_EXAMPLES),
)
async def dutch_roll_yaw_damper_columns(request: Request) -> Response:
    """``/yaw-damper`` for a fleet given as the columnar batch's ``columns`` and ``units``, in
    one call of the same compiled passes: each row's smallest gain that meets ``target``, or
    each row's loop closed at ``gain`` (one, or a list); ``washout_s`` one or a list (null: no
    washout for that row). The answer is columns, one entry per row, null where a quantity
    does not exist, complex roots as ``{"re", "im"}``; ``reason`` says why a row's gain is
    null. A row that cannot be evaluated (a bad input, no rudder) is null throughout and
    listed in ``row_errors``; the other rows are answered. No root locus: ask ``/yaw-damper``
    for one design's."""
    body = await request.body()
    request.state.input_shape = "columns"
    limit = request.app.state.settings.max_batch_items
    return await evaluate_bounded(request, _fleet, body, limit, inline=len(body) <= INLINE_BYTES)


def _fleet(body: bytes, limit: int) -> Response:
    data = _parse(_COLUMNS_REQUEST, body)
    columns = data.pop("columns")
    fleet_size(columns, limit)
    washout = data.pop("washout_s", None)
    if isinstance(washout, list):  # null: no washout for that row, as the library's NaN
        washout = [math.nan if w is None else w for w in washout]
    result = drcore.yaw_damper_columns(columns, data.pop("units"), washout_s=washout,
                                       errors="collect", **data)  # fmt: skip
    errors: dict[int, drcore.InputError] = result.pop("errors")
    return JSONResponse(dumps({
        "columns": {name: _column(name, col) for name, col in result.items()},
        "row_errors": [_row_error(i, exc) for i, exc in errors.items()],
    }))  # fmt: skip


_COMPLEX = {f"{name}_per_s" for name in Z_NAMES}


def _column(name: str, column: Any) -> Any:
    """A column as the contract's: complex as its parts, flags as booleans, Levels as
    integers, null where NaN (the serializer writes a float array's NaN as null)."""
    if name in _COMPLEX:
        return {"re": np.ascontiguousarray(column.real), "im": np.ascontiguousarray(column.imag)}
    if name in ("oscillatory", "coupled"):
        return [None if math.isnan(x) else x == 1.0 for x in column.tolist()]
    if name.endswith("_level"):
        return [None if math.isnan(x) else int(x) for x in column.tolist()]
    if isinstance(column, list):  # the reasons
        return column
    return np.ascontiguousarray(column)  # drcore's columns are views of one table
