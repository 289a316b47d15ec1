"""``/docs`` works without internet: every asset it names is the service's own, and served; in
headless Chromium, with every host but loopback unresolvable, Swagger UI renders the operations."""

from __future__ import annotations

import shutil
import subprocess
import tempfile
from html.parser import HTMLParser
from pathlib import Path
from urllib.parse import urlsplit

import httpx
import pytest

from service.routes.docs import ASSETS, STATIC
from tests.service.conftest import ClientFactory
from tests.service.live import LiveServer

pytestmark = pytest.mark.anyio

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"


class _Links(HTMLParser):
    """Every ``src`` and ``href`` of a page."""

    def __init__(self) -> None:
        super().__init__()
        self.urls: list[str] = []

    def handle_starttag(self, tag: str, attrs: list[tuple[str, str | None]]) -> None:
        self.urls += [v for k, v in attrs if k in ("src", "href") and v is not None]


def _links(page: str) -> list[str]:
    parser = _Links()
    parser.feed(page)
    return parser.urls


async def test_every_asset_the_page_names_is_local_and_served(client: httpx.AsyncClient) -> None:
    page = await client.get("/docs")
    assert page.status_code == 200
    assert "text/html" in page.headers["content-type"]
    urls = _links(page.text)
    assert len(urls) == 3  # the script, the stylesheet, the icon
    for url in urls:
        parts = urlsplit(url)
        assert not parts.scheme and not parts.netloc, url
        response = await client.get(url)
        assert response.status_code == 200, url
        assert len(response.content) > 0
    assert "http://" not in page.text and "https://" not in page.text
    assert 'validatorUrl": null' in page.text  # no badge from the online validator


async def test_the_assets_are_the_vendored_files(client: httpx.AsyncClient) -> None:
    for name, media_type in ASSETS.items():
        response = await client.get("/docs", params={"asset": name})
        assert response.status_code == 200, name
        assert response.headers["content-type"] == media_type
        assert response.content == (STATIC / name).read_bytes()
    assert "Apache License" in (STATIC / "LICENSE").read_text(encoding="utf-8")


async def test_an_unknown_asset_is_a_404_problem(client: httpx.AsyncClient) -> None:
    for name in ("../main.py", "index.html", "swagger-ui.js.map"):
        response = await client.get("/docs", params={"asset": name})
        assert response.status_code == 404
        assert response.headers["content-type"] == "application/problem+json"


async def test_the_page_and_its_assets_stay_open_with_api_keys(make_client: ClientFactory) -> None:
    async with make_client(api_keys=["secret"]) as keyed:
        page = await keyed.get("/docs")
        assert page.status_code == 200
        for url in _links(page.text):
            assert (await keyed.get(url)).status_code == 200, url
        assert (await keyed.get("/v1/examples")).status_code == 401


async def test_no_oauth2_redirect_and_no_redoc(client: httpx.AsyncClient) -> None:
    assert (await client.get("/docs/oauth2-redirect")).status_code == 404
    assert (await client.get("/redoc")).status_code == 404


def _chromium(url: str, *extra: str) -> subprocess.CompletedProcess[str]:
    with tempfile.TemporaryDirectory() as profile:
        command = [
            CHROMIUM,
            "--headless",
            "--no-sandbox",
            "--disable-gpu",
            "--disable-background-networking",
            "--disable-component-update",
            "--disable-sync",
            "--no-first-run",
            f"--user-data-dir={profile}",
            # Offline, whatever the machine reaches: every host name but loopback's fails.
            "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE 127.0.0.1",
            "--virtual-time-budget=10000",
            *extra,
            url,
        ]
        return subprocess.run(command, capture_output=True, text=True, timeout=120, check=False)


@pytest.mark.slow
@pytest.mark.skipif(
    not Path(CHROMIUM).exists(), reason="no chromium here (apt-get install chromium)"
)
def test_swagger_ui_renders_the_operations_in_headless_chromium(tmp_path: Path) -> None:
    with LiveServer() as server:
        dom = _chromium(f"{server.base}/docs", "--dump-dom")
        shot = tmp_path / "docs.png"
        _chromium(f"{server.base}/docs", "--window-size=1280,1600", f"--screenshot={shot}")
    assert dom.returncode == 0, dom.stderr[-2000:]
    # Rendered by Swagger UI in the browser: the operations and their summaries.
    for text in (
        "evaluateDutchRoll",
        "evaluateDutchRollBatch",
        "sweepDutchRoll",
        "Evaluate one aircraft",
        "Evaluate many aircraft",
        "Sweep one input of an aircraft",
        "/v1/examples",
        "/healthz",
    ):
        assert text in dom.stdout, text
    assert shot.stat().st_size > 50_000  # a page drawn, not a blank one
