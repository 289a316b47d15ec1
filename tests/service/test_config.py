"""Settings from DRCORE_* variables, the command line over them, and CORS by setting."""

from __future__ import annotations

import pytest
from fastapi import FastAPI
from pydantic import ValidationError

from service.__main__ import parse_args, retired_settings
from service.config import Settings

from .conftest import ClientFactory

ENV = (
    "HOST",
    "PORT",
    "WORKERS",
    "MAX_BATCH_ITEMS",
    "MAX_BODY_BYTES",
    "MAX_SWEEP_POINTS",
    "LOG_LEVEL",
    "CORS_ORIGINS",
    "API_KEYS",
    "ACCESS_LOG",
    "REQUEST_TIMEOUT_S",
    "MAX_CONCURRENT_EVALUATIONS",
    "HEADER_TIMEOUT_S",  # retired: the proxy's (test_retired_settings_are_named_at_start)
    "BODY_TIMEOUT_S",
    "WRITE_TIMEOUT_S",
    "KEEP_ALIVE_TIMEOUT_S",
    "SHUTDOWN_TIMEOUT_S",
)


@pytest.fixture(autouse=True)
def clean_env(monkeypatch: pytest.MonkeyPatch) -> None:
    for name in ENV:
        monkeypatch.delenv(f"DRCORE_{name}", raising=False)


def test_defaults() -> None:
    s = Settings()
    assert (s.host, s.port, s.workers) == ("127.0.0.1", 8000, 1)
    assert s.max_batch_items == 10_000
    assert s.max_sweep_points == 1000
    assert s.max_body_bytes >= 10_000 * 2_000  # 10,000 aircraft, pretty-printed, fit
    assert s.cors_origins == [] and s.api_keys == []
    assert s.log_level == "info"
    assert s.access_log is True
    assert (s.request_timeout_s, s.max_concurrent_evaluations) == (30.0, 4)
    assert (s.body_timeout_s, s.write_timeout_s) == (60.0, 60.0)
    assert (s.keep_alive_timeout_s, s.shutdown_timeout_s) == (5.0, 30)


def test_operational_environment(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("DRCORE_ACCESS_LOG", "false")
    monkeypatch.setenv("DRCORE_REQUEST_TIMEOUT_S", "2.5")
    monkeypatch.setenv("DRCORE_MAX_CONCURRENT_EVALUATIONS", "2")
    monkeypatch.setenv("DRCORE_WRITE_TIMEOUT_S", "3")
    monkeypatch.setenv("DRCORE_KEEP_ALIVE_TIMEOUT_S", "0.5")
    s = Settings()
    assert s.access_log is False
    assert (s.request_timeout_s, s.max_concurrent_evaluations) == (2.5, 2)
    assert (s.write_timeout_s, s.keep_alive_timeout_s) == (3.0, 0.5)


def test_environment(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("DRCORE_PORT", "9001")
    monkeypatch.setenv("DRCORE_WORKERS", "4")
    monkeypatch.setenv("DRCORE_MAX_BATCH_ITEMS", "50")
    monkeypatch.setenv("DRCORE_LOG_LEVEL", "WARNING")
    monkeypatch.setenv("DRCORE_CORS_ORIGINS", "https://a.example, https://b.example")
    monkeypatch.setenv("DRCORE_API_KEYS", "k1,k2,")
    s = Settings()
    assert (s.port, s.workers, s.max_batch_items, s.log_level) == (9001, 4, 50, "warning")
    assert s.cors_origins == ["https://a.example", "https://b.example"]
    assert s.api_keys == ["k1", "k2"]
    assert "k1" not in repr(s)
    monkeypatch.setenv("DRCORE_CORS_ORIGINS", '["https://c.example"]')
    assert Settings().cors_origins == ["https://c.example"]


@pytest.mark.parametrize(
    ("name", "value"),
    [
        ("PORT", "0"),
        ("PORT", "70000"),
        ("WORKERS", "0"),
        ("MAX_BODY_BYTES", "-1"),
        ("LOG_LEVEL", "loud"),
        ("REQUEST_TIMEOUT_S", "0"),
        ("MAX_CONCURRENT_EVALUATIONS", "0"),
        ("WRITE_TIMEOUT_S", "-1"),
        ("BODY_TIMEOUT_S", "soon"),
    ],
)
def test_bad_environment(monkeypatch: pytest.MonkeyPatch, name: str, value: str) -> None:
    monkeypatch.setenv(f"DRCORE_{name}", value)
    with pytest.raises(ValidationError):
        Settings()


def test_command_line_over_settings(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("DRCORE_PORT", "9001")
    args = parse_args([], Settings())
    assert (args.host, args.port, args.workers) == ("127.0.0.1", 9001, 1)
    args = parse_args(["--host", "0.0.0.0", "--port", "8123", "--workers", "3"], Settings())
    assert (args.host, args.port, args.workers) == ("0.0.0.0", 8123, 3)
    with pytest.raises(SystemExit):
        parse_args(["--port", "0"], Settings())


def test_the_module_app() -> None:
    from service.main import app

    assert isinstance(app, FastAPI)
    assert isinstance(app.state.settings, Settings)


@pytest.mark.anyio
async def test_cors_only_when_configured(make_client: ClientFactory) -> None:
    preflight = {"Origin": "https://a.example", "Access-Control-Request-Method": "POST"}
    async with make_client() as client:
        response = await client.get("/healthz", headers={"Origin": "https://a.example"})
        assert "access-control-allow-origin" not in response.headers
    async with make_client(cors_origins=["https://a.example"]) as client:
        response = await client.options("/v1/dutch-roll", headers=preflight)
        assert response.status_code == 200
        assert response.headers["access-control-allow-origin"] == "https://a.example"
        response = await client.get("/nowhere", headers={"Origin": "https://a.example"})
        assert response.status_code == 404
        assert response.headers["access-control-allow-origin"] == "https://a.example"
        # A refused preflight is a problem document, as every other error (Starlette's own
        # answer is text/plain).
        for refused in (
            {**preflight, "Origin": "https://evil.example"},
            {**preflight, "Access-Control-Request-Method": "DELETE"},
        ):
            response = await client.options("/v1/dutch-roll", headers=refused)
            assert response.status_code == 400
            assert response.headers["content-type"] == "application/problem+json"
            body = response.json()
            assert body["status"] == 400 and "Disallowed CORS" in body["detail"]
            assert int(response.headers["content-length"]) == len(response.content)


def test_retired_settings_are_named_at_start() -> None:
    # The settings ignore an unknown DRCORE_ variable: one that acted once is named instead.
    (warning,) = retired_settings({"DRCORE_HEADER_TIMEOUT_S": "1", "DRCORE_WRITE_TIMEOUT_S": "1"})
    assert warning.startswith("DRCORE_HEADER_TIMEOUT_S is set but no longer acts")
    assert "client_header_timeout" in warning
    assert retired_settings({"DRCORE_WRITE_TIMEOUT_S": "1"}) == []
    assert not hasattr(Settings(), "header_timeout_s")
