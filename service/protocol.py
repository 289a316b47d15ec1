"""uvicorn's h11 protocol with the client timeouts it lacks.

uvicorn closes a keep-alive connection that stays idle (``timeout_keep_alive``), but arms no timer
while a request is arriving: a client that opens a connection and sends nothing, or trickles its
headers a byte at a time (slowloris), or sends a head and then its body at a crawl, or never reads
the response, holds the connection and its memory for as long as it likes. This subclass adds
one timer per phase, each a single ``call_later`` armed only while its phase is incomplete:

* **head**: the request line and headers must be complete within ``header_timeout_s`` of the
  connection opening (or, on a keep-alive connection, of the first byte of the next request);
* **body**: the body within ``body_timeout_s`` of the head;
* **write**: a client that lets the server's send buffer stay full for ``write_timeout_s`` is
  dropped.

A head or body that times out is answered ``408`` (an ``application/problem+json`` document) and
the connection closed; the application, if it was reading the body, sees the client disconnect.

It is also strict where h11 is lenient (RFC 9112): a request with both ``Content-Length`` and
``Transfer-Encoding`` is answered ``400`` and its connection closed (section 6.3: it is how a
request is smuggled past a proxy), so nothing after it on the connection is read; an HTTP version
other than 1.0 and 1.1 gets ``505``. A malformed request (a bad header, a negative or otherwise
illegal chunk size, even in the middle of a body the application is reading) gets ``400``. Every
one of these answers is a problem document with ``Date``, ``X-Request-ID`` and ``Connection:
close``, and has its line in the access log. The timeouts come from
the ``DRCORE_*`` settings (:class:`~service.config.Settings`); ``python -m service`` selects this
protocol with ``http="service.protocol:GuardedH11Protocol"``.
"""

from __future__ import annotations

import asyncio
import email.utils
import functools
import logging
import time
from typing import Any

import h11
from uvicorn.protocols.http.h11_impl import H11Protocol

from service.config import Settings
from service.errors import problem
from service.logs import ACCESS_LOGGER, emit_access, iso_time
from service.middleware import new_request_id
from service.responses import PROBLEM_MEDIA_TYPE, dumps

__all__ = ["GuardedH11Protocol", "StrictConnection", "Timeouts", "timeouts"]

# h11's documented default for the largest request head it buffers.
_MAX_HEAD_BYTES = 16 * 1024
_VERSIONS = frozenset((b"1.0", b"1.1"))

logger = logging.getLogger("service")


class Timeouts:
    """The three client timeouts, in seconds."""

    __slots__ = ("body", "head", "write")

    def __init__(self, head: float, body: float, write: float) -> None:
        self.head, self.body, self.write = head, body, write


@functools.cache
def timeouts() -> Timeouts:
    """This process's timeouts, read once from the environment."""
    s = Settings()
    return Timeouts(s.header_timeout_s, s.body_timeout_s, s.write_timeout_s)


def _raw_problem(status: int, reason: str, detail: str, request_id: bytes | None = None) -> bytes:
    """A whole response, written by the protocol itself (no application behind it)."""
    body = dumps(problem(status, "about:blank", reason, detail))
    rid = (request_id or new_request_id()).decode("ascii")
    head = (
        f"HTTP/1.1 {status} {reason}\r\n"
        f"date: {email.utils.formatdate(usegmt=True)}\r\n"
        f"content-type: {PROBLEM_MEDIA_TYPE}\r\n"
        f"content-length: {len(body)}\r\n"
        f"x-request-id: {rid}\r\n"
        "connection: close\r\n\r\n"
    )
    return head.encode("ascii") + body


class StrictConnection(h11.Connection):
    """h11's server connection, refusing what RFC 9112 says a server must not process: a
    request with both ``Content-Length`` and ``Transfer-Encoding``, and HTTP versions other
    than 1.0 and 1.1 (h11 parses any ``HTTP/d.d``). ``rejection`` is the answer to send."""

    def __init__(self, max_incomplete_event_size: int) -> None:
        super().__init__(h11.SERVER, max_incomplete_event_size=max_incomplete_event_size)
        self.rejection: tuple[int, str, str] | None = None

    def next_event(self) -> Any:
        """The next event, or :class:`h11.RemoteProtocolError` for a request refused here."""
        event = super().next_event()
        if isinstance(event, h11.Request):
            if event.http_version not in _VERSIONS:
                version = event.http_version.decode("ascii", "replace")
                self.rejection = (
                    505,
                    "HTTP Version Not Supported",
                    f"HTTP/{version} is not supported; send HTTP/1.1 (or 1.0).",
                )
                raise h11.RemoteProtocolError("unsupported HTTP version")
            names = {name for name, _ in event.headers}
            if b"content-length" in names and b"transfer-encoding" in names:
                self.rejection = (
                    400,
                    "Bad Request",
                    "A request may not have both Content-Length and Transfer-Encoding.",
                )
                raise h11.RemoteProtocolError("both Content-Length and Transfer-Encoding")
        return event


class GuardedH11Protocol(H11Protocol):
    """:class:`uvicorn.protocols.http.h11_impl.H11Protocol` with head, body and write timeouts."""

    def __init__(self, *args: Any, **kwargs: Any) -> None:
        super().__init__(*args, **kwargs)
        self.conn = StrictConnection(self.config.h11_max_incomplete_event_size or _MAX_HEAD_BYTES)
        self._limits = timeouts()
        self._head_timer: asyncio.TimerHandle | None = None
        self._body_timer: asyncio.TimerHandle | None = None
        self._write_timer: asyncio.TimerHandle | None = None

    # -- the connection's life --------------------------------------------------------------

    def connection_made(self, transport: asyncio.Transport) -> None:  # type: ignore[override]
        """Arm the head timer: even a connection that sends nothing is bounded."""
        super().connection_made(transport)
        self._head_timer = self.loop.call_later(self._limits.head, self._on_head_timeout)

    def connection_lost(self, exc: Exception | None) -> None:
        """Disarm every timer."""
        self._cancel_timers()
        super().connection_lost(exc)

    def data_received(self, data: bytes) -> None:
        """Feed h11, then arm or disarm the head and body timers for the phase it is in."""
        super().data_received(data)
        self._track()

    def on_response_complete(self) -> None:
        """uvicorn's keep-alive handling, then the timers of a pipelined next request."""
        super().on_response_complete()
        self._track()

    def _track(self) -> None:
        state = self.conn.their_state
        if state is h11.IDLE:
            # Awaiting a request head. A new connection's timer is already armed; on a kept-alive
            # connection uvicorn's keep-alive timer runs until the first byte, this one after.
            if self._head_timer is None and self.timeout_keep_alive_task is None:
                self._head_timer = self.loop.call_later(self._limits.head, self._on_head_timeout)
            return
        if self._head_timer is not None:
            self._head_timer.cancel()
            self._head_timer = None
        if state is h11.SEND_BODY:
            if self._body_timer is None:
                self._body_timer = self.loop.call_later(self._limits.body, self._on_body_timeout)
        elif self._body_timer is not None:
            self._body_timer.cancel()
            self._body_timer = None

    def _cancel_timers(self) -> None:
        for timer in (self._head_timer, self._body_timer, self._write_timer):
            if timer is not None:
                timer.cancel()
        self._head_timer = self._body_timer = self._write_timer = None

    # -- the timeouts -----------------------------------------------------------------------

    def _peer(self) -> str | None:
        return f"{self.client[0]}:{self.client[1]}" if self.client else None

    def _on_head_timeout(self) -> None:
        self._head_timer = None
        if self.transport.is_closing() or self.conn.their_state is not h11.IDLE:
            return
        logger.warning(
            "Closed a connection whose request head did not arrive in time",
            extra={"event": "header_timeout", "client": self._peer()},
        )
        detail = f"The request's headers did not arrive within {self._limits.head:g} s."
        self._abort(self._answer_unrouted(408, "Request Timeout", detail))

    def _on_body_timeout(self) -> None:
        self._body_timer = None
        if self.transport.is_closing() or self.conn.their_state is not h11.SEND_BODY:
            return
        logger.warning(
            "Closed a connection whose request body did not arrive in time",
            extra={"event": "body_timeout", "client": self._peer()},
        )
        cycle = self.cycle
        response: bytes | None = None
        if cycle is not None and not cycle.response_started:
            detail = f"The request body did not arrive within {self._limits.body:g} s."
            response = _raw_problem(408, "Request Timeout", detail)
            # The access log's status for a request that the application did not answer.
            self.scope["state"]["drcore.aborted"] = 408
        if cycle is not None:
            # The application, if it is still reading, sees the client gone; what it sends
            # from now on is dropped.
            cycle.disconnected = True
            cycle.message_event.set()
        self._abort(response)

    def _on_write_timeout(self) -> None:
        self._write_timer = None
        if self.transport.is_closing():
            return
        logger.warning(
            "Dropped a client that read nothing of its response in time",
            extra={"event": "write_timeout", "client": self._peer()},
        )
        if self.cycle is not None:
            self.cycle.disconnected = True
            self.cycle.message_event.set()
        self.transport.abort()  # closing would wait for a flush that never comes
        self.flow.resume_writing()

    def _abort(self, response: bytes | None) -> None:
        self._cancel_timers()
        if response is not None:
            self.transport.write(response)
        self.transport.close()

    # -- write flow control -----------------------------------------------------------------

    def pause_writing(self) -> None:
        """The send buffer is full: from now the client has ``write_timeout_s`` to read."""
        super().pause_writing()
        if self._write_timer is None:
            self._write_timer = self.loop.call_later(self._limits.write, self._on_write_timeout)

    def resume_writing(self) -> None:
        """The client reads again."""
        super().resume_writing()
        if self._write_timer is not None:
            self._write_timer.cancel()
            self._write_timer = None

    # -- errors -----------------------------------------------------------------------------

    def _answer_unrouted(self, status: int, reason: str, detail: str) -> bytes:
        """The answer to a request that never reached the application, with its access line."""
        rid = new_request_id()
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
                "request_id": rid.decode("ascii"),
                "client": self.client[0] if self.client else None,
            }
            emit_access(log, dumps(line).decode())
        return _raw_problem(status, reason, detail, rid)

    def send_400_response(self, msg: str) -> None:
        """uvicorn's answer to a malformed request, as a problem document (or the 400 or 505 of
        :class:`StrictConnection`)."""
        rejection = self.conn.rejection if isinstance(self.conn, StrictConnection) else None
        status, reason, detail = rejection or (400, "Bad Request", "The request is not valid HTTP.")
        cycle = self.cycle
        if cycle is None or cycle.response_complete:
            self.transport.write(self._answer_unrouted(status, reason, detail))
        elif not cycle.response_started:
            # Malformed in the middle of its body (an illegal chunk size): the application,
            # reading it, sees the client gone and logs what the client got.
            rid = None
            state = self.scope.get("state") if self.scope else None
            if state is not None:
                state["drcore.aborted"] = status
                rid = str(state.get("request_id", "")).encode("ascii") or None
            cycle.disconnected = True
            cycle.message_event.set()
            self.transport.write(_raw_problem(status, reason, detail, rid))
        self._cancel_timers()
        self.transport.close()
