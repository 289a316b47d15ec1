"""``python -m service --workers 2``'s own supervisor: a worker that dies is replaced, and the
whole server still stops gracefully (exit 0) on SIGTERM."""

from __future__ import annotations

import os
import signal
import time

import httpx

from .live import LiveServer, descendants


def _workers(server: LiveServer) -> set[int]:
    """The worker processes: the supervisor's children that serve (not the resource tracker)."""
    assert server.proc is not None
    found = set()
    for pid in descendants(server.proc.pid):
        try:
            with open(f"/proc/{pid}/cmdline", "rb") as fh:
                cmdline = fh.read()
        except OSError:
            continue
        if b"resource_tracker" not in cmdline:
            found.add(pid)
    return found


def test_a_dead_worker_is_replaced_and_the_server_still_stops_cleanly() -> None:
    with LiveServer(workers=2) as server:
        before = _workers(server)
        assert len(before) == 2, before
        victim = min(before)
        os.kill(victim, signal.SIGKILL)
        deadline = time.monotonic() + 30
        while True:
            now = _workers(server)
            if len(now) == 2 and victim not in now:
                break
            assert time.monotonic() < deadline, now
            time.sleep(0.2)
        for _ in range(10):  # fresh connections, whichever worker takes them
            assert httpx.get(f"{server.base}/healthz", timeout=10).status_code == 200
        assert server.stop() == 0
    assert "starting another" in server.log()
