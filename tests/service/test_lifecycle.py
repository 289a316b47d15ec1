"""The real server's life, with two workers: JSON logs, readiness, metrics summed over the
workers, and a graceful shutdown on SIGTERM that finishes the requests in flight."""

from __future__ import annotations

import json
import signal
import socket
import time
from pathlib import Path
from typing import Any

import httpx
import pytest

import drcore

from .live import LiveServer, read_response
from .test_operations import sample

JET = json.dumps(drcore.examples()["jet-transport"]).encode()


def _wait_until_refused(port: int, within_s: float) -> None:
    """New connections are refused soon after SIGTERM (each worker stops listening within a
    tick of its loop; on a loaded machine that takes a moment, so poll rather than sleep)."""
    deadline = time.monotonic() + within_s
    while True:
        try:
            socket.create_connection(("127.0.0.1", port), 1).close()
        except OSError:
            return
        if time.monotonic() > deadline:
            pytest.fail(f"still accepting connections {within_s} s after SIGTERM")
        time.sleep(0.05)


def _request_in_flight_survives_sigterm(server: LiveServer) -> None:
    """Send a request's head and half its body, SIGTERM the server, then the rest: the server
    soon refuses new connections but answers this one, and exits 0."""
    with server.connect(timeout=20) as sock:
        head = (
            "POST /v1/dutch-roll HTTP/1.1\r\nHost: t\r\nContent-Type: application/json\r\n"
            f"Content-Length: {len(JET)}\r\n\r\n"
        )
        sock.sendall(head.encode() + JET[:100])
        time.sleep(0.3)
        assert server.proc is not None
        server.proc.send_signal(signal.SIGTERM)
        _wait_until_refused(server.port, within_s=5.0)
        sock.sendall(JET[100:])
        status, headers, body = read_response(sock)
    assert status == 200
    assert headers["connection"] == "close"
    report: dict[str, Any] = json.loads(body)
    assert report["methods"]["exact"]["eigenvalue"]["re"] == pytest.approx(-0.00964, abs=1e-4)
    assert server.proc.wait(timeout=15) == 0


def test_one_worker_stops_gracefully() -> None:
    with LiveServer(workers=1) as server:
        _request_in_flight_survives_sigterm(server)


def test_two_workers_log_json_sum_their_metrics_and_stop_gracefully(tmp_path: Path) -> None:
    server = LiveServer(workers=2, env={"TMPDIR": str(tmp_path)})
    try:
        server.start()
        (metrics_dir,) = tmp_path.glob("drcore-metrics-*")
        with httpx.Client(base_url=server.base, timeout=10) as client:
            assert client.get("/readyz").json() == {"status": "ready"}
            # Fresh connections, so that both workers take some.
            for _ in range(20):
                with httpx.Client(base_url=server.base, timeout=10) as one:
                    assert one.get("/v1/examples", headers={"X-Request-ID": "lc-1"}).status_code
            counts = {
                sample(
                    client.get("/metrics", headers={"Connection": "close"}).text,
                    "drcore_http_requests_total",
                    method="GET",
                    route="/v1/examples",
                    status="200",
                )
                for _ in range(6)
            }
        assert counts == {20.0}  # whichever worker answers, it sums both
        assert len(list(metrics_dir.glob("counter_*.db"))) >= 2  # one file per worker at least
        _request_in_flight_survives_sigterm(server)
    finally:
        server.__exit__()
    log = server.log()
    assert not metrics_dir.exists()  # removed on exit

    lines = [json.loads(line) for line in log.splitlines() if line.startswith("{")]
    assert len(lines) == len(log.strip().splitlines()), log  # every line is JSON
    access = [line for line in lines if line["logger"] == "service.access"]
    assert sum(line["request_id"] == "lc-1" for line in access) == 20
    assert {"ts", "method", "path", "status", "duration_ms", "request_id"} <= set(access[0])
    last = [line for line in access if line["path"] == "/v1/dutch-roll"]
    assert [line["status"] for line in last] == [200]
    assert any(line["logger"].startswith("uvicorn") for line in lines)
