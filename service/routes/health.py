"""``/healthz``: liveness; ``/readyz``: readiness."""

from __future__ import annotations

import math

from fastapi import APIRouter, FastAPI, Request
from starlette.responses import Response

import drcore
from drcore.evaluate import warmup_small
from service import schemas
from service.errors import problem
from service.openapi import problem_response
from service.responses import JSONResponse, ProblemResponse, dumps
from service.startup import RETRY_AFTER_S, SelfCheck, wait_for_compile

__all__ = ["finish_warmup", "router", "self_check"]

router = APIRouter(tags=["health"])

_OK = dumps({"status": "ok"})
_READY = dumps({"status": "ready"})
_JET = drcore.examples()["jet-transport"]


def self_check() -> bool:
    """Whether the numerical core is compiled (or loaded from its cache) and answers the paper's
    jet transport as it should: a damped oscillatory exact root with finite parts. The rest
    (handling qualities, sensitivities, LAPACK's second pass, the parallel loops, the yaw
    damper) is compiled by :func:`finish_warmup`, after."""
    try:
        wait_for_compile()
        warmup_small()
        z = drcore.evaluate(_JET, ["exact"])["methods"]["exact"]["eigenvalue"]
    except Exception:
        return False
    return z is not None and math.isfinite(z["re"]) and math.isfinite(z["im"]) and z["re"] < 0


def finish_warmup() -> None:
    """The rest of :func:`drcore.warmup`, once the service is ready."""
    drcore.warmup()


def is_ready(app: FastAPI) -> bool:
    """The application has passed its self-check (started by the lifespan, or now when there
    was none) and is not stopping."""
    if getattr(app.state, "ready", None) is None:
        app.state.ready = self_check()
    return bool(app.state.ready)


def _starting(app: FastAPI) -> bool:
    check: SelfCheck | None = getattr(app.state, "self_check", None)
    return check is not None and check.running


@router.get(
    "/healthz",
    operation_id="healthz",
    summary="Liveness",
    response_model=schemas.Health,
    response_class=JSONResponse,
)
async def healthz() -> Response:
    """``{"status": "ok"}`` while the process serves requests."""
    return JSONResponse(_OK)


@router.get(
    "/readyz",
    operation_id="readyz",
    summary="Readiness",
    response_model=schemas.Readiness,
    response_class=JSONResponse,
    responses={503: problem_response("Not ready: starting, stopping, or the self-check failed.")},
)
async def readyz(request: Request) -> Response:
    """``{"status": "ready"}`` once the numerical core has passed its self-check (the paper's
    jet transport, evaluated at startup) and until the server begins to stop; a 503 problem
    otherwise. Never asks for an API key."""
    # While the kernel compiles (a first start) or loads, the server already listens: the
    # 503 says which, with Retry-After.
    if is_ready(request.app):
        return JSONResponse(_READY)
    if _starting(request.app):
        detail = (
            "The service is starting: its numerical core is being compiled (on a first start, "
            "tens of seconds) or loaded from its cache."
        )
    else:
        detail = "The service is not ready: it is stopping, or its self-check failed."
    headers = {"Retry-After": str(RETRY_AFTER_S)}
    return ProblemResponse(problem(503, "not-ready", "Service Unavailable", detail), 503, headers)
