"""The numerical core's self-check at start-up, in a thread of its own.

With an empty numba cache the first :func:`drcore.warmup` compiles the kernel (tens of seconds
on a small machine); with a warm one it loads it (well under a second). The check compiles what
single aircraft and small batches run (:func:`drcore.evaluate.warmup_small`); the rest
(handling qualities, sensitivities, LAPACK's second pass, the parallel loops of large batches,
the yaw damper) is compiled after it, in the same thread, while the service already answers.

Run in the lifespan itself, the check would keep the server from listening until it is done:
no ``/healthz`` either, and an orchestrator would restart a process that is only compiling. So
the lifespan starts it here and returns at once: ``/healthz`` answers 200 from the first
moment, ``/readyz`` 503 (with ``Retry-After``) until the check has passed, and a ``POST`` that
arrives meanwhile waits for it off the event loop (:class:`service.middleware.RequestMiddleware`)
rather than compile on the loop and stall every other request behind it.

The compile itself starts before that, in a child process (:func:`compile_apart`, which
``python -m service`` calls before it imports the application): it fills numba's disk cache on
another core while this process imports the web stack and starts listening, and the check,
which waits for it first (:func:`wait_for_compile`), then loads the kernel from the cache. A
thread of this process could not do the same, as numba's compile holds the GIL.
"""

from __future__ import annotations

import asyncio
import atexit
import contextlib
import logging
import os
import subprocess
import sys
import threading
from collections.abc import Callable
from concurrent.futures import Future

__all__ = ["RETRY_AFTER_S", "SelfCheck", "compile_apart", "wait_for_compile"]

RETRY_AFTER_S = 1
"""The ``Retry-After`` (seconds) of an answer refused while the core is not ready."""
COMPILE_WAIT_S = 300.0
"""How long the self-check waits for :func:`compile_apart`'s child before it stops it and
compiles itself (a first start takes some 11 s on a quiet 2-core machine, about 100 s on one
loaded 8-11)."""
_COMPILE = "from drcore.evaluate import warmup_small; warmup_small()"
_child: list[subprocess.Popen[bytes]] = []


def compile_apart() -> None:
    """Start compiling what readiness waits for (:func:`drcore.evaluate.warmup_small`) in a
    child process with this one's environment (so its numba cache), to be waited for by
    :func:`wait_for_compile`. Nothing on a single CPU (the child would only take turns with
    this process) or where the child cannot start: the self-check then compiles."""
    if len(os.sched_getaffinity(0)) < 2:
        return
    try:
        child = subprocess.Popen([sys.executable, "-c", _COMPILE], stdin=subprocess.DEVNULL,
                                 stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)  # fmt: skip
    except (OSError, ValueError, TypeError):  # no executable, or none usable
        return
    _child.append(child)
    atexit.register(_stop, child)


def wait_for_compile(timeout: float = COMPILE_WAIT_S) -> None:
    """Wait for :func:`compile_apart`'s child, if there is one, up to ``timeout`` s (then stop
    it). Whatever it did not compile, the caller's :func:`~drcore.evaluate.warmup_small`
    compiles."""
    while _child:
        child = _child.pop()
        try:
            status = child.wait(timeout)
        except subprocess.TimeoutExpired:
            _stop(child)
            status = None
        if status != 0:
            why = f"exited with status {status}" if status is not None else "took too long"
            logging.getLogger("service").warning(
                "the kernel's compile in a child process %s; compiling it here",
                why,
                extra={"event": "compile_child_failed"},
            )


def _stop(child: subprocess.Popen[bytes]) -> None:
    if child.poll() is None:
        child.kill()
        child.wait()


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
