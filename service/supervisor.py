"""The worker supervisor of ``python -m service --workers N``: ``N`` processes each running a
``uvicorn.Server`` (uvicorn's public API only) on one listening socket, replaced if they die, and
stopped gracefully on SIGTERM. A module of its own, so that the worker processes (started by
``spawn``) can import their entry point.
"""

from __future__ import annotations

import logging
import multiprocessing
import os
import signal
import socket
import sys
import threading
import time
from multiprocessing.process import BaseProcess
from types import FrameType

import uvicorn

__all__ = ["EXIT_STARTUP_FAILED", "Supervisor", "exit_quietly"]

EXIT_STARTUP_FAILED = 3
"""The exit status when the server could not start (uvicorn's command line uses the same)."""

logger = logging.getLogger("uvicorn.error")


def exit_quietly(signum: int, frame: FrameType | None) -> None:
    raise SystemExit(0)


def _serve_worker(config: uvicorn.Config, sock: socket.socket) -> None:
    """One worker process of :class:`Supervisor`: serve on the inherited ``sock`` until SIGTERM,
    drain, exit 0."""
    config.configure_logging()
    server = uvicorn.Server(config)
    # uvicorn drains on SIGTERM, then re-raises the signal with the handler that was there
    # before it: this one, so that a graceful stop exits 0.
    signal.signal(signal.SIGTERM, exit_quietly)
    signal.signal(signal.SIGINT, exit_quietly)
    server.run(sockets=[sock])
    if not server.started:
        sys.exit(EXIT_STARTUP_FAILED)


class Supervisor:
    """``workers`` processes each running a ``uvicorn.Server`` on one shared listening socket.

    A worker that dies is replaced; one that exits with an error status (1, or
    :data:`EXIT_STARTUP_FAILED`: it could not load the app or start) within :attr:`STARTUP_S` of
    starting stops the whole server with :data:`EXIT_STARTUP_FAILED`, as it would only fail
    again.

    On SIGTERM or SIGINT the supervisor closes its own copy of the listening socket first, then
    asks each worker to stop (SIGTERM: each stops listening, drains its requests up to the
    shutdown timeout, exits 0), waits for them, and exits 0. Closing the socket first matters:
    while any process holds it open the kernel keeps accepting connections into its backlog,
    which would be reset when the last holder exits.
    """

    STARTUP_S = 5.0

    def __init__(self, config: uvicorn.Config, sock: socket.socket, drain_s: float) -> None:
        self.config = config
        self.sock = sock
        self.drain_s = drain_s
        self.context = multiprocessing.get_context("spawn")
        self.workers: list[tuple[BaseProcess, float]] = []
        self.stopping = threading.Event()

    def _spawn(self) -> tuple[BaseProcess, float]:
        process = self.context.Process(
            target=_serve_worker, kwargs={"config": self.config, "sock": self.sock}
        )
        process.start()
        return process, time.monotonic()

    def _on_signal(self, signum: int, frame: FrameType | None) -> None:
        self.stopping.set()

    def run(self) -> int:
        """Serve until a signal; the exit status."""
        previous = {
            sig: signal.signal(sig, self._on_signal) for sig in (signal.SIGTERM, signal.SIGINT)
        }
        status = 0
        try:
            logger.info("Started supervisor process [%d]", os.getpid())
            self.workers = [self._spawn() for _ in range(self.config.workers)]
            while not self.stopping.wait(0.25):
                for i, (process, started) in enumerate(self.workers):
                    if process.is_alive():
                        continue
                    early = time.monotonic() - started < self.STARTUP_S
                    if early and process.exitcode in (1, EXIT_STARTUP_FAILED):
                        logger.error("Worker [%s] failed to start", process.pid)
                        status = EXIT_STARTUP_FAILED
                        self.stopping.set()
                        break
                    logger.warning(
                        "Worker [%s] died with %s; starting another", process.pid, process.exitcode
                    )
                    self.workers[i] = self._spawn()
        finally:
            self.sock.close()  # before the workers drain: no new connection is queued
            for process, _ in self.workers:
                if process.is_alive():
                    process.terminate()  # SIGTERM: a graceful drain
            deadline = time.monotonic() + self.drain_s
            for process, _ in self.workers:
                process.join(max(0.0, deadline - time.monotonic()))
                if process.is_alive():
                    process.kill()
                    process.join()
            for sig, handler in previous.items():
                signal.signal(sig, handler)
            logger.info("Stopped supervisor process [%d]", os.getpid())
        return status
