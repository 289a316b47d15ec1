"""Control derivatives in the contract: optional in every aircraft form, checked by name."""

from __future__ import annotations

from typing import Any

import httpx
import pytest

import drcore
from drcore.examples import CONTROL_DERIVATIVES

from .helpers import assert_problem, locs

pytestmark = pytest.mark.anyio


def _jet_with_controls() -> dict[str, Any]:
    jet = drcore.examples()["jet-transport"]
    jet["derivatives"] |= CONTROL_DERIVATIVES["jet-transport"]
    return jet


async def test_the_single_route_takes_them_and_its_answer_is_the_library_s(
    client: httpx.AsyncClient,
) -> None:
    jet = _jet_with_controls()
    response = await client.post("/v1/dutch-roll", json=jet)
    assert response.status_code == 200, response.text
    assert response.json()["methods"] == drcore.evaluate(jet)["methods"]


async def test_both_batch_forms_take_them(client: httpx.AsyncClient) -> None:
    jet = _jet_with_controls()
    rows = await client.post("/v1/dutch-roll/batch", json={"aircraft": [jet, jet]})
    assert rows.status_code == 200, rows.text
    cols = {k: [v, v] for k, v in jet.items() if k not in ("name", "units", "derivatives")}
    cols |= {k: [v, v] for k, v in jet["derivatives"].items()}
    cols["Cn_dr"] = [-0.1, None]  # the second aircraft has no rudder
    answer = await client.post("/v1/dutch-roll/batch",
                               json={"units": "imperial", "columns": cols})  # fmt: skip
    assert answer.status_code == 200, answer.text
    assert not answer.json().get("errors")


@pytest.mark.parametrize("name", ["CY_da", "Cl_dr", "Cn_dr"])
async def test_a_bad_one_is_a_422_naming_it(client: httpx.AsyncClient, name: str) -> None:
    jet = _jet_with_controls()
    jet["derivatives"][name] = "big"
    problem = assert_problem(await client.post("/v1/dutch-roll", json=jet), 422)
    assert locs(problem) == [["body", "derivatives", name]]


async def test_the_sweep_carries_them_but_does_not_sweep_them(client: httpx.AsyncClient) -> None:
    jet = _jet_with_controls()
    body = {"aircraft": jet, "parameter": "Cn_beta", "values": [0.1, 0.12]}
    ok = await client.post("/v1/dutch-roll/sweep", json=body)
    assert ok.status_code == 200, ok.text
    bad = await client.post("/v1/dutch-roll/sweep", json={**body, "parameter": "Cn_dr"})
    assert locs(assert_problem(bad, 422)) == [["body", "parameter"]]
