"""``/v1/dutch-roll/yaw-damper``: one aircraft's yaw damper (``drcore.yaw_damper``), as JSON or,
at ``/svg``, as the root-locus chart (an operation of its own that answers only SVG)."""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter, Request
from pydantic import TypeAdapter
from starlette.responses import Response

import drcore
from drcore.examples import CONTROL_DERIVATIVES
from service import schemas
from service.locus import locus_chart
from service.openapi import PROBLEM_RESPONSES, request_body
from service.responses import JSONResponse
from service.routes.dutch_roll import _parse
from service.routing import RequestRoute
from service.svg import SVG_MEDIA_TYPE

__all__ = ["PATHS", "router"]

router = APIRouter(prefix="/v1/dutch-roll", tags=["dutch-roll"], route_class=RequestRoute)

PATHS = ("/v1/dutch-roll/yaw-damper", "/v1/dutch-roll/yaw-damper/svg")
"""The operations on one aircraft here (each bounded as the others on one aircraft)."""

_REQUEST = TypeAdapter(schemas.YawDamperRequest)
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
