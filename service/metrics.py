"""Prometheus metrics (``prometheus-client``): request counts, latency, batch sizes, timeouts.

With several uvicorn workers each is its own process; ``python -m service`` then points
``PROMETHEUS_MULTIPROC_DIR`` at a fresh temporary directory before the workers start (and removes
it when the server stops), each worker writes its values there, and whichever worker answers
``GET /metrics`` sums them all. The mode is chosen when this module is first imported, from that
variable, as ``prometheus_client`` requires. In multiprocess mode the ``process_*`` and
``python_*`` collectors of a single process are not exported.

Labels are bounded: ``route`` is the route's template (``/v1/examples/{id}``) or ``unmatched``,
``method`` one of the methods HTTP defines or ``other``.
"""

from __future__ import annotations

import os
from typing import Any

from prometheus_client import (
    CONTENT_TYPE_LATEST,
    REGISTRY,
    CollectorRegistry,
    Counter,
    Histogram,
    generate_latest,
    multiprocess,
)

__all__ = [
    "CONTENT_TYPE",
    "MULTIPROCESS",
    "observe_batch",
    "observe_request",
    "observe_timeout",
    "render",
]

MULTIPROCESS = bool(os.environ.get("PROMETHEUS_MULTIPROC_DIR"))
"""Whether prometheus_client writes its values to ``PROMETHEUS_MULTIPROC_DIR`` (its documented
switch, read when the library is first imported, as here)."""
CONTENT_TYPE = CONTENT_TYPE_LATEST

_REQUESTS = Counter(
    "drcore_http_requests",
    "HTTP requests answered, by method, route template and status.",
    ["method", "route", "status"],
)
_LATENCY = Histogram(
    "drcore_http_request_duration_seconds",
    "Time from a request's arrival at the application to the end of its response.",
    ["method", "route"],
    buckets=(0.0005, 0.001, 0.0025, 0.005, 0.01, 0.025, 0.05, 0.1, 0.25, 0.5, 1, 2.5, 5, 10, 30),
)
_BATCH = Histogram(
    "drcore_batch_size",
    "Aircraft per batch (form rows or columns) and points per sweep (form sweep).",
    ["form"],
    buckets=(1, 2, 5, 10, 20, 50, 100, 200, 500, 1000, 2000, 5000, 10000),
)
_TIMEOUTS = Counter(
    "drcore_evaluation_timeouts",
    "Batches and sweeps answered 503 for going over the compute bound (DRCORE_REQUEST_TIMEOUT_S).",
)

_METHODS = frozenset(("GET", "HEAD", "POST", "PUT", "PATCH", "DELETE", "OPTIONS", "TRACE"))
# (method, route, status) -> the counter's and the histogram's children, so that a request costs
# two dict look-ups and no label resolution.
_children: dict[tuple[str, str, int], tuple[Any, Any]] = {}


def observe_request(method: str, route: str, status: int, seconds: float) -> None:
    """Count one answered request and its duration."""
    key = (method, route, status)
    pair = _children.get(key)
    if pair is None:
        label = method if method in _METHODS else "other"
        pair = (_REQUESTS.labels(label, route, str(status)), _LATENCY.labels(label, route))
        if len(_children) < 10_000:  # bounded anyway; the guard keeps it so
            _children[key] = pair
    pair[0].inc()
    pair[1].observe(seconds)


_batch_children: dict[str, Any] = {}
"""The batch-size histogram's child per form (three of them), resolved once."""


def observe_batch(form: str, size: int) -> None:
    """Record the size of a batch (``form`` ``rows`` or ``columns``) or a sweep (``sweep``)."""
    child = _batch_children.get(form)
    if child is None:
        child = _batch_children[form] = _BATCH.labels(form)
    child.observe(size)


def observe_timeout() -> None:
    """Count a request answered 503 by the compute bound."""
    _TIMEOUTS.inc()


def render() -> bytes:
    """The exposition of every metric: this process's, or all workers' in multiprocess mode."""
    if MULTIPROCESS:
        registry = CollectorRegistry()
        multiprocess.MultiProcessCollector(registry)  # type: ignore[no-untyped-call]
        return generate_latest(registry)
    return generate_latest(REGISTRY)
