"""The ASGI application: :func:`create_app` builds it from :class:`~service.config.Settings`;
``app`` is the one uvicorn serves (``service.main:app``), configured from the environment."""

from __future__ import annotations

from collections.abc import AsyncIterator
from contextlib import asynccontextmanager
from typing import Any

from fastapi import FastAPI
from fastapi.encoders import jsonable_encoder as jsonable
from fastapi.routing import APIRoute
from fastapi.telemetry import TelemetryConfig
from starlette.middleware import Middleware

import drcore
from service.access import AccessMiddleware
from service.budget import ResponseBudget
from service.compute import ComputeGate
from service.config import Settings
from service.cors import CorsMiddleware
from service.errors import install_handlers
from service.middleware import RequestMiddleware
from service.openapi import build_openapi, problem_response
from service.responses import JSONResponse
from service.routes import (
    charts,
    controls,
    docs,
    dutch_roll,
    examples,
    health,
    metrics,
    requirements,
    uncertainty,
    yaw_damper,
)
from service.security import ApiKeyMiddleware, document_security
from service.startup import SelfCheck

__all__ = ["app", "create_app"]

_DESCRIPTION = """\
The Dutch-roll mode of an aircraft by the exact lateral eigenproblem, the traditional
approximation and W. F. Phillips' improved closed-form approximation (Journal of Aircraft, 2000),
plus the full lateral model with I_xz and C_Y,pbar.

Complex numbers are `{"re", "im"}`; every number in a response is finite, and a quantity that
does not exist is `null`. Every error is an RFC 9457 `application/problem+json` document.
`GET /v1/examples` gives the paper's two aircraft, ready to POST.

Every response carries an `X-Request-ID` (the request's own, if it sent a sane one). When the
service runs with API keys, every route but `/healthz`, `/readyz`, `/docs` and `/openapi.json`
needs one, as `Authorization: Bearer <key>` or `X-API-Key: <key>`.
"""

_TAGS = [
    {"name": "dutch-roll", "description": "Evaluate one aircraft, a batch, or a sweep."},
    {"name": "examples", "description": "The paper's worked examples."},
    {"name": "health", "description": "Liveness and readiness."},
    {"name": "operations", "description": "Metrics for operators."},
]

TELEMETRY_OFF: TelemetryConfig = {
    "tracing": False,
    "metrics": False,
    "logs": False,
    "operation_spans": False,
}

_UNAUTHORIZED = problem_response(
    "No API key, or not a valid one (only when the service runs with API keys)."
)
_BOUNDED_ROUTES = (
    "/v1/dutch-roll/batch",
    "/v1/dutch-roll/sweep",
    "/v1/dutch-roll/sweep/svg",
    requirements.PATH,
    uncertainty.PATH,
    uncertainty.COLUMNS_PATH,
)
_TIMED_OUT_BODY = problem_response("The request body did not arrive within the body timeout.")
_OVER_BOUND = problem_response(
    "The evaluation did not finish within the compute bound of one request, or the server "
    "holds as many unread answers as it has room for, or its numerical core is still compiling "
    "at start-up (with Retry-After)."
)
_STARTING = problem_response(
    "The service is starting and its numerical core was still compiling when the compute bound "
    "of the request ran out (with Retry-After)."
)
_NOT_JSON = problem_response("The body is not JSON (Content-Type application/json or +json).")


def _rounded(value: Any) -> Any:
    """``value`` with each float to 6 significant digits: an example reads as well, and the
    committed document does not depend on the last bits the compiled kernel gives on one
    processor."""
    if isinstance(value, float):
        return float(f"{value:.6g}")
    if isinstance(value, dict):
        return {k: _rounded(v) for k, v in value.items()}
    if isinstance(value, list):
        return [_rounded(v) for v in value]
    return value


def _document_operations(document: dict[str, Any]) -> None:
    """The responses that the service's operational layer adds to the routes' own."""
    paths = document["paths"]
    for path in (p for p, ops in paths.items() if "post" in ops):  # every route with a body
        paths[path]["post"]["responses"]["408"] = _TIMED_OUT_BODY
        paths[path]["post"]["responses"]["415"] = _NOT_JSON
        paths[path]["post"]["responses"]["503"] = _STARTING
    for path in _BOUNDED_ROUTES:
        paths[path]["post"]["responses"]["503"] = _OVER_BOUND
    jet = drcore.examples()["jet-transport"]
    examples = {
        **dutch_roll.response_examples(),
        **uncertainty.response_examples(),
        "getExample": jet,
        "listExamples": {
            "examples": [{"id": k, "request": v} for k, v in drcore.examples().items()]
        },
        "healthz": {"status": "ok"},
        "readyz": {"status": "ready"},
    }
    for item in paths.values():
        for operation in item.values():
            content = operation["responses"]["200"].get("content", {})
            if operation.get("operationId") in examples and "application/json" in content:
                content["application/json"]["example"] = _rounded(
                    jsonable(examples[operation["operationId"]])
                )
    document_security(document, _UNAUTHORIZED)


def create_app(settings: Settings | None = None) -> FastAPI:
    """Build the application; ``settings`` default to those of the environment."""
    settings = Settings() if settings is None else settings
    # Outermost first. The access log sees every answer, CORS headers go on errors too, an
    # unauthorized request is refused before its body is read; then every rule of the request
    # itself, in one layer (service.middleware).
    budget = ResponseBudget(settings.response_buffer_bytes, settings.response_wait_s)
    # The kernel compiles (or loads) in a thread of its own, so that the server listens at once.
    startup = SelfCheck(health.self_check, health.finish_warmup)
    middleware = [Middleware(AccessMiddleware, access_log=settings.access_log)]
    if settings.cors_origins:
        middleware.append(
            Middleware(
                CorsMiddleware,
                allow_origins=settings.cors_origins,
                allow_methods=["GET", "POST"],
                allow_headers=["*"],
                expose_headers=["X-Request-ID"],
            )
        )
    if settings.api_keys:
        middleware.append(Middleware(ApiKeyMiddleware, keys=settings.api_keys))
    post_paths: set[str] = set()  # filled once the routes are in
    middleware.append(
        Middleware(
            RequestMiddleware,
            post_paths=post_paths,
            budget=budget,
            max_body_bytes=settings.max_body_bytes,
            body_timeout_s=settings.body_timeout_s,
            write_timeout_s=settings.write_timeout_s,
            startup=startup,
            startup_wait_s=settings.request_timeout_s,
            path_limits=dict.fromkeys(
                (
                    *dutch_roll.SINGLE_AIRCRAFT_PATHS,
                    *controls.SINGLE_AIRCRAFT_PATHS,
                    *yaw_damper.PATHS,
                    requirements.PATH,
                    *charts.SINGLE_AIRCRAFT_PATHS,
                    uncertainty.PATH,
                ),
                dutch_roll.SINGLE_AIRCRAFT_BYTES,
            ),
        )
    )

    compute = ComputeGate(settings.request_timeout_s, settings.max_concurrent_evaluations)

    @asynccontextmanager
    async def lifespan(app: FastAPI) -> AsyncIterator[None]:
        app.state.ready = False
        startup.start(lambda passed: setattr(app.state, "ready", passed))
        try:
            yield
        finally:
            startup.stop()
            app.state.ready = False
            compute.close()

    app = FastAPI(
        # FastAPI's native OpenTelemetry, off: the service's metrics are its Prometheus ones
        # (/metrics), and the check whether a tracer is configured cost each request ~7 us.
        telemetry=TELEMETRY_OFF,
        title="drcore",
        version=drcore.__version__,
        summary="Dutch-roll stability evaluation",
        description=_DESCRIPTION,
        openapi_tags=_TAGS,
        default_response_class=JSONResponse,
        middleware=middleware,
        docs_url=None,  # service.routes.docs: Swagger UI from the files shipped with the service
        redoc_url=None,
        # Swagger UI's OAuth2 redirect page serves no purpose here: the keys are not OAuth2.
        swagger_ui_oauth2_redirect_url=None,
        # /v1/examples/ is a 404, not a redirect whose Location is built from the Host header.
        redirect_slashes=False,
        lifespan=lifespan,
    )
    app.state.settings = settings
    app.state.compute = compute
    app.state.response_budget = budget
    app.state.ready = None  # not yet checked: /readyz checks on first call without a lifespan
    app.state.self_check = startup
    install_handlers(app)
    for module in (
        dutch_roll,
        controls,
        yaw_damper,
        requirements,
        uncertainty,
        charts,
        examples,
        health,
        metrics,
        docs,
    ):
        app.include_router(module.router)
        post_paths.update(
            route.path
            for route in module.router.routes
            if isinstance(route, APIRoute) and "POST" in route.methods
        )

    def openapi() -> dict[str, Any]:
        if app.openapi_schema:
            return app.openapi_schema
        document = build_openapi(app)
        _document_operations(document)
        return document

    app.openapi = openapi  # type: ignore[method-assign]
    return app


app = create_app()
