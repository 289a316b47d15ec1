"""Security: optional API keys (Bearer or X-API-Key, constant-time, 401 problem+json, the probes
and the documentation open), no CORS unless configured, nothing leaked, nothing logged."""

from __future__ import annotations

import hmac
import logging
from collections.abc import AsyncIterator
from typing import Any

import httpx
import pytest

import service.security
from service.security import OPEN_PATHS, ApiKeyMiddleware

from .conftest import ClientFactory
from .helpers import assert_problem

pytestmark = pytest.mark.anyio

KEYS = ["first-key-0123456789", "second-key-abcdefghij"]
PROTECTED = [
    ("POST", "/v1/dutch-roll"),
    ("POST", "/v1/dutch-roll/batch"),
    ("POST", "/v1/dutch-roll/sweep"),
    ("GET", "/v1/examples"),
    ("GET", "/v1/examples/jet-transport"),
    ("GET", "/metrics"),
    ("GET", "/nowhere"),  # unknown paths too: a 401 says nothing about what exists
]


@pytest.fixture
async def keyed(make_client: ClientFactory) -> AsyncIterator[httpx.AsyncClient]:
    async with make_client(api_keys=KEYS) as client:
        yield client


async def test_without_keys_everything_is_open(client: httpx.AsyncClient) -> None:
    for _, path in PROTECTED[3:6]:
        response = await client.get(path)
        assert response.status_code == 200, path
        assert "www-authenticate" not in response.headers


@pytest.mark.parametrize(("method", "path"), PROTECTED)
async def test_a_request_without_a_key_is_refused(
    keyed: httpx.AsyncClient, method: str, path: str
) -> None:
    response = await keyed.request(method, path)
    problem = assert_problem(response, 401)
    assert problem["type"].endswith(":unauthorized")
    assert "requires an API key" in problem["detail"]
    assert response.headers["www-authenticate"].startswith("Bearer")
    assert response.headers["x-request-id"]


@pytest.mark.parametrize(
    "headers",
    [
        {"Authorization": "Bearer wrong"},
        {"Authorization": f"Basic {KEYS[0]}"},
        {"Authorization": KEYS[0]},
        {"Authorization": "Bearer "},
        {"X-API-Key": "wrong"},
        {"X-API-Key": KEYS[0][:-1]},
        {"X-API-Key": KEYS[0] + "x"},
        {"Authorization": "Bearer wrong", "X-API-Key": KEYS[0]},
    ],
)
async def test_a_wrong_key_is_refused(keyed: httpx.AsyncClient, headers: dict[str, str]) -> None:
    response = await keyed.get("/v1/examples", headers=headers)
    problem = assert_problem(response, 401)
    sent_a_key = "Bearer wrong" in headers.values() or "X-API-Key" in headers
    assert ("not valid" in problem["detail"]) is sent_a_key
    assert KEYS[0] not in response.text


@pytest.mark.parametrize(
    "headers",
    [
        {"Authorization": f"Bearer {KEYS[0]}"},
        {"Authorization": f"bearer {KEYS[1]}"},
        {"Authorization": f"BEARER  {KEYS[1]} "},
        {"X-API-Key": KEYS[0]},
        {"X-API-Key": KEYS[1]},
        {"Authorization": f"Basic {KEYS[1]}", "X-API-Key": KEYS[1]},
    ],
)
async def test_a_valid_key_is_accepted(
    keyed: httpx.AsyncClient, headers: dict[str, str], jet: dict[str, Any]
) -> None:
    assert (await keyed.get("/v1/examples", headers=headers)).status_code == 200
    response = await keyed.post("/v1/dutch-roll", json=jet, headers=headers)
    assert response.status_code == 200


@pytest.mark.parametrize("path", sorted(OPEN_PATHS - {"/docs/oauth2-redirect"}))
async def test_probes_and_documentation_stay_open(keyed: httpx.AsyncClient, path: str) -> None:
    assert (await keyed.get(path)).status_code == 200


async def test_the_body_of_a_refused_request_is_not_read(keyed: httpx.AsyncClient) -> None:
    sent: list[int] = []

    async def body() -> AsyncIterator[bytes]:
        while sum(sent) < 1 << 30:
            sent.append(1 << 16)
            yield b" " * (1 << 16)

    response = await keyed.post("/v1/dutch-roll/batch", content=body())
    assert_problem(response, 401)
    assert response.headers["connection"] == "close"
    assert sum(sent) <= 1 << 16


async def test_every_key_is_compared_in_constant_time(monkeypatch: pytest.MonkeyPatch) -> None:
    calls: list[tuple[bytes, bytes]] = []
    real = hmac.compare_digest

    def spy(a: bytes, b: bytes) -> bool:
        calls.append((a, b))
        return real(a, b)

    monkeypatch.setattr(service.security.hmac, "compare_digest", spy)
    middleware = ApiKeyMiddleware(lambda *a: None, KEYS)  # type: ignore[arg-type]
    for candidate, expected in ((KEYS[0], True), (KEYS[1], True), ("nope", False), ("", False)):
        calls.clear()
        assert middleware._valid(candidate.encode()) is expected
        assert len(calls) == len(KEYS)  # no early exit on a match
        assert all(len(a) == len(b) == 32 for a, b in calls)  # digests: lengths say nothing


def test_keys_are_required_to_build_the_middleware() -> None:
    with pytest.raises(ValueError):
        ApiKeyMiddleware(lambda *a: None, [])  # type: ignore[arg-type]


async def test_keys_never_reach_the_logs(
    keyed: httpx.AsyncClient, caplog: pytest.LogCaptureFixture
) -> None:
    with caplog.at_level(logging.DEBUG):
        await keyed.get("/v1/examples", headers={"Authorization": f"Bearer {KEYS[0]}"})
        await keyed.get("/v1/examples", headers={"X-API-Key": "a-wrong-secret"})
    assert caplog.records
    assert KEYS[0] not in caplog.text and "a-wrong-secret" not in caplog.text


async def test_the_documentation_declares_the_optional_keys(client: httpx.AsyncClient) -> None:
    document = (await client.get("/openapi.json")).json()
    schemes = document["components"]["securitySchemes"]
    assert schemes["bearerAuth"]["scheme"] == "bearer"
    assert schemes["apiKeyHeader"] == {
        **schemes["apiKeyHeader"],
        "in": "header",
        "name": "X-API-Key",
    }
    # Optional (it depends on the deployment), as the document's default, which generators
    # read as optional; the open paths need none.
    assert {} in document["security"]
    for path, item in document["paths"].items():
        for operation in item.values():
            if path in OPEN_PATHS:
                assert operation["security"] == [] and "401" not in operation["responses"]
            else:
                assert "security" not in operation
                assert "401" in operation["responses"]


async def test_no_cors_headers_unless_configured(
    client: httpx.AsyncClient, make_client: ClientFactory
) -> None:
    preflight = {"Origin": "https://evil.example", "Access-Control-Request-Method": "POST"}
    response = await client.options("/v1/dutch-roll", headers=preflight)
    assert not any(h.startswith("access-control-") for h in response.headers)
    async with make_client(cors_origins=["https://a.example"], api_keys=KEYS) as cors:
        # A preflight carries no credentials: it is answered by CORS, before the key check.
        allowed = {**preflight, "Origin": "https://a.example"}
        response = await cors.options("/v1/dutch-roll", headers=allowed)
        assert response.status_code == 200
        assert response.headers["access-control-allow-origin"] == "https://a.example"
        response = await cors.options("/v1/dutch-roll", headers=preflight)
        assert "access-control-allow-origin" not in response.headers
        refused = await cors.get("/v1/examples", headers={"Origin": "https://a.example"})
        assert_problem(refused, 401)
        assert refused.headers["access-control-allow-origin"] == "https://a.example"
        assert "x-request-id" in refused.headers["access-control-expose-headers"].lower()
