"""The OpenAPI document: the committed file is what the app serves, and it is usable."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import httpx
import pytest

from service.openapi import render_openapi

pytestmark = pytest.mark.anyio

COMMITTED = Path(__file__).resolve().parents[2] / "openapi" / "openapi.json"

OPERATIONS = {
    ("post", "/v1/dutch-roll"): "evaluateDutchRoll",
    ("post", "/v1/dutch-roll/batch"): "evaluateDutchRollBatch",
    ("post", "/v1/dutch-roll/sweep"): "sweepDutchRoll",
    ("post", "/v1/dutch-roll/sweep/svg"): "sweepDutchRollSvg",
    ("post", "/v1/dutch-roll/sensitivity"): "dutchRollSensitivity",
    ("post", "/v1/dutch-roll/mode-shape"): "dutchRollModeShape",
    ("post", "/v1/dutch-roll/mode-shape/svg"): "dutchRollModeShapeSvg",
    ("post", "/v1/dutch-roll/response"): "dutchRollResponse",
    ("post", "/v1/dutch-roll/response/svg"): "dutchRollResponseSvg",
    ("post", "/v1/dutch-roll/yaw-damper"): "dutchRollYawDamper",
    ("post", "/v1/dutch-roll/yaw-damper/svg"): "dutchRollYawDamperChart",
    ("post", "/v1/dutch-roll/zeta-omega/svg"): "dutchRollZetaOmegaChart",
    ("post", "/v1/dutch-roll/zeta-omega/batch/svg"): "dutchRollZetaOmegaBatchChart",
    ("post", "/v1/dutch-roll/zeta-omega/sweep/svg"): "dutchRollZetaOmegaSweepChart",
    ("get", "/v1/examples"): "listExamples",
    ("get", "/v1/examples/{id}"): "getExample",
    ("get", "/healthz"): "healthz",
    ("get", "/readyz"): "readyz",
    ("get", "/metrics"): "metrics",
}


@pytest.fixture
async def served(client: httpx.AsyncClient) -> dict[str, Any]:
    response = await client.get("/openapi.json")
    assert response.status_code == 200
    return response.json()


async def test_the_committed_document_is_what_the_app_serves(served: dict[str, Any]) -> None:
    assert COMMITTED.read_text(encoding="utf-8") == render_openapi(served), (
        "openapi/openapi.json is stale: run `python scripts/write_openapi.py`"
    )


async def test_operation_ids_are_pinned(served: dict[str, Any]) -> None:
    found = {
        (method, path): op["operationId"]
        for path, item in served["paths"].items()
        for method, op in item.items()
    }
    assert found == OPERATIONS


async def test_request_bodies_are_described(served: dict[str, Any], jet: dict[str, Any]) -> None:
    components = served["components"]["schemas"]
    bodies = {
        "/v1/dutch-roll": "DutchRollRequest",
        "/v1/dutch-roll/batch": "BatchRequest",
        "/v1/dutch-roll/sweep": "SweepRequest",
        "/v1/dutch-roll/sensitivity": "SensitivityRequest",
    }
    for path, component in bodies.items():
        content = served["paths"][path]["post"]["requestBody"]["content"]["application/json"]
        assert content["schema"] == {"$ref": f"#/components/schemas/{component}"}
        assert component in components
        assert content["examples"]
    single = served["paths"]["/v1/dutch-roll"]["post"]["requestBody"]["content"]
    first = next(iter(single["application/json"]["examples"].values()))
    assert first["value"] == jet  # the paper's jet is the example /docs opens with
    required = components["Aircraft"]["required"]
    assert {"units", "wing_area", "span", "ixx", "izz", "airspeed", "derivatives"} <= set(required)
    assert components["Aircraft"]["additionalProperties"] is False


def _refs(node: Any) -> set[str]:
    if isinstance(node, dict):
        found = {node["$ref"]} if isinstance(node.get("$ref"), str) else set()
        return found.union(*(_refs(v) for v in node.values()))
    if isinstance(node, list):
        return set().union(*(_refs(v) for v in node))
    return set()


async def test_every_reference_resolves(served: dict[str, Any]) -> None:
    components = served["components"]["schemas"]
    for ref in _refs(served):
        assert ref.startswith("#/components/schemas/")
        assert ref.removeprefix("#/components/schemas/") in components, ref


async def test_errors_are_documented_as_problems(served: dict[str, Any]) -> None:
    for (method, path), _ in OPERATIONS.items():
        responses = served["paths"][path][method]["responses"]
        for status, response in responses.items():
            if status.startswith(("4", "5")):
                assert list(response["content"]) == ["application/problem+json"], (path, status)


PICTURES = {
    "/v1/dutch-roll/sweep": "SweepRequest",
    "/v1/dutch-roll/mode-shape": "ModeShapeRequest",
    "/v1/dutch-roll/response": "ResponseRequest",
}


async def test_each_answer_has_one_content_type(served: dict[str, Any]) -> None:
    """A generated client parses a 200 by its one content type: the numbers' operations
    declare JSON only, each picture's own operation SVG only, with the same request body."""
    for path, component in PICTURES.items():
        for at, media in ((path, "application/json"), (f"{path}/svg", "image/svg+xml")):
            op = served["paths"][at]["post"]
            assert list(op["responses"]["200"]["content"]) == [media], at
            body = op["requestBody"]["content"]["application/json"]["schema"]
            assert body == {"$ref": f"#/components/schemas/{component}"}, at
            # the negotiation's ?format= is not advertised (the sweep chart's ?y= is its own)
            assert "format" not in {p["name"] for p in op.get("parameters", [])}, at
        svg = served["paths"][f"{path}/svg"]["post"]["responses"]["200"]["content"]
        assert svg["image/svg+xml"]["schema"] == {"type": "string"}


async def test_the_documentation_examples_are_valid_requests(
    client: httpx.AsyncClient, served: dict[str, Any]
) -> None:
    paths = ("/v1/dutch-roll", "/v1/dutch-roll/batch", *PICTURES, *(f"{p}/svg" for p in PICTURES))
    for path in paths:
        content = served["paths"][path]["post"]["requestBody"]["content"]["application/json"]
        for name, example in content["examples"].items():
            response = await client.post(path, json=example["value"])
            assert response.status_code == 200, (path, name, response.text)
            want = "image/svg+xml" if path.endswith("/svg") else "application/json"
            assert response.headers["content-type"].startswith(want), (path, name)


async def test_docs_page(client: httpx.AsyncClient) -> None:
    response = await client.get("/docs")
    assert response.status_code == 200
    assert "text/html" in response.headers["content-type"]
    assert "/openapi.json" in response.text


def test_the_document_is_json_with_sorted_keys() -> None:
    text = COMMITTED.read_text(encoding="utf-8")
    assert text.endswith("}\n")
    assert json.dumps(json.loads(text), indent=2, sort_keys=True, ensure_ascii=False) + "\n" == text


def _validator(name: str) -> Any:
    import jsonschema
    from referencing import Registry, Resource
    from referencing.jsonschema import DRAFT202012

    document = json.loads(COMMITTED.read_text(encoding="utf-8"))
    resource = Resource.from_contents(document, default_specification=DRAFT202012)
    registry = Registry().with_resource("urn:drcore", resource)
    schema = {"$ref": f"urn:drcore#/components/schemas/{name}"}
    return jsonschema.Draft202012Validator(schema, registry=registry)


@pytest.mark.parametrize(
    ("name", "change", "valid"),
    [
        ("DutchRollRequest", {}, True),
        ("DutchRollRequest", {"mass": 3900.0}, False),  # weight and mass
        ("DutchRollRequest", {"weight": None}, False),  # neither
        ("DutchRollRequest", {"weight": None, "mass": 3900.0}, True),
        ("DutchRollRequest", {"altitude": 35000.0}, False),  # density and altitude
        ("DutchRollRequest", {"density": None}, False),
    ],
)
def test_the_schema_states_the_exactly_one_rules(
    name: str, change: dict[str, Any], valid: bool, jet: dict[str, Any]
) -> None:
    validator = _validator(name)
    assert validator.is_valid({**jet, **change}) is valid


def test_the_schema_states_one_batch_form(jet: dict[str, Any]) -> None:
    validator = _validator("BatchRequest")
    cols = {k: [v] for k, v in jet.items() if k not in ("name", "units", "derivatives")}
    cols.update({k: [v] for k, v in jet["derivatives"].items()})
    assert validator.is_valid({"aircraft": [jet]})
    assert validator.is_valid({"columns": cols, "units": "imperial"})
    assert not validator.is_valid({"columns": cols})  # units required with columns
    assert not validator.is_valid({"aircraft": [jet], "units": "imperial"})
    assert not validator.is_valid({"aircraft": [jet], "columns": cols, "units": "imperial"})
    assert not validator.is_valid({})
    both = {**cols, "mass": [1.0]}
    assert not validator.is_valid({"columns": both, "units": "imperial"})
