"""Optional API keys (``DRCORE_API_KEYS``), as pure ASGI middleware.

With keys configured, a request must carry one of them, as ``Authorization: Bearer <key>`` or
``X-API-Key: <key>``, or it is answered ``401`` (problem+json, ``WWW-Authenticate: Bearer``)
before its body is read. A request that sends both headers (or either twice) must have every one
of them valid (an ``Authorization`` of another scheme than ``Bearer`` carries no key and is
ignored). The scheme and the key may be separated by any run of spaces or tabs.

The probes and the documentation stay open: ``/healthz``, ``/readyz``,
``/docs`` and ``/openapi.json`` (the contract is public; it holds no secret). ``/metrics`` is
not open: it reveals the traffic. Without keys the middleware is not installed at all.

Keys are compared as SHA-256 digests with :func:`hmac.compare_digest`, against every configured
key whatever the outcome, so the time taken says nothing about a key's content or length.
"""

from __future__ import annotations

import hashlib
import hmac
from collections.abc import Iterable
from typing import Any

from starlette.types import ASGIApp, Receive, Scope, Send

from service.errors import problem
from service.responses import ProblemResponse

__all__ = ["OPEN_PATHS", "ApiKeyMiddleware", "document_security"]

OPEN_PATHS = frozenset(("/healthz", "/readyz", "/docs", "/openapi.json"))
"""Paths that never ask for a key."""

_HOW = "Send an API key as 'Authorization: Bearer <key>' or 'X-API-Key: <key>'."


def _digest(key: bytes) -> bytes:
    return hashlib.sha256(key).digest()


class ApiKeyMiddleware:
    """Refuse with 401 a request to a path outside :data:`OPEN_PATHS` without a valid key."""

    def __init__(self, app: ASGIApp, keys: Iterable[str]) -> None:
        self.app = app
        self._digests = tuple(_digest(k.encode("utf-8")) for k in keys)
        if not self._digests:
            raise ValueError("ApiKeyMiddleware needs at least one key")

    def _valid(self, candidate: bytes) -> bool:
        digest = _digest(candidate)
        ok = False
        for known in self._digests:  # no early exit: every key is compared, every time
            ok |= hmac.compare_digest(digest, known)
        return ok

    async def __call__(self, scope: Scope, receive: Receive, send: Send) -> None:
        """Pass an authorized request through; answer any other with 401."""
        if scope["type"] != "http" or scope["path"] in OPEN_PATHS:
            await self.app(scope, receive, send)
            return
        candidates: list[bytes] = []
        for name, value in scope["headers"]:
            if name == b"authorization":
                parts = value.split(None, 1)  # any run of spaces or tabs
                if len(parts) == 2 and parts[0].lower() == b"bearer":
                    candidates.append(parts[1].strip())
            elif name == b"x-api-key":
                candidates.append(value.strip())
        # Every credential sent is checked, and all must hold: a valid key beside an invalid
        # one is not let through on the strength of the valid one.
        valid = [bool(c) and self._valid(c) for c in candidates]  # each one compared
        if candidates and all(valid):
            await self.app(scope, receive, send)
            return
        if not candidates:
            detail = f"This service requires an API key. {_HOW}"
        else:
            detail = f"The API key is not valid. {_HOW}"
        body = problem(
            401, "unauthorized", "Unauthorized", detail, [{"loc": ["header"], "msg": detail}]
        )
        # The body, if any, is left unread: the connection closes after the answer.
        headers = {"WWW-Authenticate": 'Bearer realm="drcore"', "Connection": "close"}
        await ProblemResponse(body, status_code=401, headers=headers)(scope, receive, send)


SCHEMES = {
    "bearerAuth": {
        "type": "http",
        "scheme": "bearer",
        "description": "An API key as a bearer token; needed only when the service is run "
        "with DRCORE_API_KEYS.",
    },
    "apiKeyHeader": {
        "type": "apiKey",
        "in": "header",
        "name": "X-API-Key",
        "description": "An API key in the X-API-Key header; needed only when the service is "
        "run with DRCORE_API_KEYS.",
    },
}
# Anonymous ({}) or either scheme: whether a key is needed depends on the deployment.
_SECURITY: list[dict[str, list[str]]] = [{}, {"bearerAuth": []}, {"apiKeyHeader": []}]


def document_security(document: dict[str, Any], unauthorized: dict[str, Any]) -> None:
    """Declare the security schemes in an OpenAPI ``document``, the optional security as the
    document's default, and on each operation outside :data:`OPEN_PATHS` the ``unauthorized``
    (401) response; the operations of :data:`OPEN_PATHS` have none (``security: []``).

    The default is the document's rather than each operation's because that is how generators
    read optional security: openapi-python-client, for one, makes every operation that lists
    ``security`` demand its ``AuthenticatedClient``, ``{}`` among the requirements or not, and
    takes either client where the operation inherits the document's."""
    document.setdefault("components", {})["securitySchemes"] = SCHEMES
    document["security"] = _SECURITY
    for path, item in document.get("paths", {}).items():
        for operation in item.values():
            if path in OPEN_PATHS:
                operation["security"] = []
            else:
                operation.setdefault("responses", {})["401"] = unauthorized
