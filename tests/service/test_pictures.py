"""Every picture answers: schema-valid inputs that answer 200 as JSON answer 200 as SVG (a flat
or empty chart where the data are degenerate) or a 4xx problem, never a 500; both through the
picture's own operation (``<path>/svg``) and the JSON operation's negotiation (``?format=svg``).
"""

from __future__ import annotations

from typing import Any

import httpx
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import drcore
from service.config import Settings
from service.main import create_app

pytestmark = pytest.mark.anyio

JET = drcore.examples()["jet-transport"]
# The reliability issue's reproductions: each was a 500.
CASES = [
    ("/v1/dutch-roll/response", {**JET, "duration_s": 1e-14}),
    ("/v1/dutch-roll/response", {**JET, "density": 1e-20}),
    ("/v1/dutch-roll/response", {**JET, "ixx": 1e300, "izz": 1e300}),
    ("/v1/dutch-roll/mode-shape", {**JET, "density": 5e-324}),
    ("/v1/dutch-roll/sweep",
     {"aircraft": JET, "parameter": "Cl_pbar", "values": [-0.3, -0.29999999999999]}),
]  # fmt: skip


WAYS = ("own", "negotiated")
"""The picture's own operation, or ``?format=svg`` on the JSON operation."""


async def _svg(path: str, body: dict[str, Any], way: str = "own") -> httpx.Response:
    app = create_app(Settings())
    transport = httpx.ASGITransport(app=app, raise_app_exceptions=False)
    async with httpx.AsyncClient(transport=transport, base_url="http://t") as client:
        if way == "own":
            return await client.post(f"{path}/svg", json=body)
        return await client.post(path, json=body, params={"format": "svg"})


def _answered(response: httpx.Response) -> None:
    kind = response.headers["content-type"]
    if response.status_code == 200:
        assert kind.startswith("image/svg+xml") and response.text.rstrip().endswith("</svg>")
        assert "nan" not in response.text.lower().replace("nano", "")
    else:
        assert 400 <= response.status_code < 500, response.text[:300]
        assert kind == "application/problem+json"


@pytest.mark.parametrize("way", WAYS)
@pytest.mark.parametrize(
    ("path", "body"), CASES, ids=[f"{p}-{k}" for k, (p, _) in enumerate(CASES)]
)
async def test_the_reproductions_are_drawn(path: str, body: dict[str, Any], way: str) -> None:
    response = await _svg(path, body, way)
    assert response.status_code == 200, response.text[:300]
    _answered(response)


def test_a_flat_sweep_says_so() -> None:
    import asyncio

    response = asyncio.run(_svg(*CASES[-1]))
    assert "are one point at this precision" in response.text


_SCALE = st.floats(min_value=-300, max_value=300).map(lambda e: 10.0**e)
_FIELDS = ("density", "ixx", "izz", "airspeed", "span", "wing_area", "weight")


@settings(max_examples=60, deadline=None, derandomize=True, database=None,
          suppress_health_check=list(HealthCheck))  # fmt: skip
@given(
    field=st.sampled_from(_FIELDS),
    scale=_SCALE,
    duration=_SCALE,
    route=st.sampled_from(["response", "mode-shape", "sweep"]),
    width=st.floats(min_value=-16, max_value=2).map(lambda e: 10.0**e),
    way=st.sampled_from(WAYS),
)
def test_any_scale_of_the_inputs_is_drawn_or_refused(
    field: str, scale: float, duration: float, route: str, width: float, way: str
) -> None:
    """Each input scaled by 10^-300 .. 10^300, durations likewise, sweeps 1e-16 .. 100 wide."""
    import asyncio

    ac = {**JET, field: JET[field] * scale}
    if route == "response":
        body: dict[str, Any] = {**ac, "duration_s": duration}
    elif route == "mode-shape":
        body = ac
    else:
        lp = JET["derivatives"]["Cl_pbar"]
        body = {"aircraft": ac, "parameter": "Cl_pbar", "values": [lp, lp + width]}
    _answered(asyncio.run(_svg(f"/v1/dutch-roll/{route}", body, way)))
