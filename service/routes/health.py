"""``/healthz``: liveness."""

from __future__ import annotations

from fastapi import APIRouter
from starlette.responses import Response

from service import schemas
from service.responses import JSONResponse, dumps

__all__ = ["router"]

router = APIRouter(tags=["health"])

_OK = dumps({"status": "ok"})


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
