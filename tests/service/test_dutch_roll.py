"""POST /v1/dutch-roll: one aircraft, one report, to the paper's printed digits."""

from __future__ import annotations

from typing import Any

import httpx
import pytest

from .helpers import assert_finite

pytestmark = pytest.mark.anyio

PRINTED = {  # SPEC section 4: the paper's dimensionless Dutch-roll roots, upper root
    "jet-transport": {
        "exact": -0.00964 + 0.11129j,
        "traditional": -0.01106 + 0.10053j,
        "improved": -0.00957 + 0.11140j,
    },
    "light-airplane": {"exact": -0.04498 + 0.21791j, "traditional": -0.04690 + 0.19634j},
}

FT, LBF, SLUG_FT2, SLUG_FT3 = 0.3048, 4.4482216152605, 1.3558179483314004, 515.378818


def assert_root(result: dict[str, Any], printed: complex, tol: float = 1e-4) -> None:
    ev = result["eigenvalue"]
    assert abs(ev["re"] - printed.real) <= tol, (ev, printed)
    assert abs(ev["im"] - printed.imag) <= tol, (ev, printed)


async def evaluate(client: httpx.AsyncClient, body: dict[str, Any]) -> dict[str, Any]:
    response = await client.post("/v1/dutch-roll", json=body)
    assert response.status_code == 200, response.text
    assert response.headers["content-type"] == "application/json"
    return response.json()


@pytest.mark.parametrize("case", sorted(PRINTED))
async def test_paper_examples_to_the_printed_digits(
    client: httpx.AsyncClient, case: str, jet: dict[str, Any], light: dict[str, Any]
) -> None:
    report = await evaluate(client, {"jet-transport": jet, "light-airplane": light}[case])
    for method, printed in PRINTED[case].items():
        assert_root(report["methods"][method], printed)


async def test_report_shape(client: httpx.AsyncClient, jet: dict[str, Any]) -> None:
    report = await evaluate(client, jet)
    assert report["name"] == jet["name"]
    assert set(report) >= {
        "name",
        "ratios",
        "roll_damping_ratio",
        "time_scale_s",
        "methods",
        "other_modes",
        "warnings",
    }
    assert list(report["methods"]) == ["exact", "traditional", "improved"]
    assert report["roll_damping_ratio"] == report["ratios"]["R_l_pbar"]
    assert report["time_scale_s"] == pytest.approx(jet["span"] / (2 * jet["airspeed"]))
    exact = report["methods"]["exact"]
    assert set(exact["eigenvector"]) == {"beta", "pbar", "rbar", "xi", "phi", "psi"}
    assert exact["eigenvector"]["phi"]["im"] == 0.0  # the largest component is real, positive
    assert exact["time_to_double_s"] is None  # a damped root has no time to double
    assert set(report["methods"]["improved"]["components"]) >= {
        "yaw_damping_per_s",
        "coupling_damping_per_s",
        "phase_damping_per_s",
    }
    codes = {w["code"] for w in report["warnings"]}
    assert "traditional_outside_validity" in codes  # |R_l,pbar| = 0.87 < 1
    assert_finite(report)


async def test_methods_are_chosen_by_the_request(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    report = await evaluate(client, {**jet, "methods": ["full", "exact"]})
    assert set(report["methods"]) == {"full", "exact"}
    # With I_xz = 0 and C_Y,pbar = 0 the full model is Eq. 1 exactly.
    full, exact = report["methods"]["full"]["eigenvalue"], report["methods"]["exact"]["eigenvalue"]
    assert full == pytest.approx(exact)


async def test_integers_are_numbers_and_optional_fields_may_be_null(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    body = {**jet, "span": 120, "wing_area": 2000, "gravity": None, "mass": None, "ixz": None}
    body.pop("name")
    report = await evaluate(client, body)
    assert report["name"] is None
    assert_root(report["methods"]["exact"], PRINTED["jet-transport"]["exact"])


async def test_altitude_instead_of_density(client: httpx.AsyncClient, jet: dict[str, Any]) -> None:
    body = {**jet, "altitude": 35000}
    del body["density"]
    report = await evaluate(client, body)
    for method, printed in PRINTED["jet-transport"].items():
        assert_root(report["methods"][method], printed)


async def test_si_units_give_the_same_dimensionless_roots(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    si = {
        **jet,
        "units": "si",
        "wing_area": jet["wing_area"] * FT**2,
        "span": jet["span"] * FT,
        "mass": jet["weight"] * LBF / 9.80665,
        "ixx": jet["ixx"] * SLUG_FT2,
        "izz": jet["izz"] * SLUG_FT2,
        "airspeed": jet["airspeed"] * FT,
        "density": jet["density"] * SLUG_FT3,
    }
    del si["weight"]
    report = await evaluate(client, si)
    for method, printed in PRINTED["jet-transport"].items():
        assert_root(report["methods"][method], printed)


async def test_an_unevaluable_method_is_reported_in_the_result(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    body = {**jet, "derivatives": {**jet["derivatives"], "Cl_pbar": 0.0}}
    report = await evaluate(client, body)
    improved = report["methods"]["improved"]
    assert improved["evaluable"] is False
    assert improved["eigenvalue"] is None
    assert report["methods"]["exact"]["eigenvalue"] is not None
    assert report["methods"]["traditional"]["eigenvalue"] is not None
    assert any(
        w["code"] == "not_evaluable" and w["methods"] == ["improved"] for w in report["warnings"]
    )
    assert_finite(report)


async def test_a_unit_mistake_is_a_plausibility_warning(
    client: httpx.AsyncClient, jet: dict[str, Any]
) -> None:
    """density in kg/m^3 under imperial units: 200, with a warning that names the input, the
    value, the range and a hint; in the row batch and the columns too."""
    body = {**jet, "density": 1.225}
    rep = await evaluate(client, body)
    [w] = [w for w in rep["warnings"] if w["code"] == "implausible_input"]
    assert w["inputs"] == ["density"] and w["methods"] == []
    assert "1.225 slug/ft^3" in w["message"] and "is it in kg/m^3?" in w["message"]
    assert all("inputs" not in w for w in rep["warnings"] if w["code"].startswith("trad"))
    batch = await client.post("/v1/dutch-roll/batch", json={"aircraft": [jet, body]})
    codes = [[w["code"] for w in r["warnings"]] for r in batch.json()["results"]]
    assert "implausible_input" not in codes[0] and "implausible_input" in codes[1]
    top = {k: [v, body[k]] for k, v in jet.items() if k not in ("name", "units", "derivatives")}
    cols = {**top, **{k: [v, v] for k, v in jet["derivatives"].items()}}
    answer = (await client.post("/v1/dutch-roll/batch", json={"columns": cols,
                                "units": "imperial"})).json()  # fmt: skip
    assert answer["plausibility"]["warn_implausible_input"] == [False, True]
    assert answer["plausibility"]["mach_number"][0] == pytest.approx(0.8, abs=1e-3)
