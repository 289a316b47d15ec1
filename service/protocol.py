"""uvicorn's h11 protocol with the connection-level bounds uvicorn has no setting for.

uvicorn closes a keep-alive connection that stays idle (``timeout_keep_alive``) and bounds the
size of a request head (``h11_max_incomplete_event_size``), but arms no timer while a request
head arrives, drops a client that never reads only when the operating system gives up, and
closes a connection whose client has shut down its sending side before it answers. This
subclass adds those, and does it only through the callbacks of :class:`asyncio.Protocol`
(``connection_made``, ``data_received``, ``eof_received``, ``pause_writing``,
``resume_writing``, ``connection_lost``), each calling uvicorn's own first: it reads and sets
none of uvicorn's attributes, and keeps its state in one attribute of its own,
``drcore_guard``.

* **head**: a connection's first request head (request line and headers, up to its blank line)
  must arrive within ``header_timeout_s`` of the connection opening, or the client is answered
  ``408`` (a problem document, with its access line) and the connection closed. It bounds a
  client that connects and sends nothing, or trickles its head (slowloris). The heads of later
  requests on a kept-alive connection are not timed here (it would take a second HTTP parser
  beside h11's): uvicorn's keep-alive timeout bounds the wait for their first byte, and the
  proxy of ``deploy/`` bounds the rest (``client_header_timeout``).
* **write**: a client that lets the server's send buffer stay full for ``write_timeout_s`` is
  dropped (the connection aborted; the application sees the client gone).
* **half-close**: a client that shuts down its sending side after its request (``SHUT_WR``) still
  gets its answer; the connection closes after it, or at the keep-alive timeout. One that shuts
  it down in the middle of its body (which can then never be complete) is dropped as a client
  that left: the application says, through :data:`service.connection.CONNECTION`, while it
  awaits a body, and a connection whose sending side closed with a body still awaited is
  aborted.
* **chunk size**: h11 takes a chunk size of up to 20 hex digits (``ffffffffffffffffffff`` is
  2**80 - 1 bytes) and then waits for the chunk to the body timeout. A size past 64 bits
  (:data:`LARGEST_CHUNK`) is refused as the illegal one it is: :class:`service.framing.ChunkSizes`
  follows each request's framing in what arrives and, at such a size, ends its line where h11
  refuses it, so h11 finds an illegal chunk size (in its turn, after the requests before it on
  the connection are answered) and uvicorn answers ``400`` and closes, at once.

The body timeout, the HTTP versions and the framing rules are the application's
(:class:`service.middleware.RequestMiddleware`), where the request is visible through ASGI.
``python -m service`` selects this protocol with ``http="service.protocol:GuardedH11Protocol"``.
"""

from __future__ import annotations

import asyncio
import email.utils
import functools
import logging
import time
from typing import Any

from uvicorn.protocols.http.h11_impl import H11Protocol

from service.access import new_request_id, peer
from service.config import Settings
from service.connection import CONNECTION
from service.errors import problem
from service.framing import ChunkSizes
from service.logs import ACCESS_LOGGER, emit_access, iso_time
from service.responses import PROBLEM_MEDIA_TYPE, dumps

__all__ = ["LARGEST_CHUNK", "GuardedH11Protocol", "Timeouts", "timeouts"]

logger = logging.getLogger("service")

_END_OF_HEAD = b"\r\n\r\n"
LARGEST_CHUNK = (1 << 64) - 1
"""The largest chunk size taken (16 hex digits): what h11 meant by its bound of 20 digits
("len(str(2**64)) == 20", a count of decimal digits applied to hex ones), and what llhttp,
uvicorn's other parser, takes. A chunk within it but over the body limit is the application's
413, as its bytes arrive."""
# Ends a chunk-size line in a way h11 refuses (its size may be followed by ";extensions" or
# blanks, nothing else): a chunk past LARGEST_CHUNK is refused as an illegal one, by h11, when
# h11 reaches it (after the requests before it on the connection have been answered).
_NOT_A_CHUNK_SIZE = b"!\r\n"
# After the client's end of stream, the time the application has to read what had arrived
# before it (a body complete in the buffer is read at once) before a body still awaited counts
# as one that will never come.
_EOF_GRACE_S = 0.1


class Timeouts:
    """The connection timeouts, in seconds."""

    __slots__ = ("head", "write")

    def __init__(self, head: float, write: float) -> None:
        self.head, self.write = head, write


@functools.cache
def timeouts() -> Timeouts:
    """This process's timeouts, read once from the environment."""
    s = Settings()
    return Timeouts(s.header_timeout_s, s.write_timeout_s)


def raw_problem(status: int, reason: str, detail: str, client: Any = None) -> bytes:
    """A whole response written by the protocol itself (no application behind it), with its
    line in the access log."""
    rid = new_request_id().decode("ascii")
    log = logging.getLogger(ACCESS_LOGGER)
    if log.isEnabledFor(logging.INFO):
        line = {
            "ts": iso_time(time.time()),
            "level": "info",
            "logger": ACCESS_LOGGER,
            "method": None,
            "path": None,
            "status": status,
            "duration_ms": 0.0,
            "request_id": rid,
            "client": client[0] if client else None,
        }
        emit_access(log, dumps(line).decode())
    body = dumps(problem(status, "about:blank", reason, detail))
    head = (
        f"HTTP/1.1 {status} {reason}\r\n"
        f"date: {email.utils.formatdate(usegmt=True)}\r\n"
        f"content-type: {PROBLEM_MEDIA_TYPE}\r\n"
        f"content-length: {len(body)}\r\n"
        f"x-request-id: {rid}\r\n"
        "connection: close\r\n\r\n"
    )
    return head.encode("ascii") + body


class _Guard:
    """One connection's timers, beside the protocol that owns it."""

    __slots__ = (
        "client", "ended", "head_timer", "limits", "loop", "sizes", "tail", "transport",
        "waiting", "write_timer",
    )  # fmt: skip

    def __init__(self, transport: asyncio.Transport, limits: Timeouts) -> None:
        self.transport = transport
        self.limits = limits
        self.loop = asyncio.get_running_loop()
        self.client = transport.get_extra_info("peername")
        # The last bytes seen of the first head (its blank line may straddle two reads); None
        # once that head is complete.
        self.tail: bytes | None = b""
        self.head_timer: asyncio.TimerHandle | None = self.loop.call_later(
            limits.head, self.on_head_timeout
        )
        self.write_timer: asyncio.TimerHandle | None = None
        self.sizes = ChunkSizes(LARGEST_CHUNK)
        self.waiting = False  # a request body is awaited (the application says)
        self.ended = False  # the client shut down its sending side

    def awaiting_body(self, waiting: bool) -> None:
        self.waiting = waiting
        if waiting and self.ended:
            self.loop.call_later(_EOF_GRACE_S, self.drop_if_awaiting)

    def eof(self) -> None:
        self.ended = True
        if self.waiting:
            self.loop.call_later(_EOF_GRACE_S, self.drop_if_awaiting)

    def drop_if_awaiting(self) -> None:
        if self.waiting and not self.transport.is_closing():
            # The body can never be complete: the client is gone, as far as the request goes.
            self.transport.abort()

    def received(self, data: bytes) -> bytes:
        """``data``, or, where a chunk size in it is past :data:`LARGEST_CHUNK`, ``data`` up to
        that size with a line end that makes it a chunk size h11 refuses."""
        if self.tail is not None:
            seen = self.tail + data
            if _END_OF_HEAD in seen:
                self.tail = None
                self.cancel_head()
            else:
                self.tail = seen[-3:]
        over = self.sizes.feed(data)
        if over is None:
            return data
        logger.warning(
            "Refused a request that announced a chunk no 64-bit count holds",
            extra={"event": "chunk_too_large", "client": peer(self.client)},
        )
        return data[:over] + _NOT_A_CHUNK_SIZE

    def cancel_head(self) -> None:
        if self.head_timer is not None:
            self.head_timer.cancel()
            self.head_timer = None

    def on_head_timeout(self) -> None:
        self.head_timer = None
        if self.transport.is_closing():
            return
        logger.warning(
            "Closed a connection whose request head did not arrive in time",
            extra={"event": "header_timeout", "client": peer(self.client)},
        )
        detail = f"The request's headers did not arrive within {self.limits.head:g} s."
        self.transport.write(raw_problem(408, "Request Timeout", detail, self.client))
        self.transport.close()

    def paused(self) -> None:
        if self.write_timer is None:
            self.write_timer = self.loop.call_later(self.limits.write, self.on_write_timeout)

    def resumed(self) -> None:
        if self.write_timer is not None:
            self.write_timer.cancel()
            self.write_timer = None

    def on_write_timeout(self) -> None:
        self.write_timer = None
        if self.transport.is_closing() and self.transport.get_write_buffer_size() == 0:
            return
        logger.warning(
            "Dropped a client that read nothing of its response in time",
            extra={"event": "write_timeout", "client": peer(self.client)},
        )
        self.transport.abort()  # closing would wait for a flush that never comes

    def close(self) -> None:
        self.cancel_head()
        self.resumed()


class GuardedH11Protocol(H11Protocol):
    """:class:`uvicorn.protocols.http.h11_impl.H11Protocol` with a head timeout, a write
    timeout and answers for half-closed clients (see the module's docstring)."""

    drcore_guard: _Guard | None = None

    def connection_made(self, transport: asyncio.Transport) -> None:  # type: ignore[override]
        """Arm the head timer: even a connection that sends nothing is bounded."""
        super().connection_made(transport)
        self.drcore_guard = _Guard(transport, timeouts())

    def data_received(self, data: bytes) -> None:
        """Watch for the end of the first head and for chunk sizes over the limit, then let
        uvicorn parse (a request's task, made there, inherits :data:`CONNECTION`)."""
        if self.drcore_guard is not None:
            data = self.drcore_guard.received(data)
            CONNECTION.set(self.drcore_guard)
        super().data_received(data)

    def eof_received(self) -> bool:  # type: ignore[override]
        """Keep the sending side open: a client may shut down its own after its request and
        still read the answer. (asyncio's default, returning None, closes the transport.)"""
        super().eof_received()
        if self.drcore_guard is not None:
            self.drcore_guard.eof()
        return True

    def pause_writing(self) -> None:
        """The send buffer is full: from now the client has ``write_timeout_s`` to read."""
        super().pause_writing()
        if self.drcore_guard is not None:
            self.drcore_guard.paused()

    def resume_writing(self) -> None:
        """The client reads again."""
        super().resume_writing()
        if self.drcore_guard is not None:
            self.drcore_guard.resumed()

    def connection_lost(self, exc: Exception | None) -> None:
        """Disarm every timer."""
        if self.drcore_guard is not None:
            self.drcore_guard.close()
        super().connection_lost(exc)
