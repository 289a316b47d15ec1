"""POST /v1/dutch-roll/batch: rows in order with per-item errors, and the columnar form."""

from __future__ import annotations

import copy
from typing import Any

import httpx
import pytest

import drcore
from drcore.physics.sensitivity import QUANTITIES
from drcore.report.encoded import encode

from .conftest import ClientFactory
from .helpers import assert_close, assert_finite, assert_problem, assert_problem_body, locs

pytestmark = pytest.mark.anyio


def columns_of(rows: list[dict[str, Any]]) -> dict[str, list[Any]]:
    flat = [
        {k: v for k, v in r.items() if k not in ("name", "units", "derivatives")} | r["derivatives"]
        for r in rows
    ]
    return {k: [f[k] for f in flat] for k in flat[0]}


async def batch(client: httpx.AsyncClient, body: Any) -> dict[str, Any]:
    response = await client.post("/v1/dutch-roll/batch", json=body)
    assert response.status_code == 200, response.text
    assert response.headers["content-type"] == "application/json"
    return response.json()


async def test_results_in_order_equal_single_evaluations(
    client: httpx.AsyncClient, jet: dict[str, Any], light: dict[str, Any]
) -> None:
    doubled = {**jet, "ixx": 2 * jet["ixx"], "name": "doubled"}
    rows = [light, jet, doubled, light]
    results = (await batch(client, {"aircraft": rows}))["results"]
    assert [r["name"] for r in results] == [r["name"] for r in rows]
    for row, result in zip(rows, results, strict=True):
        single = (await client.post("/v1/dutch-roll", json=row)).json()
        assert_close(result, single)
    exact = results[2]["methods"]["exact"]["eigenvalue"]
    assert exact["re"] == pytest.approx(-0.00839, abs=1e-4)
    assert exact["im"] == pytest.approx(0.11090, abs=1e-4)
    assert_finite(results)


async def test_an_invalid_item_fails_alone(
    client: httpx.AsyncClient, jet: dict[str, Any], light: dict[str, Any]
) -> None:
    bad_span = {**jet, "span": -1}
    too_high = {k: v for k, v in light.items() if k != "density"} | {"altitude": 1e7}
    nan_text = httpx.Request("POST", "/", json={"aircraft": [jet, {**jet, "span": 1.25}]}).content
    rows: list[Any] = [jet, bad_span, 42, light, too_high, {**jet, "mass": 1.0}]
    results = (await batch(client, {"aircraft": rows}))["results"]
    assert "methods" in results[0] and "methods" in results[3]
    for i in (1, 2, 4, 5):
        assert set(results[i]) == {"error"}
        assert_problem_body(results[i]["error"], 422)
        assert all(loc[:3] == ["body", "aircraft", i] for loc in locs(results[i]["error"]))
    assert locs(results[1]["error"]) == [["body", "aircraft", 1, "span"]]
    assert locs(results[2]["error"]) == [["body", "aircraft", 2]]
    assert locs(results[4]["error"]) == [["body", "aircraft", 4, "altitude"]]  # drcore's check
    assert "at index 4" in results[4]["error"]["detail"]
    assert locs(results[5]["error"]) == [
        ["body", "aircraft", 5, "weight"],
        ["body", "aircraft", 5, "mass"],
    ]

    response = await client.post("/v1/dutch-roll/batch", content=nan_text.replace(b"1.25", b"NaN"))
    results = response.json()["results"]
    assert "methods" in results[0]
    assert locs(results[1]["error"]) == [["body", "aircraft", 1, "span"]]


async def test_valid_items_go_through_one_vectorized_call(
    client: httpx.AsyncClient,
    jet: dict[str, Any],
    light: dict[str, Any],
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    calls: list[int] = []
    real = drcore.evaluate_batch_blocks

    def counting(aircraft: Any, *args: Any, **kwargs: Any) -> Any:
        calls.append(len(aircraft))
        return real(aircraft, *args, **kwargs)

    def forbidden(*args: Any, **kwargs: Any) -> Any:
        raise AssertionError("the batch route must not loop over single evaluations")

    monkeypatch.setattr(drcore, "evaluate_batch_blocks", counting)
    monkeypatch.setattr(drcore, "evaluate_batch", forbidden)
    monkeypatch.setattr(drcore, "evaluate", forbidden)
    rows = [jet, light, {**jet, "span": 0}] * 5
    results = (await batch(client, {"aircraft": rows}))["results"]
    assert calls == [10]  # the schema refuses the five, drcore solves the rest at once
    assert ["error" in r for r in results] == [False, False, True] * 5


async def test_methods_apply_to_every_item(
    client: httpx.AsyncClient, jet: dict[str, Any], light: dict[str, Any]
) -> None:
    results = (await batch(client, {"aircraft": [jet, light], "methods": ["full"]}))["results"]
    assert [list(r["methods"]) for r in results] == [["full"], ["full"]]


async def test_items_may_mix_units_and_forms(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    by_altitude = {k: v for k, v in jet.items() if k != "density"} | {"altitude": 35000.0}
    si = copy.deepcopy(jet) | {"units": "si", "span": 36.576, "wing_area": 185.806}
    results = (await batch(client, {"aircraft": [jet, by_altitude, si]}))["results"]
    assert all("methods" in r for r in results)
    a, b = (r["methods"]["exact"]["eigenvalue"] for r in results[:2])
    assert a["re"] == pytest.approx(b["re"], abs=1e-4)


async def test_an_empty_batch(client: httpx.AsyncClient) -> None:
    assert await batch(client, {"aircraft": []}) == {"results": []}


async def test_batch_limit(make_client: ClientFactory, jet: dict[str, Any]) -> None:
    async with make_client(max_batch_items=3) as client:
        assert len((await batch(client, {"aircraft": [jet] * 3}))["results"]) == 3
        response = await client.post("/v1/dutch-roll/batch", json={"aircraft": [jet] * 4})
        problem = assert_problem(response, 413)
        assert locs(problem) == [["body", "aircraft"]]
        assert "at most 3" in problem["detail"]
        columns = {"columns": columns_of([jet] * 4), "units": "imperial"}
        response = await client.post("/v1/dutch-roll/batch", json=columns)
        assert locs(assert_problem(response, 413)) == [["body", "columns"]]


@pytest.mark.parametrize(
    ("body", "loc"),
    [
        ({}, ["body"]),
        ({"aircraft": [], "columns": {}, "units": "si"}, ["body"]),
        ({"aircraft": {}}, ["body", "aircraft"]),
        ({"aircraft": [], "units": "si"}, ["body", "units"]),
        ({"aircraft": [], "methods": ["nope"]}, ["body", "methods", 0]),
        ({"aircraft": [], "extra": 1}, ["body", "extra"]),
    ],
)
async def test_bad_envelopes(client: httpx.AsyncClient, body: Any, loc: list[Any]) -> None:
    response = await client.post("/v1/dutch-roll/batch", json=body)
    assert loc in locs(assert_problem(response, 422))


async def test_columns_answer_in_columns(
    client: httpx.AsyncClient, jet: dict[str, Any], light: dict[str, Any]
) -> None:
    doubled = {**jet, "ixx": 2 * jet["ixx"]}
    rows = [jet, light, doubled]
    body = {"columns": columns_of(rows), "units": "imperial"}
    out = (await batch(client, body))["columns"]
    assert list(out) == ["exact", "traditional", "improved"]
    ev = out["exact"]["eigenvalue"]
    assert ev["re"] == pytest.approx([-0.00964, -0.04498, -0.00839], abs=1e-4)
    assert ev["im"] == pytest.approx([0.11129, 0.21791, 0.11090], abs=1e-4)
    assert out["improved"]["eigenvalue"]["re"][0] == pytest.approx(-0.00957, abs=1e-4)
    assert out["exact"]["time_to_double_s"] == [None, None, None]  # masked: all damped
    assert out["exact"]["oscillatory"] == [True, True, True]
    assert set(out["exact"]["eigenvector_phi"]) == {"re", "im"}
    assert_finite(out)

    rows_out = (await batch(client, {"aircraft": rows}))["results"]
    for i, row in enumerate(rows_out):
        for method, result in row["methods"].items():
            assert out[method]["damping_ratio"][i] == pytest.approx(result["damping_ratio"])


async def test_columns_mask_is_null(client: httpx.AsyncClient, jet: dict[str, Any]) -> None:
    cols = columns_of([jet, jet])
    cols["Cl_pbar"] = [-0.312, 0.0]
    out = (await batch(client, {"columns": cols, "units": "imperial"}))["columns"]
    improved = out["improved"]
    assert improved["evaluable"] == [True, False]
    assert improved["eigenvalue"]["re"][1] is None and improved["eigenvalue"]["im"][1] is None
    assert improved["damping_rate_per_s"][1] is None
    assert improved["damping_rate_per_s"][0] is not None
    assert out["exact"]["eigenvalue"]["re"][1] is not None


@pytest.mark.parametrize(
    ("change", "status", "loc"),
    [
        ({"span": [120.0]}, 422, ["body", "columns", "span"]),
        ({"span": ...}, 422, ["body", "columns", "span"]),
        ({"span": [120.0, True]}, 422, ["body", "columns", "span", 1]),
        ({"Cl_pbar": "x"}, 422, ["body", "columns", "Cl_pbar"]),
        ({"mass": [1.0, 1.0]}, 422, ["body", "columns", "mass"]),
        ({"density": ...}, 422, ["body", "columns", "altitude"]),
        ({"colour": [1, 2]}, 422, ["body", "columns", "colour"]),
    ],
)
async def test_bad_columns(
    client: httpx.AsyncClient, jet: dict[str, Any], change: dict[str, Any], status: int, loc: Any
) -> None:
    cols = columns_of([jet, jet])
    for key, value in change.items():
        if value is ...:
            cols.pop(key)
        else:
            cols[key] = value
    response = await client.post(
        "/v1/dutch-roll/batch", json={"columns": cols, "units": "imperial"}
    )
    assert loc in locs(assert_problem(response, status))


@pytest.mark.parametrize(
    ("change", "loc"),
    [
        ({"span": [120.0, -1.0]}, ["body", "columns", "span", 1]),
        ({"density": ..., "altitude": [0.0, 1e7]}, ["body", "columns", "altitude", 1]),
        ({"weight": [1.0, 1e300], "gravity": 1e-300}, ["body", "columns", "weight", 1]),
    ],
)
async def test_a_bad_row_gets_nulls_and_a_row_error(
    client: httpx.AsyncClient, jet: dict[str, Any], change: dict[str, Any], loc: Any
) -> None:
    """A row drcore refuses is null in every column and listed in row_errors; the other rows
    are answered, and the keys are those of a clean answer."""
    cols = columns_of([jet, jet])
    clean = (await client.post("/v1/dutch-roll/batch",
                               json={"columns": cols, "units": "imperial"})).json()  # fmt: skip
    for key, value in change.items():
        if value is ...:
            cols.pop(key)
        else:
            cols[key] = value
    response = await client.post(
        "/v1/dutch-roll/batch", json={"columns": cols, "units": "imperial"}
    )
    assert response.status_code == 200, response.text
    body = response.json()
    [err] = body["row_errors"]
    assert err["row"] == 1 and err["loc"] == loc and err["msg"].startswith("Parameter '")
    assert clean["row_errors"] == []
    assert {g: list(c) for g, c in body["columns"].items()} == {
        g: list(c) for g, c in clean["columns"].items()
    }
    for group in (*body["columns"].values(), body["other_modes"], body["ratios"]):
        for col in group.values():
            for values in col.values() if isinstance(col, dict) else [col]:
                assert values[1] is None
    assert body["columns"]["exact"]["evaluable"][0] is True


async def test_columns_with_nan_and_without_units(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    cols = columns_of([jet, jet])
    response = await client.post("/v1/dutch-roll/batch", json={"columns": cols})
    assert ["body", "units"] in locs(assert_problem(response, 422))
    cols["span"] = [120.0, 0.125]
    content = httpx.Request("POST", "/", json={"columns": cols, "units": "si"}).content
    response = await client.post(
        "/v1/dutch-roll/batch", content=content.replace(b"0.125", b"Infinity")
    )
    assert locs(assert_problem(response, 422)) == [["body", "columns", "span", 1]]


@pytest.mark.parametrize("n", [20, 1000, 1001, 2300])
async def test_large_batches_stream_small_ones_are_sent_whole(
    client: httpx.AsyncClient, jet: dict[str, Any], light: dict[str, Any], n: int
) -> None:
    """Above ``BLOCK`` aircraft the answer is streamed a block at a time (no
    Content-Length); either way the same results, errors in their places."""
    from service.routes.dutch_roll import BLOCK

    rows: list[Any] = [
        {**(jet if i % 2 else light), "ixx": (jet if i % 2 else light)["ixx"] * (1 + i / n)}
        for i in range(n)
    ]
    bad = sorted({0, n // 2, n // 2 + 1, n - 1})
    for i in bad:
        rows[i] = {**rows[i], "span": -1}
    response = await client.post("/v1/dutch-roll/batch", json={"aircraft": rows})
    assert response.status_code == 200
    assert ("content-length" in response.headers) == (n <= BLOCK)
    results = response.json()["results"]
    assert len(results) == n
    assert [i for i, r in enumerate(results) if "error" in r] == bad
    ref = drcore.evaluate_batch([r for i, r in enumerate(rows) if i not in bad])
    good = [r for i, r in enumerate(results) if i not in bad]
    for got, want in zip(good[:: max(1, n // 50)], ref[:: max(1, n // 50)], strict=True):
        assert_close(got, want)


async def test_a_batch_item_is_the_single_answer_to_the_byte(client: httpx.AsyncClient) -> None:
    """POST /v1/dutch-roll and the same aircraft as a batch item give the same JSON: one path."""
    from tests.core.reference import random_columns, row

    cols = random_columns(40, seed=11)
    items = [row(cols, i) for i in range(40)]
    results = (await batch(client, {"aircraft": items, "methods": list(drcore.METHODS)}))["results"]
    for i in range(0, 40, 5):
        single = await client.post("/v1/dutch-roll", json={**items[i], "methods": drcore.METHODS})
        assert single.status_code == 200
        assert single.json() == results[i]
        assert single.content == encode(results[i])  # the item's text, key order and digits


@pytest.mark.parametrize(
    "bad",
    [{"span": [120.0]}, {"span": {"b": 120.0}}, {"ixx": 10**400}, {"span": "wide"},
     {"span": None}, {"derivatives": {"Cl_pbar": [1.0]}}],
    ids=["array", "object", "huge-int", "string", "null", "nested-array"],
)  # fmt: skip
async def test_every_kind_of_bad_value_fails_only_its_own_item(
    client: httpx.AsyncClient, jet: dict[str, Any], bad: dict[str, Any]
) -> None:
    """The schema reads each aircraft: a bad value is that item's problem, located at its
    index, and quotes nothing of the other aircraft."""
    spoilt = copy.deepcopy(jet)
    for key, value in bad.items():
        if key == "derivatives":
            spoilt["derivatives"].update(value)
        else:
            spoilt[key] = value
    other = {**jet, "name": "the other aircraft"}
    import json as _json

    body = _json.dumps({"aircraft": [other, spoilt, other]})
    response = await client.post(
        "/v1/dutch-roll/batch", content=body, headers={"content-type": "application/json"}
    )
    assert response.status_code == 200
    results = response.json()["results"]
    assert "methods" in results[0] and "methods" in results[2]
    problem = results[1]["error"]
    assert problem["status"] == 422
    assert all(loc[:3] == ["body", "aircraft", 1] for loc in locs(problem))
    assert "the other aircraft" not in _json.dumps(problem)


async def test_fields_on_both_batch_forms(client: httpx.AsyncClient, jet: dict[str, Any]) -> None:
    fields = ["damping_ratio", "natural_frequency_rad_s", "eigenvalue"]
    rows = await client.post("/v1/dutch-roll/batch", json={"aircraft": [jet], "fields": fields})
    [rep] = rows.json()["results"]
    assert set(rep) == {"name", "units", "methods"}
    assert all(set(r) == set(fields) for r in rep["methods"].values())
    cols = await client.post(
        "/v1/dutch-roll/batch",
        json={"columns": columns_of([jet, jet]), "units": "imperial", "fields": fields},
    )
    body = cols.json()
    assert set(body) == {"columns", "row_errors"}
    assert all(set(c) == set(fields) for c in body["columns"].values())
    assert body["columns"]["exact"]["damping_ratio"][0] == rep["methods"]["exact"]["damping_ratio"]


async def test_a_scalar_column_broadcasts(client: httpx.AsyncClient, jet: dict[str, Any]) -> None:
    cols = columns_of([jet, jet])
    cols["span"] = jet["span"]
    response = await client.post(
        "/v1/dutch-roll/batch", json={"columns": cols, "units": "imperial"}
    )
    assert response.status_code == 200, response.text
    assert len(response.json()["columns"]["exact"]["damping_ratio"]) == 2


_JACOBIAN = ["Cn_beta", "ixx", "airspeed"]


@pytest.mark.parametrize(
    "name",
    [
        "d_damping_ratio_d_ixx",
        "d_damping_rate_per_s_d_Cn_beta",
        "d_natural_frequency_rad_s_d_airspeed",
    ],
)
async def test_fields_narrow_the_jacobian_to_one_column(
    client: httpx.AsyncClient, jet: dict[str, Any], light: dict[str, Any], name: str
) -> None:
    """A d_<quantity>_d_<input> column named in ``fields`` is the one column of each method
    that has one, its values those of the unnarrowed answer (bit for bit: one computation),
    and those equal the sensitivity operation's (an independent route through drcore's
    per-aircraft sensitivity)."""
    body = {"columns": columns_of([jet, light]), "units": "imperial", "jacobian": _JACOBIAN}
    whole = await batch(client, body)
    narrow = await batch(client, {**body, "fields": [name]})
    assert set(narrow) == {"columns", "row_errors"}
    assert set(narrow["columns"]) == set(whole["columns"]) == {"exact", "traditional", "improved"}
    assert narrow["columns"]["traditional"] == {}
    quantity, _, parameter = name[2:].rpartition("_d_")
    for method in ("exact", "improved"):
        assert narrow["columns"][method] == {name: whole["columns"][method][name]}
        for i, aircraft in enumerate((jet, light)):
            sens = await client.post(
                "/v1/dutch-roll/sensitivity", json={**aircraft, "parameters": [parameter]}
            )
            want = sens.json()["methods"][method][quantity][parameter]
            assert narrow["columns"][method][name][i] == pytest.approx(want, rel=1e-12, abs=0)


async def test_fields_naming_no_jacobian_column_keep_them_all(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    # The narrowing of the other columns leaves the jacobian whole, as before d_ names were
    # accepted in fields (drcore.Client reads a jacobian so).
    body = {"columns": columns_of([jet]), "units": "imperial", "jacobian": ["ixx"]}
    got = await batch(client, {**body, "fields": ["damping_ratio", "d_damping_ratio_d_ixx"]})
    assert list(got["columns"]["exact"]) == ["damping_ratio", "d_damping_ratio_d_ixx"]
    got = await batch(client, {**body, "fields": ["damping_ratio"]})
    assert list(got["columns"]["exact"]) == ["damping_ratio", *(f"d_{q}_d_ixx" for q in QUANTITIES)]


@pytest.mark.parametrize(
    ("fields", "jacobian", "loc", "said"),
    [
        (["d_damping_ratio_d_chord"], ["ixx"], ["body", "fields", 0], "d_damping_ratio_d_chord"),
        (["damping_ratio", "d_zeta_d_ixx"], ["ixx"], ["body", "fields", 1], "d_zeta_d_ixx"),
        (["d_damping_ratio_d_span"], ["ixx"], ["body", "fields"], "'jacobian' lists ixx"),
        (["d_damping_ratio_d_ixx"], None, ["body", "fields"], "'jacobian' is not given"),
    ],
)
async def test_an_unknown_or_unasked_jacobian_column_is_refused(
    client: httpx.AsyncClient,
    jet: dict[str, Any],
    fields: list[str],
    jacobian: list[str] | None,
    loc: list[Any],
    said: str,
) -> None:
    body: dict[str, Any] = {"columns": columns_of([jet]), "units": "imperial", "fields": fields}
    if jacobian is not None:
        body["jacobian"] = jacobian
    problem = assert_problem(await client.post("/v1/dutch-roll/batch", json=body), 422)
    assert locs(problem) == [loc]
    assert said in problem["errors"][0]["msg"], problem


async def test_a_jacobian_column_in_the_rows_form_is_refused(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    body = {"aircraft": [jet], "fields": ["damping_ratio", "d_damping_ratio_d_ixx"]}
    problem = assert_problem(await client.post("/v1/dutch-roll/batch", json=body), 422)
    assert locs(problem) == [["body", "fields", 1]]
    assert "'d_damping_ratio_d_ixx' is a column of the columnar form" in problem["errors"][0]["msg"]
