"""The OpenAPI document: FastAPI's, plus the request bodies the heavy routes parse themselves.

Those routes read the raw body and validate it with a pydantic ``TypeAdapter`` (faster than
FastAPI's body handling), so FastAPI cannot see their request types; each route points at its
schema through ``openapi_extra`` (:func:`request_body`) and :func:`build_openapi` adds the
schemas to ``components``.
"""

from __future__ import annotations

import json
from typing import Any

from fastapi import FastAPI
from fastapi.openapi.utils import get_openapi
from pydantic import TypeAdapter

from service import schemas
from service.responses import PROBLEM_MEDIA_TYPE

__all__ = [
    "NOT_FOUND_RESPONSES",
    "PROBLEM_RESPONSES",
    "build_openapi",
    "problem_response",
    "render_openapi",
    "request_body",
]

_REF = "#/components/schemas/{model}"

# Components the routes refer to by name without FastAPI knowing the type.
_COMPONENTS: dict[str, Any] = {
    "DutchRollRequest": schemas.DutchRollRequest,
    "BatchRequest": schemas.BatchRequest,
    "SweepRequest": schemas.SweepRequest,
    "SensitivityRequest": schemas.SensitivityRequest,
    "ModeShapeRequest": schemas.ModeShapeRequest,
    "ResponseRequest": schemas.ResponseRequest,
    "UncertaintyRequest": schemas.UncertaintyRequest,
    "UncertaintyColumnsRequest": schemas.UncertaintyColumnsRequest,
    "TransferFunctionsRequest": schemas.TransferFunctionsRequest,
    "TransferFunctionsColumnsRequest": schemas.TransferFunctionsColumnsRequest,
    "YawDamperRequest": schemas.YawDamperRequest,
    "YawDamperColumnsRequest": schemas.YawDamperColumnsRequest,
    "RequirementsRequest": schemas.RequirementsRequest,
    "Problem": schemas.Problem,
    "OtherMode": schemas.OtherMode,  # no longer referred to (SingleMode, CoupledMode); kept
}


def request_body(
    component: str, examples: dict[str, Any], parameters: list[dict[str, Any]] | None = None
) -> dict[str, Any]:
    """``openapi_extra`` for a route whose JSON body is the schema ``component`` (and which
    takes the query ``parameters``)."""
    assert component in _COMPONENTS, component
    return {
        **({"parameters": parameters} if parameters else {}),
        "requestBody": {
            "required": True,
            "content": {
                "application/json": {
                    "schema": {"$ref": _REF.format(model=component)},
                    "examples": {
                        key: {"summary": summary, "value": value}
                        for key, (summary, value) in examples.items()
                    },
                }
            },
        },
    }


def problem_response(description: str) -> dict[str, Any]:
    """An OpenAPI response whose body is a problem document."""
    return {
        "description": description,
        "content": {PROBLEM_MEDIA_TYPE: {"schema": {"$ref": _REF.format(model="Problem")}}},
    }


PROBLEM_RESPONSES: dict[int | str, dict[str, Any]] = {
    413: problem_response("The body, the batch or the sweep is over its limit."),
    422: problem_response(
        "Invalid input: malformed JSON, or a field missing, unknown or out of range."
    ),
}
"""The problem responses of every route that takes a body."""
NOT_FOUND_RESPONSES: dict[int | str, dict[str, Any]] = {
    404: problem_response("Nothing has this id."),
    422: problem_response("Invalid path parameter."),
}
"""The problem responses of a route that looks something up by a path parameter."""


def build_openapi(app: FastAPI) -> dict[str, Any]:
    """The app's OpenAPI document (cached on the app after the first call)."""
    if app.openapi_schema:
        return app.openapi_schema
    document = get_openapi(
        title=app.title,
        version=app.version,
        summary=app.summary,
        description=app.description,
        routes=app.routes,
        tags=app.openapi_tags,
    )
    components = document.setdefault("components", {}).setdefault("schemas", {})
    for name, tp in _COMPONENTS.items():
        schema = TypeAdapter(tp).json_schema(ref_template=_REF, mode="validation")
        for key, sub in schema.pop("$defs", {}).items():
            _add(components, key, sub)
        _add(components, name, schema)
    document["components"]["schemas"] = dict(sorted(components.items()))
    _aircraft_bodies(document)
    _rename(document, _RENAMES)
    app.openapi_schema = document
    return document


_HQ = "handling_qualities"
_AIRCRAFT_BODY = (
    "The request; or an Aircraft alone, as GET /v1/examples/{id} answers it (every option at "
    "its default), so that a generated client posts the example's model as it is."
)


def _aircraft_bodies(document: dict[str, Any]) -> None:
    """Each body that an Aircraft alone is (every option at its default) stated as ``anyOf``
    the request and ``Aircraft``, so that a generated client takes the example's ``Aircraft``
    where it takes the request: generators make a class of each component, nominal in Python,
    and openapi-python-client merges an ``allOf`` into a class of its own rather than one
    deriving from Aircraft (so ``allOf`` would not do). The bodies are found from the schemas,
    not listed: see :func:`_as_aircraft`."""
    components = document["components"]["schemas"]
    for item in document["paths"].values():
        for operation in item.values():
            content = operation.get("requestBody", {}).get("content", {}).get("application/json")
            if content is None or "$ref" not in content["schema"]:
                continue
            name = content["schema"]["$ref"].rpartition("/")[2]
            extra = _as_aircraft(components, name)
            if extra is not None:
                content["schema"] = {
                    "anyOf": [{"$ref": _REF.format(model=name)},
                              {"$ref": _REF.format(model="Aircraft")}],
                    **extra,
                }  # fmt: skip
                operation["requestBody"]["description"] = _AIRCRAFT_BODY


def _as_aircraft(components: dict[str, Any], name: str) -> dict[str, Any] | None:
    """What an Aircraft must also be to be a body of the request ``name`` (``{}``: nothing),
    or None where no Aircraft is one: the request has the Aircraft's rules and properties (but
    for ``handling_qualities``) and requires nothing more than it does; an Aircraft's
    ``handling_qualities`` then is refused where the request has none (``not`` required), and
    required and not null where the request requires it."""
    aircraft, request = components["Aircraft"], components[name]
    if name == "Aircraft" or request.get("type") != "object":
        return None
    if request.get("additionalProperties") is not False or request.get("allOf") != aircraft.get(
        "allOf"
    ):
        return None
    mine, theirs = aircraft["properties"], request["properties"]
    if any(theirs.get(k) != v for k, v in mine.items() if k != _HQ):
        return None
    if not set(request.get("required", ())) <= {*aircraft["required"], _HQ}:
        return None
    if _HQ not in theirs:
        return {"not": {"required": [_HQ]}}
    if theirs[_HQ] == mine[_HQ]:
        return {}
    given = {k: v for k, v in theirs[_HQ].items() if k != "description"}
    if _HQ in request.get("required", ()) and mine[_HQ].get("anyOf") == [given, {"type": "null"}]:
        return {"required": [_HQ], "not": {"properties": {_HQ: {"type": "null"}}}}
    return None


# Components whose Python type cannot carry the name: the echoed inertias are drcore's
# InertiaAxes (a report type); the name is the choice of axes, as generators expect.
_RENAMES = {"InertiaAxes": "StabilityAxisInertias", "InertiaAxesChoice": "InertiaAxes"}


def _rename(document: dict[str, Any], renames: dict[str, str]) -> None:
    """Rename components (all at once) and every reference to them."""
    schemas_ = document["components"]["schemas"]
    document["components"]["schemas"] = dict(
        sorted((renames.get(name, name), schema) for name, schema in schemas_.items())
    )
    for old, new in renames.items():
        if document["components"]["schemas"].get(new, {}).get("title") == old:
            document["components"]["schemas"][new]["title"] = new
    refs = {_REF.format(model=old): _REF.format(model=new) for old, new in renames.items()}

    def walk(node: Any) -> None:
        if isinstance(node, dict):
            ref = node.get("$ref")
            if isinstance(ref, str) and ref in refs:
                node["$ref"] = refs[ref]
            for value in node.values():
                walk(value)
        elif isinstance(node, list):
            for value in node:
                walk(value)

    walk(document)


def _add(components: dict[str, Any], name: str, schema: dict[str, Any]) -> None:
    existing = components.get(name)
    if existing is not None and existing != schema:
        raise RuntimeError(f"OpenAPI component {name!r} would be defined twice, differently")
    components[name] = schema


def render_openapi(document: dict[str, Any]) -> str:
    """The committed form of the document: sorted keys, indent 2, a trailing newline."""
    return json.dumps(document, indent=2, sort_keys=True, ensure_ascii=False) + "\n"
