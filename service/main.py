"""The ASGI application: :func:`create_app` builds it from :class:`~service.config.Settings`;
``app`` is the one uvicorn serves (``service.main:app``), configured from the environment."""

from __future__ import annotations

from typing import Any

from fastapi import FastAPI
from starlette.middleware import Middleware
from starlette.middleware.cors import CORSMiddleware

import drcore
from service.config import Settings
from service.errors import install_handlers
from service.middleware import BodyLimitMiddleware, UnexpectedErrorMiddleware
from service.openapi import build_openapi
from service.responses import JSONResponse
from service.routes import dutch_roll, examples, health

__all__ = ["app", "create_app"]

_DESCRIPTION = """\
The Dutch-roll mode of an aircraft by the exact lateral eigenproblem, the traditional
approximation and W. F. Phillips' improved closed-form approximation (Journal of Aircraft, 2000),
plus the full lateral model with I_xz and C_Y,pbar.

Complex numbers are `{"re", "im"}`; every number in a response is finite, and a quantity that
does not exist is `null`. Every error is an RFC 9457 `application/problem+json` document.
`GET /v1/examples` gives the paper's two aircraft, ready to POST.
"""

_TAGS = [
    {"name": "dutch-roll", "description": "Evaluate one aircraft, a batch, or a sweep."},
    {"name": "examples", "description": "The paper's worked examples."},
    {"name": "health", "description": "Liveness."},
]


def create_app(settings: Settings | None = None) -> FastAPI:
    """Build the application; ``settings`` default to those of the environment."""
    settings = Settings() if settings is None else settings
    middleware = [
        Middleware(UnexpectedErrorMiddleware),
        Middleware(BodyLimitMiddleware, max_body_bytes=settings.max_body_bytes),
    ]
    if settings.cors_origins:
        # Outermost, so that error responses carry the CORS headers too.
        middleware.insert(
            0,
            Middleware(
                CORSMiddleware,
                allow_origins=settings.cors_origins,
                allow_methods=["GET", "POST"],
                allow_headers=["*"],
            ),
        )
    app = FastAPI(
        title="drcore",
        version=drcore.__version__,
        summary="Dutch-roll stability evaluation",
        description=_DESCRIPTION,
        openapi_tags=_TAGS,
        default_response_class=JSONResponse,
        middleware=middleware,
        redoc_url=None,
    )
    app.state.settings = settings
    install_handlers(app)
    for module in (dutch_roll, examples, health):
        app.include_router(module.router)

    def openapi() -> dict[str, Any]:
        return build_openapi(app)

    app.openapi = openapi  # type: ignore[method-assign]
    return app


app = create_app()
