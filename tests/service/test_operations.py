"""Operations, in process: request ids, the JSON access log, readiness, Prometheus metrics, and
the compute bound (a 503 problem past DRCORE_REQUEST_TIMEOUT_S)."""

from __future__ import annotations

import asyncio
import io
import json
import logging
import re
import sys
import threading
import time
from typing import Any

import httpx
import pytest

import drcore
from service.compute import ComputeGate
from service.errors import ProblemException
from service.logs import AccessLogHandler, JsonFormatter, emit_access, iso_time, log_config

from .conftest import ClientFactory
from .helpers import assert_problem

pytestmark = pytest.mark.anyio

ACCESS = "service.access"


def access_lines(caplog: pytest.LogCaptureFixture) -> list[dict[str, Any]]:
    return [json.loads(r.getMessage()) for r in caplog.records if r.name == ACCESS]


# -- request ids ----------------------------------------------------------------------------


async def test_a_request_id_is_generated_and_echoed(client: httpx.AsyncClient) -> None:
    first = (await client.get("/healthz")).headers["x-request-id"]
    second = (await client.get("/healthz")).headers["x-request-id"]
    assert re.fullmatch(r"[0-9a-f]{32}", first) and re.fullmatch(r"[0-9a-f]{32}", second)
    assert first != second


@pytest.mark.parametrize("path", ["/healthz", "/v1/dutch-roll", "/nowhere"])
async def test_a_sane_client_request_id_is_honoured(client: httpx.AsyncClient, path: str) -> None:
    response = await client.post(path, headers={"X-Request-ID": "abc-123:x/y"}, content=b"{")
    assert response.headers["x-request-id"] == "abc-123:x/y"


@pytest.mark.parametrize("bad", ["a" * 129, "has space", "caf\u00e9"])
async def test_an_insane_client_request_id_is_replaced(client: httpx.AsyncClient, bad: str) -> None:
    response = await client.get("/healthz", headers={"X-Request-ID": bad.encode("utf-8")})
    assert re.fullmatch(r"[0-9a-f]{32}", response.headers["x-request-id"])


# -- the access log -------------------------------------------------------------------------


async def test_one_json_line_per_request(
    client: httpx.AsyncClient, jet: dict[str, Any], caplog: pytest.LogCaptureFixture
) -> None:
    with caplog.at_level(logging.INFO, logger=ACCESS):
        ok = await client.post("/v1/dutch-roll", json=jet, headers={"X-Request-ID": "req-1"})
        bad = await client.post("/v1/dutch-roll", content=b"{")
        missing = await client.get("/v1/examples/nope")
    lines = access_lines(caplog)
    assert [line["status"] for line in lines] == [200, 422, 404]
    first = lines[0]
    assert set(first) == {
        "ts", "level", "logger", "method", "path", "status", "duration_ms", "request_id", "client"
    }  # fmt: skip
    assert (first["method"], first["path"], first["request_id"]) == (
        "POST",
        "/v1/dutch-roll",
        "req-1",
    )
    assert 0 < first["duration_ms"] < 10_000
    assert re.fullmatch(r"\d{4}-\d\d-\d\dT\d\d:\d\d:\d\d\.\d{3}Z", first["ts"])
    assert lines[1]["request_id"] == bad.headers["x-request-id"]
    assert lines[2]["path"] == "/v1/examples/nope"
    assert missing.status_code == 404 and ok.status_code == 200


async def test_the_access_log_can_be_turned_off(
    make_client: ClientFactory, caplog: pytest.LogCaptureFixture
) -> None:
    async with make_client(access_log=False) as client:
        with caplog.at_level(logging.INFO, logger=ACCESS):
            await client.get("/healthz")
    assert access_lines(caplog) == []


async def test_a_long_path_is_cut_in_the_log(
    client: httpx.AsyncClient, caplog: pytest.LogCaptureFixture
) -> None:
    with caplog.at_level(logging.INFO, logger=ACCESS):
        await client.get("/" + "x" * 5000)
    (line,) = access_lines(caplog)
    assert len(line["path"]) == 512 and line["path"].endswith("...")


async def test_an_unexpected_error_is_logged_with_its_request_id(
    client: httpx.AsyncClient,
    jet: dict[str, Any],
    monkeypatch: pytest.MonkeyPatch,
    caplog: pytest.LogCaptureFixture,
) -> None:
    def broken(*args: Any, **kwargs: Any) -> Any:
        raise RuntimeError("boom")

    monkeypatch.setattr(drcore, "evaluate_batch_blocks", broken)
    with caplog.at_level(logging.INFO):
        response = await client.post("/v1/dutch-roll", json=jet, headers={"X-Request-ID": "r-500"})
    assert_problem(response, 500)
    assert response.headers["x-request-id"] == "r-500"
    (error,) = [r for r in caplog.records if r.name == "service"]
    assert getattr(error, "request_id", None) == "r-500"
    assert [line["status"] for line in access_lines(caplog)] == [500]


def test_the_access_handler_takes_lines_straight_and_anything_else_through_logging() -> None:
    stream = io.StringIO()
    log = logging.getLogger("test.access.fast")
    handler = AccessLogHandler(stream)
    log.handlers, log.propagate = [handler], False
    log.setLevel(logging.INFO)
    try:
        emit_access(log, '{"a": 1}')
        handler.addFilter(lambda record: "drop" not in record.getMessage())
        emit_access(log, '{"drop": 1}')  # a filter: the line goes through logging, and its filter
        emit_access(log, '{"b": 2}')
        handler.setLevel(logging.WARNING)
        handler.filters.clear()
        emit_access(log, '{"c": 3}')  # below the handler's level: dropped
    finally:
        log.handlers = []
    assert stream.getvalue().splitlines() == ['{"a": 1}', '{"b": 2}']
    assert log_config("info")["handlers"]["access"]["class"] == "service.logs.AccessLogHandler"
    assert log_config("warning")["loggers"][ACCESS]["level"] == "WARNING"
    assert log_config("info", access_log=False)["loggers"][ACCESS]["level"] == "CRITICAL"


def test_the_json_formatter() -> None:
    try:
        raise ValueError("bad thing")
    except ValueError:
        record = logging.LogRecord("service", logging.ERROR, __file__, 1, "x %s", ("y",), None)
        record.exc_info = sys.exc_info()
    record.__dict__["request_id"] = "abc"
    line = json.loads(JsonFormatter().format(record))
    assert line["msg"] == "x y" and line["level"] == "error" and line["logger"] == "service"
    assert line["request_id"] == "abc"
    assert "ValueError: bad thing" in line["exc"]
    assert iso_time(0.25) == "1970-01-01T00:00:00.250Z"


# -- readiness ------------------------------------------------------------------------------


async def test_ready(client: httpx.AsyncClient) -> None:
    response = await client.get("/readyz")
    assert response.status_code == 200
    assert response.json() == {"status": "ready"}


async def test_not_ready_when_the_self_check_fails(
    make_client: ClientFactory, monkeypatch: pytest.MonkeyPatch
) -> None:
    def broken(*args: Any, **kwargs: Any) -> Any:
        raise RuntimeError("the core is broken")

    monkeypatch.setattr(drcore, "evaluate", broken)
    async with make_client() as client:
        not_ready = await client.get("/readyz")
        problem = assert_problem(not_ready, 503)
        assert not_ready.headers["retry-after"] == "1"
        assert problem["type"].endswith("not-ready")
        assert (await client.get("/healthz")).status_code == 200  # alive all the same


async def test_the_lifespan_checks_at_startup_and_unreadies_at_shutdown() -> None:
    from service.config import Settings
    from service.main import create_app

    app = create_app(Settings())
    assert app.state.ready is None
    async with app.router.lifespan_context(app):
        assert app.state.self_check.join(timeout=120) is True
        assert app.state.ready is True
    assert app.state.ready is False


@pytest.mark.parametrize("passes", [True, False])
async def test_the_rest_of_the_compile_follows_a_passed_check(passes: bool) -> None:
    from service.startup import SelfCheck

    events: list[str] = []
    check = SelfCheck(lambda: passes, lambda: events.append("then"))
    check.start(lambda passed: events.append(f"ready={passed}"))
    assert check.join(timeout=10) is passes
    for _ in range(100):  # ``then`` runs after the answer is given
        if len(events) == (2 if passes else 1):
            break
        await asyncio.sleep(0.01)
    assert events == ([f"ready={passes}", "then"] if passes else ["ready=False"])
    assert not check.running and await check.wait(0.1)


class _SlowCheck:
    """A self-check that takes as long as the test says (the kernel compiling)."""

    def __init__(self) -> None:
        self.release = threading.Event()
        self.calls = 0

    def __call__(self) -> bool:
        self.calls += 1
        assert self.release.wait(30)
        return True


def _serve_during_startup(
    monkeypatch: pytest.MonkeyPatch, **settings: Any
) -> tuple[Any, _SlowCheck]:
    from service.config import Settings
    from service.main import create_app
    from service.routes import health

    check = _SlowCheck()
    monkeypatch.setattr(health, "self_check", check)
    return create_app(Settings(**settings)), check


async def test_the_server_answers_while_the_core_compiles(
    monkeypatch: pytest.MonkeyPatch, jet: dict[str, Any]
) -> None:
    """The lifespan returns at once: /healthz 200 and /readyz 503 with Retry-After while the
    self-check (the kernel's compile on a first start) runs; a POST meanwhile waits for it off
    the event loop (the probes still answer) and is then evaluated; /readyz 200 after."""
    app, check = _serve_during_startup(monkeypatch)
    transport = httpx.ASGITransport(app=app)
    async with (
        app.router.lifespan_context(app),
        httpx.AsyncClient(transport=transport, base_url="http://t") as client,
    ):
        assert check.calls == 1
        assert (await client.get("/healthz")).status_code == 200
        starting = await client.get("/readyz")
        problem = assert_problem(starting, 503)
        assert starting.headers["retry-after"] == "1"
        assert problem["type"].endswith("not-ready") and "starting" in problem["detail"]
        post = asyncio.ensure_future(client.post("/v1/dutch-roll", json=jet))
        await asyncio.sleep(0.2)
        assert not post.done()  # waiting for the core...
        assert (await client.get("/healthz")).status_code == 200  # ...not holding the loop
        check.release.set()
        answer = await asyncio.wait_for(post, 30)
        assert answer.status_code == 200
        assert answer.json()["methods"]["exact"]["eigenvalue"]["re"] < 0
        assert (await client.get("/readyz")).json() == {"status": "ready"}
    assert check.calls == 1


async def test_a_post_waits_for_the_core_up_to_the_compute_bound(
    monkeypatch: pytest.MonkeyPatch, jet: dict[str, Any]
) -> None:
    app, check = _serve_during_startup(monkeypatch, request_timeout_s=0.2)
    transport = httpx.ASGITransport(app=app)
    try:
        async with (
            app.router.lifespan_context(app),
            httpx.AsyncClient(transport=transport, base_url="http://t") as client,
        ):
            refused = await client.post("/v1/dutch-roll", json=jet)
            problem = assert_problem(refused, 503)
            assert refused.headers["retry-after"] == "1"
            assert problem["type"].endswith("not-ready") and "compiled" in problem["detail"]
    finally:
        check.release.set()


# -- metrics --------------------------------------------------------------------------------


def sample(text: str, name: str, **labels: str) -> float:
    """The value of one sample of a Prometheus text exposition (0 if absent)."""
    for line in text.splitlines():
        if not line.startswith(name + "{") and not line.startswith(name + " "):
            continue
        found = dict(re.findall(r'(\w+)="([^"]*)"', line.partition(" ")[0]))
        if all(found.get(k) == v for k, v in labels.items()):
            return float(line.rsplit(" ", 1)[1])
    return 0.0


async def test_metrics(client: httpx.AsyncClient, jet: dict[str, Any]) -> None:
    before = (await client.get("/metrics")).text
    await client.post("/v1/dutch-roll", json=jet)
    await client.post("/v1/dutch-roll/batch", json={"aircraft": [jet] * 3})
    await client.get("/v1/examples/nope")
    await client.request("BREW", "/healthz")
    response = await client.get("/metrics")
    assert response.status_code == 200
    assert response.headers["content-type"].startswith("text/plain")
    text = response.text

    def grew(name: str, **labels: str) -> float:
        return sample(text, name, **labels) - sample(before, name, **labels)

    total = "drcore_http_requests_total"
    assert grew(total, method="POST", route="/v1/dutch-roll", status="200") == 1
    assert grew(total, method="POST", route="/v1/dutch-roll/batch", status="200") == 1
    assert grew(total, method="GET", route="/v1/examples/{id}", status="404") == 1
    assert grew(total, method="other", route="/healthz", status="405") == 1
    latency = "drcore_http_request_duration_seconds_count"
    assert grew(latency, method="POST", route="/v1/dutch-roll") == 1
    assert grew("drcore_batch_size_sum", form="rows") == 3
    assert grew("drcore_batch_size_bucket", form="rows", le="5.0") == 1
    assert grew("drcore_batch_size_bucket", form="rows", le="2.0") == 0


async def test_unmatched_paths_share_one_label(client: httpx.AsyncClient) -> None:
    labels = {"method": "GET", "route": "unmatched", "status": "404"}
    before = sample((await client.get("/metrics")).text, "drcore_http_requests_total", **labels)
    for i in range(3):
        await client.get(f"/random/{i}")
    text = (await client.get("/metrics")).text
    assert "/random/" not in text
    assert sample(text, "drcore_http_requests_total", **labels) == before + 3


# -- the compute bound ----------------------------------------------------------------------


async def test_a_sweep_over_the_compute_bound_is_a_503(
    make_client: ClientFactory, jet: dict[str, Any], monkeypatch: pytest.MonkeyPatch
) -> None:
    real = drcore.sweep
    release = threading.Event()

    def slow(*args: Any, **kwargs: Any) -> Any:
        release.wait(5)
        return real(*args, **kwargs)

    monkeypatch.setattr(drcore, "sweep", slow)
    body = {"aircraft": jet, "parameter": "ixx", "values": [1e5, 2e5]}
    async with make_client(request_timeout_s=0.2) as client:
        before = sample((await client.get("/metrics")).text, "drcore_evaluation_timeouts_total")
        t0 = time.monotonic()
        response = await client.post("/v1/dutch-roll/sweep", json=body)
        assert time.monotonic() - t0 < 2
        problem = assert_problem(response, 503)
        assert response.headers["retry-after"] == "1"
        assert problem["type"].endswith(":timeout")
        assert "0.2 s" in problem["detail"]
        after = sample((await client.get("/metrics")).text, "drcore_evaluation_timeouts_total")
        assert after == before + 1
        release.set()
        monkeypatch.setattr(drcore, "sweep", real)
        await asyncio.sleep(0.05)
        assert (await client.post("/v1/dutch-roll/sweep", json=body)).status_code == 200


async def test_an_abandoned_evaluation_holds_its_slot_and_a_queued_one_never_starts() -> None:
    gate = ComputeGate(timeout_s=0.2, slots=1)
    started: list[str] = []
    release = threading.Event()

    def work(name: str) -> str:
        started.append(name)
        if name == "slow":
            release.wait(5)
        return name

    try:
        with pytest.raises(ProblemException):
            await gate.run(work, "slow")  # abandoned at 0.2 s; its thread goes on
        with pytest.raises(ProblemException):
            await gate.run(work, "queued")  # waits for the one thread, in vain
        assert started == ["slow"]
        release.set()
        await asyncio.sleep(0.05)
        assert await gate.run(work, "next") == "next"
        assert started == ["slow", "next"]  # "queued" was dropped, never run
    finally:
        release.set()
        gate.close()


async def test_errors_raised_in_the_pool_pass_through() -> None:
    gate = ComputeGate(timeout_s=5, slots=2)

    def bad() -> None:
        raise drcore.InputError("span", "a number", "nothing")

    try:
        with pytest.raises(drcore.InputError):
            await gate.run(bad)
    finally:
        gate.close()
