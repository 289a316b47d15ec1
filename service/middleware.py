"""Pure ASGI middleware: the access log, request ids and metrics; the request-body limit; the
strict HTTP edge (HEAD, JSON bodies only); the response-memory budget and backpressure; and the
last line of defence against a 500.

All are plain ASGI callables rather than ``BaseHTTPMiddleware``: they add no task or copy per
request, and the body limit can refuse a request while its body is still arriving.
"""

from __future__ import annotations

import asyncio
import contextlib
import ctypes
import ctypes.util
import gc
import itertools
import logging
import math
import os
import re
import time
from collections.abc import Container
from typing import Any

import orjson
from starlette.requests import ClientDisconnect
from starlette.types import ASGIApp, Message, Receive, Scope, Send

from service.errors import internal_problem, problem, too_large_problem
from service.logs import ACCESS_LOGGER, emit_access, iso_time
from service.metrics import observe_request
from service.responses import ProblemResponse

__all__ = [
    "ANSWER_PER_REQUEST_BYTE",
    "AccessMiddleware",
    "BodyLimitMiddleware",
    "FlowMiddleware",
    "HttpEdgeMiddleware",
    "ResponseBudget",
    "UnexpectedErrorMiddleware",
    "busy_problem",
    "expected_answer",
    "reserve_answer",
]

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
    echoed in the response's ``X-Request-ID`` and kept in ``request.state.request_id`` (and a
    ``Retry-After`` on any 503 that has none); the
    Prometheus request count and latency; and one JSON line on the ``service.access`` logger:
    ``ts``, ``method``, ``path``, ``status``, ``duration_ms``, ``request_id``, ``client``.

    ``status`` is the response's, 408 for a request whose body timed out, and 499 for one whose
    client went away before it was answered. A response that was started but not finished (its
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
        method = scope["method"]  # as sent (HttpEdgeMiddleware serves a HEAD as a GET)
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
                status = state.get("drcore.aborted", 499)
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


# -- the strict HTTP edge ---------------------------------------------------------------------


def _is_json(content_type: bytes) -> bool:
    """``application/json`` or any ``application/...+json``, with or without parameters."""
    media = content_type.partition(b";")[0].strip().lower()
    return media == b"application/json" or (
        media.startswith(b"application/") and media.endswith(b"+json")
    )


class HttpEdgeMiddleware:
    """``HEAD`` answered as ``GET`` without a body; a ``POST`` to one of ``post_paths`` whose
    ``Content-Type`` is not JSON refused with 415 before its body is read (elsewhere a ``POST``
    gets the router's 404 or 405).

    Only JSON is evaluated: a browser page can post ``text/plain``, a form or an untyped body to
    another origin without a CORS preflight, but not ``application/json``.
    """

    def __init__(self, app: ASGIApp, post_paths: Container[str]) -> None:
        self.app = app
        self.post_paths = post_paths

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Serve one request through the edge's rules."""
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        method = scope["method"]
        if method == "POST" and scope["path"] in self.post_paths:
            content_type = b""
            for name, value in scope["headers"]:
                if name == b"content-type":
                    content_type = value
                    break
            if not _is_json(content_type):
                await self._unsupported(scope, receive, send, content_type)
                return
        elif method == "HEAD":
            state = scope.get("state")
            if state is None:
                state = scope["state"] = {}
            state["drcore.method"] = "HEAD"
            scope["method"] = "GET"

            async def bodiless_send(message: Message) -> None:
                if message["type"] == "http.response.body" and message.get("body"):
                    message = {**message, "body": b""}
                await send(message)

            await self.app(scope, receive, bodiless_send)
            return
        await self.app(scope, receive, send)

    @staticmethod
    async def _unsupported(scope: Scope, receive: Receive, send: Send, sent: bytes) -> None:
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
        headers = {"Connection": "close", "Accept-Post": "application/json"}
        await ProblemResponse(body, status_code=415, headers=headers)(scope, receive, send)


# -- response memory --------------------------------------------------------------------------

CHUNK_BYTES = 256 * 1024
"""A response body larger than this is sent in pieces of this size, each only once the client
has taken enough of the previous ones (uvicorn waits for the transport to drain before a write
while its buffer is over the high-water mark)."""

_TRIM_IDLE_S = 1.0


def _ms(since: float) -> float:
    return round((time.perf_counter() - since) * 1000.0, 3)


_TRIM_AFTER_BYTES = 8 * 1024 * 1024


def _load_malloc_trim() -> Any:
    """glibc's ``malloc_trim``, or None elsewhere (musl, macOS)."""
    name = ctypes.util.find_library("c")
    if not name:
        return None
    try:
        trim = ctypes.CDLL(name).malloc_trim
    except (OSError, AttributeError):
        return None
    trim.argtypes = [ctypes.c_size_t]
    trim.restype = ctypes.c_int
    return trim


_MALLOC_TRIM = _load_malloc_trim()


class ResponseBudget:
    """The bytes of answers that this worker holds for its clients, against a budget.

    Two things are counted: an evaluation (batch or sweep), from the moment it is admitted until
    its answer has been written, is charged the size its answer is expected to have
    (:data:`ANSWER_PER_REQUEST_BYTE` times its request body, at most the whole budget); any
    other large body is charged its bytes not yet written. An evaluation that would take the
    count over ``limit`` waits up to ``wait_s`` for answers to be read, then is refused with a
    503; a ``POST`` arriving while the budget is spent waits the same way before its body is
    read. One evaluation always fits when nothing else is held. Once the count has stayed
    at zero for a second after a burst, the cycle collector runs and the C heap's free memory is
    given back to the system (glibc otherwise keeps freed memory in its arenas); under steady
    load the count does not rest at zero that long, and neither runs.
    """

    def __init__(self, limit: int, wait_s: float) -> None:
        self.limit = limit
        self.wait_s = wait_s
        self.held = 0
        self.peak = 0
        self._since_trim = 0
        self._room: asyncio.Event | None = None
        self._trim_timer: asyncio.TimerHandle | None = None
        self._idle_since = 0.0

    def over(self) -> bool:
        """Whether the budget is spent."""
        return self.held >= self.limit

    def _fits(self, n: int) -> bool:
        return self.held == 0 or self.held + n <= self.limit

    async def admit(self, n: int) -> bool:
        """Wait until ``n`` more bytes fit, up to ``wait_s``; take them and return True, or
        return False if they never fitted."""
        deadline = time.monotonic() + self.wait_s
        while not self._fits(n):
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                return False
            if self._room is None:
                self._room = asyncio.Event()
            self._room.clear()
            with contextlib.suppress(TimeoutError):
                async with asyncio.timeout(remaining):
                    await self._room.wait()
        self.take(n)
        return True

    def take(self, n: int) -> None:
        """``n`` more bytes held."""
        self.held += n
        self._since_trim += n
        self.peak = max(self.peak, self.held)

    def give(self, n: int) -> None:
        """``n`` bytes written (or dropped)."""
        if not n:
            return
        self.held -= n
        if self._room is not None:
            self._room.set()  # the waiters check whether what they need now fits
        if self.held == 0 and self._since_trim >= _TRIM_AFTER_BYTES:
            loop = asyncio.get_running_loop()
            self._idle_since = loop.time()
            if self._trim_timer is None:
                self._trim_timer = loop.call_later(_TRIM_IDLE_S, self._trim, loop)

    def _trim(self, loop: asyncio.AbstractEventLoop) -> None:
        self._trim_timer = None
        if self.held:  # a new burst began: trim when it ends
            return
        idle = loop.time() - self._idle_since
        if idle < _TRIM_IDLE_S:  # held again, and freed again, since: wait for a quiet second
            self._trim_timer = loop.call_later(_TRIM_IDLE_S - idle, self._trim, loop)
            return
        self._since_trim = 0
        # What an answer held is often freed only by the cycle collector (an exception's
        # traceback holding the frames of a cancelled stream, say), which an idle process does
        # not run: collect, then hand the heap's free pages back (milliseconds on a large heap,
        # so off the event loop).
        started = time.perf_counter()
        found = gc.collect()
        logger.debug(
            "Released memory after a burst of answers",
            extra={"event": "memory_trim", "objects": found, "gc_ms": _ms(started)},
        )
        if _MALLOC_TRIM is not None:
            loop.run_in_executor(None, _MALLOC_TRIM, 0)

    def retry_after(self) -> str:
        """The ``Retry-After`` of a refusal, whole seconds."""
        return str(max(1, math.ceil(self.wait_s)))


ANSWER_PER_REQUEST_BYTE = 12
"""The expected size of an evaluation's answer per byte of its request: a full report is about
5.5 KB for an aircraft sent in about 0.5 KB (a columnar or sweep answer is smaller)."""

RESERVED = "drcore.reserved"
"""The request state's key for the bytes its evaluation was charged (released at its end)."""


async def reserve_answer(budget: ResponseBudget, state: dict[str, Any], body_bytes: int) -> bool:
    """Charge an evaluation about to run for its expected answer (see :class:`ResponseBudget`);
    False if it did not fit in time. The charge is released when its response is written."""
    if state.get(RESERVED):  # charged already, as it arrived (a large body)
        return True
    if not await budget.admit(expected_answer(budget, body_bytes)):
        return False
    state[RESERVED] = expected_answer(budget, body_bytes)
    return True


def expected_answer(budget: ResponseBudget, body_bytes: int) -> int:
    """The bytes an evaluation of a ``body_bytes`` request is charged (at most the budget)."""
    return min(max(body_bytes, 1) * ANSWER_PER_REQUEST_BYTE, budget.limit)


def busy_problem() -> dict[str, Any]:
    """The 503 problem for a request refused because the response budget is spent."""
    detail = (
        "The server holds as many unread answers as it has room for; "
        "send the request again shortly."
    )
    return problem(503, "busy", "Service Unavailable", detail)


SMALL_BODY_BYTES = 64 * 1024
"""A request body up to this size (a single aircraft is about 0.5 KB) is read whatever the
response budget holds: its answer is small."""


def _large_body(scope: Scope) -> int:
    """The declared size of a body over :data:`SMALL_BODY_BYTES` (a chunked one counts as the
    largest), else 0."""
    for name, value in scope["headers"]:
        if name == b"content-length":
            if not value.isdigit():
                break
            size = int(value)
            return size if size > SMALL_BODY_BYTES else 0
    return 1 << 62


class FlowMiddleware:
    """Large response bodies written with backpressure, within the worker's
    :class:`ResponseBudget`.

    A body over :data:`CHUNK_BYTES` is handed to the server a piece at a time; each piece waits
    for the client to have read the earlier ones, so a client that does not read holds at most a
    piece or two in the server's buffers, and a streamed answer's next block is not produced
    until the client has taken this one. A ``POST`` with a body over :data:`SMALL_BODY_BYTES`
    whose expected answer does not fit in the budget waits (up to ``wait_s``) before its body is
    read, and is then refused with a 503 problem carrying ``Retry-After``.
    """

    def __init__(self, app: ASGIApp, budget: ResponseBudget) -> None:
        self.app = app
        self.budget = budget

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Serve one request within the budget."""
        if scope["type"] != "http":
            await self.app(scope, receive, send)
            return
        budget = self.budget
        state = scope.get("state")
        if state is None:
            state = scope["state"] = {}
        size = _large_body(scope) if scope["method"] == "POST" else 0
        if size:
            # Charged before its body is read: a crowd of large requests waits here without
            # holding their bodies, and the evaluation finds its charge already taken.
            expected = expected_answer(budget, size)
            if not await budget.admit(expected):
                await self._refuse(scope, receive, send)
                return
            state[RESERVED] = expected

        async def flowing_send(message: Message) -> None:
            body = message.get("body", b"") if message["type"] == "http.response.body" else b""
            size = len(body)
            if size <= CHUNK_BYTES:
                await send(message)
                return
            more = message.get("more_body", False)
            held = size
            budget.take(held)
            try:
                for start in range(0, size, CHUNK_BYTES):
                    piece = body[start : start + CHUNK_BYTES]
                    last = start + CHUNK_BYTES >= size
                    await send(
                        {"type": "http.response.body", "body": piece, "more_body": more or not last}
                    )
                    budget.give(len(piece))
                    held -= len(piece)
            finally:
                budget.give(held)

        try:
            await self.app(scope, receive, flowing_send)
        finally:
            budget.give(state.pop(RESERVED, 0))

    async def _refuse(self, scope: Scope, receive: Receive, send: Send) -> None:
        # No Connection: close: the server reads and drops the unread body after the answer and
        # keeps the connection (closing with it unread could reset the answer away).
        headers = {"Retry-After": self.budget.retry_after()}
        await ProblemResponse(busy_problem(), status_code=503, headers=headers)(
            scope, receive, send
        )
