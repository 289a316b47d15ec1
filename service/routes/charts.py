"""The zeta-omega_n chart (``/v1/dutch-roll/zeta-omega/...``): SVG only.

Each operation reads its body with the schema of the numbers' operation it draws (the single
request, the batch, the sweep) and answers ``drcore.charts``'s SVG text: the numbers are
drcore's, computed and drawn there; this module computes none.
"""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter, Request
from pydantic import ValidationError
from starlette.responses import Response

import drcore
import drcore.charts
from service import schemas
from service.compute import evaluate_bounded
from service.metrics import observe_batch
from service.openapi import PROBLEM_RESPONSES, request_body
from service.routes.dutch_roll import (
    _JET,
    _LIGHT,
    _REQUEST,
    _SWEEP,
    INLINE_BYTES,
    _as_columns,
    _parse,
    _too_many,
    _valid_items,
    sweep_values,
)
from service.routing import RequestRoute
from service.svg import SVG_MEDIA_TYPE

__all__ = ["SINGLE_AIRCRAFT_PATHS", "router"]

router = APIRouter(prefix="/v1/dutch-roll", tags=["dutch-roll"], route_class=RequestRoute)

SINGLE_AIRCRAFT_PATHS = ("/v1/dutch-roll/zeta-omega/svg",)
"""The chart operations on one aircraft (bounded as the single request's body is)."""
_HQ = {"class": "III", "category": "B"}


class SVGResponse(Response):
    media_type = SVG_MEDIA_TYPE


_ONLY_SVG: dict[int | str, dict[str, Any]] = {
    200: {
        "description": "The chart, as SVG.",
        "content": {SVG_MEDIA_TYPE: {"schema": {"type": "string"}}},
    },
    **PROBLEM_RESPONSES,
}


@router.post(
    "/zeta-omega/svg",
    operation_id="dutchRollZetaOmegaChart",
    summary="The zeta-omega_n chart of one aircraft",
    response_class=SVGResponse,
    responses=_ONLY_SVG,
    openapi_extra=request_body(
        "DutchRollRequest",
        {"jet-transport": ("The jet, Class III, Category B", {**_JET, "handling_qualities": _HQ})},
    ),
)
async def zeta_omega_chart(request: Request) -> Response:
    """The Dutch roll's damping ratio against its natural frequency, each method a marker, on
    the Level 1, 2 and 3 regions of MIL-F-8785C Table VI for ``handling_qualities`` (without
    them, no regions: the chart says so), at the aircraft's flight condition. The regions are
    the table's without the increment; where omega_n^2 |phi/beta| exceeds 20 (rad/s)^2 the
    method's own raised minima are drawn dashed in its colour (a whole boundary for a Level
    the increment decides, a tick at its omega_n for each raised Level), and a note states
    them."""
    data = _parse(_REQUEST, await request.body())
    methods = data.pop("methods", schemas.DEFAULT_METHODS)
    return SVGResponse(drcore.charts.zeta_omega(data, methods=methods))


@router.post(
    "/zeta-omega/batch/svg",
    operation_id="dutchRollZetaOmegaBatchChart",
    summary="The zeta-omega_n chart of many aircraft",
    response_class=SVGResponse,
    responses=_ONLY_SVG,
    openapi_extra=request_body(
        "BatchRequest",
        {
            "rows": ("Both of the paper's aircraft, Class I, Category A",
                     {"aircraft": [_JET, _LIGHT], "handling_qualities": {"class": "I",
                                                                         "category": "A"}}),
            "columns": ("The same as columns",
                        {"columns": _as_columns([_JET, _LIGHT]), "units": "imperial",
                         "handling_qualities": {"class": "I", "category": "A"}}),
        },
    ),
)  # fmt: skip
async def zeta_omega_batch_chart(request: Request) -> Response:
    """The batch request's aircraft (``aircraft`` or ``columns`` with ``units``) on one
    zeta-omega_n chart, a marker per aircraft and method, on the Level regions of
    ``handling_qualities`` (an aircraft whose omega_n^2 |phi/beta| raises its minimum zeta
    omega_n with its own raised minima, dashed). An aircraft that is not valid is left out,
    as the batch answers it with an error in its place: the chart lists it and why, and
    ``<g class="left-out" data-rows="...">`` gives the places; when none is valid, the first
    one's 422."""
    body = await request.body()
    limit = request.app.state.settings.max_batch_items
    request.state.input_shape = "batch"
    inline = len(body) <= INLINE_BYTES
    return await evaluate_bounded(request, _batch, body, limit, request, inline=inline)


def _batch(body: bytes, limit: int, request: Request) -> Response:
    envelope, read = schemas.batch_readers(limit)
    try:
        data = read.validate_json(body)
        excluded: dict[int, str] = {}
    except ValidationError as exc:
        _too_many(exc, limit)
        # As the batch reads it: the envelope's problems fail the request; an aircraft the
        # schema refuses is left out of the chart, which lists it, as drcore's refusals are.
        data = _parse(envelope, body)
        if "aircraft" not in data:
            data = _parse(read, body)  # columns: their reading's problem is the request's
        valid, _, problems = _valid_items(data["aircraft"])
        if not valid:
            data = _parse(read, body)  # nothing to draw: the aircraft's problems
        excluded = {i: _reason(p["error"]) for i, p in problems.items()}
        data["aircraft"] = valid
    methods = data.get("methods", schemas.DEFAULT_METHODS)
    hq = data.get("handling_qualities")
    if "columns" in data:
        request.state.input_shape = "columns"
        chart = drcore.charts.zeta_omega(data["columns"], hq, methods, units=data["units"],
                                         errors="collect")  # fmt: skip
        return SVGResponse(chart)
    observe_batch("rows", len(data["aircraft"]) + len(excluded))
    return SVGResponse(drcore.charts.zeta_omega(data["aircraft"], hq, methods, errors="collect",
                                                excluded=excluded))  # fmt: skip


def _reason(problem: dict[str, Any]) -> str:
    """Why the schema refused an aircraft, for the chart: its first error, at its field."""
    first = (problem.get("errors") or [{}])[0]
    field = ".".join(str(part) for part in first.get("loc", [])[3:])
    return f"{field or 'the aircraft'}: {first.get('msg', problem.get('detail', ''))}"


@router.post(
    "/zeta-omega/sweep/svg",
    operation_id="dutchRollZetaOmegaSweepChart",
    summary="The zeta-omega_n chart of a sweep",
    response_class=SVGResponse,
    responses=_ONLY_SVG,
    openapi_extra=request_body(
        "SweepRequest",
        {
            "yaw-damping": (
                "The jet as its yaw damping C_n,rbar grows, Class III, Category B",
                {"aircraft": _JET, "parameter": "Cn_rbar",
                 "values": {"start": -0.05, "stop": -0.5, "num": 30}, "handling_qualities": _HQ},
            )
        },
    ),
)  # fmt: skip
async def zeta_omega_sweep_chart(request: Request) -> Response:
    """The sweep request's points on the zeta-omega_n chart: each method's Dutch roll a path
    through the Level regions of ``handling_qualities`` (or the aircraft's own) as
    ``parameter`` takes ``values``."""
    body = await request.body()
    limit = request.app.state.settings.max_sweep_points
    request.state.input_shape = "sweep"
    return await evaluate_bounded(request, _sweep, body, limit)


def _sweep(body: bytes, limit: int) -> Response:
    data = _parse(_SWEEP, body)
    aircraft = drcore.Aircraft.from_dict(data["aircraft"])
    values = sweep_values(data["values"], limit)
    methods = data.get("methods", schemas.DEFAULT_METHODS)
    return SVGResponse(drcore.charts.zeta_omega_sweep(
        aircraft, data["parameter"], values, data.get("handling_qualities"), methods,
    ))  # fmt: skip
