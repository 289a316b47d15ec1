"""The strict HTTP edge, in process: HEAD on every GET route, JSON bodies only (415), no slash
redirects, echoed input cut short, both credentials checked, and the response budget's 503."""

from __future__ import annotations

import json
from typing import Any

import httpx
import pytest

from service.config import Settings
from service.main import create_app

from .conftest import ClientFactory
from .helpers import assert_problem

pytestmark = pytest.mark.anyio

KEY = "edge-key-0123456789"


def _get_paths() -> list[str]:
    app = create_app(Settings())
    paths = []
    for route in app.routes:
        if "GET" in (getattr(route, "methods", None) or ()):
            paths.append(route.path.replace("{example_id}", "jet-transport"))  # type: ignore[attr-defined]
    return sorted(paths)


@pytest.mark.parametrize("path", _get_paths())
async def test_head_answers_every_get_route_as_get_without_a_body(
    client: httpx.AsyncClient, path: str
) -> None:
    get = await client.get(path)
    head = await client.head(path)
    assert head.status_code == get.status_code, path
    assert head.content == b""
    assert head.headers["content-type"] == get.headers["content-type"]
    if "content-length" in get.headers and path != "/metrics":  # metrics move between calls
        assert head.headers["content-length"] == get.headers["content-length"]


async def test_head_on_a_post_route_is_a_405(client: httpx.AsyncClient) -> None:
    response = await client.head("/v1/dutch-roll")
    assert response.status_code == 405
    assert response.headers["content-type"] == "application/problem+json"
    assert response.headers["allow"] == "POST"
    assert response.content == b""


@pytest.mark.parametrize(
    "content_type",
    [
        "application/json",
        "application/json; charset=utf-8",
        "Application/JSON;charset=UTF-8",
        "application/vnd.drcore+json",
    ],
)
async def test_json_bodies_are_evaluated(
    client: httpx.AsyncClient, jet: dict[str, Any], content_type: str
) -> None:
    response = await client.post(
        "/v1/dutch-roll", content=json.dumps(jet), headers={"content-type": content_type}
    )
    assert response.status_code == 200, response.text


@pytest.mark.parametrize(
    "content_type",
    [
        "text/plain",
        "text/plain;charset=UTF-8",
        "application/x-www-form-urlencoded",
        "multipart/form-data; boundary=x",
        "application/jsonp",
        "text/json",
        None,
    ],
)
@pytest.mark.parametrize("path", ["/v1/dutch-roll", "/v1/dutch-roll/batch", "/v1/dutch-roll/sweep"])
async def test_a_body_that_is_not_json_gets_415_unread(
    make_client: ClientFactory, jet: dict[str, Any], content_type: str | None, path: str
) -> None:
    app = create_app(Settings())
    transport = httpx.ASGITransport(app=app)
    headers = {} if content_type is None else {"content-type": content_type}
    async with httpx.AsyncClient(transport=transport, base_url="http://t") as bare:
        response = await bare.post(path, content=json.dumps(jet), headers=headers)
    problem = assert_problem(response, 415)
    assert problem["errors"][0]["loc"] == ["header", "content-type"]
    assert response.headers["connection"] == "close"


async def test_an_unknown_post_path_is_still_a_404(client: httpx.AsyncClient) -> None:
    response = await client.post(
        "/v1/nothing", content=b"x", headers={"content-type": "text/plain"}
    )
    assert_problem(response, 404)


@pytest.mark.parametrize("path", ["/v1/examples/", "/healthz/", "/v1/dutch-roll/"])
async def test_a_trailing_slash_is_a_404_without_a_location(
    client: httpx.AsyncClient, path: str
) -> None:
    response = await client.get(path, headers={"host": "evil.example"})
    assert_problem(response, 404)
    assert "location" not in response.headers


async def test_the_oauth2_redirect_page_is_not_served(client: httpx.AsyncClient) -> None:
    assert_problem(await client.get("/docs/oauth2-redirect"), 404)


async def test_a_long_unknown_path_is_not_echoed_whole(client: httpx.AsyncClient) -> None:
    response = await client.get("/" + "a" * 60_000)
    assert_problem(response, 404)
    assert len(response.content) < 2_000


async def test_a_long_unknown_field_is_not_echoed_whole(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    response = await client.post("/v1/dutch-roll", json={**jet, "x" * 50_000: 1})
    assert_problem(response, 422)
    assert len(response.content) < 3_000


@pytest.mark.parametrize(
    ("headers", "status"),
    [
        ({"Authorization": f"Bearer {KEY}", "X-API-Key": KEY}, 200),
        ({"Authorization": f"Bearer\t{KEY}"}, 200),
        ({"Authorization": f"Bearer \t {KEY}"}, 200),
        ({"Authorization": f"Bearer {KEY}", "X-API-Key": "wrong"}, 401),
        ({"X-API-Key": "wrong", "Authorization": f"Bearer {KEY}"}, 401),
        ({"Authorization": "Bearer wrong", "X-API-Key": KEY}, 401),
        ({"X-API-Key": ""}, 401),
    ],
)
async def test_every_credential_sent_must_be_valid(
    make_client: ClientFactory, headers: dict[str, str], status: int
) -> None:
    async with make_client(api_keys=[KEY]) as keyed:
        response = await keyed.get("/v1/examples", headers=headers)
    assert response.status_code == status
    assert KEY not in response.text


async def test_over_the_response_budget_a_batch_waits_then_gets_503_with_retry_after(
    jet: dict[str, Any],
) -> None:
    app = create_app(Settings(response_buffer_bytes=1_000_000, response_wait_s=0.2))
    budget = app.state.response_budget
    transport = httpx.ASGITransport(app=app)
    async with httpx.AsyncClient(transport=transport, base_url="http://t") as client:
        ok = await client.post("/v1/dutch-roll/batch", json={"aircraft": [jet] * 3})
        assert ok.status_code == 200
        assert budget.held == 0  # given back once the answer is written
        budget.take(budget.limit)  # as if unread answers filled it
        try:
            for path, body in (
                ("/v1/dutch-roll/batch", {"aircraft": [jet] * 3}),
                ("/v1/dutch-roll/sweep", {"aircraft": jet, "parameter": "ixx", "values": [1e5]}),
            ):
                response = await client.post(path, json=body)
                problem = assert_problem(response, 503)
                assert response.headers["retry-after"] == "1"
                assert "unread answers" in problem["detail"]
            # A single evaluation is not held back: its answer is small.
            assert (await client.post("/v1/dutch-roll", json=jet)).status_code == 200
        finally:
            budget.give(budget.limit)
        assert (await client.post("/v1/dutch-roll/batch", json={"aircraft": [jet]})).is_success
