"""The OpenAPI document: the committed file is what the app serves, and it is usable."""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import httpx
import numpy as np
import pytest

import drcore
from drcore.examples import CONTROL_DERIVATIVES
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
    ("post", "/v1/dutch-roll/uncertainty"): "dutchRollUncertainty",
    ("post", "/v1/dutch-roll/uncertainty/columns"): "dutchRollUncertaintyColumns",
    ("post", "/v1/dutch-roll/transfer-functions"): "dutchRollTransferFunctions",
    ("post", "/v1/dutch-roll/transfer-functions/svg"): "dutchRollTransferFunctionsSvg",
    ("post", "/v1/dutch-roll/transfer-functions/columns"): "dutchRollTransferFunctionsColumns",
    ("post", "/v1/dutch-roll/response/svg"): "dutchRollResponseSvg",
    ("post", "/v1/dutch-roll/yaw-damper"): "dutchRollYawDamper",
    ("post", "/v1/dutch-roll/yaw-damper/svg"): "dutchRollYawDamperChart",
    ("post", "/v1/dutch-roll/yaw-damper/columns"): "dutchRollYawDamperColumns",
    ("post", "/v1/dutch-roll/requirements"): "dutchRollRequirements",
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
        assert _body_component(content["schema"]) == component
        assert component in components
        assert content["examples"]
    single = served["paths"]["/v1/dutch-roll"]["post"]["requestBody"]["content"]
    first = next(iter(single["application/json"]["examples"].values()))
    assert first["value"] == jet  # the paper's jet is the example /docs opens with
    required = components["Aircraft"]["required"]
    assert {"units", "wing_area", "span", "ixx", "izz", "airspeed", "derivatives"} <= set(required)
    assert components["Aircraft"]["additionalProperties"] is False


def _body_component(schema: dict[str, Any]) -> str:
    """The request component of a body's schema: its ``$ref``, or the first of its ``anyOf``
    where an Aircraft alone is a body too."""
    ref = schema["$ref"] if "$ref" in schema else schema["anyOf"][0]["$ref"]
    return str(ref).rpartition("/")[2]


_LEVELS = {"class": "IV", "category": "A"}
# Each operation of one aircraft: (body component, whether an Aircraft alone is a body: with
# Levels (handling_qualities), without them); None: never (the operation needs an option).
AIRCRAFT_BODIES = {
    "/v1/dutch-roll": ("DutchRollRequest", True, True),
    "/v1/dutch-roll/zeta-omega/svg": ("DutchRollRequest", True, True),
    "/v1/dutch-roll/sensitivity": ("SensitivityRequest", False, True),
    "/v1/dutch-roll/mode-shape": ("ModeShapeRequest", False, True),
    "/v1/dutch-roll/mode-shape/svg": ("ModeShapeRequest", False, True),
    "/v1/dutch-roll/response": ("ResponseRequest", False, True),
    "/v1/dutch-roll/response/svg": ("ResponseRequest", False, True),
    "/v1/dutch-roll/transfer-functions": ("TransferFunctionsRequest", True, True),
    "/v1/dutch-roll/transfer-functions/svg": ("TransferFunctionsRequest", True, True),
    "/v1/dutch-roll/requirements": ("RequirementsRequest", True, False),
    "/v1/dutch-roll/yaw-damper": ("YawDamperRequest", None, None),  # gain or target
    "/v1/dutch-roll/yaw-damper/svg": ("YawDamperRequest", None, None),
    "/v1/dutch-roll/uncertainty": ("UncertaintyRequest", None, None),  # the uncertain inputs
}


@pytest.mark.parametrize("path", list(AIRCRAFT_BODIES))
async def test_an_example_aircraft_is_a_body_wherever_it_is_a_valid_request(
    client: httpx.AsyncClient, served: dict[str, Any], path: str
) -> None:
    """Where an Aircraft alone (what GET /v1/examples/{id} answers) is a valid request, the
    body is ``anyOf`` the request and ``Aircraft`` (a generated client then takes the
    example's model as it is), and the schema's verdict on the example, with and without
    Levels, is the service's: 200 where it is valid, 422 where not."""
    import jsonschema
    from referencing import Registry, Resource
    from referencing.jsonschema import DRAFT202012

    component, with_levels, without = AIRCRAFT_BODIES[path]
    body = served["paths"][path]["post"]["requestBody"]
    schema = body["content"]["application/json"]["schema"]
    assert _body_component(schema) == component
    aircraft = {"$ref": "#/components/schemas/Aircraft"}
    assert (schema.get("anyOf", [None])[1:] == [aircraft]) is bool(with_levels or without)
    if without is None:
        assert schema == {"$ref": f"#/components/schemas/{component}"}
    else:
        assert "GET /v1/examples/{id}" in body["description"]
    example = (await client.get("/v1/examples/light-airplane")).json()
    if path.startswith("/v1/dutch-roll/transfer-functions"):  # they need a control
        example["derivatives"] |= CONTROL_DERIVATIVES["light-airplane"]
    registry = Registry().with_resource(
        "urn:drcore", Resource.from_contents(served, default_specification=DRAFT202012)
    )
    pointer = "/".join(
        p.replace("~", "~0").replace("/", "~1")
        for p in ("paths", path, "post", "requestBody", "content", "application/json")
    )
    validator = jsonschema.Draft202012Validator(
        {"$ref": f"urn:drcore#/{pointer}/schema"}, registry=registry
    )
    for aircraft_, valid in ((example, without), ({**example, "handling_qualities": _LEVELS},
                             with_levels)):  # fmt: skip
        assert validator.is_valid(aircraft_) is bool(valid), (path, valid)
        response = await client.post(path, json=aircraft_)
        assert response.status_code == (200 if valid else 422), (path, response.text)


def _refs(node: Any) -> set[str]:
    if isinstance(node, dict):
        found = {node["$ref"]} if isinstance(node.get("$ref"), str) else set()
        return found.union(*(_refs(v) for v in node.values()))
    if isinstance(node, list):
        return set().union(*(_refs(v) for v in node))
    return set()


def _enums(node: Any, where: str = "") -> dict[tuple[Any, ...], list[str]]:
    """Every enum in ``node``: its values, and where each appears."""
    found: dict[tuple[Any, ...], list[str]] = {}

    def walk(value: Any, at: str) -> None:
        if isinstance(value, dict):
            if "enum" in value:
                found.setdefault(tuple(value["enum"]), []).append(at)
            for key, item in value.items():
                walk(item, f"{at}/{key}")
        elif isinstance(value, list):
            for i, item in enumerate(value):
                walk(item, f"{at}/{i}")

    walk(node, where)
    return found


async def test_each_enum_is_one_component(served: dict[str, Any]) -> None:
    # A generator makes a type of each enum it meets: an enum written twice is two types.
    enums = _enums(served)
    assert {k: v for k, v in enums.items() if len(v) > 1} == {}
    components = served["components"]["schemas"]
    named = {
        "InertiaAxes": ("stability", "body"),
        "PictureFormat": ("json", "svg"),
        "Method": ("exact", "traditional", "improved", "full"),
    }
    for name, values in named.items():
        assert tuple(components[name]["enum"]) == values and components[name]["title"] == name
        assert enums[values] == [f"/components/schemas/{name}"]
    parameters = tuple(components["SensitivityParameter"]["enum"])
    assert enums[parameters] == ["/components/schemas/SensitivityParameter"]  # both lists'
    # The inertias echoed in a report are an object of their own name.
    inertias = components["StabilityAxisInertias"]
    assert set(inertias["properties"]) == {"ixx", "izz", "ixz"}


async def test_answers_by_method_have_a_property_per_method(served: dict[str, Any]) -> None:
    # Not a map of any key: a generated client gets a typed field per method.
    import drcore

    components = served["components"]["schemas"]
    by_method = {
        "MethodResults": drcore.METHODS,
        "PartialMethodResults": drcore.METHODS,
        "SweepMethodSeries": drcore.METHODS,
        "DutchRollLevels": drcore.METHODS,
        "SensitivityMethodResults": ("exact", "improved"),
    }
    for name, methods in by_method.items():
        assert set(components[name]["properties"]) == set(methods), name
        assert "additionalProperties" not in components[name]
    refs = {
        ("DutchRollReport", "methods"): "MethodResults",
        ("PartialReport", "methods"): "PartialMethodResults",
        ("SweepResult", "methods"): "SweepMethodSeries",
        ("SensitivityResult", "methods"): "SensitivityMethodResults",
        ("HandlingQualities", "dutch_roll"): "DutchRollLevels",
        ("SensitivityQuantities", "damping_ratio"): "SensitivityByInput",
    }
    for (owner, field), target in refs.items():
        assert components[owner]["properties"][field] == {
            "$ref": f"#/components/schemas/{target}"
        }, (owner, field)


async def test_the_columns_state_every_jacobian_column_the_service_answers(
    client: httpx.AsyncClient, served: dict[str, Any], jet: dict[str, Any], light: dict[str, Any]
) -> None:
    """Every d_<quantity>_d_<input> column: each quantity of drcore's sensitivities by each
    input of the spec's SensitivityParameter enum is a property of the exact and improved
    columns (and of no other method's), a name ``fields`` takes, and answered by the service
    when ``jacobian`` lists every input."""
    from drcore.physics.sensitivity import QUANTITIES

    components = served["components"]["schemas"]
    parameters = components["SensitivityParameter"]["enum"]
    want = [f"d_{q}_d_{p}" for q in QUANTITIES for p in parameters]
    assert len(want) == 4 * 18
    assert components["JacobianColumn"]["enum"] == want
    items = components["BatchRequest"]["properties"]["fields"]["items"]
    assert items == {"anyOf": [{"$ref": f"#/components/schemas/{n}"}
                               for n in ("FieldName", "JacobianColumn")]}  # fmt: skip
    cols = {k: [v, w] for k, v in jet.items() for w in [light.get(k)]
            if k not in ("name", "units", "derivatives")}  # fmt: skip
    cols.update({k: [v, light["derivatives"][k]] for k, v in jet["derivatives"].items()})
    body = {"columns": cols, "units": "imperial", "methods": list(drcore.METHODS)}
    answer = await client.post("/v1/dutch-roll/batch", json={**body, "jacobian": parameters})
    assert answer.status_code == 200, answer.text
    got = answer.json()["columns"]
    for method in drcore.METHODS:
        properties = components[f"{method.capitalize()}Columns"]["properties"]
        stated = [k for k in properties if k.startswith("d_")]
        answered = [k for k in got[method] if k.startswith("d_")]
        if method in ("exact", "improved"):
            assert answered == want, method
            assert sorted(stated) == sorted(want), method
            for name in want:
                assert properties[name]["type"] == "array", name
                assert properties[name]["items"] == {
                    "anyOf": [{"type": "number"}, {"type": "null"}]
                }
                assert all(isinstance(x, float) for x in got[method][name]), name
        else:
            assert answered == stated == [], method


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
            assert _body_component(body) == component, at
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


# Each operation's example answer, and the request it answers (the first example of its body).
ANSWERED = {
    ("post", "/v1/dutch-roll"): lambda jet, light: jet,
    ("post", "/v1/dutch-roll/batch"): lambda jet, light: {"aircraft": [jet, light]},
    ("post", "/v1/dutch-roll/sweep"): lambda jet, light: {
        "aircraft": jet, "parameter": "ixx", "values": [115000.0, 230000.0]
    },
    ("post", "/v1/dutch-roll/sensitivity"): lambda jet, light: {
        **jet, "parameters": ["Cn_beta", "ixx"]
    },
    ("post", "/v1/dutch-roll/mode-shape"): lambda jet, light: jet,
    ("post", "/v1/dutch-roll/response"): lambda jet, light: {**jet, "num": 3, "duration_s": 10.0},
    ("get", "/v1/examples"): None,
    ("get", "/v1/examples/{id}"): None,
    ("get", "/healthz"): None,
    ("get", "/readyz"): None,
}  # fmt: skip


@pytest.mark.parametrize(("method", "path"), list(ANSWERED), ids=lambda x: str(x))
async def test_every_answer_has_an_example_that_is_the_answer(
    client: httpx.AsyncClient,
    served: dict[str, Any],
    jet: dict[str, Any],
    light: dict[str, Any],
    method: str,
    path: str,
) -> None:
    import jsonschema
    from referencing import Registry, Resource
    from referencing.jsonschema import DRAFT202012

    content = served["paths"][path][method]["responses"]["200"]["content"]["application/json"]
    example = content["example"]
    # The example is an answer the schema describes...
    resource = Resource.from_contents(served, default_specification=DRAFT202012)
    pointer = "/".join(
        p.replace("~", "~0").replace("/", "~1")
        for p in ("paths", path, method, "responses", "200", "content", "application/json")
    )
    schema = {"$ref": f"urn:drcore#/{pointer}/schema"}
    registry = Registry().with_resource("urn:drcore", resource)
    jsonschema.Draft202012Validator(schema, registry=registry).validate(example)
    # ...and the service's answer to its request.
    request = ANSWERED[method, path]
    if request is not None:
        response = await client.post(path, json=request(jet, light))
    else:
        response = await client.get(path.replace("{id}", "jet-transport"))
    assert response.status_code == 200
    _assert_close(response.json(), example)  # the example's numbers: 6 significant digits


def _assert_close(got: Any, want: Any, where: str = "") -> None:
    """The same JSON value, numbers within the example's rounding (6 significant digits)."""
    if isinstance(want, dict):
        assert isinstance(got, dict) and list(got) == list(want), where
        for key in want:
            _assert_close(got[key], want[key], f"{where}.{key}")
    elif isinstance(want, list):
        assert isinstance(got, list) and len(got) == len(want), where
        for i, (g, w) in enumerate(zip(got, want, strict=True)):
            _assert_close(g, w, f"{where}[{i}]")
    elif isinstance(want, float) and not isinstance(got, bool):
        np.testing.assert_allclose(got, want, rtol=5e-6, atol=0, err_msg=where)
    else:
        assert got == want, where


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
