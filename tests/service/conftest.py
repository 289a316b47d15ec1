"""Fixtures for the service's contract tests: an in-process client per test, over ASGI."""

from __future__ import annotations

from collections.abc import AsyncIterator, Callable
from contextlib import AbstractAsyncContextManager, asynccontextmanager
from typing import Any

import httpx
import pytest

import drcore
from service.config import Settings
from service.main import create_app

ClientFactory = Callable[..., AbstractAsyncContextManager[httpx.AsyncClient]]

# Programs over the generated clients, type-checked and run by test_generated_clients.py: they
# import packages generated there, so they are not collected here.
collect_ignore = ["typed_clients"]


@pytest.fixture
def anyio_backend() -> str:
    return "asyncio"


@pytest.fixture
def make_client() -> ClientFactory:
    """``async with make_client(max_batch_items=3) as client``: a client of an app built with
    those settings (the rest default)."""

    @asynccontextmanager
    async def factory(**settings: Any) -> AsyncIterator[httpx.AsyncClient]:
        app = create_app(Settings(**settings))
        transport = httpx.ASGITransport(app=app)
        # Bodies sent as content= are JSON too: the service evaluates nothing else (415).
        headers = {"content-type": "application/json"}
        async with httpx.AsyncClient(
            transport=transport, base_url="http://testserver", headers=headers
        ) as client:
            yield client

    return factory


@pytest.fixture
async def client(make_client: ClientFactory) -> AsyncIterator[httpx.AsyncClient]:
    async with make_client() as c:
        yield c


@pytest.fixture
def jet() -> dict[str, Any]:
    return drcore.examples()["jet-transport"]


@pytest.fixture
def light() -> dict[str, Any]:
    return drcore.examples()["light-airplane"]
