"""POST /v1/dutch-roll/uncertainty and /uncertainty/columns: drcore.uncertainty's answer over
HTTP (one aircraft, a fleet of designs each its own single answer with the same seed), the
sample limit (of a fleet, designs times samples), 422s naming the field and the row, no NaN;
and the Python client's twin methods."""

from __future__ import annotations

from typing import Any

import httpx
import numpy as np
import pytest
from numpy.testing import assert_allclose
from pydantic import TypeAdapter

import drcore
from drcore.client import AsyncClient, ProblemError
from service import schemas
from service.config import Settings
from service.main import create_app
from tests.core.test_client import assert_same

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


async def test_a_body_over_the_single_aircraft_limit_is_a_413_unread(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    import orjson

    from service.routes.dutch_roll import SINGLE_AIRCRAFT_BYTES

    body = orjson.dumps({**_body(jet), "name": "x" * SINGLE_AIRCRAFT_BYTES})
    problem = assert_problem(await client.post(PATH, content=body), 413)
    assert f"limit of {SINGLE_AIRCRAFT_BYTES} bytes" in problem["detail"]


# --- a fleet of designs: POST /v1/dutch-roll/uncertainty/columns --------------------------------

COLUMNS_PATH = "/v1/dutch-roll/uncertainty/columns"
CN_RBAR = [-0.2, -0.25, -0.3]
"""Three designs of the jet, each with its own C_n,rbar (Level 2, near the Level 1 boundary
at -0.2225, and Level 1): the probabilities differ across the fleet."""


def _fleet(jet: dict[str, Any], n: int = 3) -> dict[str, Any]:
    flat = {k: v for k, v in jet.items() if k not in ("name", "units", "derivatives")}
    cols: dict[str, Any] = {k: [v] * n for k, v in (flat | jet["derivatives"]).items()}
    cols["Cn_rbar"] = (CN_RBAR * n)[:n]
    return cols


def _row(jet: dict[str, Any], cols: dict[str, Any], d: int) -> dict[str, Any]:
    """Design ``d`` of the columns as a single aircraft."""
    derivs = {k: cols[k][d] for k in jet["derivatives"]}
    return {**jet, **{k: cols[k][d] for k in cols if k not in derivs}, "derivatives": derivs}


def _columns_body(jet: dict[str, Any], **extra: Any) -> dict[str, Any]:
    return {"columns": _fleet(jet), "units": "imperial", "handling_qualities": HQ,
            "uncertain": UNCERTAIN, "samples": 2000, "seed": 3, **extra}  # fmt: skip


def _design(value: Any, d: int) -> Any:
    """Design ``d``'s figures of a fleet's answer, as one aircraft's answer has them."""
    if isinstance(value, dict):
        return {k: _design(v, d) for k, v in value.items()}
    if isinstance(value, list):
        entry = value[d]  # an interval of no valid sample is [null, null], one aircraft's null
        return None if entry == [None, None] else entry
    return value


def _design_answer(fleet: dict[str, Any], d: int) -> dict[str, Any]:
    fleet_wide = ("samples", "seed", "correlation", "interval", "quantiles", "warnings")
    return {k: v if k in fleet_wide else _design(v, d) for k, v in fleet.items()}


@pytest.mark.parametrize(
    "options",
    [
        {},
        {"correlation": {"Cn_beta,Cl_pbar": -0.6}, "methods": ["exact", "improved"]},
        {"uncertain": {"ixx": {"sd_rel": 0.6}, "Cn_rbar": {"sd": 0.05}}, "modes": ["dutch_roll"]},
    ],
    ids=["default", "correlated", "invalid-samples"],
)
async def test_each_design_is_its_single_aircraft_answer_with_the_same_seed(
    client: httpx.AsyncClient, jet: dict[str, Any], options: dict[str, Any]
) -> None:
    """Common random numbers: design d of the fleet is sampled on the seed's normal scores as
    one aircraft is, so its every figure is that aircraft's /uncertainty answer."""
    body = _columns_body(jet, **options)
    response = await client.post(COLUMNS_PATH, json=body)
    assert response.status_code == 200, response.text
    assert "NaN" not in response.text
    fleet = response.json()
    TypeAdapter(schemas.UncertaintyColumnsResult).validate_python(fleet)
    assert len(fleet["standard"]) == len(fleet["invalid_samples"]) == len(CN_RBAR)
    single_options = {k: body[k] for k in ("uncertain", "samples", "seed", "correlation",
                                           "methods", "modes") if k in body}  # fmt: skip
    for d in range(len(CN_RBAR)):
        one = {**_row(jet, body["columns"], d), "handling_qualities": HQ, **single_options}
        single = (await client.post(PATH, json=one)).json()
        single.pop("name"), single.pop("units")
        mine = _design_answer(fleet, d)
        mine["warnings"] = single["warnings"] = None  # the fleet's names its worst design
        assert mine == single, d
    if "ixx" in body["uncertain"]:
        assert min(fleet["invalid_samples"]) > 0
        assert [w["code"] for w in fleet["warnings"]] == ["invalid_samples"]
    # The designs differ: C_n,rbar = -0.3 is more often Level 1 than -0.2.
    p1 = fleet["methods"]["exact"]["dutch_roll"]["p_level"]["1"]
    assert p1[0] < p1[1] < p1[2]


async def test_the_fleet_answer_is_the_librarys(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    response = await client.post(COLUMNS_PATH, json=_columns_body(jet))
    cols = {k: np.array(v) for k, v in _fleet(jet).items()}
    library = drcore.uncertainty(cols, HQ, UNCERTAIN, 2000, 3, units="imperial")
    answer = response.json()
    want = _as_json(library)
    assert answer == want
    p = np.array([answer["methods"]["exact"]["dutch_roll"]["p_level"][k]
                  for k in ("1", "2", "3", "none")])  # fmt: skip
    assert_allclose(p.sum(axis=0), 1.0, rtol=0, atol=1e-12)


def _as_json(value: Any) -> Any:
    """The library's answer as JSON reads it: arrays as lists, NaN as null."""
    if isinstance(value, dict):
        return {k: _as_json(v) for k, v in value.items()}
    if isinstance(value, np.ndarray | list):
        return [_as_json(v) for v in value]
    if isinstance(value, float | np.floating):
        return None if np.isnan(value) else float(value)
    return value.item() if isinstance(value, np.integer) else value


@pytest.mark.parametrize(
    ("change", "loc", "row"),
    [
        ({"span": [120.0, -1.0, 120.0]}, ["body", "columns", "span", 1], 1),
        ({"ixx": [1.0e5, 1.0e5, float("-1e5")]}, ["body", "columns", "ixx", 2], 2),
        ({"ixz": [500.0, 0.0, 500.0]}, ["body", "uncertain", "ixz", "sd_rel", 1], 1),
    ],
    ids=["span", "ixx", "relative-to-zero"],
)
async def test_a_bad_design_is_a_422_naming_its_row(
    client: httpx.AsyncClient,
    jet: dict[str, Any],
    change: dict[str, Any],
    loc: list[Any],
    row: int,
) -> None:
    body = _columns_body(jet, uncertain={**UNCERTAIN, "ixz": {"sd_rel": 0.1}})
    body["columns"] |= change
    problem = assert_problem(await client.post(COLUMNS_PATH, json=body), 422)
    assert locs(problem) == [loc]
    assert f"at index {row}" in problem["detail"]


@pytest.mark.parametrize(
    ("change", "loc"),
    [
        ({"uncertain": {"Cn_beta": {"sd": -1.0}}}, ["body", "uncertain", "Cn_beta", "sd"]),
        ({"correlation": [[1.0, 0.5], [0.4, 1.0]]}, ["body", "correlation"]),
        ({"handling_qualities": None}, ["body", "handling_qualities"]),
        ({"units": "metric"}, ["body", "units"]),
        ({"samples": 0}, ["body", "samples"]),
        ({"aircraft": []}, ["body", "aircraft"]),
    ],
)
async def test_bad_options_of_a_fleet_are_a_422_naming_the_field(
    client: httpx.AsyncClient, jet: dict[str, Any], change: dict[str, Any], loc: list[Any]
) -> None:
    problem = assert_problem(await client.post(COLUMNS_PATH, json=_columns_body(jet, **change)),
                             422)  # fmt: skip
    assert loc in locs(problem), locs(problem)


async def test_designs_times_samples_are_bounded_by_the_sample_limit(
    make_client: ClientFactory, jet: dict[str, Any]
) -> None:
    async with make_client(max_samples=5000, max_batch_items=3) as client:
        # Three designs of 2000 samples: 6000 in all, over 5000 (each design alone is not).
        problem = assert_problem(await client.post(COLUMNS_PATH, json=_columns_body(jet)), 413)
        assert locs(problem) == [["body", "samples"]]
        assert "at most 5000 samples in all" in problem["detail"]
        assert "3 x 2000 = 6000" in problem["detail"]
        ok = await client.post(COLUMNS_PATH, json=_columns_body(jet, samples=1666))
        assert ok.status_code == 200
        # Four designs: over the item limit.
        body = _columns_body(jet, samples=10)
        body["columns"] = _fleet(jet, 4)
        problem = assert_problem(await client.post(COLUMNS_PATH, json=body), 413)
        assert locs(problem) == [["body", "columns"]]
        assert "at most 3 aircraft" in problem["detail"]


async def test_the_client_sends_a_fleet_in_requests_the_server_takes(jet: dict[str, Any]) -> None:
    """Over a server whose sample limit is 1500: the fleet of 5 x 1000 samples is sent one
    design per request (learnt from the first 413), and joined as the library's answer."""
    app = create_app(Settings(max_samples=1500))
    cols = {k: np.array(v) for k, v in _fleet(jet, 5).items()}
    want = drcore.uncertainty(cols, HQ, UNCERTAIN, 1000, 8, units="imperial", methods="exact")
    async with AsyncClient("http://testserver", transport=httpx.ASGITransport(app=app),
                           max_batch_items=2) as remote:  # fmt: skip
        got = await remote.uncertainty(cols, HQ, UNCERTAIN, 1000, 8, units="imperial",
                                       methods="exact")  # fmt: skip
        assert remote.max_samples == 1500
        assert_same(got, want)
        bad = cols | {"span": np.where(np.arange(5) == 3, -1.0, cols["span"])}
        with pytest.raises(ProblemError) as err:
            await remote.uncertainty(bad, HQ, UNCERTAIN, 1000, 8, units="imperial")
        assert err.value.status == 422 and err.value.index == 3
        assert err.value.errors[0]["loc"] == ["body", "columns", "span", 3]
        assert "at index 3 instead" in err.value.detail
        with pytest.raises(drcore.InputError) as raised:
            drcore.uncertainty(bad, HQ, UNCERTAIN, 1000, 8, units="imperial")
        assert raised.value.index == 3
