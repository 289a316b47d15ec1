"""``/v1/dutch-roll/requirements``: the Level boundaries of one aircraft (drcore.requirements).

The body is read by the schema (``service.schemas.RequirementsRequest``) and handed to drcore
as the plain dict it yields. The search takes some tens of kernel calls (about 30 ms of one
core for eleven inputs), so it runs in the compute pool under the request's time limit, as a
sweep does, rather than on the event loop.
"""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter, Request
from pydantic import TypeAdapter, ValidationError
from starlette.responses import Response

import drcore
from service import schemas
from service.compute import evaluate_bounded
from service.errors import ProblemException, validation_problem
from service.openapi import PROBLEM_RESPONSES, request_body
from service.responses import JSONResponse
from service.routing import RequestRoute

__all__ = ["PATH", "router"]

router = APIRouter(prefix="/v1/dutch-roll", tags=["dutch-roll"], route_class=RequestRoute)

PATH = "/v1/dutch-roll/requirements"
"""An operation on one aircraft: bounded by the single aircraft's body limit."""

_REQUIREMENTS = TypeAdapter(schemas.RequirementsRequest)
_JET = drcore.examples()["jet-transport"]
_EXAMPLE = {
    **_JET,
    "handling_qualities": {"class": "III", "category": "B"},
    "parameters": ["Cn_rbar", "Cl_beta", "izz"],
}


def _requirements(body: bytes) -> Response:
    try:
        data: dict[str, Any] = _REQUIREMENTS.validate_json(body)
    except ValidationError as exc:
        raise ProblemException(validation_problem(exc)) from None
    hq = data.pop("handling_qualities")
    parameters = data.pop("parameters", None)
    methods = data.pop("methods", drcore.design.DEFAULT_METHODS)
    return JSONResponse(drcore.requirements(data, hq, parameters, methods))


@router.post(
    "/requirements",
    operation_id="dutchRollRequirements",
    summary="Level boundaries: the input values at which each mode's Level changes",
    response_model=schemas.RequirementsResult,
    response_class=JSONResponse,
    responses=PROBLEM_RESPONSES,
    openapi_extra=request_body(
        "RequirementsRequest",
        {
            "jet-transport": (
                "The README's jet as a Class III airplane in Category B: how far to Level 1",
                _EXAMPLE,
            )
        },
    ),
)
async def dutch_roll_requirements(request: Request) -> Response:
    """For each input (default the nine stability derivatives, ixx, izz), each method's Dutch
    roll and the exact solver's roll and spiral: the current value and Level, the value nearest
    it at which the mode reaches a better Level (``better``) and a worse one (``worse``), each
    with the Level there and the requirement that governs; null where no value in the input's
    plausible range does; and per method the smallest relative change of one input that makes
    the Dutch roll Level 1. Found on the exact gradients (Newton's method, bracketed) to 1e-9
    relative; the value returned has the Level stated."""
    return await evaluate_bounded(request, _requirements, await request.body())
