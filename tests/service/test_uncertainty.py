"""POST /v1/dutch-roll/uncertainty: drcore.uncertainty's answer over HTTP, the sample limit,
422s naming the field, no NaN; and the Python client's twin methods."""

from __future__ import annotations

from typing import Any

import httpx
import pytest
from pydantic import TypeAdapter

import drcore
from drcore.client import AsyncClient, ProblemError
from service import schemas
from service.main import create_app

from .conftest import ClientFactory
from .helpers import assert_finite, assert_problem, locs

pytestmark = pytest.mark.anyio

PATH = "/v1/dutch-roll/uncertainty"
HQ = {"class": "III", "category": "B"}
UNCERTAIN = {"Cn_beta": {"sd_rel": 0.3}, "Cl_pbar": {"low": -0.5, "high": -0.3}}


def _body(jet: dict[str, Any], **extra: Any) -> dict[str, Any]:
    return {**jet, "handling_qualities": HQ, "uncertain": UNCERTAIN, "samples": 2000,
            "seed": 3, **extra}  # fmt: skip


async def test_the_answer_is_the_librarys(client: httpx.AsyncClient, jet: dict[str, Any]) -> None:
    response = await client.post(PATH, json=_body(jet, correlation={"Cn_beta,Cl_pbar": 0.4}))
    assert response.status_code == 200, response.text
    assert response.headers["content-type"] == "application/json"
    answer = response.json()
    library = drcore.uncertainty(jet, HQ, UNCERTAIN, 2000, 3, correlation={"Cn_beta,Cl_pbar": 0.4})
    assert answer == library
    assert_finite(answer)
    assert list(answer["methods"]) == list(drcore.DEFAULT_METHODS)
    dr = answer["methods"]["exact"]["dutch_roll"]
    assert set(dr["p_level"]) == {"1", "2", "3", "none"}
    assert sum(dr["p_level"].values()) == pytest.approx(1.0, abs=1e-12)
    for key, (lo, hi) in dr["interval_95"].items():
        assert 0.0 <= lo <= dr["p_level"][key] <= hi <= 1.0
    assert set(dr["damping_ratio"]["quantiles"]) == {"0.05", "0.25", "0.5", "0.75", "0.95"}
    assert set(dr["drivers"]) == set(UNCERTAIN)
    assert {"roll", "spiral", "roll_spiral"} <= set(answer)
    TypeAdapter(schemas.UncertaintyResult).validate_python(answer)


async def test_methods_modes_and_a_matrix_correlation(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    body = _body(jet, methods=["improved"], modes=["dutch_roll"],
                 correlation=[[1.0, -0.3], [-0.3, 1.0]])  # fmt: skip
    answer = (await client.post(PATH, json=body)).json()
    assert list(answer["methods"]) == ["improved"]
    assert not {"roll", "spiral", "roll_spiral"} & set(answer)
    assert answer["correlation"] == [[1.0, -0.3], [-0.3, 1.0]]
    assert answer["methods"]["improved"]["dutch_roll"]["first_order"] is not None


async def test_without_a_seed_one_is_drawn_and_echoed(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    body = _body(jet, samples=300)
    del body["seed"]
    first = (await client.post(PATH, json=body)).json()
    again = (await client.post(PATH, json={**body, "seed": first["seed"]})).json()
    assert first == again


async def test_samples_over_the_limit_are_a_413_naming_samples(
    make_client: ClientFactory, jet: dict[str, Any]
) -> None:
    async with make_client(max_samples=1000) as client:
        problem = assert_problem(await client.post(PATH, json=_body(jet, samples=1001)), 413)
        assert locs(problem) == [["body", "samples"]]
        assert "at most 1000 samples" in problem["detail"]
        # The default, 100,000, is over this limit too.
        body = _body(jet)
        del body["samples"]
        assert_problem(await client.post(PATH, json=body), 413)
        assert (await client.post(PATH, json=_body(jet, samples=1000))).status_code == 200


@pytest.mark.parametrize(
    ("change", "loc"),
    [
        ({"uncertain": {"Cn_beta": {"sd": -1.0}}}, ["body", "uncertain", "Cn_beta", "sd"]),
        ({"uncertain": {"Cn_beta": {"sd": 0.1, "low": 0.0}}}, ["body", "uncertain", "Cn_beta"]),
        (
            {"uncertain": {"Cn_beta": {"low": 0.2, "high": 0.1}}},
            ["body", "uncertain", "Cn_beta", "high"],
        ),
        ({"uncertain": {"Cn_beta": {"spread": 0.1}}}, ["body", "uncertain", "Cn_beta", "spread"]),
        ({"uncertain": {"mass": {"sd": 1.0}}}, ["body", "uncertain", "mass"]),
        ({"uncertain": {"Cn_da": {"sd": 0.01}}}, ["body", "uncertain", "Cn_da", "[key]"]),
        ({"uncertain": {"ixz": {"sd_rel": 0.1}}}, ["body", "uncertain", "ixz", "sd_rel"]),
        ({"uncertain": {}}, ["body", "uncertain"]),
        ({"correlation": [[1.0, 0.5], [0.4, 1.0]]}, ["body", "correlation"]),
        ({"correlation": [[1.0, 0.5, 0.0], [0.5, 1.0, 0.0]]}, ["body", "correlation"]),
        ({"correlation": {"Cn_beta,Cn_rbar": 0.5}}, ["body", "correlation", "Cn_beta,Cn_rbar"]),
        (
            {"correlation": {"Cn_beta,Cl_pbar": 1.5}},
            ["body", "correlation", "dict[constrained-str,constrained-float]", "Cn_beta,Cl_pbar"],
        ),
        (
            {"correlation": {"Cn_beta\n  ,Cl_pbar": 0.5}},
            [
                "body",
                "correlation",
                "dict[constrained-str,constrained-float]",
                "Cn_beta\n  ,Cl_pbar",
                "[key]",
            ],
        ),
        ({"samples": 0}, ["body", "samples"]),
        ({"samples": "many"}, ["body", "samples"]),
        ({"seed": -1}, ["body", "seed"]),
        ({"modes": ["dutch"]}, ["body", "modes", 0]),
        ({"handling_qualities": None}, ["body", "handling_qualities"]),
    ],
)
async def test_bad_input_is_a_422_naming_the_field(
    client: httpx.AsyncClient, jet: dict[str, Any], change: dict[str, Any], loc: list[Any]
) -> None:
    problem = assert_problem(await client.post(PATH, json=_body(jet, **change)), 422)
    assert loc in locs(problem), locs(problem)


async def test_a_matrix_that_is_not_positive_semi_definite_is_a_422(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    uncertain = {"Cn_beta": {"sd_rel": 0.1}, "Cn_rbar": {"sd_rel": 0.1}, "Cl_pbar": {"sd": 0.01}}
    bad = [[1.0, 0.9, -0.9], [0.9, 1.0, 0.9], [-0.9, 0.9, 1.0]]
    problem = assert_problem(
        await client.post(PATH, json=_body(jet, uncertain=uncertain, correlation=bad)), 422
    )
    assert locs(problem) == [["body", "correlation"]]
    assert "positive semi-definite" in problem["detail"]


async def test_no_nan_when_every_sample_is_invalid(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    body = _body(jet, uncertain={"ixx": {"low": -2.0, "high": -1.0}}, samples=20)
    response = await client.post(PATH, json=body)
    assert response.status_code == 200
    assert "NaN" not in response.text
    answer = response.json()
    assert answer["invalid_samples"] == 20
    assert answer["methods"]["exact"]["dutch_roll"]["p_level"]["1"] is None
    assert [w["code"] for w in answer["warnings"]] == ["invalid_samples"]
    TypeAdapter(schemas.UncertaintyResult).validate_python(answer)


async def test_the_client_twins(jet: dict[str, Any]) -> None:
    app = create_app()
    transport = httpx.ASGITransport(app=app)
    async with AsyncClient("http://testserver", transport=transport) as remote:
        got = await remote.uncertainty(jet, HQ, UNCERTAIN, samples=500, seed=1, methods=["exact"])
        assert got == drcore.uncertainty(jet, HQ, UNCERTAIN, 500, 1, methods=["exact"])
        with pytest.raises(ProblemError) as err:
            await remote.uncertainty(jet, HQ, {"Cn_beta": {"sd": -1.0}}, samples=10)
        assert err.value.status == 422
        assert err.value.errors[0]["loc"] == ["body", "uncertain", "Cn_beta", "sd"]
        with pytest.raises(drcore.InputError) as refused:  # columns of designs: in process only
            await remote.uncertainty({"span": [1.0]}, HQ, UNCERTAIN, units="imperial")
        assert refused.value.param == "units"


async def test_a_body_over_the_single_aircraft_limit_is_a_413_unread(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    import orjson

    from service.routes.dutch_roll import SINGLE_AIRCRAFT_BYTES

    body = orjson.dumps({**_body(jet), "name": "x" * SINGLE_AIRCRAFT_BYTES})
    problem = assert_problem(await client.post(PATH, content=body), 413)
    assert f"limit of {SINGLE_AIRCRAFT_BYTES} bytes" in problem["detail"]
