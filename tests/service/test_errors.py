"""Every error class of the contract: a 4xx problem+json naming each bad field, never a 500
and never a trace (and an unexpected failure a bare 500 problem, logged)."""

from __future__ import annotations

import copy
import logging
from collections.abc import AsyncIterator
from typing import Any

import httpx
import pytest

import drcore
from service.config import Settings
from service.main import create_app

from .conftest import ClientFactory
from .helpers import assert_problem, locs

pytestmark = pytest.mark.anyio


def with_(aircraft: dict[str, Any], **changes: Any) -> dict[str, Any]:
    """A copy of ``aircraft`` with fields set, or removed where the value is ``...``."""
    out = copy.deepcopy(aircraft)
    for key, value in changes.items():
        target = out["derivatives"] if key in out["derivatives"] else out
        if value is ...:
            target.pop(key)
        else:
            target[key] = value
    return out


async def post(client: httpx.AsyncClient, body: Any) -> httpx.Response:
    return await client.post("/v1/dutch-roll", json=body)


@pytest.mark.parametrize("literal", ["NaN", "Infinity", "-Infinity", "1e400"])
async def test_non_finite_numbers(
    client: httpx.AsyncClient, jet: dict[str, Any], literal: str
) -> None:
    text = httpx.Request("POST", "/", json=with_(jet, span=12345.5)).content.decode()
    body = text.replace("12345.5", literal)
    problem = assert_problem(await client.post("/v1/dutch-roll", content=body), 422)
    assert locs(problem) == [["body", "span"]]
    assert "finite" in problem["errors"][0]["msg"]


async def test_non_finite_derivative(client: httpx.AsyncClient, jet: dict[str, Any]) -> None:
    text = httpx.Request("POST", "/", json=with_(jet, Cl_pbar=-0.3125)).content.decode()
    response = await client.post("/v1/dutch-roll", content=text.replace("-0.3125", "NaN"))
    assert locs(assert_problem(response, 422)) == [["body", "derivatives", "Cl_pbar"]]


@pytest.mark.parametrize(
    ("field", "loc", "says"),
    [
        ("span", ["body", "span"], "Field required"),
        ("units", ["body", "units"], "Field required"),
        ("derivatives", ["body", "derivatives"], "Field required"),
        # By its name or its AVL alias: drcore's rule, in drcore's words.
        ("Cn_beta", ["body", "derivatives", "Cn_beta"],
         "Parameter 'Cn_beta' must be present (a finite number); got nothing instead."),
    ],
)  # fmt: skip
async def test_missing_field(
    client: httpx.AsyncClient, jet: dict[str, Any], field: str, loc: list[str], says: str
) -> None:
    problem = assert_problem(await post(client, with_(jet, **{field: ...})), 422)
    assert locs(problem) == [loc]
    assert problem["errors"][0]["msg"] == says


async def test_optional_fields_may_be_left_out(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    response = await post(client, with_(jet, name=..., CY_pbar=...))
    assert response.status_code == 200, response.text


async def test_unknown_fields(client: httpx.AsyncClient, jet: dict[str, Any]) -> None:
    body = with_(jet, colour="red")
    body["derivatives"]["Cl_delta_a"] = 0.1
    problem = assert_problem(await post(client, body), 422)
    assert sorted(map(str, locs(problem))) == sorted(
        map(str, [["body", "colour"], ["body", "derivatives", "Cl_delta_a"]])
    )
    assert all("Unknown field" in e["msg"] for e in problem["errors"])


async def test_an_unknown_field_names_the_nearest(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    body = with_(jet, airsped=1.0)
    body["derivatives"]["Cn_rbr"] = 0.1
    problem = assert_problem(await post(client, body), 422)
    msgs = {str(e["loc"][-1]): e["msg"] for e in problem["errors"]}
    assert "did you mean 'airspeed'?" in msgs["airsped"]
    assert "did you mean 'Cn_rbar'?" in msgs["Cn_rbr"]


@pytest.mark.parametrize(
    ("value", "says"), [(True, "boolean"), (False, "boolean"), ("120", "string"), (None, "null")]
)
async def test_a_boolean_string_or_null_is_not_a_number(
    client: httpx.AsyncClient, jet: dict[str, Any], value: Any, says: str
) -> None:
    problem = assert_problem(await post(client, with_(jet, span=value)), 422)
    assert locs(problem) == [["body", "span"]]
    assert says in problem["errors"][0]["msg"]


async def test_a_boolean_derivative_is_not_a_number(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    problem = assert_problem(await post(client, with_(jet, Cl_beta=True)), 422)
    assert locs(problem) == [["body", "derivatives", "Cl_beta"]]


async def test_a_huge_integer_is_refused(client: httpx.AsyncClient, jet: dict[str, Any]) -> None:
    text = httpx.Request("POST", "/", json=with_(jet, span=12345)).content.decode()
    response = await client.post("/v1/dutch-roll", content=text.replace("12345", "9" * 400))
    assert locs(assert_problem(response, 422)) == [["body", "span"]]


@pytest.mark.parametrize("units", ["metric", "SI", "", 1])
async def test_wrong_units(client: httpx.AsyncClient, jet: dict[str, Any], units: Any) -> None:
    problem = assert_problem(await post(client, with_(jet, units=units)), 422)
    assert locs(problem) == [["body", "units"]]
    assert "'imperial' or 'si'" in problem["errors"][0]["msg"]


@pytest.mark.parametrize(
    "field", ["wing_area", "span", "weight", "ixx", "izz", "airspeed", "density", "gravity"]
)
@pytest.mark.parametrize("value", [0, -1.5])
async def test_zero_or_negative_sizes(
    client: httpx.AsyncClient, jet: dict[str, Any], field: str, value: float
) -> None:
    problem = assert_problem(await post(client, with_(jet, **{field: value})), 422)
    assert locs(problem) == [["body", field]]
    assert "greater than 0" in problem["errors"][0]["msg"]


async def test_zero_mass(client: httpx.AsyncClient, jet: dict[str, Any]) -> None:
    problem = assert_problem(await post(client, with_(jet, weight=..., mass=0)), 422)
    assert locs(problem) == [["body", "mass"]]


@pytest.mark.parametrize(
    ("changes", "pair", "says"),
    [
        ({"mass": 3900.0}, ("weight", "mass"), "got both"),
        ({"weight": ...}, ("weight", "mass"), "got neither"),
        ({"altitude": 35000.0}, ("density", "altitude"), "got both"),
        ({"density": ...}, ("density", "altitude"), "got neither"),
    ],
)
async def test_exactly_one_of_weight_mass_and_density_altitude(
    client: httpx.AsyncClient,
    jet: dict[str, Any],
    changes: dict[str, Any],
    pair: tuple[str, str],
    says: str,
) -> None:
    problem = assert_problem(await post(client, with_(jet, **changes)), 422)
    assert locs(problem) == [["body", pair[0]], ["body", pair[1]]]
    for error in problem["errors"]:
        assert f"'{pair[0]}'" in error["msg"] and f"'{pair[1]}'" in error["msg"]
        assert says in error["msg"]


async def test_drcore_domain_errors_map_to_422_at_their_field(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    body = with_(jet, density=..., altitude=400000.0)
    problem = assert_problem(await post(client, body), 422)
    assert locs(problem) == [["body", "altitude"]]
    assert "altitude" in problem["errors"][0]["msg"]
    problem = assert_problem(await post(client, with_(jet, ixz=1e6)), 422)
    assert locs(problem) == [["body", "ixz"]]


@pytest.mark.parametrize("methods", [["bogus"], [], "exact", [1]])
async def test_bad_methods(client: httpx.AsyncClient, jet: dict[str, Any], methods: Any) -> None:
    problem = assert_problem(await post(client, {**jet, "methods": methods}), 422)
    assert all(loc[:2] == ["body", "methods"] for loc in locs(problem))


@pytest.mark.parametrize("path", ["/v1/dutch-roll", "/v1/dutch-roll/batch", "/v1/dutch-roll/sweep"])
@pytest.mark.parametrize("body", [b"", b"{", b'{"units": "si",}', b"\xff\xfe", b"{'a': 1}"])
async def test_malformed_json(client: httpx.AsyncClient, path: str, body: bytes) -> None:
    problem = assert_problem(await client.post(path, content=body), 422)
    assert problem["type"].endswith("malformed-json")
    assert locs(problem) == [["body"]]


@pytest.mark.parametrize("body", [[], 3, "aircraft", None])
async def test_a_body_that_is_not_an_object(client: httpx.AsyncClient, body: Any) -> None:
    problem = assert_problem(await post(client, body), 422)
    assert locs(problem) == [["body"]]


async def body_chunks(total: int, chunk: int, sent: list[int]) -> AsyncIterator[bytes]:
    """``total`` bytes of body in ``chunk``-sized pieces, counting what was taken in ``sent``."""
    while sum(sent) < total:
        sent.append(chunk)
        yield b" " * chunk


@pytest.mark.parametrize("path", ["/v1/dutch-roll", "/v1/dutch-roll/batch", "/v1/dutch-roll/sweep"])
async def test_a_declared_oversized_body_is_refused_unread(
    make_client: ClientFactory, path: str
) -> None:
    sent: list[int] = []
    gigabyte = 1 << 30
    async with make_client(max_body_bytes=1000) as client:
        response = await client.post(
            path,
            content=body_chunks(gigabyte, 1 << 20, sent),
            headers={"Content-Length": str(gigabyte)},
        )
    problem = assert_problem(response, 413)
    assert locs(problem) == [["body"]]
    assert "1000 bytes" in problem["detail"]
    assert sum(sent) <= 1 << 20  # at most the one chunk a transport may read ahead


async def test_an_undeclared_oversized_body_is_refused_while_it_arrives(
    make_client: ClientFactory,
) -> None:
    sent: list[int] = []
    async with make_client(max_body_bytes=10_000) as client:
        request = client.build_request(
            "POST", "/v1/dutch-roll", content=body_chunks(1 << 30, 4096, sent)
        )
        assert "content-length" not in request.headers
        response = await client.send(request)
    assert_problem(response, 413)
    assert sum(sent) < 20_000  # refused within a chunk of passing the limit


async def test_a_body_at_the_limit_is_read(make_client: ClientFactory, jet: dict[str, Any]) -> None:
    body = httpx.Request("POST", "/", json=jet).content
    async with make_client(max_body_bytes=len(body)) as client:
        assert (await client.post("/v1/dutch-roll", content=body)).status_code == 200
    async with make_client(max_body_bytes=len(body) - 1) as client:
        assert_problem(await client.post("/v1/dutch-roll", content=body), 413)


@pytest.mark.parametrize("path", ["/", "/v1", "/v1/dutch-rolls", "/v2/dutch-roll"])
async def test_not_found(client: httpx.AsyncClient, path: str) -> None:
    assert_problem(await client.get(path), 404)


@pytest.mark.parametrize(
    ("method", "path", "allow"),
    [
        ("GET", "/v1/dutch-roll", "POST"),
        ("PUT", "/v1/dutch-roll/batch", "POST"),
        ("DELETE", "/v1/dutch-roll/sweep", "POST"),
        ("POST", "/v1/examples", "GET"),
        ("POST", "/healthz", "GET"),
    ],
)
async def test_method_not_allowed(
    client: httpx.AsyncClient, method: str, path: str, allow: str
) -> None:
    response = await client.request(method, path)
    assert_problem(response, 405)
    assert allow in response.headers["allow"]


async def test_an_unexpected_failure_is_a_bare_logged_500(
    client: httpx.AsyncClient,
    jet: dict[str, Any],
    monkeypatch: pytest.MonkeyPatch,
    caplog: pytest.LogCaptureFixture,
) -> None:
    def broken(*args: Any, **kwargs: Any) -> Any:
        raise RuntimeError("secret detail at /srv/drcore/kernel.py")

    monkeypatch.setattr(drcore, "evaluate_batch_blocks", broken)
    with caplog.at_level(logging.ERROR, logger="service"):
        response = await post(client, jet)
    problem = assert_problem(response, 500)
    assert "secret" not in response.text and "RuntimeError" not in response.text
    assert problem["errors"] == []
    assert any(r.exc_info and "secret detail" in str(r.exc_info[1]) for r in caplog.records)


async def test_every_error_names_the_field_in_its_detail(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    problem = assert_problem(await post(client, with_(jet, span=-1, ixx=...)), 422)
    assert problem["detail"].startswith("body.")
    assert "1 more error" in problem["detail"]


async def test_fastapi_parameter_errors_are_problems_too() -> None:
    # No route of the contract has a parameter FastAPI validates; one added later must still
    # answer with a problem.
    app = create_app(Settings())

    @app.get("/probe")
    async def probe(n: int) -> dict[str, int]:
        return {"n": n}

    transport = httpx.ASGITransport(app=app)
    async with httpx.AsyncClient(transport=transport, base_url="http://testserver") as client:
        problem = assert_problem(await client.get("/probe", params={"n": "many"}), 422)
    assert locs(problem) == [["query", "n"]]


async def test_a_name_longer_than_its_limit_is_refused_not_echoed(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    from service.config import NAME_MAX_LENGTH

    ok = await client.post("/v1/dutch-roll", json={**jet, "name": "x" * NAME_MAX_LENGTH})
    assert ok.status_code == 200
    long = "x" * 50_000
    response = await client.post("/v1/dutch-roll", json={**jet, "name": long})
    problem = assert_problem(response, 422)
    assert ["body", "name"] in locs(problem)
    assert len(response.content) < 3000
    rows = await client.post(
        "/v1/dutch-roll/batch", json={"aircraft": [jet, {**jet, "name": long}]}
    )
    results = rows.json()["results"]
    assert "methods" in results[0] and ["body", "aircraft", 1, "name"] in locs(results[1]["error"])


async def test_a_sweep_range_wider_than_a_float_is_refused_for_what_was_sent(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    body = {
        "aircraft": jet,
        "parameter": "ixx",
        "values": {"start": 1e308, "stop": -1e308, "num": 3},
    }
    problem = assert_problem(await client.post("/v1/dutch-roll/sweep", json=body), 422)
    assert locs(problem) == [["body", "values"]]
    assert "1e+308" in problem["detail"] and "nan" not in problem["detail"]


async def test_a_misspelt_name_among_allowed_values_names_the_nearest(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    problem = assert_problem(await post(client, with_(jet, methods=["exakt"])), 422)
    assert "did you mean 'exact'?" in problem["errors"][0]["msg"]
    body = {"aircraft": jet, "parameter": "Cl_pbr", "values": [1.0], "fields": ["damping_ration"]}
    response = await client.post("/v1/dutch-roll/sweep", json=body)
    msgs = {e["loc"][1]: e["msg"] for e in assert_problem(response, 422)["errors"]}
    assert "did you mean 'Cl_pbar'?" in msgs["parameter"]
    assert "did you mean 'damping_ratio'?" in msgs["fields"]
    assert len(msgs["fields"]) < 200  # not the list of every name


async def test_a_problem_lists_the_first_errors_and_counts_the_rest(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    body = {**jet, **{f"extra_{i}": 1 for i in range(200)}}
    problem = assert_problem(await post(client, body), 422)
    assert len(problem["errors"]) == 50 and problem["errors_not_listed"] == 150
    assert problem["detail"].endswith("(and 199 more errors)")
    assert "errors_not_listed" not in assert_problem(await post(client, {**jet, "x": 1}), 422)


async def test_a_hundred_thousand_unknown_fields_are_answered_small_and_fast(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    """The reliability issue's 100,000 unknown fields took 11 s here and answered 9.3 MB (a
    message and a did-you-mean search each); now 0.5 s and a few KB (bound 5 s, 64 KB). (In a
    batch: a single aircraft's body of 1.1 MB is refused by its size.)"""
    import time

    import orjson

    body = orjson.dumps({"aircraft": [{**jet, **{f"x{i}": 1 for i in range(100_000)}}]})
    start = time.perf_counter()
    response = await client.post(
        "/v1/dutch-roll/batch", content=body, headers={"content-type": "application/json"}
    )
    took = time.perf_counter() - start
    assert response.status_code == 200  # the batch answers; its aircraft has its problem
    (item,) = response.json()["results"]
    assert item["error"]["status"] == 422 and item["error"]["errors_not_listed"] == 100_000 - 50
    assert len(response.content) < 64_000 and took < 5.0, (len(response.content), took)


async def _post_timed(client: httpx.AsyncClient, path: str, body: bytes) -> tuple[Any, float]:
    import time

    start = time.perf_counter()
    response = await client.post(path, content=body, headers={"content-type": "application/json"})
    return response, time.perf_counter() - start


async def test_half_a_million_empty_aircraft_get_their_413_at_once(
    client: httpx.AsyncClient,
) -> None:
    """The reliability issue's ``{"aircraft": [{}] * 500000}``: 4.5 s and 1.7 GB of errors here
    before its 413, when every item was read first; now the list's length is checked first
    (0.26 s; bound 2 s)."""
    import orjson

    response, took = await _post_timed(
        client, "/v1/dutch-roll/batch", orjson.dumps({"aircraft": [{}] * 500_000})
    )
    problem = assert_problem(response, 413)
    assert "at most 10000 aircraft; got 500000" in problem["detail"]
    assert took < 2.0, took


async def test_sixty_thousand_unknown_field_names_are_one_error(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    """``fields`` of 60,000 unknown names (the issue: 2.2 GB for four at once) is refused by its
    length before its names are read."""
    import orjson

    from service.schemas.requests import BATCH_FIELDS_MAX

    body = orjson.dumps({"aircraft": [jet], "fields": [f"nope_{i}" for i in range(60_000)]})
    response, took = await _post_timed(client, "/v1/dutch-roll/batch", body)
    problem = assert_problem(response, 422)
    assert len(problem["errors"]) == 1 and problem["errors"][0]["loc"] == ["body", "fields"]
    assert f"at most {BATCH_FIELDS_MAX} items" in problem["errors"][0]["msg"]
    assert took < 2.0, took


async def test_a_large_single_body_is_refused_unread_and_leaves_the_loop_free(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    """400,000 unknown fields (5.5 MB) for one aircraft: a 413 by its length, unread (the issue:
    33.8 s, /healthz stalled 30.1 s, a 37.5 MB answer); /healthz answers meanwhile."""
    import asyncio
    import time

    import orjson

    from service.routes.dutch_roll import SINGLE_AIRCRAFT_BYTES

    body = orjson.dumps({**jet, **{f"x{i}": 1 for i in range(400_000)}})
    bad = asyncio.create_task(_post_timed(client, "/v1/dutch-roll", body))
    await asyncio.sleep(0)
    start = time.perf_counter()
    health = await client.get("/healthz")
    took = time.perf_counter() - start
    response, bad_took = await bad
    problem = assert_problem(response, 413)
    assert (
        f"limit of {SINGLE_AIRCRAFT_BYTES} bytes for an operation on one aircraft"
        in (problem["detail"])
    )
    assert health.status_code == 200 and took < 0.5 and bad_took < 1.0, (took, bad_took)
