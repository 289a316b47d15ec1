"""The inner layer of every request, in one ASGI callable: the strict HTTP edge (framing, HEAD,
JSON bodies only), the request body's size and time limits, the response budget and
backpressure, and the last line of defence against a 500.

One callable rather than a layer per concern: each layer is an awaited call and a wrapper of
``receive`` and ``send`` per request, and five of them cost a single evaluation about a sixth of
its time in process. The outer layer (:mod:`service.access`: request id, access line, metrics)
stays apart, so that CORS and API keys, when configured, sit between the two: outside this one
(a refused key reads no body) and inside the access line (every answer is logged).
"""

from __future__ import annotations

import asyncio
import logging
from collections.abc import Container, Mapping
from typing import Any

from starlette.requests import ClientDisconnect
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from service.access import peer
from service.budget import (
    ANSWER_PER_REQUEST_BYTE,
    CHUNK_BYTES,
    RESERVED,
    SMALL_BODY_BYTES,
    ResponseBudget,
    busy_problem,
    expected_answer,
)
from service.errors import internal_problem, problem, too_large_problem
from service.responses import ProblemResponse
from service.startup import RETRY_AFTER_S, SelfCheck

__all__ = ["RequestMiddleware"]

logger = logging.getLogger("service")

_VERSIONS = frozenset(("1.0", "1.1"))
_UNBOUNDED = 1 << 62  # the declared size of a chunked body: any


class _BodyTooLarge(Exception):
    pass


class _BodyTimedOut(Exception):
    pass


class _WriteStalled(Exception):
    pass


def _is_json(content_type: bytes) -> bool:
    """``application/json`` or any ``application/...+json``, with or without parameters."""
    media = content_type.partition(b";")[0].strip().lower()
    return media == b"application/json" or (
        media.startswith(b"application/") and media.endswith(b"+json")
    )


def _framing(version: str, length: bool, encoding: bytes | None) -> tuple[int, str] | None:
    """The refusal (status, detail) of a request that RFC 9112 says a server must not process
    as framed, or None: an HTTP version other than 1.0 and 1.1 (the parser takes 0.9 and 2.0);
    both ``Content-Length`` and ``Transfer-Encoding`` (section 6.3, how a request is smuggled
    past a proxy); ``Transfer-Encoding`` in HTTP/1.0 (section 6.1); a transfer coding other
    than ``chunked`` alone (section 6.1: the parser frames ``gzip, chunked`` as chunked and
    hands on a body still coded, which nothing here decodes)."""
    if version not in _VERSIONS:
        return 505, f"HTTP/{version[:10]} is not supported; send HTTP/1.1 (or 1.0)."
    if encoding is None:
        return None
    if length:
        return 400, "A request may not have both Content-Length and Transfer-Encoding."
    if version == "1.0":
        return 400, "An HTTP/1.0 request may not have a Transfer-Encoding."
    if encoding.strip(b" \t").lower() != b"chunked":
        got = encoding.decode("latin-1")[:100]
        return 400, f"Transfer-Encoding must be chunked alone; got {got}."
    return None


async def _answer(
    scope: Scope, receive: Receive, send: Send, status: int, body: dict[str, Any], **headers: str
) -> None:
    await ProblemResponse(body, status_code=status, headers=headers or None)(scope, receive, send)


class RequestMiddleware:
    """Every request, in this order:

    1. **framing**: another HTTP version is a 505 problem, ``Content-Length`` with
       ``Transfer-Encoding``, ``Transfer-Encoding`` in HTTP/1.0 or other than ``chunked`` a 400
       problem (the server's parser refuses most of these first, with its own 400), each with
       ``Connection: close`` and the body unread (nothing after it on the connection is read);
    2. **size**: a declared ``Content-Length`` over ``max_body_bytes`` (or the smaller limit of
       its path in ``path_limits``: an operation on one aircraft) is a 413 before any of
       the body is read; a body without one (chunked) is counted as it arrives and refused as
       soon as the count passes the limit, so an oversized body is never held;
    3. **type**: a ``POST`` to one of ``post_paths`` whose ``Content-Type`` is not JSON is a 415
       before its body is read (a browser page can post ``text/plain``, a form or an untyped
       body to another origin without a CORS preflight, but not ``application/json``);
    4. **start-up**: a ``POST`` that arrives while the numerical core is still compiling
       (``startup`` running) waits for it, up to ``startup_wait_s``, without holding the event
       loop; then a 503 problem with ``Retry-After``;
    5. **budget**: a ``POST`` whose body may be over :data:`SMALL_BODY_BYTES` waits, before its
       body is read, until the answer its declared size would have fits beside the answers
       held and the bodies arriving (up to the budget's ``wait_s``; then a 503 problem with
       ``Retry-After``). While its body arrives it counts in ``budget.arriving`` for
       :data:`ANSWER_PER_REQUEST_BYTE` per byte received, not per byte announced (a client that
       announces 60 MB and sends one byte counts 12 bytes). Its evaluation is charged its
       expected answer when admitted (:func:`service.budget.reserve_answer`), once the body is
       in, where only the answers held count: no body waits on another;
    6. **time**: a body not all arrived within ``body_timeout_s`` of the head is a 408 problem
       (``Connection: close``); a client that shut down its sending side with the body
       incomplete is gone (the server closes the connection at its end of stream);
    7. **HEAD** is served as ``GET`` without a body;
    8. **backpressure**: a response body over :data:`CHUNK_BYTES` is handed to the server a
       piece at a time, each once the client has taken the earlier ones (uvicorn waits for its
       buffer to drain before a write while it is over the high-water mark), so a client that
       does not read holds a piece or two, and a streamed answer's next block is not made
       until the client has taken this one; a piece (or a streamed block) the client has not
       taken within ``write_timeout_s`` ends the answer there: its budget is given back and the
       server closes the connection (uvicorn has no write timeout of its own);
    9. **the last line**: an exception no handler took is a bare 500 problem, logged with its
       traceback; the client sees nothing of what failed (after the response has started, the
       server drops the connection).
    """

    def __init__(
        self,
        app: ASGIApp,
        post_paths: Container[str],
        budget: ResponseBudget,
        max_body_bytes: int,
        body_timeout_s: float = 60.0,
        write_timeout_s: float = 60.0,
        path_limits: Mapping[str, int] | None = None,
        startup: SelfCheck | None = None,
        startup_wait_s: float = 30.0,
    ) -> None:
        self.app = app
        self.startup = startup
        self.startup_wait_s = startup_wait_s
        self.post_paths = post_paths
        self.budget = budget
        self.max_body_bytes = max_body_bytes
        self.body_timeout_s = body_timeout_s
        self.write_timeout_s = write_timeout_s
        # Each path's limit, never above the body limit of every request.
        self.path_limits = {p: min(n, max_body_bytes) for p, n in (path_limits or {}).items()}

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Serve one request through the rules above."""
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        length: int | None = None
        encoding: bytes | None = None
        content_type = b""
        for name, value in scope["headers"]:
            if name == b"content-length":
                length = int(value) if value.isdigit() else _UNBOUNDED
            elif name == b"transfer-encoding":
                # Two fields are one list (RFC 9110 section 5.3): "chunked, chunked" is refused.
                encoding = value if encoding is None else encoding + b", " + value
            elif name == b"content-type":
                content_type = value
        refusal = _framing(scope["http_version"], length is not None, encoding)
        if refusal is not None:
            status, detail = refusal
            reason = "HTTP Version Not Supported" if status == 505 else "Bad Request"
            body = problem(status, "about:blank", reason, detail)
            await _answer(scope, receive, send, status, body, Connection="close")
            return
        limit = self.path_limits.get(scope["path"], self.max_body_bytes)
        if length is not None and length > limit:
            await self._too_large(scope, receive, send, limit)
            return
        method = scope["method"]
        if method == "POST" and scope["path"] in self.post_paths and not _is_json(content_type):
            await self._not_json(scope, receive, send, content_type)
            return
        startup = self.startup
        # While the kernel compiles, a request evaluated on the event loop would wait there for
        # it and stall every other (the probes too): it waits here instead.
        if (
            method == "POST"
            and startup is not None
            and startup.running
            and not await startup.wait(self.startup_wait_s)
        ):
            await self._starting(scope, receive, send)
            return
        state = scope.get("state")
        if state is None:
            state = scope["state"] = {}
        budget = self.budget
        declared = _UNBOUNDED if length is None else length
        large = method == "POST" and declared > SMALL_BODY_BYTES
        if large and not await budget.room(expected_answer(budget, declared)):
            # No Connection: close: the server reads and drops the unread body after the
            # answer and keeps the connection (closing with it unread could reset it away).
            await _answer(
                scope, receive, send, 503, busy_problem(), **{"Retry-After": budget.retry_after()}
            )
            return
        head = method == "HEAD"
        inner_scope = scope
        if head:
            state["drcore.method"] = "HEAD"
            # A copy: the server reads its own scope's method to know that the answer to a
            # HEAD has no body (it would wait for the GET's Content-Length of bytes otherwise).
            inner_scope = {**scope, "method": "GET"}

        deadline = asyncio.get_running_loop().time() + self.body_timeout_s
        received = 0
        arriving = 0  # this request's charge in ``budget.arriving``
        complete = False  # the body is in (or the client gone)
        started = False

        async def inner_receive() -> Message:
            nonlocal received, arriving, complete
            if complete:  # what remains to hear is the client leaving
                return await receive()
            try:
                async with asyncio.timeout_at(deadline):
                    message = await receive()
            except TimeoutError:
                raise _BodyTimedOut from None
            if message["type"] == "http.request":
                chunk = len(message.get("body", b""))
                received += chunk
                if received > limit:
                    raise _BodyTooLarge
                complete = not message.get("more_body", False)
                if large and not complete:
                    more = min(chunk * ANSWER_PER_REQUEST_BYTE, budget.limit - arriving)
                    budget.arrive(more)
                    arriving += more
            else:
                complete = True
            if complete and arriving:  # the evaluation is charged on admission, in its place
                budget.arrive(-arriving)
                arriving = 0
            return message

        async def inner_send(message: Message) -> None:
            nonlocal started
            kind = message["type"]
            if kind == "http.response.start":
                started = True
                await send(message)
                return
            if kind != "http.response.body":
                await send(message)
                return
            body = message.get("body", b"")
            if head and body:
                message = {**message, "body": b""}
                body = b""
            size = len(body)
            more = message.get("more_body", False)
            if size <= CHUNK_BYTES:
                if more:  # a streamed block: its client may have stopped reading
                    await timed_send(message)
                else:  # a whole small answer, handed over without waiting
                    await send(message)
                return
            held = size
            budget.take(held)
            try:
                for start in range(0, size, CHUNK_BYTES):
                    piece = body[start : start + CHUNK_BYTES]
                    last = start + CHUNK_BYTES >= size
                    await timed_send(
                        {"type": "http.response.body", "body": piece, "more_body": more or not last}
                    )
                    budget.give(len(piece))
                    held -= len(piece)
            finally:
                budget.give(held)

        async def timed_send(message: Message) -> None:
            # uvicorn's send waits while its buffer is over the high-water mark, as long as the
            # client reads nothing: bounded here.
            try:
                async with asyncio.timeout(self.write_timeout_s):
                    await send(message)
            except TimeoutError:
                raise _WriteStalled from None

        try:
            await self.app(inner_scope, inner_receive, inner_send)
        except _BodyTooLarge:
            if started:
                raise
            await self._too_large(scope, receive, send, limit)
        except _BodyTimedOut:
            if started:
                raise
            await self._timed_out(scope, receive, send)
        except _WriteStalled:
            # The answer cannot be finished: returning without it, the server closes the
            # connection (and the access line says "complete": false).
            logger.warning(
                "Gave up on a client that read nothing of its answer in time",
                extra={"event": "write_timeout", "client": peer(scope.get("client"))},
            )
        except ClientDisconnect:
            # The client left (or timed out) while its body was being read: nobody to answer.
            logger.debug("Client disconnected on %s %s", method, scope.get("path"))
        except Exception:
            if started:
                # Too late for a problem document; the server logs it and drops the connection.
                raise
            logger.exception(
                "Unexpected error on %s %s",
                method,
                scope.get("path"),
                extra={"request_id": state.get("request_id")},
            )
            await _answer(scope, receive, send, 500, internal_problem())
        finally:
            if head and "route" in inner_scope:  # the access line's route template
                scope["route"] = inner_scope["route"]
            if arriving:
                budget.arrive(-arriving)
            budget.give(state.pop(RESERVED, 0))

    async def _too_large(self, scope: Scope, receive: Receive, send: Send, limit: int) -> None:
        detail = f"The request body exceeds the limit of {limit} bytes"
        if limit < self.max_body_bytes:
            detail += " for an operation on one aircraft (send many as a batch)"
        detail += "."
        # The rest of the body is left unread: the server closes the connection after answering.
        body = too_large_problem(["body"], detail)
        await _answer(scope, receive, send, 413, body, Connection="close")

    async def _starting(self, scope: Scope, receive: Receive, send: Send) -> None:
        detail = (
            "The service is starting: its numerical core is still being compiled "
            f"({self.startup_wait_s:g} s after this request arrived)."
        )
        body = problem(503, "not-ready", "Service Unavailable", detail)
        await _answer(scope, receive, send, 503, body, **{"Retry-After": str(RETRY_AFTER_S)})

    async def _timed_out(self, scope: Scope, receive: Receive, send: Send) -> None:
        logger.warning(
            "Closed a connection whose request body did not arrive in time",
            extra={"event": "body_timeout", "client": peer(scope.get("client"))},
        )
        detail = f"The request body did not arrive within {self.body_timeout_s:g} s."
        body = problem(408, "about:blank", "Request Timeout", detail)
        await _answer(scope, receive, send, 408, body, Connection="close")

    @staticmethod
    async def _not_json(scope: Scope, receive: Receive, send: Send, sent: bytes) -> None:
        got = sent.decode("latin-1")[:100] or "none"
        detail = (
            "The request body must be JSON: Content-Type application/json (or a +json type); "
            f"got {got}."
        )
        body = problem(
            415,
            "unsupported-media-type",
            "Unsupported Media Type",
            detail,
            [{"loc": ["header", "content-type"], "msg": detail}],
        )
        # The body is left unread: the connection closes after the answer.
        await _answer(
            scope,
            receive,
            send,
            415,
            body,
            Connection="close",
            **{"Accept-Post": "application/json"},
        )
