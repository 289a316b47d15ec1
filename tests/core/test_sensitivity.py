"""Sensitivities (SPEC section 9) against central differences of the solvers themselves."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import drcore
from drcore.physics.sensitivity import PARAMETERS, QUANTITIES

# Central differences of drcore.evaluate with step 1e-6 of the input (relative, or absolute
# 1e-6 for a zero input): truncation and round-off leave about 1e-6 relative.
RTOL, ATOL = 1e-4, 1e-9


def _shifted(ac: dict[str, Any], p: str, h: float) -> dict[str, Any]:
    out = {**ac, "derivatives": dict(ac["derivatives"])}
    if p in out["derivatives"]:
        out["derivatives"][p] += h
    else:
        out[p] += h
    return out


def _value(ac: dict[str, Any], m: str, q: str) -> float:
    v = drcore.evaluate(ac, [m])["methods"][m][q]
    assert v is not None
    return float(v)


def _cases() -> list[tuple[str, str, str]]:
    return [(name, m, p) for name in ("jet-transport", "light-airplane")
            for m in ("exact", "improved") for p in PARAMETERS]  # fmt: skip


@pytest.mark.parametrize(("name", "method", "param"), _cases())
def test_against_central_differences(name: str, method: str, param: str) -> None:
    ac = drcore.examples()[name]
    given = {**ac, **ac["derivatives"]}
    if param not in given:  # mass for a weight-given aircraft: give mass instead
        if param == "mass":
            g = 32.174
            ac = {k: v for k, v in ac.items() if k != "weight"} | {"mass": ac["weight"] / g}
        elif param == "ixz":
            ac = {**ac, "ixz": 0.0}
        elif param == "CY_pbar":
            ac = _shifted({**ac, "derivatives": {**ac["derivatives"], "CY_pbar": 0.0}}, param, 0)
        else:
            pytest.skip(f"{name} has no {param}")
    x0 = {**ac, **ac["derivatives"]}[param]
    h = 1e-6 * max(abs(x0), 1.0 if param.startswith("C") else abs(x0))
    if h == 0.0:
        h = 1e-6
    got = drcore.sensitivity(ac, [param], [method])["methods"][method]
    for q in QUANTITIES:
        fd = _value(_shifted(ac, param, h), method, q) - _value(_shifted(ac, param, -h), method, q)
        fd /= 2 * h
        assert got[q][param] == pytest.approx(fd, rel=RTOL, abs=ATOL), (q, got[q][param], fd)


def test_single_and_columns_and_jacobian_agree() -> None:
    jet = drcore.examples()["jet-transport"]
    cols: dict[str, Any] = {
        k: v for k, v in jet.items() if k not in ("name", "units", "derivatives")
    }
    cols.update(jet["derivatives"])
    cols["Cn_beta"] = np.linspace(0.02, 0.2, 4)
    by_cols = drcore.sensitivity(cols, ["Cn_beta", "ixx"], units="imperial")
    res = drcore.evaluate_columns(
        cols, "imperial", ["exact", "improved"], jacobian=["Cn_beta", "ixx"]
    )
    for i, v in enumerate(cols["Cn_beta"]):
        ac = {**jet, "derivatives": {**jet["derivatives"], "Cn_beta": float(v)}}
        one = drcore.sensitivity(ac, ["Cn_beta", "ixx"])
        for m in ("exact", "improved"):
            for q in QUANTITIES:
                for p in ("Cn_beta", "ixx"):
                    assert one["methods"][m][q][p] == by_cols[m][q][p][i]
                    assert res[m][f"d_{q}_d_{p}"][i] == by_cols[m][q][p][i]


def test_ranking_and_warnings() -> None:
    s = drcore.sensitivity(drcore.examples()["jet-transport"])
    assert s["parameters"] == [*drcore.input_table.STABILITY, "ixx", "izz", "airspeed", "density"]
    assert sorted(s["ranking"]) == sorted(s["parameters"])
    d = s["methods"]["exact"]["damping_rate_per_s"]
    jet = drcore.examples()["jet-transport"]
    x = {**jet, **jet["derivatives"]}
    effects = [abs(d[p]) * abs(x.get(p, 0.0)) for p in s["ranking"]]
    assert effects == sorted(effects, reverse=True)
    assert s["methods"]["exact"]["damping_rate_per_s"]["CY_pbar"] == 0.0  # Eq. 1 drops it


@pytest.mark.parametrize(
    ("kwargs", "param"),
    [({"parameters": ["chord"]}, "parameters"), ({"methods": ["traditional"]}, "methods"),
     ({"parameters": []}, "parameters")],
)  # fmt: skip
def test_bad_requests(kwargs: dict[str, Any], param: str) -> None:
    with pytest.raises(drcore.InputError) as info:
        drcore.sensitivity(drcore.examples()["jet-transport"], **kwargs)
    assert info.value.param == param


@pytest.mark.parametrize("method", ["exact", "improved"])
def test_a_random_fleet_against_central_differences(method: str) -> None:
    from tests.core.reference import random_columns

    cols = random_columns(2000, seed=9)
    params = ["Cn_beta", "Cl_pbar", "izz", "airspeed", "span"]
    s = drcore.sensitivity(cols, params, [method], units="imperial")
    osc = np.asarray(drcore.evaluate_columns(cols, "imperial", [method])[method]["oscillatory"])
    for p in params:  # every oscillatory root has its derivatives
        assert np.isfinite(s[method]["damping_ratio"][p][osc]).all()
    rows = np.random.default_rng(0).choice(np.flatnonzero(osc), 40, replace=False)
    for p in params:
        h = 1e-6 * (1.0 if p.startswith("C") else np.abs(cols[p][rows]))
        shifted = []
        for sign in (1.0, -1.0):
            c = {k: v[rows] for k, v in cols.items()}
            c[p] = c[p] + sign * h
            shifted.append(drcore.evaluate_columns(c, "imperial", [method])[method])
        for q in QUANTITIES:
            fd = (np.ma.getdata(shifted[0][q]) - np.ma.getdata(shifted[1][q])) / (2 * h)
            # A root near a real pair or a coupled roll-spiral merger has a steep derivative;
            # central differences of step 1e-6 hold it to 1e-3.
            assert s[method][q][p][rows] == pytest.approx(fd, rel=1e-3, abs=1e-6), (p, q)
