"""A short run of the load test (``bench/load.py``): two workers, mixed good and bad requests,
three rounds; no 5xx, no dropped connection, one access-log line per request, memory flat."""

from __future__ import annotations

import json
import subprocess
import sys

import pytest

from .live import ROOT


@pytest.mark.slow
def test_a_short_load_run_is_clean() -> None:
    command = [sys.executable, str(ROOT / "bench" / "load.py"), "--rounds", "3", "--seconds"]
    command += ["1.5", "--clients", "8", "--rss-growth-mb", "25"]
    done = subprocess.run(command, cwd=ROOT, capture_output=True, timeout=180, check=False)
    summary = json.loads(done.stdout)
    assert done.returncode == 0 and summary["ok"], json.dumps(summary, indent=1)[:4000]
    for r in summary["rounds"]:
        assert r["server_errors_5xx"] == 0 and r["dropped_connections"] == 0
        assert not r["unexpected"]
        assert {"200", "404", "413", "422"} <= set(r["statuses"])
    assert summary["memory_flat"]
    assert summary["server_exit_code"] == 0
    assert summary["access_log_lines"] == summary["requests_sent"]  # one line per request
