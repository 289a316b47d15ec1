"""``/v1/examples``: the paper's worked examples, ready to POST."""

from __future__ import annotations

from fastapi import APIRouter
from starlette.responses import Response

import drcore
from service import schemas
from service.errors import ProblemException, problem
from service.openapi import NOT_FOUND_RESPONSES
from service.responses import JSONResponse, dumps

__all__ = ["router"]

router = APIRouter(prefix="/v1/examples", tags=["examples"])

# Static data: serialized once, at import.
_EXAMPLES = drcore.examples()
_LIST = dumps({"examples": [{"id": k, "request": v} for k, v in _EXAMPLES.items()]})
_BY_ID = {k: dumps(v) for k, v in _EXAMPLES.items()}


@router.get(
    "",
    operation_id="listExamples",
    summary="List the worked examples",
    response_model=schemas.ExampleList,
    response_class=JSONResponse,
)
async def list_examples() -> Response:
    """The paper's light airplane and jet transport, each with its id and request body."""
    return JSONResponse(_LIST)


@router.get(
    "/{id}",
    operation_id="getExample",
    summary="Get one worked example",
    response_model=schemas.Aircraft,
    response_class=JSONResponse,
    responses=NOT_FOUND_RESPONSES,
)
async def get_example(id: str) -> Response:
    """One example as a request body for ``POST /v1/dutch-roll``."""
    body = _BY_ID.get(id)
    if body is None:
        shown = id if len(id) <= 40 else id[:37] + "..."
        detail = f"No example {shown!r}; the examples are {', '.join(_BY_ID)}."
        raise ProblemException(
            problem(
                404, "about:blank", "Not Found", detail, [{"loc": ["path", "id"], "msg": detail}]
            )
        )
    return JSONResponse(body)
