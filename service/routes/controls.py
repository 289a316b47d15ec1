"""``/v1/dutch-roll/transfer-functions``: the responses to the controls in the frequency domain.

The transfer functions of the lateral model from the aileron and the rudder to beta, p, r and
phi (``drcore.transfer_functions``), as JSON, and their Bode plot as an SVG operation of its
own. The body is read by the schema and handed to drcore as the plain dict it yields, as the
other operations on one aircraft are.
"""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter, Request
from pydantic import TypeAdapter, ValidationError
from starlette.responses import Response

import drcore
from drcore.examples import CONTROL_DERIVATIVES
from service import schemas
from service.errors import ProblemException, validation_problem
from service.openapi import PROBLEM_RESPONSES, request_body
from service.pictures import bode_chart
from service.responses import JSONResponse
from service.routing import RequestRoute
from service.svg import SVG_MEDIA_TYPE

__all__ = ["SINGLE_AIRCRAFT_PATHS", "router"]

router = APIRouter(prefix="/v1/dutch-roll", tags=["dutch-roll"], route_class=RequestRoute)

SINGLE_AIRCRAFT_PATHS = ("/v1/dutch-roll/transfer-functions",
                         "/v1/dutch-roll/transfer-functions/svg")  # fmt: skip
"""Operations on one aircraft, bounded as the others (``dutch_roll.SINGLE_AIRCRAFT_BYTES``)."""

_TRANSFER = TypeAdapter(schemas.TransferFunctionsRequest)
_OPTIONS = ("outputs", "inputs", "model", "frequencies_rad_s")

_JET = drcore.examples()["jet-transport"]
_JET_CONTROLS = {
    **_JET,
    "derivatives": {**_JET["derivatives"], **CONTROL_DERIVATIVES["jet-transport"]},
}
_EXAMPLES = {
    "jet-transport": ("The jet's eight transfer functions", _JET_CONTROLS),
    "yaw-rate-rudder": (
        "The jet's yaw rate over rudder, at three frequencies",
        {
            **_JET_CONTROLS,
            "outputs": ["r"],
            "inputs": ["rudder"],
            "frequencies_rad_s": [0.1, 1.0, 10.0],
        },
    ),
}
_SVG_ONLY: dict[int | str, dict[str, Any]] = {
    200: {
        "description": "The Bode plot: magnitude (dB) and phase (deg) against log frequency.",
        "content": {SVG_MEDIA_TYPE: {"schema": {"type": "string"}}},
    },
    **PROBLEM_RESPONSES,
}


class SVGResponse(Response):
    """An SVG document."""

    media_type = SVG_MEDIA_TYPE


def _parse(body: bytes) -> dict[str, Any]:
    try:
        data: dict[str, Any] = _TRANSFER.validate_json(body)
    except ValidationError as exc:
        raise ProblemException(validation_problem(exc)) from None
    return data


def _transfer_functions(data: dict[str, Any]) -> dict[str, Any]:
    options = {k: data.pop(k) for k in _OPTIONS if k in data}
    return drcore.transfer_functions(data, **options)


@router.post(
    "/transfer-functions",
    operation_id="dutchRollTransferFunctions",
    summary="Transfer functions from aileron and rudder, and their frequency response",
    response_model=schemas.TransferFunctions,
    response_class=JSONResponse,
    responses=PROBLEM_RESPONSES,
    openapi_extra=request_body("TransferFunctionsRequest", _EXAMPLES),
)
async def dutch_roll_transfer_functions(request: Request) -> Response:
    """G(s) = C (s I - A)^-1 B of the exact (Eq. 1) or full linear model, s in 1/s, from each
    of ``inputs`` (rad; default the controls the aircraft has derivatives of: a control asked
    for without them is a 422 naming them) to each of ``outputs`` (beta, phi in rad, p, r in
    rad/s): numerator and denominator coefficients (highest power of s first), poles, zeros
    and gain (scipy.signal.tf2zpk's k), and the magnitude (dB) and unwrapped phase (deg) at
    ``frequencies_rad_s``; null where a value does not exist (the zero function's magnitude)."""
    data = _parse(await request.body())
    return JSONResponse(_transfer_functions(data))


@router.post(
    "/transfer-functions/svg",
    operation_id="dutchRollTransferFunctionsSvg",
    summary="Bode plot of the transfer functions from aileron and rudder",
    response_class=SVGResponse,
    responses=_SVG_ONLY,
    openapi_extra=request_body("TransferFunctionsRequest", _EXAMPLES),
)
async def dutch_roll_transfer_functions_svg(request: Request) -> Response:
    """The Bode plot of the asked transfer functions (the body as for
    ``/v1/dutch-roll/transfer-functions``): magnitude (dB) above, phase (deg) below, against
    log frequency, one line per output and input."""
    data = _parse(await request.body())
    name = data.get("name")
    return SVGResponse(bode_chart(_transfer_functions(data), name))
