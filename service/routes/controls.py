"""``/v1/dutch-roll/transfer-functions``: the responses to the controls in the frequency domain.

The transfer functions of the lateral model from the aileron and the rudder to beta, p, r and
phi (``drcore.transfer_functions``), as JSON, and their Bode plot as an SVG operation of its
own. The body is read by the schema and handed to drcore as the plain dict it yields, as the
other operations on one aircraft are. At ``/columns``, a fleet's
(``drcore.transfer_functions_columns``), bounded as the columnar batch (``max_batch_items``).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from fastapi import APIRouter, Request
from pydantic import TypeAdapter, ValidationError
from starlette.responses import Response

import drcore
from drcore.examples import CONTROL_DERIVATIVES
from service import schemas
from service.compute import evaluate_bounded
from service.errors import ProblemException, validation_problem
from service.openapi import PROBLEM_RESPONSES, request_body
from service.pictures import bode_chart
from service.responses import JSONResponse, dumps
from service.routes.dutch_roll import _as_columns, _row_error, fleet_size
from service.routes.dutch_roll import _parse as _parse_with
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


_COLUMNS = TypeAdapter(schemas.TransferFunctionsColumnsRequest)
INLINE_BYTES = 1024
"""A fleet's body this small (two rows at most) is answered on the event loop, as one
aircraft's transfer functions are; a larger one in the compute pool."""
_FLEET = _as_columns([
    _JET_CONTROLS,
    {**_JET_CONTROLS, "derivatives": {**_JET_CONTROLS["derivatives"], "Cn_dr": -0.05}},
])  # fmt: skip
_COLUMNS_EXAMPLES = {
    "yaw-rate-rudder": (
        "Yaw rate over rudder of the paper's jet and of the jet with half its rudder power",
        {"columns": _FLEET, "units": "imperial", "outputs": ["r"], "inputs": ["rudder"]},
    ),
}


@router.post(
    "/transfer-functions/columns",
    operation_id="dutchRollTransferFunctionsColumns",
    summary="A fleet's transfer functions from aileron and rudder, in columns",
    response_model=schemas.TransferFunctionsColumnsResult,
    response_class=JSONResponse,
    responses=PROBLEM_RESPONSES,
    openapi_extra=request_body("TransferFunctionsColumnsRequest", _COLUMNS_EXAMPLES),
)
async def dutch_roll_transfer_functions_columns(request: Request) -> Response:
    """``/transfer-functions`` for a fleet given as the columnar batch's ``columns`` and
    ``units``, in one call of the same compiled coefficient loop: per output and input, each
    row's ``numerator`` (s^3 .. s^0) and ``denominator`` (s^4 .. s^0), ``poles`` and ``zeros``
    (``{"re", "im"}``, one row per aircraft) and ``gain``. A row without a control asked for
    is null in its functions; a control that no row has is a 422 naming it. A row that cannot
    be evaluated is null throughout and listed in ``row_errors``; the other rows are answered.
    No frequency response: ask ``/transfer-functions`` for one design's."""
    body = await request.body()
    request.state.input_shape = "columns"
    limit = request.app.state.settings.max_batch_items
    return await evaluate_bounded(request, _fleet, body, limit, inline=len(body) <= INLINE_BYTES)


def _rows(z: Any) -> dict[str, Any]:
    return {"re": np.ascontiguousarray(z.real), "im": np.ascontiguousarray(z.imag)}


def _fleet(body: bytes, limit: int) -> Response:
    data = _parse_with(_COLUMNS, body)
    columns = data.pop("columns")
    fleet_size(columns, limit)
    result = drcore.transfer_functions_columns(columns, data.pop("units"), errors="collect",
                                               **data)  # fmt: skip
    errors: dict[int, drcore.InputError] = result.pop("errors")
    # The serializer writes a float array's NaN as null.
    functions = [
        {**f, "poles": _rows(f["poles"]), "zeros": _rows(f["zeros"])} for f in result["functions"]
    ]
    return JSONResponse(dumps({
        "model": result["model"],
        "functions": functions,
        "row_errors": [_row_error(i, exc) for i, exc in errors.items()],
    }))  # fmt: skip
