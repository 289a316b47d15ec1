"""The additions to v1 over HTTP: MIL-F-8785C Levels, the approximation check, AVL's names and
body-axis inertias; bad input a 422 problem naming the field."""

from __future__ import annotations

from typing import Any

import httpx
import pytest

import drcore

from .helpers import assert_finite

pytestmark = pytest.mark.anyio

HQ = {"class": "III", "category": "B"}


async def _post(client: httpx.AsyncClient, path: str, body: Any, status: int = 200) -> Any:
    response = await client.post(path, json=body)
    assert response.status_code == status, response.text
    if status != 200:
        assert response.headers["content-type"] == "application/problem+json"
    return response.json()


async def test_single_report_has_the_levels(client: httpx.AsyncClient, jet: dict[str, Any]) -> None:
    got = await _post(client, "/v1/dutch-roll", {**jet, "handling_qualities": HQ})
    assert_finite(got)
    assert got == drcore.evaluate({**jet, "handling_qualities": HQ})
    assert got["handling_qualities"]["dutch_roll"]["exact"]["level"] in (1, 2, 3)


async def test_batch_rows_mix_and_columns_have_levels(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    got = await _post(
        client, "/v1/dutch-roll/batch",
        {"aircraft": [{**jet, "handling_qualities": HQ}, jet],
         "handling_qualities": {"class": "I", "category": "A"}},
    )  # fmt: skip
    levels = [r["handling_qualities"]["class"] for r in got["results"]]
    assert levels == ["III", "I"]
    cols = {k: [v] for k, v in jet.items() if k not in ("name", "units", "derivatives")}
    cols.update({k: [v] for k, v in jet["derivatives"].items()})
    got = await _post(
        client,
        "/v1/dutch-roll/batch",
        {"columns": cols, "units": "imperial", "handling_qualities": HQ},
    )
    assert got["columns"]["exact"]["hq_level"] == [2.0]
    assert got["handling_qualities"]["roll_level"] == [1]  # a group beside the methods
    # Levels are integers, as in the reports (the columns' floats written as such).
    levels = [got["handling_qualities"][k] for k in ("roll_level", "spiral_level")]
    levels += [got["columns"][m]["hq_level"] for m in got["columns"]]
    assert all(type(v) is int or v is None for column in levels for v in column), levels


async def test_sweep_has_levels(client: httpx.AsyncClient, jet: dict[str, Any]) -> None:
    body = {"aircraft": jet, "parameter": "Cn_beta", "values": [0.0, 0.1], "handling_qualities": HQ}
    got = await _post(client, "/v1/dutch-roll/sweep", body)
    assert len(got["methods"]["improved"]["handling_level"]) == 2
    assert set(got["handling_qualities"]) == {"roll_level", "spiral_level", "roll_spiral_level"}


async def test_the_issues_case_disagrees(client: httpx.AsyncClient, jet: dict[str, Any]) -> None:
    body = {**jet, "derivatives": {**jet["derivatives"], "Cn_beta": 0.0}, "methods": ["improved"]}
    got = await _post(client, "/v1/dutch-roll", body)
    assert got["methods"]["improved"]["agrees_with_exact"] is False
    assert "approximation_disagrees" in {w["code"] for w in got["warnings"]}


async def test_avl_names_and_body_axes(client: httpx.AsyncClient, jet: dict[str, Any]) -> None:
    d = jet["derivatives"]
    renamed = {**jet, "derivatives": {**{k: v for k, v in d.items() if k != "Cl_pbar"},
                                      "Clp": d["Cl_pbar"]}}  # fmt: skip
    assert (await _post(client, "/v1/dutch-roll", renamed)) == (
        await _post(client, "/v1/dutch-roll", jet)
    )
    body = {**jet, "inertia_axes": "body", "alpha_deg": 4.0}
    got = await _post(client, "/v1/dutch-roll", body)
    assert set(got["inertia_stability_axes"]) == {"ixx", "izz", "ixz"}


@pytest.mark.parametrize(
    ("change", "loc"),
    [
        (
            {"handling_qualities": {"class": "V", "category": "A"}},
            ["body", "handling_qualities", "class"],
        ),
        ({"handling_qualities": {"class": "I"}}, ["body", "handling_qualities", "category"]),
        (
            {"handling_qualities": {"class": "I", "category": "B", "flight_phase": "CO"}},
            ["body", "handling_qualities", "flight_phase"],
        ),
        ({"inertia_axes": "body"}, ["body", "alpha_deg"]),
        ({"alpha_deg": 2.0}, ["body", "alpha_deg"]),
        ({"inertia_axes": "body", "alpha_deg": 95.0}, ["body", "alpha_deg"]),
        ({"derivatives": {"Clp": -0.3}}, ["body", "derivatives", "Clp"]),
        ({"derivatives": {"Cl_pbar": None}}, ["body", "derivatives", "Cl_pbar"]),
    ],
)
async def test_bad_additions_are_422_naming_the_field(
    client: httpx.AsyncClient, jet: dict[str, Any], change: dict[str, Any], loc: list[Any]
) -> None:
    body = {**jet, **change}
    if "derivatives" in change:
        body["derivatives"] = {**jet["derivatives"], **change["derivatives"]}
    got = await _post(client, "/v1/dutch-roll", body, 422)
    assert loc in [e["loc"] for e in got["errors"]], got


async def test_sensitivity_endpoint(client: httpx.AsyncClient, jet: dict[str, Any]) -> None:
    body = {**jet, "parameters": ["Cn_beta", "Cl_pbar"]}
    got = await _post(client, "/v1/dutch-roll/sensitivity", body)
    assert got == drcore.sensitivity(jet, ["Cn_beta", "Cl_pbar"])
    assert set(got["methods"]) == {"exact", "improved"}
    bad = await _post(client, "/v1/dutch-roll/sensitivity", {**jet, "parameters": ["chord"]}, 422)
    assert ["body", "parameters", 0] in [e["loc"] for e in bad["errors"]]
    bad = await _post(client, "/v1/dutch-roll/sensitivity", {**jet, "methods": ["full"]}, 422)
    assert ["body", "methods", 0] in [e["loc"] for e in bad["errors"]]


async def test_columns_jacobian(client: httpx.AsyncClient, jet: dict[str, Any]) -> None:
    cols = {k: [v, v] for k, v in jet.items() if k not in ("name", "units", "derivatives")}
    cols.update({k: [v, v] for k, v in jet["derivatives"].items()})
    body = {"columns": cols, "units": "imperial", "jacobian": ["Cn_beta"]}
    got = await _post(client, "/v1/dutch-roll/batch", body)
    d = drcore.sensitivity(jet, ["Cn_beta"])["methods"]["exact"]["damping_ratio"]["Cn_beta"]
    assert got["columns"]["exact"]["d_damping_ratio_d_Cn_beta"] == [d, d]
    bad = await _post(client, "/v1/dutch-roll/batch", {"aircraft": [jet], "jacobian": ["ixx"]}, 422)
    assert ["body", "jacobian"] in [e["loc"] for e in bad["errors"]]


@pytest.mark.parametrize(
    ("methods", "status"), [(["traditional"], 422), (["traditional", "improved"], 200)]
)
async def test_a_jacobian_without_a_method_that_has_one_is_refused(
    client: httpx.AsyncClient, jet: dict[str, Any], methods: list[str], status: int
) -> None:
    # Only exact and improved have a jacobian: with neither, the option would change nothing.
    cols = {k: [v] for k, v in jet.items() if k not in ("name", "units", "derivatives")}
    cols.update({k: [v] for k, v in jet["derivatives"].items()})
    body = {"columns": cols, "units": "imperial", "jacobian": ["ixx"], "methods": methods}
    got = await _post(client, "/v1/dutch-roll/batch", body, status)
    if status == 422:
        assert [e["loc"] for e in got["errors"]] == [["body", "jacobian"]]
        assert "neither (got traditional)" in got["errors"][0]["msg"]
    else:
        assert "d_damping_ratio_d_ixx" in got["columns"]["improved"]


@pytest.mark.parametrize(
    "path", ["/v1/dutch-roll/sensitivity", "/v1/dutch-roll/mode-shape", "/v1/dutch-roll/response"]
)
async def test_levels_asked_of_an_operation_that_gives_none_are_refused(
    client: httpx.AsyncClient, jet: dict[str, Any], path: str
) -> None:
    got = await _post(client, path, {**jet, "handling_qualities": HQ}, 422)
    assert [e["loc"] for e in got["errors"]] == [["body", "handling_qualities"]]
    await _post(client, path, jet)  # without it: answered


@pytest.mark.parametrize("path", ["/v1/dutch-roll/mode-shape", "/v1/dutch-roll/response"])
async def test_pictures_as_json_and_svg(
    client: httpx.AsyncClient, jet: dict[str, Any], path: str
) -> None:
    got = await _post(client, path, jet)
    assert_finite(got)
    for how in ({"headers": {"accept": "image/svg+xml"}}, {"params": {"format": "svg"}}):
        response = await client.post(path, json=jet, **how)  # type: ignore[arg-type]
        assert response.status_code == 200
        assert response.headers["content-type"].startswith("image/svg+xml")
        assert response.text.startswith("<?xml") and "</svg>" in response.text
    response = await client.post(path, json=jet, params={"format": "png"})
    assert response.status_code == 422
    assert response.headers["content-type"] == "application/problem+json"


@pytest.mark.parametrize("path", ["/v1/dutch-roll/mode-shape", "/v1/dutch-roll/response"])
async def test_each_picture_has_its_own_operation(
    client: httpx.AsyncClient, jet: dict[str, Any], path: str
) -> None:
    """``<path>/svg`` answers the negotiated picture, byte for byte, whatever the Accept
    header; the same body's problems as the JSON operation's."""
    negotiated = await client.post(path, json=jet, params={"format": "svg"})
    for accept in ("application/json", "image/svg+xml", "*/*"):
        own = await client.post(f"{path}/svg", json=jet, headers={"accept": accept})
        assert own.status_code == 200
        assert own.headers["content-type"].startswith("image/svg+xml")
        assert own.content == negotiated.content
    bad = {**jet, "span": -1.0}
    want = await _post(client, path, bad, 422)
    assert await _post(client, f"{path}/svg", bad, 422) == want


async def test_sweep_format_svg(client: httpx.AsyncClient, jet: dict[str, Any]) -> None:
    body = {"aircraft": jet, "parameter": "Cn_beta", "values": [0.05, 0.1]}
    response = await client.post("/v1/dutch-roll/sweep", json=body, params={"format": "svg"})
    assert response.status_code == 200
    assert response.headers["content-type"].startswith("image/svg+xml")
    own = await client.post("/v1/dutch-roll/sweep/svg", json=body)
    assert own.headers["content-type"].startswith("image/svg+xml")
    assert own.content == response.content
    over = {**body, "values": {"start": 0.05, "stop": 0.1, "num": 10**6}}
    assert (await _post(client, "/v1/dutch-roll/sweep/svg", over, 413))["status"] == 413


@pytest.mark.parametrize(
    ("change", "loc"),
    [
        ({"num": 1}, ["body", "num"]),
        ({"duration_s": -1.0}, ["body", "duration_s"]),
        ({"model": "improved"}, ["body", "model"]),
        ({"initial": {"beta": 1.0}}, ["body", "initial", "beta"]),
    ],
)
async def test_bad_response_requests(
    client: httpx.AsyncClient, jet: dict[str, Any], change: dict[str, Any], loc: list[Any]
) -> None:
    got = await _post(client, "/v1/dutch-roll/response", {**jet, **change}, 422)
    assert loc in [e["loc"] for e in got["errors"]]
