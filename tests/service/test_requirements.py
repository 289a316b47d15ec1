"""POST /v1/dutch-roll/requirements: the Level boundaries of one aircraft (API.md, "Level
boundaries"), the library's answer; every problem names its field."""

from __future__ import annotations

from typing import Any

import httpx
import pytest

import drcore
from drcore import design

from .helpers import assert_finite, assert_problem, locs

pytestmark = pytest.mark.anyio

PATH = "/v1/dutch-roll/requirements"
HQ = {"class": "III", "category": "B"}


async def post(client: httpx.AsyncClient, body: Any) -> httpx.Response:
    return await client.post(PATH, json=body)


async def test_the_contracts_shape_and_the_librarys_numbers(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    """The answer has API.md's names, with the roll and spiral beside the methods, and is
    drcore.requirements's, number for number."""
    response = await post(client, {**jet, "handling_qualities": HQ})
    assert response.status_code == 200, response.text
    assert response.headers["content-type"] == "application/json"
    got = response.json()
    assert {"name", "units", "standard", "methods", "roll", "spiral"} <= set(got)
    assert got["standard"] == "MIL-F-8785C"
    assert list(got["methods"]) == list(design.DEFAULT_METHODS)
    assert got["parameters"] == list(design.DEFAULT_PARAMETERS)
    for m in got["methods"].values():
        assert list(m["dutch_roll"]) == list(design.DEFAULT_PARAMETERS)
        for entry in m["dutch_roll"].values():
            assert set(entry) == {"value", "level", "better", "worse"}
            for side in ("better", "worse"):
                if entry[side] is not None:
                    assert set(entry[side]) == {"value", "level", "governing"}
                    assert entry[side]["governing"] in design.GOVERNING
    cn = got["methods"]["exact"]["dutch_roll"]["Cn_rbar"]
    assert cn["level"] == 2 and cn["better"]["level"] == 1
    assert cn["better"]["value"] == pytest.approx(-0.2224887, abs=1e-7)
    assert got["methods"]["exact"]["smallest_change"]["input"] == "izz"
    assert got == drcore.requirements(jet, HQ)
    assert_finite(got)


async def test_parameters_and_methods(client: httpx.AsyncClient, light: dict[str, Any]) -> None:
    body = {**light, "handling_qualities": {"class": "I", "category": "B"},
            "parameters": ["Cn_beta", "airspeed"], "methods": ["traditional"]}  # fmt: skip
    response = await post(client, body)
    assert response.status_code == 200, response.text
    got = response.json()
    assert list(got["methods"]) == ["traditional"]
    assert list(got["roll"]) == list(got["spiral"]) == ["Cn_beta", "airspeed"]


@pytest.mark.parametrize(
    ("change", "loc", "said"),
    [
        ({"handling_qualities": None}, ["body", "handling_qualities"], ""),
        ({"parameters": ["Cn_rbarr"]}, ["body", "parameters", 0], "Cn_rbarr"),
        ({"parameters": []}, ["body", "parameters"], ""),
        ({"parameters": ["mass"]}, ["body", "parameters"], "mass"),  # the jet gives weight
        ({"methods": ["exakt"]}, ["body", "methods", 0], "exakt"),
        ({"handling_qualities": {"class": "V", "category": "B"}},
         ["body", "handling_qualities", "class"], "V"),
        ({"span": -1.0}, ["body", "span"], "-1"),
    ],
)  # fmt: skip
async def test_bad_requests_are_422_naming_the_field(
    client: httpx.AsyncClient, jet: dict[str, Any], change: dict[str, Any], loc: list[Any],
    said: str,
) -> None:  # fmt: skip
    body = {**jet, "handling_qualities": HQ, **change}
    if change.get("handling_qualities", 0) is None:
        del body["handling_qualities"]  # missing, not null
    problem = assert_problem(await post(client, body), 422)
    assert loc in locs(problem), problem
    assert said in problem["detail"]


async def test_a_null_handling_qualities_is_refused(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    problem = assert_problem(await post(client, {**jet, "handling_qualities": None}), 422)
    assert ["body", "handling_qualities"] in locs(problem)


async def test_degenerate_input_is_200_with_nulls_never_nan(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    """Directionally unstable, and almost no roll damping: the Levels none or null, every
    number finite (JSON has no NaN: the parse would fail on one)."""
    for derivs in ({"Cn_beta": -0.05}, {"Cl_pbar": -1e-6}, {"Cn_beta": 0.0, "Cl_beta": 0.0}):
        body = {**jet, "derivatives": {**jet["derivatives"], **derivs}, "handling_qualities": HQ}
        response = await post(client, body)
        assert response.status_code == 200, response.text
        assert "NaN" not in response.text and "Infinity" not in response.text
        assert_finite(response.json())


async def test_the_body_is_bounded_as_a_single_aircraft(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    body = {**jet, "handling_qualities": HQ, "name": "x" * 100, "pad": "y" * 70_000}
    assert_problem(await post(client, body), 413)
