"""The outermost layer of every request: its id, its access line and its metrics, and the
answer to a request still running when the server's shutdown timeout expires."""

from __future__ import annotations

import asyncio
import itertools
import logging
import os
import re
import time
from typing import Any

import orjson
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from service.errors import problem
from service.logs import ACCESS_LOGGER, emit_access, iso_time
from service.metrics import observe_request
from service.responses import ProblemResponse

__all__ = ["AccessMiddleware", "new_request_id", "peer"]

logger = logging.getLogger("service")

# A client's X-Request-ID is honoured when it is 1..128 visible ASCII characters (no spaces);
# anything else is replaced, so that a log line or a response header never carries junk.
_CLIENT_ID = re.compile(rb"[\x21-\x7e]{1,128}")
# Generated ids: a random prefix per process and a counter, 32 hex digits, unique across workers
# and restarts without a system call per request.
_ID_PREFIX = os.urandom(8).hex()
_ID_COUNTER = itertools.count(1)
_LOGGED_PATH = 512


def peer(client: Any) -> str | None:
    """A client address (host, port) as the logs write it, ``host:port``; None if unknown."""
    return f"{client[0]}:{client[1]}" if client else None


def new_request_id() -> bytes:
    """A fresh request id."""
    return f"{_ID_PREFIX}{next(_ID_COUNTER) & 0xFFFFFFFFFFFFFFFF:016x}".encode()


class AccessMiddleware:
    """Per request: a request id (the client's ``X-Request-ID`` if it is sane, else a new one),
    echoed in the response's ``X-Request-ID`` and kept in ``request.state.request_id`` (and a
    ``Retry-After`` on any 503 that has none); the
    Prometheus request count and latency; and one JSON line on the ``service.access`` logger:
    ``ts``, ``method``, ``path``, ``status``, ``duration_ms``, ``request_id``, ``client``.

    ``status`` is the response's, and 499 for a request whose client went away before it was
    answered. A response that was started but not finished (its
    client left, or the server stopped in the middle of it) is logged with ``"complete": false``.

    A request still unanswered when the server's shutdown timeout expires (its task cancelled)
    is answered here: a 503 problem with ``Connection: close``, logged as such.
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
        method = scope["method"]  # as sent (RequestMiddleware serves a HEAD as a GET)
        status = 0
        complete = False

        async def send_with_id(message: Message) -> None:
            nonlocal status, complete
            if message["type"] == "http.response.start":
                status = message["status"]
                headers = [*message.get("headers", ()), (b"x-request-id", request_id)]
                if status == 503 and not any(name.lower() == b"retry-after" for name, _ in headers):
                    headers.append((b"retry-after", b"1"))  # every 503 says when to try again
                message["headers"] = headers
            elif message["type"] == "http.response.body" and not message.get("more_body"):
                complete = True
            await send(message)

        try:
            await self.app(scope, receive, send_with_id)
        except asyncio.CancelledError:
            # uvicorn cancels what is still running when the shutdown timeout expires. Answer
            # rather than let it send its bare text/plain 500; a response already under way
            # cannot be finished honestly, and is cut off (the connection closes).
            if not status:
                await _shutdown_response(scope, receive, send_with_id)
            logger.warning(
                "Stopped a request still running at the end of the shutdown timeout",
                extra={"event": "shutdown_cancelled", "request_id": rid},
            )
        finally:
            elapsed = time.perf_counter() - start
            if not status:
                status = 499
                complete = True  # nothing was started, so nothing was cut off
            route = scope.get("route")
            template = getattr(route, "path", None) or "unmatched"
            observe_request(method, template, status, elapsed)
            if self.access_log and self.log.isEnabledFor(logging.INFO):
                line = self._line(scope, method, status, elapsed, rid, complete)
                emit_access(self.log, line)

    @staticmethod
    def _line(
        scope: Scope, method: str, status: int, elapsed: float, rid: str, complete: bool = True
    ) -> str:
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
        if not complete:
            line["complete"] = False
        return orjson.dumps(line).decode()


async def _shutdown_response(scope: Scope, receive: Receive, send: Send) -> None:
    detail = "The server is shutting down and could not finish this request; send it again."
    body = problem(503, "shutting-down", "Service Unavailable", detail)
    headers = {"Connection": "close", "Retry-After": "1"}
    await ProblemResponse(body, status_code=503, headers=headers)(scope, receive, send)
