"""``python -m service [--host H] [--port P] [--workers N] [--log-level L]``: serve the app with
uvicorn.

Defaults come from the settings (``DRCORE_HOST``, ``DRCORE_PORT``, ``DRCORE_WORKERS``,
``DRCORE_LOG_LEVEL``), which default to 127.0.0.1:8000 with one worker; the timeouts too
(``DRCORE_KEEP_ALIVE_TIMEOUT_S``, ``DRCORE_SHUTDOWN_TIMEOUT_S``; the body's and the write's are
the application's).

The server is uvicorn's ``uvicorn[standard]`` stack, set with its documented ``Config`` options
only: the httptools protocol (llhttp) on uvloop, no WebSocket protocol. It logs one JSON line per
request (stdout) and JSON for everything else (stderr), sends no ``Server`` header, and on SIGTERM
stops listening, lets the requests in flight finish (up to the shutdown timeout) and exits 0.
What uvicorn has no option for (a time limit on a request head, a bound on its size, an answer
to a client that shut down its sending side) is the proxy's of ``deploy/``
(``docs/operations.md``). With ``--workers`` above 1 it binds the socket itself and runs that many
``uvicorn.Server`` processes on it (:class:`Supervisor`, which restarts a worker that dies), gives
them a temporary ``PROMETHEUS_MULTIPROC_DIR`` (unless one is set) so that ``/metrics`` sums them
all, and removes it on exit. Only uvicorn's public ``Config`` and ``Server`` are used.
"""

from __future__ import annotations

import argparse
import logging
import os
import shutil
import signal
import sys
import tempfile
from collections.abc import Mapping, Sequence

import uvicorn

from service.config import Settings
from service.logs import log_config
from service.startup import compile_apart
from service.supervisor import EXIT_STARTUP_FAILED, Supervisor, exit_quietly

HTTP = "httptools"
"""uvicorn's HTTP/1.1 parser (llhttp, through httptools; ``uvicorn[standard]``): it refuses a
chunk size past 64 bits, an ambiguous framing and a malformed line at once, with a 400."""
LOOP = "uvloop"
"""The event loop of ``uvicorn[standard]``."""
RETIRED = {
    "DRCORE_HEADER_TIMEOUT_S": "a request head's time limit is the proxy's "
    "(client_header_timeout in deploy/nginx.conf)",
}
"""Settings that acted once and no longer do, with where their bound went: named at start, as
the settings ignore a variable they do not know."""


def retired_settings(environ: Mapping[str, str]) -> list[str]:
    """A warning for each retired setting ``environ`` still sets.

    Examples
    --------
    >>> retired_settings({"DRCORE_HEADER_TIMEOUT_S": "10", "DRCORE_PORT": "8000"})
    ['DRCORE_HEADER_TIMEOUT_S is set but no longer acts: a request head's time limit is the \
proxy's (client_header_timeout in deploy/nginx.conf)']
    """
    return [
        f"{name} is set but no longer acts: {why}"
        for name, why in RETIRED.items()
        if name in environ
    ]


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
        # The kernel compiles in a child on another core while this process imports the app.
        compile_apart()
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
        http=HTTP,
        loop=LOOP,
        ws="none",  # no WebSocket route: an Upgrade is served as plain HTTP
        timeout_keep_alive=settings.keep_alive_timeout_s,  # type: ignore[arg-type]
        timeout_graceful_shutdown=settings.shutdown_timeout_s,
        server_header=False,
        lifespan="on",
    )
    for warning in retired_settings(os.environ):
        logging.getLogger("service").warning(warning, extra={"event": "retired_setting"})
    try:
        serve(config, drain_s=settings.shutdown_timeout_s + 10.0)
    finally:
        if metrics_dir is not None:
            os.environ.pop("PROMETHEUS_MULTIPROC_DIR", None)
            shutil.rmtree(metrics_dir, ignore_errors=True)


if __name__ == "__main__":
    main()
