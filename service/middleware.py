"""Pure ASGI middleware: the request-body limit, and the last line of defence against a 500.

Both are plain ASGI callables rather than ``BaseHTTPMiddleware``: they add no task or copy per
request, and the body limit can refuse a request while its body is still arriving.
"""

from __future__ import annotations

import logging

from starlette.types import ASGIApp, Message, Receive, Scope, Send

from service.errors import internal_problem, too_large_problem
from service.responses import ProblemResponse

__all__ = ["BodyLimitMiddleware", "UnexpectedErrorMiddleware"]

logger = logging.getLogger("service")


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
        except Exception:
            if started:
                # Too late for a problem document; the server logs it and drops the connection.
                raise
            logger.exception("Unexpected error on %s %s", scope.get("method"), scope.get("path"))
            await ProblemResponse(internal_problem(), status_code=500)(scope, receive, send)
