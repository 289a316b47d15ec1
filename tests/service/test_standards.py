"""Requirement sets through the contract: by name or inline, echoed, and a bad set a 422 at
the part that is wrong."""

from __future__ import annotations

import copy
from typing import Any

import httpx
import pytest

import drcore
from drcore.standards import NAMED

from .helpers import assert_problem, locs

pytestmark = pytest.mark.anyio


def _jet(requirements: Any) -> dict[str, Any]:
    jet = drcore.examples()["jet-transport"]
    jet["handling_qualities"] = {"class": "III", "category": "A", "requirements": requirements}
    return jet


@pytest.mark.parametrize("requirements", ["MIL-F-8785C", "MIL-F-8785C (textbook)"])
async def test_a_named_set(client: httpx.AsyncClient, requirements: str) -> None:
    response = await client.post("/v1/dutch-roll", json=_jet(requirements))
    assert response.status_code == 200, response.text
    body = response.json()
    assert body["handling_qualities"]["standard"] == requirements
    assert body == drcore.evaluate(_jet(requirements))


async def test_an_inline_set_in_rows_and_columns(client: httpx.AsyncClient) -> None:
    own = copy.deepcopy(NAMED["MIL-F-8785C"]) | {"name": "Company DR-1"}
    response = await client.post("/v1/dutch-roll/batch", json={"aircraft": [_jet(own)]})
    assert response.status_code == 200, response.text
    (rep,) = response.json()["results"]
    assert rep["handling_qualities"]["standard"] == "Company DR-1"
    jet = drcore.examples()["jet-transport"]
    cols = {k: [v] for k, v in jet.items() if k not in ("name", "units", "derivatives")}
    cols |= {k: [v] for k, v in jet["derivatives"].items()}
    hq = {"class": "III", "category": "A", "requirements": own}
    answer = await client.post(
        "/v1/dutch-roll/batch",
        json={"units": "imperial", "columns": cols, "handling_qualities": hq},
    )
    assert answer.status_code == 200, answer.text
    level = rep["handling_qualities"]["dutch_roll"]["exact"]["level"]
    assert answer.json()["columns"]["exact"]["hq_level"] == [level]


async def test_an_unknown_name_is_a_422(client: httpx.AsyncClient) -> None:
    problem = assert_problem(await client.post("/v1/dutch-roll", json=_jet("MIL-STD-1797A")), 422)
    assert all(loc[:3] == ["body", "handling_qualities", "requirements"] for loc in locs(problem))


async def test_a_set_that_misses_a_class_is_a_422_at_its_rules(client: httpx.AsyncClient) -> None:
    own = copy.deepcopy(NAMED["MIL-F-8785C"]) | {"name": "Partial"}
    own["dutch_roll"]["rules"].pop()
    problem = assert_problem(await client.post("/v1/dutch-roll", json=_jet(own)), 422)
    assert locs(problem) == [["body", "handling_qualities", "requirements", "dutch_roll", "rules"]]
    assert "Class II-L, Category C" in problem["detail"]


async def test_a_level_stricter_than_the_better_one_is_a_422_at_it(
    client: httpx.AsyncClient,
) -> None:
    own = copy.deepcopy(NAMED["MIL-F-8785C"]) | {"name": "Upside down"}
    own["roll"][0]["max_time_constant_s"] = [3.0, 1.4, 10.0]
    problem = assert_problem(await client.post("/v1/dutch-roll", json=_jet(own)), 422)
    loc = ["body", "handling_qualities", "requirements", "roll", 0, "max_time_constant_s"]
    assert locs(problem) == [loc]


async def test_a_set_may_excuse_class_iii_the_omega_n_minimum(client: httpx.AsyncClient) -> None:
    own = copy.deepcopy(NAMED["MIL-F-8785C"]) | {"name": "Class III excused"}
    own["dutch_roll"]["omega_n_excused"] = ["III"]
    jet = _jet(own)
    jet["handling_qualities"]["category"] = "B"
    jet["derivatives"] |= {"Cn_beta": 0.05 * 0.129, "Cl_beta": 0.05 * -0.177}  # omega_n 0.35
    response = await client.post("/v1/dutch-roll", json=jet)
    assert response.status_code == 200, response.text
    assert response.json() == drcore.evaluate(jet)
    assert response.json()["handling_qualities"]["dutch_roll"]["exact"]["level"] == 2
    own["dutch_roll"]["omega_n_excused"] = []
    problem = assert_problem(await client.post("/v1/dutch-roll", json=_jet(own)), 422)
    assert any(loc[-2:] == ["dutch_roll", "omega_n_excused"] for loc in locs(problem))
