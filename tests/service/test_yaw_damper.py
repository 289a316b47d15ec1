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


# --- the fleet: POST /v1/dutch-roll/yaw-damper/columns -----------------------------------------

COLUMNS = f"{PATH}/columns"
N = 6


def fleet_of(ac: dict[str, Any]) -> dict[str, Any]:
    """The jet varied over ``N`` rows: its rudder power (the last row's a fiftieth of the
    paper's, which no gain in [0, 5] s brings to Level 1), directional stiffness and yaw
    damping, in the columnar batch's form."""
    cols: dict[str, Any] = {k: [v] * N for k, v in ac.items()
                            if k not in ("name", "units", "derivatives")}  # fmt: skip
    cols |= {k: [v] * N for k, v in ac["derivatives"].items()}
    cn_dr = ac["derivatives"]["Cn_dr"]
    cols["Cn_dr"] = [cn_dr * f for f in (1.0, 0.5, 1.5, 0.8, 1.2, 0.02)]
    cols["Cn_beta"] = [ac["derivatives"]["Cn_beta"] * f for f in (1.0, 1.2, 0.8, 1.0, 1.5, 1.0)]
    cols["Cn_rbar"] = [ac["derivatives"]["Cn_rbar"] * f for f in (1.0, 1.0, 1.3, 0.7, 1.0, 1.0)]
    return cols


def row(cols: dict[str, Any], i: int) -> dict[str, Any]:
    """Row ``i`` of ``fleet_of``'s columns as one aircraft."""
    derivs = {k: v[i] for k, v in cols.items() if k.startswith("C")}
    top = {k: v[i] for k, v in cols.items() if not k.startswith("C")}
    return {"units": "imperial", **top, "derivatives": derivs}


def root(answer: dict[str, Any], name: str, i: int) -> complex:
    z = answer["columns"][f"{name}_per_s"]
    return complex(z["re"][i], z["im"][i])


async def test_a_fleet_gets_each_designs_gain_for_level_1_as_the_single_calls(
    client: httpx.AsyncClient, damped_jet: dict[str, Any]
) -> None:
    cols = fleet_of(damped_jet)
    body = {"columns": cols, "units": "imperial", "target": {"level": 1}, "washout_s": 2.0,
            "handling_qualities": HQ}  # fmt: skip
    response = await client.post(COLUMNS, json=body)
    assert response.status_code == 200, response.text
    answer = orjson.loads(response.content)  # strict JSON: no NaN
    got = answer["columns"]
    assert answer["row_errors"] == [] and all(len(c) == N for c in got.values() if type(c) is list)
    for i in range(N):
        one = drcore.yaw_damper(row(cols, i), target={"level": 1}, washout_s=2.0,
                                handling_qualities=HQ, locus_points=26)  # fmt: skip
        assert got["reason"][i] == one["reason"]
        if one["gain"] is None:  # the weakest rudder
            assert i == N - 1 and got["gain"][i] is None and got["dutch_roll_level"][i] is None
            assert got["reason"][i].startswith("the rudder cannot reach it")
            continue
        assert_allclose(got["gain"][i], one["gain"], rtol=1e-12)
        assert_allclose(got["damping_ratio"][i], one["dutch_roll"]["damping_ratio"], rtol=1e-12)
        assert got["dutch_roll_level"][i] == 1 and got["oscillatory"][i] is True
        # The closed loop at the gain found, by numpy: the damping ratio answered.
        zeta = closed_loop_zeta(row(cols, i), got["gain"][i], 2.0, root(answer, "dutch_roll", i))
        assert_allclose(got["damping_ratio"][i], zeta, rtol=1e-10)
    assert got["gain"][0] == pytest.approx(0.0495519, abs=5e-8)  # docs/controls.md: 2 s washout
    assert got["gain"][1] > got["gain"][0] > got["gain"][2]  # half the rudder, twice the gain


async def test_a_fleet_closed_at_its_own_gains_and_washouts_has_numpys_roots(
    client: httpx.AsyncClient, damped_jet: dict[str, Any]
) -> None:
    cols = fleet_of(damped_jet)
    gains = [0.0, 0.5, 1.0, 2.0, 4.0, 6.0]  # 6 s: beyond the default range, which widens
    washouts = [2.0, None, 0.5, 2.0, None, 10.0]
    body = {"columns": cols, "units": "imperial", "gain": gains, "washout_s": washouts,
            "model": "exact"}  # fmt: skip
    response = await client.post(COLUMNS, json=body)
    assert response.status_code == 200, response.text
    answer = orjson.loads(response.content)
    got = answer["columns"]
    assert got["gain"] == gains and got["reason"] == [None] * N
    for i in range(N):
        tau = washouts[i]
        assert (got["washout_per_s"]["re"][i] is None) is (tau is None)
        zeta = closed_loop_zeta(row(cols, i), gains[i], tau, root(answer, "dutch_roll", i))
        assert_allclose(got["damping_ratio"][i], zeta, rtol=1e-10)
        one = drcore.yaw_damper(row(cols, i), gain=gains[i], washout_s=tau,
                                gain_range=[0.0, 6.0], locus_points=26)  # fmt: skip
        assert_allclose(got["damping_ratio"][i], one["dutch_roll"]["damping_ratio"], rtol=1e-12)
        assert got["dutch_roll_level"][i] is None  # no handling_qualities: no Levels


async def test_a_bad_row_is_null_throughout_with_its_error(
    client: httpx.AsyncClient, damped_jet: dict[str, Any]
) -> None:
    cols = fleet_of(damped_jet)
    cols["Cn_dr"][2] = None  # no rudder in that row
    cols["span"][4] = -1.0
    body = {"columns": cols, "units": "imperial", "target": {"damping_ratio": 0.3}}
    response = await client.post(COLUMNS, json=body)
    assert response.status_code == 200, response.text
    answer = orjson.loads(response.content)
    assert [e["row"] for e in answer["row_errors"]] == [2, 4]
    first, second = answer["row_errors"]
    assert first["loc"] == ["body", "columns", "Cn_dr", 2] and "nothing" in first["msg"]
    assert second["loc"] == ["body", "columns", "span", 4] and "-1.0" in second["msg"]
    for name, col in answer["columns"].items():
        for part in col.values() if isinstance(col, dict) else [col]:
            assert part[2] is None and part[4] is None, name
    assert all(answer["columns"]["gain"][i] is not None for i in (0, 1, 3))


@pytest.mark.parametrize(
    ("options", "locs"),
    [
        ({}, [["body", "gain"], ["body", "target"]]),
        ({"gain": 1.0, "target": {"damping_ratio": 0.3}}, [["body", "gain"], ["body", "target"]]),
        ({"gain": [1.0, 2.0]}, [["body", "gain"]]),
        ({"gain": [0.5, 3.0, 1.0, 1.0, 1.0, 1.0], "gain_range": [0.0, 2.0]},
         [["body", "gain", 1]]),
        ({"gain": [0.5, -1.0, 1.0, 1.0, 1.0, 1.0]}, [["body", "gain", 1]]),
        ({"gain": 1.0, "washout_s": [2.0, 0.0, None, 2.0, 2.0, 2.0]}, [["body", "washout_s", 1]]),
        ({"gain": 1.0, "washout_s": [2.0, 2.0]}, [["body", "washout_s"]]),
        ({"target": {"level": 1}}, [["body", "handling_qualities"]]),
        ({"target": {"level": 4}, "handling_qualities": HQ}, [["body", "target", "level"]]),
        ({"gain": 1.0, "gain_range": [2.0, 1.0]}, [["body", "gain_range", "1"]]),
        ({"gain": 1.0, "locus_points": 1}, [["body", "locus_points"]]),
        ({"gain": 1.0, "model": "approximate"}, [["body", "model"]]),
        ({"gain": 1.0, "methods": ["exact"]}, [["body", "methods"]]),
        ({"gain": 1.0, "units": None}, [["body", "units"]]),
    ],
)  # fmt: skip
async def test_a_fleets_bad_options_are_422s_at_their_fields(
    client: httpx.AsyncClient, damped_jet: dict[str, Any], options: dict[str, Any],
    locs: list[list[str | int]],
) -> None:  # fmt: skip
    body = {"columns": fleet_of(damped_jet), "units": "imperial", **options}
    body = {k: v for k, v in body.items() if v is not None}
    response = await client.post(COLUMNS, json=body)
    assert response.status_code == 422, response.text
    assert response.headers["content-type"] == "application/problem+json"
    assert [e["loc"] for e in response.json()["errors"]] == locs


async def test_a_fleet_over_the_batch_limit_is_a_413(
    make_client: Any, damped_jet: dict[str, Any]
) -> None:
    body = {"columns": fleet_of(damped_jet), "units": "imperial", "gain": 0.5}
    async with make_client(max_batch_items=N - 1) as c:
        response = await c.post(COLUMNS, json=body)
    assert response.status_code == 413
    assert response.json()["errors"][0]["loc"] == ["body", "columns"]
    assert f"at most {N - 1} aircraft" in response.json()["detail"]


async def test_a_degenerate_fleet_is_answered_with_nulls_not_nan(
    client: httpx.AsyncClient, damped_jet: dict[str, Any]
) -> None:
    # No directional stiffness nor yaw damping in row 1: its Dutch roll is two real roots.
    cols = fleet_of(damped_jet)
    for name in ("Cn_beta", "Cn_rbar", "Cn_pbar"):
        cols[name][1] = 0.0
    body = {"columns": cols, "units": "imperial", "target": {"level": 1}, "handling_qualities": HQ}
    response = await client.post(COLUMNS, json=body)
    assert response.status_code == 200, response.text
    assert b"NaN" not in response.content and b"Infinity" not in response.content
    answer = orjson.loads(response.content)
    assert answer["row_errors"] == [] and answer["columns"]["gain"][0] is not None


def test_the_openapi_document_has_the_fleets_operation() -> None:
    op = create_app().openapi()["paths"][COLUMNS]["post"]
    assert op["operationId"] == "dutchRollYawDamperColumns"
    assert op["requestBody"]["content"]["application/json"]["schema"] == {
        "$ref": "#/components/schemas/YawDamperColumnsRequest"
    }


async def test_the_async_client_twin_of_the_fleet(damped_jet: dict[str, Any]) -> None:
    cols = {k: np.asarray(v, dtype=np.float64) for k, v in fleet_of(damped_jet).items()}
    options: dict[str, Any] = {"target": {"level": 1}, "washout_s": 2.0, "handling_qualities": HQ}
    want = drcore.yaw_damper_columns(cols, **options)
    transport = httpx.ASGITransport(app=create_app())
    async with AsyncClient("http://drcore", transport=transport, max_batch_items=4) as c:
        got = await c.yaw_damper_columns(cols, **options)
    assert list(got) == list(want)
    for name, col in want.items():
        if isinstance(col, list):
            assert got[name] == col, name
        else:
            assert got[name].dtype == col.dtype, name
            np.testing.assert_array_equal(got[name], col, err_msg=name)
