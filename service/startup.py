"""The numerical core's self-check at start-up, in a thread of its own.

With an empty numba cache the first :func:`drcore.warmup` compiles the kernel (tens of seconds
on a small machine); with a warm one it loads it (well under a second). The check compiles what
single aircraft and small batches run (:func:`drcore.evaluate.warmup_small`); the parallel loop
of large batches is compiled after it, in the same thread, while the service already answers.

Run in the lifespan itself, the check would keep the server from listening until it is done:
no ``/healthz`` either, and an orchestrator would restart a process that is only compiling. So
the lifespan starts it here and returns at once: ``/healthz`` answers 200 from the first
moment, ``/readyz`` 503 (with ``Retry-After``) until the check has passed, and a ``POST`` that
arrives meanwhile waits for it off the event loop (:class:`service.middleware.RequestMiddleware`)
rather than compile on the loop and stall every other request behind it.
"""

from __future__ import annotations

import asyncio
import contextlib
import threading
from collections.abc import Callable
from concurrent.futures import Future

__all__ = ["RETRY_AFTER_S", "SelfCheck"]

RETRY_AFTER_S = 1
"""The ``Retry-After`` (seconds) of an answer refused while the core is not ready."""


class SelfCheck:
    """``check()`` run once in a daemon thread; its answer (a bool) when it is done; then
    ``then()`` in the same thread, once the readiness is set (the rest of the compile, which
    the check does not wait for)."""

    def __init__(self, check: Callable[[], bool], then: Callable[[], object] | None = None) -> None:
        self._check = check
        self._then = then
        self._future: Future[bool] | None = None
        self._stopped = False
        self._on_done: Callable[[bool], None] = lambda passed: None

    def start(self, on_done: Callable[[bool], None]) -> None:
        """Start the check (once). ``on_done(passed)`` is called in its thread when it finishes,
        unless :meth:`stop` was called first: the application's readiness follows it. A later
        start (the same application served again: a test client's lifespan per request) runs
        no second check: ``on_done`` gets the answer at once if there is one, or when it comes."""
        self._stopped = False
        self._on_done = on_done
        if self._future is not None:
            if self._future.done():
                on_done(self._future.result())
            return
        future: Future[bool] = Future()
        self._future = future

        def run() -> None:
            try:
                passed = bool(self._check())
            except Exception:  # the check says False for its own failures; anything else too
                passed = False
            if not self._stopped:
                self._on_done(passed)
            future.set_result(passed)
            if passed and self._then is not None and not self._stopped:
                # Should it fail, the first large batch compiles the loop itself.
                with contextlib.suppress(Exception):
                    self._then()

        threading.Thread(target=run, name="drcore-self-check", daemon=True).start()

    def stop(self) -> None:
        """The server is stopping: a check still running no longer changes the readiness."""
        self._stopped = True

    @property
    def running(self) -> bool:
        """Started and not yet finished."""
        return self._future is not None and not self._future.done()

    def join(self, timeout: float | None = None) -> bool | None:
        """Wait (blocking) up to ``timeout`` s; the answer, or None if not done by then."""
        if self._future is None:
            return None
        try:
            return self._future.result(timeout)
        except TimeoutError:
            return None

    async def wait(self, timeout: float) -> bool:
        """Wait (on the event loop, without blocking it) up to ``timeout`` s for a running
        check; True when it is not running any more."""
        if self._future is None or self._future.done():
            return True
        try:
            await asyncio.wait_for(asyncio.shield(asyncio.wrap_future(self._future)), timeout)
        except TimeoutError:
            return False
        return True
