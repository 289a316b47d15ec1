"""``/metrics``: the Prometheus exposition."""

from __future__ import annotations

from fastapi import APIRouter
from starlette.responses import Response

from service import metrics

__all__ = ["router"]

router = APIRouter(tags=["operations"])


@router.get(
    "/metrics",
    operation_id="metrics",
    summary="Prometheus metrics",
    response_class=Response,
    responses={
        200: {
            "description": "The Prometheus text exposition format.",
            "content": {"text/plain": {"schema": {"type": "string"}}},
        }
    },
)
async def get_metrics() -> Response:
    """Request counts by method, route and status (``drcore_http_requests_total``), latency
    (``drcore_http_request_duration_seconds``), batch and sweep sizes (``drcore_batch_size``)
    and compute-bound timeouts (``drcore_evaluation_timeouts_total``), summed over the workers.
    Asks for an API key when the service has keys."""
    return Response(metrics.render(), media_type=metrics.CONTENT_TYPE)
