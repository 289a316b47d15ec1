"""The worker's budget of response memory: the answers it holds for clients that have not read
them yet, and the request bodies on their way (:class:`ResponseBudget`), with the charge of an
evaluation (:func:`reserve_answer`) and the 503 of a request that does not fit."""

from __future__ import annotations

import asyncio
import contextlib
import ctypes
import ctypes.util
import gc
import logging
import math
import time
from collections.abc import Callable
from typing import Any

from service.errors import problem

__all__ = [
    "ANSWER_PER_REQUEST_BYTE",
    "CHUNK_BYTES",
    "RESERVED",
    "SMALL_BODY_BYTES",
    "ResponseBudget",
    "busy_problem",
    "expected_answer",
    "reserve_answer",
]

logger = logging.getLogger("service")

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
        self.arriving = 0  # the charge of request bodies on their way (see FlowMiddleware)
        self.peak = 0
        self._since_trim = 0
        self._room: asyncio.Event | None = None
        self._trim_timer: asyncio.TimerHandle | None = None
        self._idle_since = 0.0

    def _fits(self, n: int) -> bool:
        return self.held == 0 or self.held + n <= self.limit

    def _fits_arriving(self, n: int) -> bool:
        counted = self.held + self.arriving
        return counted == 0 or counted + n <= self.limit

    async def _wait(self, fits: Callable[[int], bool], n: int) -> bool:
        deadline = time.monotonic() + self.wait_s
        while not fits(n):
            remaining = deadline - time.monotonic()
            if remaining <= 0:
                return False
            if self._room is None:
                self._room = asyncio.Event()
            self._room.clear()
            with contextlib.suppress(TimeoutError):
                async with asyncio.timeout(remaining):
                    await self._room.wait()
        return True

    async def admit(self, n: int) -> bool:
        """Wait until ``n`` more bytes fit, up to ``wait_s``; take them and return True, or
        return False if they never fitted."""
        if not await self._wait(self._fits, n):
            return False
        self.take(n)
        return True

    async def room(self, n: int) -> bool:
        """Wait, up to ``wait_s``, until ``n`` more bytes would fit beside what is held and what
        is arriving; take nothing. False if they never fitted."""
        return await self._wait(self._fits_arriving, n)

    def arrive(self, n: int) -> None:
        """The bodies being received are charged ``n`` more (or, negative, less)."""
        self.arriving += n
        if n < 0 and self._room is not None:
            self._room.set()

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
    if state.get(RESERVED):
        return True
    expected = expected_answer(budget, body_bytes)
    if not await budget.admit(expected):
        return False
    state[RESERVED] = expected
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
