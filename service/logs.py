"""Structured logs: every line the server writes is one JSON object.

``service.access`` carries one line per request, built by
:class:`~service.access.AccessMiddleware` and written as it is (stdout); every other logger
(``service``, ``uvicorn``) goes through :class:`JsonFormatter` (stderr). :func:`log_config` is the
``logging.config.dictConfig`` that ``python -m service`` hands to uvicorn.
"""

from __future__ import annotations

import logging
import time
from typing import Any

import orjson

__all__ = [
    "ACCESS_LOGGER",
    "AccessLogHandler",
    "JsonFormatter",
    "emit_access",
    "iso_time",
    "log_config",
]

ACCESS_LOGGER = "service.access"

# The attributes every LogRecord has; anything else on a record came in through ``extra``.
_STANDARD = frozenset(logging.makeLogRecord({}).__dict__) | {"message", "asctime", "color_message"}

_second = -1
_prefix = ""


def iso_time(now: float) -> str:
    """``now`` (seconds since the epoch) as ISO 8601 UTC with milliseconds, cheaply: the part
    up to the seconds is formatted once a second."""
    global _second, _prefix
    whole = int(now)
    if whole != _second:
        _prefix = time.strftime("%Y-%m-%dT%H:%M:%S", time.gmtime(whole))
        _second = whole
    return f"{_prefix}.{int((now - whole) * 1000):03d}Z"


class JsonFormatter(logging.Formatter):
    """A record as one JSON line: ``ts``, ``level``, ``logger``, ``msg``, the record's extra
    fields, and ``exc`` (the formatted traceback) when it carries one."""

    def format(self, record: logging.LogRecord) -> str:
        """Render ``record``."""
        line: dict[str, Any] = {
            "ts": iso_time(record.created),
            "level": record.levelname.lower(),
            "logger": record.name,
            "msg": record.getMessage(),
        }
        for key, value in record.__dict__.items():
            if key not in _STANDARD and not key.startswith("_"):
                line[key] = value
        if record.exc_info:
            line["exc"] = self.formatException(record.exc_info)
        elif record.exc_text:
            line["exc"] = record.exc_text
        return orjson.dumps(line, default=str).decode()


class AccessLogHandler(logging.StreamHandler):  # type: ignore[type-arg]
    """The handler of ``service.access``: a stream of lines that come already formatted.

    :func:`emit_access` writes to it without building a ``LogRecord`` (a third of the cost of a
    request's access logging); anything else logged to it goes through ``logging`` as usual.
    """

    def emit_line(self, line: str) -> None:
        """Write one line and flush, under the handler's lock."""
        with self.lock:  # type: ignore[union-attr]
            try:
                self.stream.write(line + "\n")
                self.stream.flush()
            except Exception:
                self.handleError(logging.makeLogRecord({"msg": line}))


def emit_access(logger: logging.Logger, line: str) -> None:
    """Log ``line`` at info on ``logger``: straight to its :class:`AccessLogHandler` when that is
    all there is to it (no filter, no propagation), else through ``logging``."""
    handlers = logger.handlers
    if len(handlers) == 1 and not logger.propagate and not logger.filters:
        handler = handlers[0]
        if type(handler) is AccessLogHandler and not handler.filters:
            if handler.level <= logging.INFO:
                handler.emit_line(line)
            return
    logger.info(line)


def log_config(level: str, access_log: bool = True) -> dict[str, Any]:
    """The logging configuration of the server at ``level`` (a uvicorn level name)."""
    name = "DEBUG" if level == "trace" else level.upper()
    access_level = name if access_log else "CRITICAL"
    return {
        "version": 1,
        "disable_existing_loggers": False,
        "formatters": {
            "json": {"()": "service.logs.JsonFormatter"},
            "line": {"format": "%(message)s"},
        },
        "handlers": {
            "default": {
                "class": "logging.StreamHandler",
                "formatter": "json",
                "stream": "ext://sys.stderr",
            },
            "access": {
                "class": "service.logs.AccessLogHandler",
                "formatter": "line",
                "stream": "ext://sys.stdout",
            },
        },
        "loggers": {
            "uvicorn": {"handlers": ["default"], "level": name, "propagate": False},
            "uvicorn.error": {"level": name},
            # Replaced by service.access, which knows the request id and the duration.
            "uvicorn.access": {"handlers": [], "level": "CRITICAL", "propagate": False},
            "service": {"handlers": ["default"], "level": name, "propagate": False},
            # asyncio's errors as JSON too; its warnings (a write to a client that has gone,
            # "socket.send() raised exception.", once per write) say nothing the access line
            # does not.
            "asyncio": {"handlers": ["default"], "level": "ERROR", "propagate": False},
            ACCESS_LOGGER: {"handlers": ["access"], "level": access_level, "propagate": False},
        },
    }
