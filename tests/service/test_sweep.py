"""POST /v1/dutch-roll/sweep: eigenvalue series as JSON, or as an SVG chart."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from typing import Any

import httpx
import pytest

from service.routes.dutch_roll import wants_svg

from .conftest import ClientFactory
from .helpers import assert_finite, assert_problem, locs

pytestmark = pytest.mark.anyio

SVG = "{http://www.w3.org/2000/svg}"


async def sweep(client: httpx.AsyncClient, body: Any, **headers: str) -> httpx.Response:
    return await client.post("/v1/dutch-roll/sweep", json=body, headers=headers)


async def test_ixx_doubled_to_the_printed_digits(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    body = {"aircraft": jet, "parameter": "ixx", "values": [jet["ixx"], 2 * jet["ixx"]]}
    response = await sweep(client, body)
    assert response.status_code == 200, response.text
    assert response.headers["content-type"] == "application/json"
    result = response.json()
    assert result["parameter"] == "ixx"
    assert result["values"] == [115000.0, 230000.0]
    printed = {
        "exact": [-0.00964 + 0.11129j, -0.00839 + 0.11090j],
        "traditional": [-0.01106 + 0.10053j, -0.01106 + 0.10053j],
        "improved": [-0.00957 + 0.11140j, -0.00824 + 0.11140j],
    }
    assert list(result["methods"]) == list(printed)
    for method, roots in printed.items():
        series = result["methods"][method]
        assert len(series["damping_rate_per_s"]) == len(series["damped_frequency_rad_s"]) == 2
        for z, p in zip(series["eigenvalue"], roots, strict=True):
            assert z["re"] == pytest.approx(p.real, abs=1e-4)
            assert z["im"] == pytest.approx(p.imag, abs=1e-4)
    assert_finite(result)


async def test_a_range_of_values(client: httpx.AsyncClient, jet: dict[str, Any]) -> None:
    body = {
        "aircraft": jet,
        "parameter": "Cl_pbar",
        "values": {"start": -0.9, "stop": 0.0, "num": 10},
        "methods": ["exact", "improved"],
    }
    result = (await sweep(client, body)).json()
    assert len(result["values"]) == 10
    assert result["values"][0] == -0.9 and result["values"][-1] == 0.0
    assert list(result["methods"]) == ["exact", "improved"]
    # At C_l,pbar = 0 the improved formulas divide by zero: null, and a warning, not an error.
    assert result["methods"]["improved"]["eigenvalue"][-1] is None
    assert result["methods"]["exact"]["eigenvalue"][-1] is not None
    assert {"improved_outside_validity", "not_evaluable"} <= {w["code"] for w in result["warnings"]}
    assert_finite(result)


async def test_sweeping_one_of_a_pair_replaces_the_other(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    body = {"aircraft": jet, "parameter": "altitude", "values": [35000.0]}
    result = (await sweep(client, body)).json()
    z = result["methods"]["exact"]["eigenvalue"][0]
    assert z["re"] == pytest.approx(-0.00964, abs=1e-4)


@pytest.mark.parametrize(
    ("values", "loc"),
    [
        ([], ["body", "values"]),
        ("1,2", ["body", "values"]),
        ([1.0, "2"], ["body", "values", 1]),
        ({"start": 1.0, "stop": 2.0}, ["body", "values", "num"]),
        ({"start": 1.0, "stop": 2.0, "num": 2.5}, ["body", "values", "num"]),
        ({"start": 1.0, "stop": 2.0, "num": 0}, ["body", "values", "num"]),
        ({"start": 1.0, "stop": 2.0, "num": 3, "step": 1}, ["body", "values", "step"]),
    ],
)
async def test_bad_values(
    client: httpx.AsyncClient, jet: dict[str, Any], values: Any, loc: list[Any]
) -> None:
    response = await sweep(client, {"aircraft": jet, "parameter": "span", "values": values})
    assert locs(assert_problem(response, 422)) == [loc]


async def test_non_finite_value(client: httpx.AsyncClient, jet: dict[str, Any]) -> None:
    content = httpx.Request(
        "POST", "/", json={"aircraft": jet, "parameter": "span", "values": [100.0, 0.125]}
    ).content
    response = await client.post("/v1/dutch-roll/sweep", content=content.replace(b"0.125", b"NaN"))
    assert locs(assert_problem(response, 422)) == [["body", "values", 1]]


async def test_a_value_outside_the_parameters_domain(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    body = {"aircraft": jet, "parameter": "span", "values": [120.0, -1.0]}
    problem = assert_problem(await sweep(client, body), 422)
    assert locs(problem) == [["body", "values", 1]]


@pytest.mark.parametrize("parameter", ["Cl_foo", "units", "name", 3])
async def test_unknown_parameter(
    client: httpx.AsyncClient, jet: dict[str, Any], parameter: Any
) -> None:
    body = {"aircraft": jet, "parameter": parameter, "values": [1.0]}
    assert locs(assert_problem(await sweep(client, body), 422)) == [["body", "parameter"]]


async def test_a_bad_aircraft(client: httpx.AsyncClient, jet: dict[str, Any]) -> None:
    body = {"aircraft": {**jet, "span": 0, "mass": 1.0}, "parameter": "ixx", "values": [1.0]}
    problem = assert_problem(await sweep(client, body), 422)
    assert locs(problem) == [["body", "aircraft", "span"]]
    body["aircraft"]["span"] = 120.0
    problem = assert_problem(await sweep(client, body), 422)
    assert locs(problem) == [["body", "aircraft", "weight"], ["body", "aircraft", "mass"]]


async def test_sweep_limit(make_client: ClientFactory, jet: dict[str, Any]) -> None:
    async with make_client(max_sweep_points=5) as client:
        ok = {"aircraft": jet, "parameter": "ixx", "values": {"start": 1e5, "stop": 2e5, "num": 5}}
        assert (await sweep(client, ok)).status_code == 200
        for values in ({"start": 1e5, "stop": 2e5, "num": 6}, [1e5] * 6):
            response = await sweep(client, {**ok, "values": values})
            problem = assert_problem(response, 413)
            assert locs(problem) == [["body", "values"]]
            assert "at most 5" in problem["detail"]


async def test_the_svg_chart(client: httpx.AsyncClient, jet: dict[str, Any]) -> None:
    body = {
        "aircraft": jet,
        "parameter": "Cl_pbar",
        "values": {"start": -0.9, "stop": 0.0, "num": 40},
        "methods": ["exact", "traditional", "improved"],
    }
    response = await sweep(client, body, accept="image/svg+xml")
    assert response.status_code == 200
    assert response.headers["content-type"].startswith("image/svg+xml")
    root = ET.fromstring(response.content)
    assert root.tag == f"{SVG}svg"
    panels = root.findall(f"{SVG}g[@class='panel']")
    assert [p.get("data-quantity") for p in panels] == ["Re(λ)", "Im(λ)"]
    for panel in panels:
        drawn = {line.get("data-method") for line in panel.iter(f"{SVG}polyline")}
        assert drawn == {"exact", "traditional", "improved"}
        assert len([t for t in panel.iter(f"{SVG}text")]) >= 6  # tick labels and the axis label
    texts = [t.text for t in root.iter(f"{SVG}text")]
    assert "Cl_pbar" in texts and jet["name"] in texts
    legend = root.find(f"{SVG}g[@class='legend']")
    assert legend is not None
    assert [t.text for t in legend.iter(f"{SVG}text")] == ["exact", "traditional", "improved"]


async def test_the_chart_axis_label_has_units(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    body = {"aircraft": jet, "parameter": "airspeed", "values": [600.0, 700.0, 800.0]}
    response = await sweep(client, body, accept="image/svg+xml")
    assert "airspeed (ft/s)" in [t.text for t in ET.fromstring(response.content).iter(f"{SVG}text")]


async def test_errors_stay_problems_when_svg_is_asked_for(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    body = {"aircraft": jet, "parameter": "span", "values": []}
    assert_problem(await sweep(client, body, accept="image/svg+xml"), 422)


@pytest.mark.parametrize(
    ("accept", "svg"),
    [
        ("", False),
        ("*/*", False),
        ("application/json", False),
        ("image/svg+xml", True),
        ("image/svg+xml, application/json;q=0.9", True),
        ("image/svg+xml;q=0.5, application/json", False),
        ("application/json, image/svg+xml", False),
        ("text/html, image/svg+xml;q=0.8, */*;q=0.1", True),
        ("image/svg+xml;q=bogus", False),
    ],
)
def test_wants_svg(accept: str, svg: bool) -> None:
    assert wants_svg(accept) is svg


async def test_every_scalar_as_a_series_and_fields(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    body = {"aircraft": jet, "parameter": "ixx", "values": [115000.0, 230000.0]}
    result = (await sweep(client, body)).json()
    exact = result["methods"]["exact"]
    for key in ("natural_frequency_rad_s", "damping_ratio", "period_s", "time_to_half_s",
                "eigenvalue_per_s", "oscillatory", "within_validity"):  # fmt: skip
        assert len(exact[key]) == 2, key
    assert len(result["other_modes"]["spiral_time_constant_s"]) == 2
    assert len(result["ratios"]["R_l_pbar"]) == 2
    body["fields"] = ["natural_frequency_rad_s"]
    small = (await sweep(client, body)).json()
    assert small["methods"]["exact"] == {
        "natural_frequency_rad_s": exact["natural_frequency_rad_s"]
    }
    assert "other_modes" not in small
    body["fields"] = ["natural_frequncy_rad_s"]
    problem = assert_problem(await sweep(client, body), 422)
    assert locs(problem)[0][:2] == ["body", "fields"]


async def test_format_svg_beside_the_accept_header(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    body = {"aircraft": jet, "parameter": "ixx", "values": [115000.0, 230000.0]}
    response = await client.post("/v1/dutch-roll/sweep?format=svg", json=body)
    assert response.status_code == 200
    assert response.headers["content-type"].startswith("image/svg+xml")
    response = await client.post(
        "/v1/dutch-roll/sweep?format=json", json=body, headers={"accept": "image/svg+xml"}
    )
    assert response.headers["content-type"].startswith("application/json")
    problem = assert_problem(await client.post("/v1/dutch-roll/sweep?format=png", json=body), 422)
    assert locs(problem) == [["query", "format"]]
