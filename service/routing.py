"""The route class of the operations that read their own body.

An operation whose endpoint takes the :class:`~starlette.requests.Request` alone and returns a
:class:`~starlette.responses.Response` (every ``POST`` of ``/v1/dutch-roll``: each reads its
body with drcore's schemas itself) leaves FastAPI's per-request machinery nothing to do: no
parameter to solve, no return value to validate or serialize. :class:`RequestRoute` hands such
an endpoint the request directly, through FastAPI's documented extension point (a custom
``APIRoute`` overriding ``get_route_handler``); the operation is declared, documented and
routed as any other. Any other endpoint gets FastAPI's own handler.
"""

from __future__ import annotations

from collections.abc import Callable, Coroutine
from typing import Any

from fastapi.routing import APIRoute
from starlette.requests import Request
from starlette.responses import Response

__all__ = ["RequestRoute"]


class RequestRoute(APIRoute):
    """An :class:`~fastapi.routing.APIRoute` calling an endpoint of the request alone
    directly (saving about 20 us a request over FastAPI's dependency solving)."""

    def get_route_handler(self) -> Callable[[Request], Coroutine[Any, Any, Response]]:
        """The endpoint itself, when it takes only the request; FastAPI's handler otherwise."""
        d = self.dependant
        takes_only_request = d.request_param_name is not None and not (
            d.path_params or d.query_params or d.header_params or d.cookie_params
            or d.body_params or d.dependencies
        )  # fmt: skip
        if takes_only_request:
            endpoint: Callable[[Request], Coroutine[Any, Any, Response]] = self.endpoint
            return endpoint
        return super().get_route_handler()
