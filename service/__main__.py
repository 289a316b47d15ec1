"""``python -m service [--host H] [--port P] [--workers N] [--log-level L]``: serve the app with
uvicorn.

Defaults come from the settings (``DRCORE_HOST``, ``DRCORE_PORT``, ``DRCORE_WORKERS``,
``DRCORE_LOG_LEVEL``), which default to 127.0.0.1:8000 with one worker; the timeouts too
(``DRCORE_HEADER_TIMEOUT_S``, ``DRCORE_BODY_TIMEOUT_S``, ``DRCORE_WRITE_TIMEOUT_S``,
``DRCORE_KEEP_ALIVE_TIMEOUT_S``, ``DRCORE_SHUTDOWN_TIMEOUT_S``).

The server runs uvicorn's h11 protocol with the connection bounds of :mod:`service.protocol`, logs
one JSON line per request (stdout) and JSON for everything else (stderr), sends no ``Server``
header, and on SIGTERM stops listening, lets the requests in flight finish (up to the shutdown
timeout) and exits 0. With ``--workers`` above 1 it binds the socket itself and runs that many
``uvicorn.Server`` processes on it (:class:`Supervisor`, which restarts a worker that dies), gives
them a temporary ``PROMETHEUS_MULTIPROC_DIR`` (unless one is set) so that ``/metrics`` sums them
all, and removes it on exit. Only uvicorn's public ``Config`` and ``Server`` are used.
"""

from __future__ import annotations

import argparse
import os
import shutil
import signal
import sys
import tempfile
from collections.abc import Sequence

import uvicorn

from service.config import Settings
from service.logs import log_config
from service.supervisor import EXIT_STARTUP_FAILED, Supervisor, exit_quietly

PROTOCOL = "service.protocol:GuardedH11Protocol"
HEAD_LIMIT_BYTES = 16 * 1024
"""The largest request head read (h11's default, stated): a larger one is a 400."""


def parse_args(argv: Sequence[str] | None, settings: Settings) -> argparse.Namespace:
    """The command line, with ``settings`` as the defaults."""
    parser = argparse.ArgumentParser(
        prog="python -m service", description="Serve the drcore HTTP service with uvicorn."
    )
    parser.add_argument("--host", default=settings.host, help="address to bind (%(default)s)")
    parser.add_argument("--port", type=int, default=settings.port, help="port (%(default)s)")
    parser.add_argument(
        "--workers", type=int, default=settings.workers, help="worker processes (%(default)s)"
    )
    parser.add_argument(
        "--log-level",
        default=settings.log_level,
        choices=["critical", "error", "warning", "info", "debug", "trace"],
        help="log level (%(default)s)",
    )
    args = parser.parse_args(argv)
    if not 1 <= args.port <= 65535:
        parser.error("--port must be within 1..65535")
    if args.workers < 1:
        parser.error("--workers must be at least 1")
    return args


def serve(config: uvicorn.Config, drain_s: float = 60.0) -> None:
    """Run ``config``: one ``uvicorn.Server`` in this process, or a :class:`Supervisor` of
    ``config.workers`` of them (``drain_s``: how long the workers get to stop)."""
    try:
        if config.workers > 1:
            sock = config.bind_socket()
            status = Supervisor(config, sock, drain_s).run()
            if status:
                sys.exit(status)
            return
        config.load_app()
        server = uvicorn.Server(config)
        # uvicorn drains on SIGTERM, then re-raises the signal with the handler that was there
        # before it: this one, so that a graceful stop exits 0 as it does with workers.
        signal.signal(signal.SIGTERM, exit_quietly)
        server.run()
        if not server.started:
            sys.exit(EXIT_STARTUP_FAILED)
    except KeyboardInterrupt:
        pass


def main(argv: Sequence[str] | None = None) -> None:
    """Serve ``service.main:app`` until interrupted."""
    settings = Settings()
    args = parse_args(argv, settings)
    metrics_dir = None
    if args.workers > 1 and not os.environ.get("PROMETHEUS_MULTIPROC_DIR"):
        # Set before the workers start (they inherit the environment), as prometheus_client
        # chooses its mode when first imported.
        metrics_dir = tempfile.mkdtemp(prefix="drcore-metrics-")
        os.environ["PROMETHEUS_MULTIPROC_DIR"] = metrics_dir
    config = uvicorn.Config(
        "service.main:app",
        host=args.host,
        port=args.port,
        workers=args.workers,
        log_level=args.log_level,
        log_config=log_config(args.log_level, settings.access_log),
        access_log=False,  # service.access replaces uvicorn's
        http=PROTOCOL,
        h11_max_incomplete_event_size=HEAD_LIMIT_BYTES,
        timeout_keep_alive=settings.keep_alive_timeout_s,  # type: ignore[arg-type]
        timeout_graceful_shutdown=settings.shutdown_timeout_s,
        server_header=False,
        lifespan="on",
    )
    try:
        serve(config, drain_s=settings.shutdown_timeout_s + 10.0)
    finally:
        if metrics_dir is not None:
            os.environ.pop("PROMETHEUS_MULTIPROC_DIR", None)
            shutil.rmtree(metrics_dir, ignore_errors=True)


if __name__ == "__main__":
    main()
