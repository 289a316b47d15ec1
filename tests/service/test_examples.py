"""GET /v1/examples and /v1/examples/{id}: the paper's aircraft, ready to POST."""

from __future__ import annotations

import httpx
import pytest

import drcore

from .helpers import assert_problem, locs

pytestmark = pytest.mark.anyio


async def test_list(client: httpx.AsyncClient) -> None:
    response = await client.get("/v1/examples")
    assert response.status_code == 200
    assert response.headers["content-type"] == "application/json"
    listed = response.json()["examples"]
    assert [e["id"] for e in listed] == list(drcore.examples())
    assert {e["id"]: e["request"] for e in listed} == drcore.examples()


@pytest.mark.parametrize("example_id", list(drcore.examples()))
async def test_each_example_is_ready_to_post(client: httpx.AsyncClient, example_id: str) -> None:
    response = await client.get(f"/v1/examples/{example_id}")
    assert response.status_code == 200
    body = response.json()
    assert body == drcore.examples()[example_id]
    report = await client.post("/v1/dutch-roll", json=body)
    assert report.status_code == 200
    assert report.json()["name"] == body["name"]


async def test_an_unknown_example(client: httpx.AsyncClient) -> None:
    problem = assert_problem(await client.get("/v1/examples/concorde"), 404)
    assert locs(problem) == [["path", "id"]]
    assert "concorde" in problem["detail"] and "jet-transport" in problem["detail"]


async def test_a_long_unknown_id_is_not_echoed_whole(client: httpx.AsyncClient) -> None:
    problem = assert_problem(await client.get("/v1/examples/" + "x" * 5000), 404)
    assert len(problem["detail"]) < 200
