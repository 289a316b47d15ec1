"""``POST /v1/dutch-roll/uncertainty``: P(Level) of one aircraft whose inputs are uncertain;
``/uncertainty/columns``: of each design of a fleet, given as the columnar batch's columns.

The body is read by the schema (``service.schemas.uncertainty``) and handed to
:func:`drcore.uncertainty` as the plain dict it yields. The Monte Carlo (up to
``DRCORE_MAX_SAMPLES`` samples, over a fleet designs times samples: seconds of work) runs in
the thread pool of the compute bound (``service.compute``), as a batch does: it does not stall
the event loop, and one over the time limit is answered 503.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import orjson
from fastapi import APIRouter, Request
from pydantic import TypeAdapter
from starlette.responses import Response

import drcore
from drcore.inputs import normalize
from service import schemas
from service.compute import evaluate_bounded
from service.errors import ProblemException, too_large_problem
from service.metrics import observe_batch
from service.openapi import PROBLEM_RESPONSES, request_body
from service.responses import JSONResponse, dumps
from service.routes.dutch_roll import _as_columns, _parse
from service.routing import RequestRoute

__all__ = ["COLUMNS_PATH", "DEFAULT_SAMPLES", "PATH", "response_examples", "router"]

router = APIRouter(prefix="/v1/dutch-roll", tags=["dutch-roll"], route_class=RequestRoute)

PATH = "/v1/dutch-roll/uncertainty"
"""The operation's path: an operation on one aircraft, its body bounded as theirs."""
COLUMNS_PATH = "/v1/dutch-roll/uncertainty/columns"
"""A fleet's: bounded as the columnar batch (``max_batch_items`` designs) and by the samples
(designs times samples at most ``max_samples``)."""
DEFAULT_SAMPLES = 100_000
_REQUEST = TypeAdapter(schemas.UncertaintyRequest)
_COLUMNS_REQUEST = TypeAdapter(schemas.UncertaintyColumnsRequest)
_OPTIONS = ("uncertain", "correlation", "seed", "methods", "modes")

_JET = drcore.examples()["jet-transport"]
_EXAMPLE = {
    **_JET,
    "handling_qualities": {"class": "III", "category": "B"},
    "uncertain": {
        "Cn_beta": {"sd_rel": 0.3},
        "Cn_rbar": {"sd_rel": 0.3},
        "Cl_pbar": {"low": -0.5, "high": -0.3},
    },
    "correlation": {"Cn_beta,Cn_rbar": 0.5},
    "samples": 10_000,
    "seed": 0,
}


@router.post(
    "/uncertainty",
    operation_id="dutchRollUncertainty",
    summary="P(Level) under uncertain inputs, by Monte Carlo",
    response_model=schemas.UncertaintyResult,
    response_class=JSONResponse,
    responses=PROBLEM_RESPONSES,
    openapi_extra=request_body(
        "UncertaintyRequest",
        {"jet-transport": ("The jet with uncertain yaw derivatives and roll damping", _EXAMPLE)},
    ),
)
async def dutch_roll_uncertainty(request: Request) -> Response:
    """The probability of each MIL-F-8785C Level (1, 2, 3, none: no Level met or no such mode)
    with its 95% Wilson interval, per method for the Dutch roll and from the exact solver for
    the roll, spiral and roll-spiral modes, when the ``uncertain`` inputs are normal (``sd``,
    ``sd_rel``) or uniform (``low``/``high``, ``half_width_rel``), optionally correlated (a
    Gaussian copula): ``samples`` seeded draws solved by the compiled kernel. Also the
    quantiles, mean and sd of zeta and omega_n (and of each other mode's quantity), and the
    inputs' shares of the spread of zeta, sampled beside the first-order estimate from the
    exact gradients. Samples whose inputs fail the checks (a negative inertia) are left out
    and counted in ``invalid_samples``."""
    body = await request.body()
    limit = request.app.state.settings.max_samples
    return await evaluate_bounded(request, _uncertainty, body, limit)


def _uncertainty(body: bytes, limit: int) -> Response:
    data: dict[str, Any] = _parse(_REQUEST, body)
    samples = data.pop("samples", DEFAULT_SAMPLES)
    options = {k: data.pop(k) for k in _OPTIONS if k in data}
    hq = data.pop("handling_qualities")
    # The aircraft checked by drcore first (its cross-field rules are drcore's), so that a bad
    # aircraft is a 422 whatever the number of samples, as a sweep's is whatever its points.
    drcore.Aircraft.from_dict({**data, "handling_qualities": hq})
    if samples > limit:
        detail = f"An uncertainty request takes at most {limit} samples; got {samples}."
        raise ProblemException(too_large_problem(["body", "samples"], detail))
    result = drcore.uncertainty(data, hq, options.pop("uncertain"), samples, **options)
    return JSONResponse(dumps(result))


_FLEET = _as_columns([
    _JET,
    {**_JET, "derivatives": _JET["derivatives"] | {"Cn_rbar": -0.25}},
    {**_JET, "derivatives": _JET["derivatives"] | {"Cn_rbar": -0.3}},
])  # fmt: skip
_COLUMNS_EXAMPLE = {
    "columns": _FLEET,
    "units": "imperial",
    "handling_qualities": {"class": "III", "category": "B"},
    "uncertain": {"Cn_beta": {"sd_rel": 0.3}, "Cn_rbar": {"sd_rel": 0.3}},
    "samples": 10_000,
    "seed": 0,
    "methods": ["exact"],
}


_OPTIONS_OF_EXAMPLE = ("handling_qualities", "uncertain", "samples", "correlation", "seed")


def response_examples() -> dict[str, Any]:
    """The answers to the operations' request examples, by operation id (made when the OpenAPI
    document is built: they need the compiled kernel)."""
    single = {k: v for k, v in _EXAMPLE.items() if k not in _OPTIONS_OF_EXAMPLE}
    fleet = {k: np.array(v) for k, v in _FLEET.items()}
    options = {k: _COLUMNS_EXAMPLE[k] for k in ("samples", "seed", "methods")}
    return {
        "dutchRollUncertainty": drcore.uncertainty(
            single, _EXAMPLE["handling_qualities"], _EXAMPLE["uncertain"], _EXAMPLE["samples"],
            _EXAMPLE["seed"], correlation=_EXAMPLE["correlation"],
        ),
        # As the route answers it: arrays as lists, NaN as null.
        "dutchRollUncertaintyColumns": orjson.loads(dumps(_contiguous(drcore.uncertainty(
            fleet, _COLUMNS_EXAMPLE["handling_qualities"], _COLUMNS_EXAMPLE["uncertain"],
            units="imperial", **options,
        )))),
    }  # fmt: skip


@router.post(
    "/uncertainty/columns",
    operation_id="dutchRollUncertaintyColumns",
    summary="P(Level) under uncertain inputs of each design of a fleet, in columns",
    response_model=schemas.UncertaintyColumnsResult,
    response_class=JSONResponse,
    responses=PROBLEM_RESPONSES,
    openapi_extra=request_body(
        "UncertaintyColumnsRequest",
        {"three-yaw-dampings": ("The jet at three values of C_n,rbar, each with C_n,beta and "
                                "C_n,rbar uncertain by 30%", _COLUMNS_EXAMPLE)},
    ),
)  # fmt: skip
async def dutch_roll_uncertainty_columns(request: Request) -> Response:
    """``/uncertainty`` for a fleet of designs given as the columnar batch's ``columns`` and
    ``units``: each design's P(Level) per mode and method with its interval, quantiles and
    drivers, every figure a list of one entry per design (``interval_95`` a list of
    ``[lo, hi]``), null where it does not exist. The distributions are every design's (a
    relative spread relative to each design's own value). Every design is sampled on the same
    normal scores of ``seed`` (common random numbers): a design's figures are its own
    ``/uncertainty`` answer with the same seed and samples, and the differences between
    designs are not sampling noise. At most ``DRCORE_MAX_BATCH_ITEMS`` designs and designs
    times ``samples`` at most ``DRCORE_MAX_SAMPLES`` (413 naming ``columns`` or ``samples``);
    a design that is not an aircraft (a bad input) is a 422 naming its column and row."""
    body = await request.body()
    request.state.input_shape = "columns"
    settings = request.app.state.settings
    limits = (settings.max_batch_items, settings.max_samples)
    return await evaluate_bounded(request, _fleet, body, limits)


def _fleet(body: bytes, limits: tuple[int, int]) -> Response:
    max_designs, max_samples = limits
    data: dict[str, Any] = _parse(_COLUMNS_REQUEST, body)
    columns = data.pop("columns")
    lengths = [len(v) for v in columns.values() if isinstance(v, list)]
    n = lengths[0] if lengths else 1
    if n > max_designs:
        detail = f"A batch takes at most {max_designs} aircraft; the columns have {n}."
        raise ProblemException(too_large_problem(["body", "columns"], detail))
    samples = data.pop("samples", DEFAULT_SAMPLES)
    hq = data.pop("handling_qualities")
    # The designs checked by drcore first (their cross-field rules are drcore's), so that a
    # bad design is a 422 naming its row whatever the samples, as one aircraft's is.
    normalize(columns, data["units"], handling_qualities=hq)
    if n * samples > max_samples:
        detail = (f"An uncertainty request takes at most {max_samples} samples in all (designs "
                  f"times samples); got {n} x {samples} = {n * samples}.")  # fmt: skip
        raise ProblemException(too_large_problem(["body", "samples"], detail))
    observe_batch("columns", n)
    options = {k: data.pop(k) for k in _OPTIONS if k in data}
    result = drcore.uncertainty(columns, hq, options.pop("uncertain"), samples,
                                units=data.pop("units"), **options)  # fmt: skip
    return JSONResponse(dumps(_contiguous(result)))


def _contiguous(value: Any) -> Any:
    """drcore's answer with each array C-contiguous, as the serializer needs (a figure per
    design is often a column of a table)."""
    if isinstance(value, np.ndarray):
        return np.ascontiguousarray(value)
    if isinstance(value, Mapping):
        return {k: _contiguous(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_contiguous(v) for v in value]
    return value
