"""Fixtures for the core tests."""

from __future__ import annotations

from typing import Any

import pytest

import drcore


@pytest.fixture
def light() -> dict[str, Any]:
    return drcore.examples()["light-airplane"]


@pytest.fixture
def jet() -> dict[str, Any]:
    return drcore.examples()["jet-transport"]
