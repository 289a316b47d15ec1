"""The real server: ``python -m service`` in a subprocess, over TCP."""

from __future__ import annotations

import os
import socket
import subprocess
import sys
import time
from collections.abc import Iterator
from typing import Any

import httpx
import pytest

import drcore


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


@pytest.fixture
def server() -> Iterator[str]:
    port = free_port()
    env = {k: v for k, v in os.environ.items() if not k.startswith("DRCORE_")}
    env["DRCORE_MAX_BODY_BYTES"] = "100000"
    proc = subprocess.Popen(
        [sys.executable, "-m", "service", "--host", "127.0.0.1", "--port", str(port)],
        env=env,
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
    )
    base = f"http://127.0.0.1:{port}"
    try:
        deadline = time.monotonic() + 30
        while True:
            if proc.poll() is not None:
                out = proc.stdout.read().decode() if proc.stdout else ""
                pytest.fail(f"the server exited with {proc.returncode}:\n{out}")
            try:
                if httpx.get(f"{base}/healthz", timeout=1).status_code == 200:
                    break
            except httpx.TransportError:
                pass
            if time.monotonic() > deadline:
                pytest.fail("the server did not come up within 30 s")
            time.sleep(0.1)
        yield base
    finally:
        proc.terminate()
        try:
            proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
        if proc.stdout:
            proc.stdout.close()


def test_serves_over_tcp(server: str) -> None:
    jet: dict[str, Any] = drcore.examples()["jet-transport"]
    with httpx.Client(base_url=server, timeout=10) as client:
        response = client.get("/healthz")
        assert response.status_code == 200
        assert response.json() == {"status": "ok"}

        report = client.post("/v1/dutch-roll", json=jet)
        assert report.status_code == 200
        ev = report.json()["methods"]["exact"]["eigenvalue"]
        assert ev["re"] == pytest.approx(-0.00964, abs=1e-4)

        # The limit comes from the environment; the declared length is refused unread.
        too_big = client.post(
            "/v1/dutch-roll", content=b" " * 200_000, headers={"content-type": "application/json"}
        )
        assert too_big.status_code == 413
        assert too_big.headers["content-type"] == "application/problem+json"
