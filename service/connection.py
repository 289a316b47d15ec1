"""The connection a request arrived on, as the server's protocol shares it with the application.

:class:`service.protocol.GuardedH11Protocol` sets :data:`CONNECTION` before uvicorn parses
what arrived; the request's task, created there, inherits it (a task copies the context it is
created in). The application says through it when it awaits a request body, so that a client
that shuts down its sending side with the body incomplete is dropped rather than waited for.
"""

from __future__ import annotations

import contextvars
from typing import Protocol

__all__ = ["CONNECTION", "Connection"]


class Connection(Protocol):
    """What the application may tell a connection."""

    def awaiting_body(self, waiting: bool) -> None:
        """Whether a request on the connection now awaits more of its body."""


CONNECTION: contextvars.ContextVar[Connection | None] = contextvars.ContextVar(
    "drcore_connection", default=None
)
