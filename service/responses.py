"""Response classes that serialize with orjson, straight from drcore's plain dicts (or pass
through bytes already written, as drcore writes its reports)."""

from __future__ import annotations

from typing import Any

import orjson
from starlette.responses import JSONResponse as _StarletteJSONResponse

__all__ = ["PROBLEM_MEDIA_TYPE", "JSONResponse", "ProblemResponse", "dumps"]

PROBLEM_MEDIA_TYPE = "application/problem+json"
# NumPy arrays and scalars serialize natively; a NaN or infinity becomes null, so no response
# can carry a non-finite number even if one slipped through.
_OPTIONS = orjson.OPT_SERIALIZE_NUMPY


def dumps(content: Any) -> bytes:
    """Serialize ``content`` to JSON bytes as the service's answers other than reports are
    (drcore writes those itself: ``drcore.report.encoded.encode``)."""
    return orjson.dumps(content, option=_OPTIONS)


class JSONResponse(_StarletteJSONResponse):
    """``application/json`` rendered by orjson, without any validation of the content.

    A subclass of Starlette's, so FastAPI documents the route's response model for it.
    """

    media_type = "application/json"

    def render(self, content: Any) -> bytes:
        """Serialize ``content``; bytes pass through, already serialized."""
        if isinstance(content, bytes):
            return content
        return dumps(content)


class ProblemResponse(JSONResponse):
    """An RFC 9457 problem document."""

    media_type = PROBLEM_MEDIA_TYPE
