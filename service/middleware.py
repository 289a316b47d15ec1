"""Pure ASGI middleware: the access log, request ids and metrics; the request-body limit; and
the last line of defence against a 500.

All are plain ASGI callables rather than ``BaseHTTPMiddleware``: they add no task or copy per
request, and the body limit can refuse a request while its body is still arriving.
"""

from __future__ import annotations

import itertools
import logging
import os
import re
import time
from typing import Any

import orjson
from starlette.requests import ClientDisconnect
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from service.errors import internal_problem, too_large_problem
from service.logs import ACCESS_LOGGER, emit_access, iso_time
from service.metrics import observe_request
from service.responses import ProblemResponse

__all__ = ["AccessMiddleware", "BodyLimitMiddleware", "UnexpectedErrorMiddleware"]

logger = logging.getLogger("service")

# A client's X-Request-ID is honoured when it is 1..128 visible ASCII characters (no spaces);
# anything else is replaced, so that a log line or a response header never carries junk.
_CLIENT_ID = re.compile(rb"[\x21-\x7e]{1,128}")
# Generated ids: a random prefix per process and a counter, 32 hex digits, unique across workers
# and restarts without a system call per request.
_ID_PREFIX = os.urandom(8).hex()
_ID_COUNTER = itertools.count(1)
_LOGGED_PATH = 512


def new_request_id() -> bytes:
    """A fresh request id."""
    return f"{_ID_PREFIX}{next(_ID_COUNTER) & 0xFFFFFFFFFFFFFFFF:016x}".encode()


class AccessMiddleware:
    """Per request: a request id (the client's ``X-Request-ID`` if it is sane, else a new one),
    echoed in the response's ``X-Request-ID`` and kept in ``request.state.request_id``; the
    Prometheus request count and latency; and one JSON line on the ``service.access`` logger:
    ``ts``, ``method``, ``path``, ``status``, ``duration_ms``, ``request_id``, ``client``.

    ``status`` is the response's, 408 for a request whose body timed out, and 499 for one whose
    client went away before it was answered.
    """

    def __init__(self, app: ASGIApp, access_log: bool = True) -> None:
        self.app = app
        self.log = logging.getLogger(ACCESS_LOGGER)
        self.access_log = access_log

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Serve one request, timed, logged and counted."""
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        start = time.perf_counter()
        request_id: bytes | None = None
        for name, value in scope["headers"]:
            if name == b"x-request-id":
                if _CLIENT_ID.fullmatch(value):
                    request_id = value
                break
        if request_id is None:
            request_id = new_request_id()
        state = scope.get("state")
        if state is None:
            state = scope["state"] = {}
        state["request_id"] = rid = request_id.decode("ascii")
        status = 0

        async def send_with_id(message: Message) -> None:
            nonlocal status
            if message["type"] == "http.response.start":
                status = message["status"]
                message["headers"] = [*message.get("headers", ()), (b"x-request-id", request_id)]
            await send(message)

        try:
            await self.app(scope, receive, send_with_id)
        finally:
            elapsed = time.perf_counter() - start
            if not status:
                status = state.get("drcore.aborted", 499)
            route = scope.get("route")
            template = getattr(route, "path", None) or "unmatched"
            method = scope["method"]
            observe_request(method, template, status, elapsed)
            if self.access_log and self.log.isEnabledFor(logging.INFO):
                emit_access(self.log, self._line(scope, method, status, elapsed, rid))

    @staticmethod
    def _line(scope: Scope, method: str, status: int, elapsed: float, rid: str) -> str:
        path = scope["path"]
        if len(path) > _LOGGED_PATH:
            path = path[: _LOGGED_PATH - 3] + "..."
        client = scope.get("client")
        line: dict[str, Any] = {
            "ts": iso_time(time.time()),
            "level": "info",
            "logger": ACCESS_LOGGER,
            "method": method,
            "path": path,
            "status": status,
            "duration_ms": round(elapsed * 1000.0, 3),
            "request_id": rid,
            "client": client[0] if client else None,
        }
        return orjson.dumps(line).decode()


class _BodyTooLarge(Exception):
    pass


class BodyLimitMiddleware:
    """Refuse with 413 a request whose body exceeds ``max_body_bytes``.

    A declared ``Content-Length`` over the limit is refused before any of the body is read; a
    body without one (chunked) is counted as it arrives and refused as soon as the count passes
    the limit, so an oversized body is never held in memory.
    """

    def __init__(self, app: ASGIApp, max_body_bytes: int) -> None:
        self.app = app
        self.max_body_bytes = max_body_bytes

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Serve one ASGI connection with the limit applied."""
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        limit = self.max_body_bytes
        for name, value in scope["headers"]:
            if name == b"content-length":
                if value.isdigit() and int(value) > limit:
                    await self._refuse(scope, receive, send)
                    return
                break

        received = 0
        started = False

        async def limited_receive() -> Message:
            nonlocal received
            message = await receive()
            if message["type"] == "http.request":
                received += len(message.get("body", b""))
                if received > limit:
                    raise _BodyTooLarge
            return message

        async def tracking_send(message: Message) -> None:
            nonlocal started
            if message["type"] == "http.response.start":
                started = True
            await send(message)

        try:
            await self.app(scope, limited_receive, tracking_send)
        except _BodyTooLarge:
            if started:
                raise
            await self._refuse(scope, receive, send)

    async def _refuse(self, scope: Scope, receive: Receive, send: Send) -> None:
        detail = f"The request body exceeds the limit of {self.max_body_bytes} bytes."
        response = ProblemResponse(too_large_problem(["body"], detail), status_code=413)
        # The rest of the body is left unread: the server closes the connection after answering.
        response.headers["Connection"] = "close"
        await response(scope, receive, send)


class UnexpectedErrorMiddleware:
    """Answer any exception no handler took with a bare 500 problem, and log it with its
    traceback; the client sees nothing of what failed."""

    def __init__(self, app: ASGIApp) -> None:
        self.app = app

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Serve one ASGI connection, containing unexpected failures."""
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        started = False

        async def tracking_send(message: Message) -> None:
            nonlocal started
            if message["type"] == "http.response.start":
                started = True
            await send(message)

        try:
            await self.app(scope, receive, tracking_send)
        except ClientDisconnect:
            # The client left (or timed out) while its body was being read: nobody to answer.
            logger.debug("Client disconnected on %s %s", scope.get("method"), scope.get("path"))
        except Exception:
            if started:
                # Too late for a problem document; the server logs it and drops the connection.
                raise
            state = scope.get("state") or {}
            logger.exception(
                "Unexpected error on %s %s",
                scope.get("method"),
                scope.get("path"),
                extra={"request_id": state.get("request_id")},
            )
            await ProblemResponse(internal_problem(), status_code=500)(scope, receive, send)
