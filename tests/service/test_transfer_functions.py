"""The controls' operations in the contract: the response to an aileron or rudder input, the
transfer functions and their Bode plot; the answers are the library's, the refusals 422s naming
the field, the pictures drawn for degenerate data too."""

from __future__ import annotations

import asyncio
import math
from typing import Any

import httpx
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import drcore
from drcore.examples import CONTROL_DERIVATIVES
from service.config import Settings
from service.main import create_app

from .helpers import assert_finite, assert_problem, locs

pytestmark = pytest.mark.anyio

TF = "/v1/dutch-roll/transfer-functions"
SVG = "/v1/dutch-roll/transfer-functions/svg"
RESPONSE = "/v1/dutch-roll/response"


def with_controls(name: str = "jet-transport") -> dict[str, Any]:
    ac = drcore.examples()[name]
    ac["derivatives"] |= CONTROL_DERIVATIVES[name]
    return ac


async def test_the_transfer_functions_are_the_library_s(client: httpx.AsyncClient) -> None:
    jet = with_controls()
    response = await client.post(TF, json={**jet, "model": "full"})
    assert response.status_code == 200, response.text
    assert response.headers["content-type"] == "application/json"
    body = response.json()
    assert body == drcore.transfer_functions(jet, model="full")
    assert body["model"] == "full" and len(body["functions"]) == 8
    assert_finite(body)
    f = body["functions"][0]
    assert set(f) == {"output", "input", "numerator", "denominator", "poles", "zeros", "gain",
                      "magnitude_db", "phase_deg"}  # fmt: skip
    assert set(f["poles"][0]) == {"re", "im"} and len(f["denominator"]) == 5
    assert len(f["magnitude_db"]) == len(body["frequencies_rad_s"]) == 200


async def test_outputs_inputs_and_frequencies_are_taken(client: httpx.AsyncClient) -> None:
    light = with_controls("light-airplane")
    body = {**light, "outputs": ["phi", "beta"], "inputs": ["aileron"],
            "frequencies_rad_s": [0.1, 1.0, 10.0]}  # fmt: skip
    answer = (await client.post(TF, json=body)).json()
    assert answer["frequencies_rad_s"] == [0.1, 1.0, 10.0]
    pairs = [(f["output"], f["input"]) for f in answer["functions"]]
    assert pairs == [("phi", "aileron"), ("beta", "aileron")]
    want = drcore.transfer_functions(light, ["phi", "beta"], ["aileron"],
                                     frequencies_rad_s=[0.1, 1.0, 10.0])  # fmt: skip
    assert answer == want


async def test_a_missing_control_is_a_422_naming_its_derivatives(
    client: httpx.AsyncClient,
) -> None:
    jet = drcore.examples()["jet-transport"]
    problem = assert_problem(await client.post(TF, json=jet), 422)
    assert locs(problem) == [["body", "derivatives", "Cl_da"]]
    jet["derivatives"]["Cl_da"] = -0.06
    problem = assert_problem(await client.post(TF, json={**jet, "inputs": ["rudder"]}), 422)
    assert locs(problem) == [["body", "derivatives", "Cn_dr"]]
    assert "the rudder's derivatives (CY_dr, Cl_dr, Cn_dr): at least one" in problem["detail"]
    svg = assert_problem(await client.post(SVG, json={**jet, "inputs": ["rudder"]}), 422)
    assert locs(svg) == [["body", "derivatives", "Cn_dr"]]


@pytest.mark.parametrize(
    ("extra", "loc"),
    [
        ({"outputs": ["psi"]}, ["body", "outputs", 0]),
        ({"inputs": ["elevator"]}, ["body", "inputs", 0]),
        ({"inputs": []}, ["body", "inputs"]),
        ({"model": "improved"}, ["body", "model"]),
        ({"frequencies_rad_s": [1.0, 0.0]}, ["body", "frequencies_rad_s", 1]),
        ({"frequencies_rad_s": [1.0, "2"]}, ["body", "frequencies_rad_s", 1]),
        ({"frequencies_rad_s": []}, ["body", "frequencies_rad_s"]),
        ({"gain": 1.0}, ["body", "gain"]),
    ],
)
async def test_a_bad_request_is_a_422_naming_the_field(
    client: httpx.AsyncClient, extra: dict[str, Any], loc: list[Any]
) -> None:
    for path in (TF, SVG):
        problem = assert_problem(await client.post(path, json={**with_controls(), **extra}), 422)
        assert loc in locs(problem), (path, problem)


async def test_repeated_outputs_are_refused(client: httpx.AsyncClient) -> None:
    problem = assert_problem(await client.post(TF, json={**with_controls(),
                                                          "outputs": ["r", "r"]}), 422)  # fmt: skip
    assert locs(problem) == [["body", "outputs"]]


async def test_the_bode_plot(client: httpx.AsyncClient) -> None:
    body = {**with_controls(), "outputs": ["r", "beta"], "inputs": ["rudder"]}
    response = await client.post(SVG, json=body)
    assert response.status_code == 200, response.text
    assert response.headers["content-type"].startswith("image/svg+xml")
    text = response.text
    assert text.startswith("<?xml") and text.rstrip().endswith("</svg>")
    assert text.count('data-series="r/rudder"') == 2  # magnitude and phase
    assert text.count('data-series="beta/rudder"') == 2
    assert "frequency (rad/s)" in text and "magnitude (dB)" in text and "phase (deg)" in text
    assert "nan" not in text.lower() and "http" not in text.replace(
        'xmlns="http://www.w3.org/2000/svg"', ""
    )  # no external asset


async def test_degenerate_bode_plots_are_flat_with_a_note(client: httpx.AsyncClient) -> None:
    jet = drcore.examples()["jet-transport"]
    jet["derivatives"] |= {"CY_da": 0.0, "Cl_da": 0.0, "Cn_da": 0.0}
    zero = await client.post(SVG, json={**jet, "outputs": ["r"]})
    assert zero.status_code == 200, zero.text
    assert "zero (no magnitude)" in zero.text and "polyline" not in zero.text
    one = await client.post(SVG, json={**with_controls(), "frequencies_rad_s": [1.0]})
    assert one.status_code == 200, one.text
    assert "one frequency: drawn as points" in one.text and "<circle" in one.text
    json_zero = (await client.post(TF, json={**jet, "outputs": ["r"]})).json()
    assert json_zero["functions"][0]["magnitude_db"] == [None] * 200


async def test_the_operations_are_in_the_contract(client: httpx.AsyncClient) -> None:
    doc = (await client.get("/openapi.json")).json()
    tf = doc["paths"][TF]["post"]
    assert set(tf["responses"]["200"]["content"]) == {"application/json"}
    svg = doc["paths"][SVG]["post"]
    assert set(svg["responses"]["200"]["content"]) == {"image/svg+xml"}
    for op in (tf, svg):
        # the request, or an Aircraft alone (tests/service/test_openapi.py)
        schema = op["requestBody"]["content"]["application/json"]["schema"]
        assert [r["$ref"].rpartition("/")[2] for r in schema["anyOf"]] == [
            "TransferFunctionsRequest",
            "Aircraft",
        ]
        for name, example in op["requestBody"]["content"]["application/json"]["examples"].items():
            path = SVG if op is svg else TF
            response = await client.post(path, json=example["value"])
            assert response.status_code == 200, (name, response.text)
    request = doc["components"]["schemas"]["ResponseRequest"]["properties"]
    assert "input" in request


# The response to a control input.


async def test_the_response_to_a_rudder_doublet(client: httpx.AsyncClient) -> None:
    jet = with_controls()
    spec = {"control": "rudder", "shape": "doublet", "amplitude_deg": 2.0, "width_s": 1.5,
            "start_s": 0.7}  # fmt: skip
    body = {**jet, "duration_s": 10.0, "num": 21, "model": "full", "input": spec}
    response = await client.post(RESPONSE, json=body)
    assert response.status_code == 200, response.text
    got = response.json()
    assert got == drcore.response(jet, None, 10.0, 21, "full", spec)
    assert got["input"] == spec and len(got["rudder_deg"]) == 21 and "aileron_deg" not in got
    svg = await client.post(RESPONSE, json=body, params={"format": "svg"})
    assert svg.status_code == 200
    assert 'data-series="rudder_deg"' in svg.text and "rudder (deg)" in svg.text
    assert "Response to rudder doublet" in svg.text


async def test_a_pulse_between_two_samples_is_drawn(client: httpx.AsyncClient) -> None:
    """The chart draws the input's exact shape: a pulse no sample falls in still shows."""
    spec = {"control": "aileron", "shape": "pulse", "width_s": 0.01, "start_s": 3.333}
    body = {**with_controls(), "duration_s": 10.0, "num": 11, "input": spec}
    answer = (await client.post(RESPONSE, json=body)).json()
    assert answer["aileron_deg"] == [0.0] * 11
    svg = (await client.post(RESPONSE, json=body, params={"format": "svg"})).text
    (line,) = [ln for ln in svg.splitlines() if 'data-series="aileron_deg"' in ln]
    points = line.split('points="')[1].split('"')[0].split()
    assert len(points) == 6  # the record's start, the pulse's four corners, its end
    assert len({p.split(",")[1] for p in points}) == 2  # zero and the amplitude


async def test_a_response_to_a_missing_control_is_a_422(client: httpx.AsyncClient) -> None:
    jet = drcore.examples()["jet-transport"]
    body = {**jet, "input": {"control": "rudder", "shape": "step"}}
    problem = assert_problem(await client.post(RESPONSE, json=body), 422)
    assert locs(problem) == [["body", "derivatives", "Cn_dr"]]
    assert "the rudder's derivatives (CY_dr, Cl_dr, Cn_dr): at least one" in problem["detail"]


@pytest.mark.parametrize(
    ("spec", "loc"),
    [
        ({"shape": "step"}, ["body", "input", "control"]),
        ({"control": "rudder", "shape": "ramp"}, ["body", "input", "shape"]),
        ({"control": "rudder", "shape": "pulse", "width_s": 0}, ["body", "input", "width_s"]),
        ({"control": "rudder", "shape": "step", "start_s": -1}, ["body", "input", "start_s"]),
        ({"control": "rudder", "shape": "step", "width_s": 1}, ["body", "input", "width_s"]),
        ({"control": "rudder", "shape": "step", "gain": 1}, ["body", "input", "gain"]),
    ],
)
async def test_a_bad_input_is_a_422_naming_it(
    client: httpx.AsyncClient, spec: dict[str, Any], loc: list[Any]
) -> None:
    body = {**with_controls(), "input": spec}
    problem = assert_problem(await client.post(RESPONSE, json=body), 422)
    assert loc in locs(problem)


_SCALE = st.floats(min_value=-300, max_value=300).map(lambda e: 10.0**e)


@settings(max_examples=30, deadline=None, derandomize=True, database=None,
          suppress_health_check=list(HealthCheck))  # fmt: skip
@given(
    field=st.sampled_from(("density", "ixx", "izz", "airspeed", "span", "wing_area", "weight",
                           "Cn_dr", "Cl_da")),
    scale=_SCALE,
    svg=st.booleans(),
)  # fmt: skip
def test_any_scale_of_the_inputs_answers_or_is_refused(field: str, scale: float, svg: bool) -> None:
    """Each input scaled by 10^-300 .. 10^300: 200 without NaN (JSON or SVG) or a 4xx."""
    ac = with_controls()
    if field in ac:
        ac[field] *= scale
    else:
        ac["derivatives"][field] *= scale

    async def post() -> httpx.Response:
        app = create_app(Settings())
        transport = httpx.ASGITransport(app=app, raise_app_exceptions=False)
        async with httpx.AsyncClient(transport=transport, base_url="http://t") as client:
            return await client.post(SVG if svg else TF, json=ac)

    response = asyncio.run(post())
    if response.status_code == 200:
        if svg:
            assert "nan" not in response.text.lower() and "inf" not in response.text.lower()
        else:
            assert_finite(response.json())
            assert all(
                isinstance(w, float) and math.isfinite(w)
                for w in response.json()["frequencies_rad_s"]
            )
    else:
        assert 400 <= response.status_code < 500, response.text[:300]


# A fleet's transfer functions: POST /v1/dutch-roll/transfer-functions/columns.

COLUMNS = f"{TF}/columns"


def jet_fleet(n: int) -> dict[str, Any]:
    """The jet with its control derivatives over ``n`` rows, its rudder power varied."""
    jet = with_controls()
    cols: dict[str, Any] = {k: [v] * n for k, v in jet.items()
                            if k not in ("name", "units", "derivatives")}  # fmt: skip
    cols |= {k: [v] * n for k, v in jet["derivatives"].items()}
    cols["Cn_dr"] = [jet["derivatives"]["Cn_dr"] * (1.0 + 0.25 * i) for i in range(n)]
    return cols


def row_of(cols: dict[str, Any], i: int) -> dict[str, Any]:
    derivs = {k: v[i] for k, v in cols.items() if k.startswith("C") and v[i] is not None}
    top = {k: v[i] for k, v in cols.items() if not k.startswith("C")}
    return {"units": "imperial", **top, "derivatives": derivs}


async def test_a_fleet_s_transfer_functions_are_each_row_s(client: httpx.AsyncClient) -> None:
    n = 4
    cols = jet_fleet(n)
    for k in ("CY_dr", "Cl_dr", "Cn_dr"):
        cols[k][2] = None  # row 2 has no rudder
    cols["span"][3] = -1.0  # row 3 cannot be evaluated
    body = {"columns": cols, "units": "imperial", "model": "full", "outputs": ["r", "beta"]}
    response = await client.post(COLUMNS, json=body)
    assert response.status_code == 200, response.text
    answer = response.json()
    assert "NaN" not in response.text
    assert_finite(answer)
    assert answer["model"] == "full"
    assert answer["row_errors"] == [
        {"row": 3, "loc": ["body", "columns", "span", 3], "msg": answer["row_errors"][0]["msg"]}
    ]
    assert "span" in answer["row_errors"][0]["msg"]
    functions = answer["functions"]
    assert [(f["output"], f["input"]) for f in functions] == [
        ("r", "aileron"), ("r", "rudder"), ("beta", "aileron"), ("beta", "rudder"),
    ]  # fmt: skip
    for i in range(3):
        one = drcore.transfer_functions(row_of(cols, i), ["r", "beta"], model="full",
                                        frequencies_rad_s=[1.0])["functions"]  # fmt: skip
        mine = [f for f in functions if i != 2 or f["input"] == "aileron"]
        assert len(mine) == len(one)
        for f, g in zip(mine, one, strict=True):
            assert f["denominator"][i] == g["denominator"]
            num = f["numerator"][i]
            assert num[4 - len(g["numerator"]) :] == g["numerator"]
            assert f["gain"][i] == g["gain"]
            assert [{"re": f["poles"]["re"][i][k], "im": f["poles"]["im"][i][k]}
                    for k in range(4)] == g["poles"]  # fmt: skip
            zeros = [{"re": f["zeros"]["re"][i][k], "im": f["zeros"]["im"][i][k]}
                     for k in range(3)]  # fmt: skip
            assert zeros[: len(g["zeros"])] == g["zeros"]
            assert all(z == {"re": None, "im": None} for z in zeros[len(g["zeros"]) :])
    for f in functions:
        assert f["numerator"][3] == [None] * 4 and f["denominator"][3] == [None] * 5
        assert f["gain"][3] is None and f["poles"]["re"][3] == f["poles"]["im"][3] == [None] * 4
        if f["input"] == "rudder":  # the row without a rudder: null in its functions only
            assert f["numerator"][2] == [None] * 4 and f["gain"][2] is None
            assert f["zeros"]["re"][2] == f["zeros"]["im"][2] == [None] * 3


async def test_a_control_no_row_has_is_a_422_naming_it(client: httpx.AsyncClient) -> None:
    cols = jet_fleet(2)
    for k in ("CY_dr", "Cl_dr", "Cn_dr"):
        cols[k] = [None, None]
    body = {"columns": cols, "units": "imperial", "inputs": ["rudder"]}
    problem = assert_problem(await client.post(COLUMNS, json=body), 422)
    assert locs(problem) == [["body", "columns", "Cn_dr"]]
    assert "the rudder's derivatives (CY_dr, Cl_dr, Cn_dr): at least one" in problem["detail"]
    answer = await client.post(COLUMNS, json={**body, "inputs": ["aileron"]})
    assert answer.status_code == 200, answer.text


@pytest.mark.parametrize(
    ("extra", "loc"),
    [
        ({"outputs": ["psi"]}, ["body", "outputs", 0]),
        ({"outputs": ["r", "r"]}, ["body", "outputs"]),
        ({"inputs": []}, ["body", "inputs"]),
        ({"model": "improved"}, ["body", "model"]),
        ({"units": "cgs"}, ["body", "units"]),
        ({"frequencies_rad_s": [1.0]}, ["body", "frequencies_rad_s"]),
        ({"columns": {"span": [1.0, "x"]}}, ["body", "columns", "span", 1]),
    ],
)
async def test_a_bad_fleet_request_is_a_422_naming_the_field(
    client: httpx.AsyncClient, extra: dict[str, Any], loc: list[Any]
) -> None:
    body = {"columns": jet_fleet(2), "units": "imperial", **extra}
    problem = assert_problem(await client.post(COLUMNS, json=body), 422)
    assert loc in locs(problem), problem


async def test_a_fleet_over_the_batch_limit_is_a_413(make_client: Any) -> None:
    async with make_client(max_batch_items=3) as c:
        response = await c.post(COLUMNS, json={"columns": jet_fleet(4), "units": "imperial"})
    assert_problem(response, 413)


async def test_the_fleet_operation_is_in_the_contract(client: httpx.AsyncClient) -> None:
    doc = (await client.get("/openapi.json")).json()
    op = doc["paths"][COLUMNS]["post"]
    assert op["operationId"] == "dutchRollTransferFunctionsColumns"
    media = op["requestBody"]["content"]["application/json"]
    assert media["schema"]["$ref"].endswith("/TransferFunctionsColumnsRequest")
    for name, example in media["examples"].items():
        response = await client.post(COLUMNS, json=example["value"])
        assert response.status_code == 200, (name, response.text)
        assert response.json()["row_errors"] == []
    request = doc["components"]["schemas"]["TransferFunctionsColumnsRequest"]["properties"]
    for key, enum in (("outputs", "TransferOutput"), ("inputs", "Control")):
        assert request[key]["items"]["$ref"].endswith(f"/{enum}")
    assert request["model"]["$ref"].endswith("/LinearModel")
