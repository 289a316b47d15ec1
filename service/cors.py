"""CORS, when configured: Starlette's :class:`~starlette.middleware.cors.CORSMiddleware`, with
the preflight it refuses answered as a problem document like every other error of the service
(Starlette answers it ``text/plain``: "Disallowed CORS origin")."""

from __future__ import annotations

from typing import Any

from starlette.datastructures import MutableHeaders
from starlette.middleware.cors import CORSMiddleware
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from service.errors import problem
from service.responses import PROBLEM_MEDIA_TYPE, dumps

__all__ = ["CorsMiddleware"]


class CorsMiddleware:
    """:class:`~starlette.middleware.cors.CORSMiddleware` with ``options``; a refused
    preflight (``OPTIONS`` with ``Access-Control-Request-Method``, answered 400) becomes a 400
    problem naming what was refused, with the same headers."""

    def __init__(self, app: ASGIApp, **options: Any) -> None:
        self.cors = CORSMiddleware(app, **options)

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Serve one request through CORS."""
        if scope["type"] != "http" or scope["method"] != "OPTIONS":
            await self.cors(scope, receive, send)
            return
        start: Message | None = None

        async def problem_send(message: Message) -> None:
            nonlocal start
            if message["type"] == "http.response.start" and message["status"] == 400:
                start = message  # held until its body says what was refused
                return
            if start is None or message["type"] != "http.response.body":
                await send(message)
                return
            refused = bytes(message.get("body", b"")).decode("utf-8", "replace")
            detail = (
                f"{refused}: this preflight asks for an origin, method or header that the "
                "service does not allow (DRCORE_CORS_ORIGINS; methods GET and POST)."
            )
            body = dumps(problem(400, "cors-refused", "Bad Request", detail))
            headers = MutableHeaders(raw=list(start.get("headers", [])))
            headers["content-type"] = PROBLEM_MEDIA_TYPE
            headers["content-length"] = str(len(body))
            await send({**start, "headers": headers.raw})
            await send({"type": "http.response.body", "body": body})

        await self.cors(scope, receive, problem_send)
