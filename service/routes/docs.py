"""``/docs``: Swagger UI from files shipped with the service, for networks without internet.

FastAPI's own page loads Swagger UI's script and stylesheet from a CDN, and is blank where that
is not reached. This page is FastAPI's ``get_swagger_ui_html`` pointed at the copies in
``service/static/swagger-ui/`` (``swagger-ui-dist`` 5.36.0 from npm, Apache-2.0: its
``LICENSE``, ``NOTICE`` and the bundle's third-party licences beside it), with Swagger UI's
online validator badge turned off: the page names no URL outside the service.

The assets are served on the page's own path, ``/docs?asset=swagger-ui-bundle.js``, so that
they stay open wherever ``/docs`` is (the API-key middleware opens ``/docs`` itself), and behind
a path prefix (``root_path``). No OAuth2 redirect page is served: the API takes keys, not OAuth2.
ReDoc is not served.
"""

from __future__ import annotations

from pathlib import Path

from fastapi import APIRouter, Request
from fastapi.openapi.docs import get_swagger_ui_html
from starlette.responses import FileResponse, Response

from service.errors import problem
from service.responses import ProblemResponse

__all__ = ["ASSETS", "SWAGGER_UI_VERSION", "router"]

SWAGGER_UI_VERSION = "5.36.0"
STATIC = Path(__file__).resolve().parent.parent / "static" / "swagger-ui"
ASSETS = {
    "swagger-ui-bundle.js": "text/javascript; charset=utf-8",
    "swagger-ui.css": "text/css; charset=utf-8",
    "favicon-32x32.png": "image/png",
    "LICENSE": "text/plain; charset=utf-8",
    "NOTICE": "text/plain; charset=utf-8",
    "swagger-ui-bundle.js.LICENSE.txt": "text/plain; charset=utf-8",
}
"""The files that ``/docs?asset=NAME`` serves, and their media types."""

router = APIRouter(include_in_schema=False)


def _asset_url(root: str, name: str) -> str:
    # The version in the URL: a new Swagger UI is a new URL, so the assets can be cached long.
    return f"{root}/docs?asset={name}&v={SWAGGER_UI_VERSION}"


@router.get("/docs")
async def docs(request: Request, asset: str | None = None) -> Response:
    """The Swagger UI page, or with ``?asset=NAME`` one of its files."""
    if asset is not None:
        if asset not in ASSETS:
            detail = f"No documentation asset {asset[:60]!r}."
            return ProblemResponse(problem(404, "about:blank", "Not Found", detail), 404)
        return FileResponse(
            STATIC / asset,
            media_type=ASSETS[asset],
            headers={"Cache-Control": "public, max-age=86400"},
        )
    root = request.scope.get("root_path", "").rstrip("/")
    app = request.app
    return get_swagger_ui_html(
        openapi_url=f"{root}{app.openapi_url}",
        title=f"{app.title} - Swagger UI",
        swagger_js_url=_asset_url(root, "swagger-ui-bundle.js"),
        swagger_css_url=_asset_url(root, "swagger-ui.css"),
        swagger_favicon_url=_asset_url(root, "favicon-32x32.png"),
        swagger_ui_parameters={"validatorUrl": None},
    )
