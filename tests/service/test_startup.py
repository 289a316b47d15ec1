"""service.startup's compile child: the self-check waits for it, and not forever."""

from __future__ import annotations

import time

import pytest

from service import startup


def test_the_self_check_waits_for_the_compile_child(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(startup, "_COMPILE", "import time; time.sleep(0.6)")
    t0 = time.monotonic()
    startup.compile_apart()
    assert len(startup._child) == 1
    child = startup._child[0]
    startup.wait_for_compile()
    assert time.monotonic() - t0 >= 0.5
    assert child.returncode == 0
    assert startup._child == []


def test_a_child_past_its_time_is_stopped(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(startup, "_COMPILE", "import time; time.sleep(60)")
    startup.compile_apart()
    child = startup._child[0]
    t0 = time.monotonic()
    startup.wait_for_compile(timeout=0.3)
    assert time.monotonic() - t0 < 10
    assert child.returncode is not None and child.returncode != 0  # killed
    assert startup._child == []


def test_without_a_child_there_is_nothing_to_wait_for() -> None:
    t0 = time.monotonic()
    startup.wait_for_compile()
    assert time.monotonic() - t0 < 0.1


def test_a_child_that_fails_is_logged(
    monkeypatch: pytest.MonkeyPatch, caplog: pytest.LogCaptureFixture
) -> None:
    monkeypatch.setattr(startup, "_COMPILE", "raise SystemExit(3)")
    startup.compile_apart()
    with caplog.at_level("WARNING", logger="service"):
        startup.wait_for_compile()
    (record,) = [r for r in caplog.records if getattr(r, "event", "") == "compile_child_failed"]
    assert "exited with status 3" in record.getMessage()


def test_on_one_cpu_no_child_is_started(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(startup.os, "sched_getaffinity", lambda pid: {0})
    startup.compile_apart()
    assert startup._child == []
