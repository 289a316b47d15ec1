"""Assertions shared by the service's tests."""

from __future__ import annotations

import math
from typing import Any

import httpx

import drcore


def assert_problem(response: httpx.Response, status: int) -> dict[str, Any]:
    """Check ``response`` is an RFC 9457 problem of ``status`` that leaks nothing; return it."""
    assert response.status_code == status, response.text
    assert response.headers["content-type"] == "application/problem+json"
    body = response.json()
    assert_problem_body(body, status)
    return body


def assert_problem_body(body: dict[str, Any], status: int) -> None:
    """Check a problem document's shape and that it names no trace, path or version."""
    assert set(body) >= {"type", "title", "status", "detail", "errors"}
    assert body["status"] == status
    assert isinstance(body["type"], str) and body["type"]
    assert isinstance(body["title"], str) and body["title"]
    assert isinstance(body["detail"], str) and body["detail"]
    for error in body["errors"]:
        assert set(error) == {"loc", "msg"}
        assert isinstance(error["loc"], list) and error["msg"]
    text = str(body)
    for leak in ("Traceback", 'File "', ".py", "/work", "site-packages", drcore.__version__):
        assert leak not in text, leak


def locs(problem: dict[str, Any]) -> list[list[str | int]]:
    """The ``loc`` of each error of a problem."""
    return [e["loc"] for e in problem["errors"]]


def assert_finite(value: Any) -> None:
    """Every number anywhere in a JSON value is finite."""
    if isinstance(value, dict):
        for v in value.values():
            assert_finite(v)
    elif isinstance(value, list):
        for v in value:
            assert_finite(v)
    elif isinstance(value, float):
        assert math.isfinite(value)


def assert_close(a: Any, b: Any, rel: float = 1e-12) -> None:
    """Equal structure, equal strings and flags, floats within ``rel`` (a batch and a single
    evaluation may differ in the last bit: numpy's vector loops round their tails apart)."""
    if isinstance(a, dict):
        assert isinstance(b, dict) and a.keys() == b.keys()
        for k in a:
            assert_close(a[k], b[k], rel)
    elif isinstance(a, list):
        assert isinstance(b, list) and len(a) == len(b)
        for x, y in zip(a, b, strict=True):
            assert_close(x, y, rel)
    elif isinstance(a, float) and isinstance(b, float):
        assert abs(a - b) <= rel * max(abs(a), abs(b)) + 1e-300, (a, b)
    else:
        assert a == b
