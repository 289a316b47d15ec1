"""POST /v1/dutch-roll/yaw-damper and /yaw-damper/svg: drcore.yaw_damper's answer as JSON (no
NaN), its problems by field, the root-locus chart, and the client's twin methods."""

from __future__ import annotations

import math
from collections.abc import Iterator
from typing import Any
from xml.etree import ElementTree

import httpx
import numpy as np
import orjson
import pytest
from numpy.testing import assert_allclose

import drcore
from drcore.client import AsyncClient, Client
from drcore.examples import CONTROL_DERIVATIVES
from service.main import create_app
from tests.service.live import LiveServer

pytestmark = pytest.mark.anyio

PATH = "/v1/dutch-roll/yaw-damper"
HQ = {"class": "III", "category": "B"}


@pytest.fixture
def damped_jet(jet: dict[str, Any]) -> dict[str, Any]:
    jet["derivatives"] |= CONTROL_DERIVATIVES["jet-transport"]
    return jet


def closed_loop_zeta(ac: dict[str, Any], k: float, tau: float, near: complex) -> float:
    """The damping ratio of the closed loop's root nearest ``near``, by numpy, from the raw
    inputs (tests/core/test_yaw_damper.py's matrix)."""
    from tests.core.test_yaw_damper import reference_closed_loop

    w = np.linalg.eigvals(reference_closed_loop(ac, k, tau, False))
    lam = w[np.argmin(np.abs(w - near))]
    return float(-lam.real / abs(lam))


async def test_the_jet_brought_to_level_1_as_the_library_answers(
    client: httpx.AsyncClient, damped_jet: dict[str, Any]
) -> None:
    body = {**damped_jet, "handling_qualities": HQ, "target": {"level": 1}, "washout_s": 2.0}
    response = await client.post(PATH, json=body)
    assert response.status_code == 200, response.text
    answer = orjson.loads(response.content)  # strict JSON: no NaN
    options = {k: body.pop(k) for k in ("target", "washout_s")}
    assert answer == drcore.yaw_damper(body, **options)
    assert answer["levels"]["dutch_roll"] == 1 and answer["open_loop"]["levels"]["dutch_roll"] == 2
    dr = answer["dutch_roll"]
    near = complex(dr["eigenvalue_per_s"]["re"], dr["eigenvalue_per_s"]["im"])
    assert_allclose(closed_loop_zeta(damped_jet, answer["gain"], 2.0, near), dr["damping_ratio"],
                    rtol=1e-10)  # fmt: skip


async def test_a_gain_gives_the_closed_loop(
    client: httpx.AsyncClient, damped_jet: dict[str, Any]
) -> None:
    response = await client.post(PATH, json={**damped_jet, "gain": 0.5, "washout_s": 2.0})
    answer = response.json()
    assert response.status_code == 200 and answer["gain"] == 0.5 and answer["reason"] is None
    assert answer["dutch_roll"]["damping_ratio"] > answer["open_loop"]["dutch_roll"][
        "damping_ratio"]  # fmt: skip
    assert len(answer["root_locus"]["gain"]) == 51


@pytest.mark.parametrize(("derivs", "got"), [({"Cn_dr": None}, "nothing"), ({"Cn_dr": 0.0}, "0.0")])
async def test_no_rudder_is_a_422_naming_cn_dr(
    client: httpx.AsyncClient, damped_jet: dict[str, Any], derivs: dict[str, Any], got: str
) -> None:
    damped_jet["derivatives"] |= derivs
    response = await client.post(PATH, json={**damped_jet, "gain": 1.0})
    assert response.status_code == 422
    assert response.headers["content-type"] == "application/problem+json"
    (error,) = response.json()["errors"]
    assert error["loc"] == ["body", "derivatives", "Cn_dr"] and got in error["msg"]


@pytest.mark.parametrize(
    ("options", "locs"),
    [
        ({}, [["body", "gain"], ["body", "target"]]),
        ({"gain": 1.0, "target": {"damping_ratio": 0.3}}, [["body", "gain"], ["body", "target"]]),
        ({"target": {"level": 1}}, [["body", "handling_qualities"]]),
        ({"target": {"damping_ratio": 0.3, "level": 1}}, [["body", "target"]]),
        ({"gain": 1.0, "washout_s": -1.0}, [["body", "washout_s"]]),
        ({"gain": 3.0, "gain_range": [0.0, 2.0]}, [["body", "gain"]]),
        ({"gain": 1.0, "gain_range": [2.0, 1.0]}, [["body", "gain_range", "1"]]),
        ({"gain": 1.0, "locus_points": 5000}, [["body", "locus_points"]]),
    ],
)
async def test_bad_options_are_422s_at_their_fields(
    client: httpx.AsyncClient, damped_jet: dict[str, Any], options: dict[str, Any],
    locs: list[list[str]],
) -> None:  # fmt: skip
    response = await client.post(PATH, json={**damped_jet, **options})
    assert response.status_code == 422, response.text
    assert [e["loc"] for e in response.json()["errors"]] == locs


async def test_an_unreachable_target_is_null_with_the_reason(
    client: httpx.AsyncClient, damped_jet: dict[str, Any]
) -> None:
    body = {**damped_jet, "target": {"damping_ratio": 0.3}, "washout_s": 0.05}
    answer = orjson.loads((await client.post(PATH, json=body)).content)
    assert answer["gain"] is None and answer["dutch_roll"] is None
    assert answer["reason"].startswith("the washout limits it")


def _svg(text: str) -> ElementTree.Element:
    return ElementTree.fromstring(text.encode())


async def test_the_root_locus_chart(client: httpx.AsyncClient, damped_jet: dict[str, Any]) -> None:
    body = {**damped_jet, "handling_qualities": HQ, "target": {"level": 1}, "washout_s": 2.0}
    response = await client.post(f"{PATH}/svg", json=body)
    assert response.status_code == 200
    assert response.headers["content-type"].startswith("image/svg+xml")
    root = _svg(response.text)
    ns = "{http://www.w3.org/2000/svg}"
    series = {e.get("data-series") for e in root.iter(f"{ns}polyline")}
    assert {"dutch_roll", "roll", "spiral", "washout"} <= series
    markers = [e.get("data-marker") for e in root.iter() if e.get("data-marker")]
    assert markers.count("open-loop") == 4 and markers.count("gain") == 5
    bounds = {e.get("data-boundary") for e in root.iter() if e.get("data-boundary")}
    assert bounds == {"zeta", "zeta-omega-n", "omega-n"}
    assert "Level 1 (III, B)" in response.text and "nan" not in response.text.lower()


async def test_the_chart_of_a_target_not_met_says_why(
    client: httpx.AsyncClient, damped_jet: dict[str, Any]
) -> None:
    body = {**damped_jet, "target": {"damping_ratio": 0.95}}
    response = await client.post(f"{PATH}/svg", json=body)
    assert response.status_code == 200
    _svg(response.text)
    assert "the rudder cannot reach it" in response.text


async def test_a_degenerate_aircraft_draws_a_chart_with_a_note(
    client: httpx.AsyncClient, damped_jet: dict[str, Any]
) -> None:
    # No directional stiffness nor yaw damping: the Dutch roll is two real roots, one zero.
    damped_jet["derivatives"] |= {"Cn_beta": 0.0, "Cn_rbar": 0.0, "Cn_pbar": 0.0}
    body = {**damped_jet, "gain": 1.0}
    answer = await client.post(PATH, json=body)
    assert answer.status_code == 200
    orjson.loads(answer.content)
    response = await client.post(f"{PATH}/svg", json=body)
    assert response.status_code == 200
    _svg(response.text)
    assert "nan" not in response.text.lower() and "inf" not in response.text.lower()


def test_the_openapi_document_has_an_svg_only_operation() -> None:
    doc = create_app().openapi()
    ok = doc["paths"][f"{PATH}/svg"]["post"]["responses"]["200"]["content"]
    assert list(ok) == ["image/svg+xml"]
    assert doc["paths"][PATH]["post"]["requestBody"]["content"]["application/json"]["schema"] == {
        "$ref": "#/components/schemas/YawDamperRequest"
    }


async def test_the_async_client_twin(damped_jet: dict[str, Any]) -> None:
    transport = httpx.ASGITransport(app=create_app())
    async with AsyncClient("http://drcore", transport=transport) as c:
        got = await c.yaw_damper(damped_jet, target={"damping_ratio": 0.3}, washout_s=2.0)
    assert got == drcore.yaw_damper(damped_jet, target={"damping_ratio": 0.3}, washout_s=2.0)
    assert math.isfinite(got["gain"])


@pytest.fixture(scope="module")
def live() -> Iterator[LiveServer]:
    with LiveServer() as server:
        yield server


def test_the_client_twin(live: LiveServer) -> None:
    jet = drcore.examples()["jet-transport"]
    jet["derivatives"] |= CONTROL_DERIVATIVES["jet-transport"]
    with Client(live.base) as c:
        got = c.yaw_damper(jet, gain=0.5, model="full")
    assert got == drcore.yaw_damper(jet, gain=0.5, model="full")
