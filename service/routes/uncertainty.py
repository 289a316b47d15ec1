"""``POST /v1/dutch-roll/uncertainty``: P(Level) of one aircraft whose inputs are uncertain.

The body is read by the schema (``service.schemas.uncertainty``) and handed to
:func:`drcore.uncertainty` as the plain dict it yields. The Monte Carlo (up to
``DRCORE_MAX_SAMPLES`` samples, seconds of work) runs in the thread pool of the compute bound
(``service.compute``), as a batch does: it does not stall the event loop, and one over the time
limit is answered 503.
"""

from __future__ import annotations

from typing import Any

from fastapi import APIRouter, Request
from pydantic import TypeAdapter
from starlette.responses import Response

import drcore
from service import schemas
from service.compute import evaluate_bounded
from service.errors import ProblemException, too_large_problem
from service.openapi import PROBLEM_RESPONSES, request_body
from service.responses import JSONResponse, dumps
from service.routes.dutch_roll import _parse
from service.routing import RequestRoute

__all__ = ["DEFAULT_SAMPLES", "PATH", "router"]

router = APIRouter(prefix="/v1/dutch-roll", tags=["dutch-roll"], route_class=RequestRoute)

PATH = "/v1/dutch-roll/uncertainty"
"""The operation's path: an operation on one aircraft, its body bounded as theirs."""
DEFAULT_SAMPLES = 100_000
_REQUEST = TypeAdapter(schemas.UncertaintyRequest)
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
    "samples": 100_000,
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
