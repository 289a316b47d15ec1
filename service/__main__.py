"""``python -m service [--host H] [--port P] [--workers N]``: serve the app with uvicorn.

Defaults come from the settings (``DRCORE_HOST``, ``DRCORE_PORT``, ``DRCORE_WORKERS``,
``DRCORE_LOG_LEVEL``), which default to 127.0.0.1:8000 with one worker.
"""

from __future__ import annotations

import argparse
import copy
from collections.abc import Sequence

import uvicorn
from uvicorn.config import LOGGING_CONFIG

from service.config import Settings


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


def main(argv: Sequence[str] | None = None) -> None:
    """Serve ``service.main:app`` until interrupted."""
    args = parse_args(argv, Settings())
    # The service's own logger (unexpected errors) goes where uvicorn's error log goes.
    log_config = copy.deepcopy(LOGGING_CONFIG)
    log_config["loggers"]["service"] = {
        "handlers": ["default"],
        "level": args.log_level.upper() if args.log_level != "trace" else "DEBUG",
        "propagate": False,
    }
    uvicorn.run(
        "service.main:app",
        host=args.host,
        port=args.port,
        workers=args.workers,
        log_level=args.log_level,
        log_config=log_config,
    )


if __name__ == "__main__":
    main()
