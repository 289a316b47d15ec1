"""Phillips' improved approximation (Eqs. 28-35): its ratios, components, limits and asymptote."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from numpy.testing import assert_allclose

import drcore

from .reference import random_columns, reference_matrices


def _ratios(ac):  # type: ignore[no-untyped-def]
    a, _ = reference_matrices(ac)
    return {
        "Yb": a[0, 0], "Yr": a[0, 2] + 1, "gy": a[0, 4], "lb": a[1, 0], "lp": a[1, 1],
        "lr": a[1, 2], "nb": a[2, 0], "np": a[2, 1], "nr": a[2, 2],
    }  # fmt: skip


def test_components_are_eqs_29_to_31_for_the_jet() -> None:
    jet = drcore.examples()["jet-transport"]
    r = _ratios(jet)
    ds = (r["lb"] * (r["gy"] - (1 - r["Yr"]) * r["np"]) - r["Yb"] * r["lr"] * r["np"]) / r["lp"]
    dc = r["lr"] * r["np"] / r["lp"]
    dp = (
        r["gy"]
        * (r["lr"] * r["nb"] - r["lb"] * r["nr"])
        / (r["lp"] * (r["nb"] + r["Yb"] * r["nr"]))
        - ds / r["lp"]
    )
    imp = drcore.evaluate(jet, methods=["improved"])["methods"]["improved"]
    c = imp["components"]
    assert_allclose([c["R_Ds"], c["R_Dc"], c["R_Dp"]], [ds, dc, dp], rtol=1e-12)
    v_b = jet["airspeed"] / jet["span"]
    assert_allclose(c["yaw_damping_per_s"], -v_b * (r["Yb"] + r["nr"]), rtol=1e-12)
    assert_allclose(c["coupling_damping_per_s"], v_b * dc, rtol=1e-12)
    assert_allclose(c["phase_damping_per_s"], -v_b * dp, rtol=1e-12)
    center = (r["Yb"] + r["nr"] - dc + dp) / 2
    radicand = (1 - r["Yr"]) * r["nb"] + r["Yb"] * r["nr"] + ds - ((r["Yb"] + r["nr"]) / 2) ** 2
    assert_allclose(imp["eigenvalue"]["re"], center, rtol=1e-12)
    assert_allclose(imp["eigenvalue"]["im"], np.sqrt(radicand), rtol=1e-12)


def test_damping_components_sum_to_the_damping_rate() -> None:
    cols = random_columns(5000, seed=31)
    imp = drcore.evaluate_columns(cols, "imperial", ["improved"])["improved"]
    osc = imp["oscillatory"]
    total = imp["yaw_damping_per_s"] + imp["coupling_damping_per_s"] + imp["phase_damping_per_s"]
    assert osc.sum() > 4000
    assert_allclose(total[osc], imp["damping_rate_per_s"][osc], rtol=1e-12, atol=1e-15)


@settings(max_examples=60, deadline=None)
@given(
    grow=st.floats(1.5, 20.0),
    scale=st.floats(0.5, 2.0),
    clp=st.floats(-0.8, -0.2),
)
def test_improved_tends_to_traditional_as_roll_damping_grows(
    grow: float, scale: float, clp: float
) -> None:
    """The paper's asymptotic claim: as the roll-damping derivative grows without bound, Eqs. 28-31
    give Eq. 6, and so does the exact root. The gap falls like 1/R_l,pbar."""
    jet = drcore.examples()["jet-transport"]
    ac = {**jet, "wing_area": jet["wing_area"] * scale}

    def gaps(c: float) -> tuple[float, float]:
        d = {**jet["derivatives"], "Cl_pbar": c}
        m = drcore.evaluate({**ac, "derivatives": d})["methods"]
        t, i, e = (complex(m[k]["eigenvalue"]["re"], m[k]["eigenvalue"]["im"])
                   for k in ("traditional", "improved", "exact"))  # fmt: skip
        return abs(t - i), abs(t - e)

    (i1, e1), (i2, e2), (i3, e3) = gaps(clp), gaps(clp * grow), gaps(clp * grow**2)
    assert i3 < i2 < i1 and e3 < e2 < e1
    assert i3 < 1.5 * i1 / grow**2 and e3 < 1.5 * e1 / grow**2


def test_shrinking_ixx_alone_leaves_a_finite_gap() -> None:
    """R_Ds and R_Dc are ratios of two roll derivatives over I_xx each, so a smaller I_xx does
    not take the improved root to the traditional one: only the derivative's growth does."""
    jet = drcore.examples()["jet-transport"]
    comps = [
        drcore.evaluate({**jet, "ixx": jet["ixx"] / k}, methods=["improved"])["methods"][
            "improved"
        ]["components"]
        for k in (1.0, 10.0, 100.0)
    ]
    assert_allclose([c["R_Ds"] for c in comps], comps[0]["R_Ds"], rtol=1e-12)
    assert_allclose([c["R_Dc"] for c in comps], comps[0]["R_Dc"], rtol=1e-12)
    assert abs(comps[-1]["R_Ds"]) > 1e-4


def test_not_evaluable_without_roll_damping_others_answer() -> None:
    jet = drcore.examples()["jet-transport"]
    ac = {**jet, "derivatives": {**jet["derivatives"], "Cl_pbar": 0.0}}
    rep = drcore.evaluate(ac)
    imp = rep["methods"]["improved"]
    assert imp["evaluable"] is False
    assert imp["eigenvalue"] is None and imp["components"] is None and imp["eigenvector"] is None
    assert rep["methods"]["exact"]["evaluable"] and rep["methods"]["traditional"]["evaluable"]
    codes = {w["code"]: w["methods"] for w in rep["warnings"]}
    assert codes["not_evaluable"] == ["improved"]
    assert codes["improved_outside_validity"] == ["improved"]


@pytest.mark.parametrize(
    ("r_lp", "trad_ok", "imp_ok"),
    [(-1.001, True, True), (-0.999, False, True), (-0.301, False, True), (-0.299, False, False),
     (1.001, True, True), (0.299, False, False)],
)  # fmt: skip
def test_validity_thresholds(r_lp: float, trad_ok: bool, imp_ok: bool) -> None:
    jet = drcore.examples()["jet-transport"]
    k = jet["density"] * jet["wing_area"] * jet["span"] ** 3 / (8 * jet["ixx"])
    ac = {**jet, "derivatives": {**jet["derivatives"], "Cl_pbar": r_lp / k}}
    rep = drcore.evaluate(ac)
    assert rep["roll_damping_ratio"] == pytest.approx(r_lp, rel=1e-12)
    m = rep["methods"]
    assert m["traditional"]["within_validity"] is trad_ok
    assert m["improved"]["within_validity"] is imp_ok
    assert m["exact"]["within_validity"] is True
    codes = {w["code"] for w in rep["warnings"]}
    assert ("traditional_outside_validity" in codes) is not trad_ok
    assert ("improved_outside_validity" in codes) is not imp_ok
