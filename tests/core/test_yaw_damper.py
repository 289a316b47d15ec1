"""The yaw damper (SPEC section 10): the closed loop's roots against numpy's eigenvalues of the
closed-loop matrix built here from the raw inputs (tests/core/test_controls.reference_system),
the gain found for a target checked by the same eigenvalue computation, and a fleet in one call
against the single calls."""

from __future__ import annotations

import json
from typing import Any

import numpy as np
import pytest
from numpy.testing import assert_allclose

import drcore
from drcore.examples import CONTROL_DERIVATIVES
from drcore.physics import yaw_damper as ydp

from .reference import random_columns
from .test_controls import CONTROLS, reference_system, with_controls

NAMES = ("dutch_roll", "dutch_roll_partner", "roll", "spiral", "washout")
TOL = 1e-7
"""How much below the gain found the test looks for a gain that does not meet the target (the
bisection's bracket is 1e-9 of the gain: GAIN_TOL)."""


def reference_closed_loop(
    ac: dict[str, Any], k: float, tau: float | None, full: bool
) -> np.ndarray:
    """The closed loop over (beta, p, r, phi[, w]) from the SPEC: dr = -sgn(C_n,dr) K (r - w),
    w' = (r - w) / tau."""
    a, b = reference_system(ac, full)
    br = -np.sign(ac["derivatives"]["Cn_dr"]) * b[:, 1]
    if tau is None:
        return a + k * np.outer(br, [0.0, 0.0, 1.0, 0.0])
    m = np.zeros((5, 5))
    m[:4, :4] = a + k * np.outer(br, [0.0, 0.0, 1.0, 0.0])
    m[:4, 4] = -k * br
    m[4, 2], m[4, 4] = 1.0 / tau, -1.0 / tau
    return m


def roots_of(res: dict[str, Any]) -> np.ndarray:
    """Every closed-loop root of an answer of drcore.yaw_damper, per s."""
    out = []
    for name in ("dutch_roll", "roll", "spiral", "roll_spiral"):
        mode = res[name]
        if mode is None:
            continue
        if name == "dutch_roll":
            out += [complex(z["re"], z["im"]) for z in mode["roots_per_s"]]
        else:
            z = complex(mode["eigenvalue_per_s"]["re"], mode["eigenvalue_per_s"]["im"])
            out += [z, z.conjugate()] if name == "roll_spiral" else [z]
    if res["washout"] is not None:
        out.append(complex(res["washout"]["eigenvalue_per_s"]["re"], 0.0))
    return np.array(out)


def assert_same_roots(got: np.ndarray, want: np.ndarray, scale: float) -> None:
    """The two sets of roots equal to 1e-10 relative (1e-13 of the matrix's size for a root
    near zero, where LAPACK's own error is absolute), each matched to its nearest."""
    assert got.size == want.size
    left = list(got)
    matched = []
    for z in want:
        j = int(np.argmin(np.abs(np.array(left) - z)))
        matched.append(left.pop(j))
    assert_allclose(np.array(matched), want, rtol=1e-10, atol=1e-13 * scale)


def jet_with_controls(name: str = "jet-transport") -> dict[str, Any]:
    return with_controls(name)


@pytest.mark.parametrize("full", [False, True])
@pytest.mark.parametrize("tau", [None, 1.0, 4.0])
@pytest.mark.parametrize("k", [0.0, 0.3, 1.5])
@pytest.mark.parametrize("name", ["light-airplane", "jet-transport"])
def test_the_closed_loop_roots_are_numpys_of_the_reference_matrix(
    name: str, k: float, tau: float | None, full: bool
) -> None:
    ac = with_controls(name)
    res = drcore.yaw_damper(ac, gain=k, washout_s=tau, model="full" if full else "exact")
    m = reference_closed_loop(ac, k, tau, full)
    assert_same_roots(roots_of(res), np.linalg.eigvals(m), np.abs(m).max())


def fleet_columns(n: int, seed: int) -> dict[str, Any]:
    cols: dict[str, Any] = random_columns(n, seed=seed, ixz=True)
    rng = np.random.default_rng(seed + 1)
    for c in CONTROLS:
        cols[c] = rng.uniform(-0.3, 0.3, n)
    cols["Cn_dr"] = -rng.uniform(0.02, 0.3, n)
    return cols


def row_of(cols: dict[str, Any], i: int) -> dict[str, Any]:
    derivs = {k: float(v[i]) for k, v in cols.items() if k.startswith("C")}
    top = {k: float(v[i]) for k, v in cols.items() if not k.startswith("C")}
    return {"units": "imperial", **top, "derivatives": derivs}


@pytest.mark.parametrize("full", [False, True])
@pytest.mark.parametrize("tau", [None, 2.0])
def test_a_random_fleet_closed_at_random_gains_has_numpys_roots(
    tau: float | None, full: bool
) -> None:
    n = 60
    cols = fleet_columns(n, seed=11)
    gains = np.random.default_rng(3).uniform(0.0, 3.0, n)
    res = drcore.yaw_damper_columns(cols, gain=gains, washout_s=tau, model="full" if full else
                                    "exact", errors="collect")  # fmt: skip
    compared = 0
    for i in range(n):
        if i in res["errors"] or not np.isfinite(res["gain"][i]):
            continue
        got = np.array([res[f"{c}_per_s"][i] for c in NAMES])
        got = got[np.isfinite(got)]
        m = reference_closed_loop(row_of(cols, i), float(gains[i]), tau, full)
        assert_same_roots(got, np.linalg.eigvals(m), np.abs(m).max())
        compared += 1
    assert compared >= n - 5


def dutch_at(
    ac: dict[str, Any], k: float, tau: float | None, near: complex
) -> tuple[float, float, float]:
    """zeta, omega_n and |phi/beta| of the closed loop's root nearest ``near``, by numpy."""
    m = reference_closed_loop(ac, k, tau, False)
    w, v = np.linalg.eig(m)
    j = int(np.argmin(np.abs(w - near)))
    lam = w[j]
    return -lam.real / abs(lam), abs(lam), abs(v[3, j] / v[0, j])


@pytest.mark.parametrize("tau", [None, 2.0, 5.0])
@pytest.mark.parametrize("zeta", [0.15, 0.3, 0.5])
@pytest.mark.parametrize("name", ["light-airplane", "jet-transport"])
def test_the_gain_for_a_damping_ratio_is_the_smallest_numpy_confirms(
    name: str, zeta: float, tau: float | None
) -> None:
    ac = with_controls(name)
    res = drcore.yaw_damper(ac, target={"damping_ratio": zeta}, washout_s=tau)
    k = res["gain"]
    if k is None:
        assert res["reason"].startswith(("the rudder cannot reach it", "the washout limits it"))
        return
    near = complex(res["dutch_roll"]["eigenvalue_per_s"]["re"],
                   res["dutch_roll"]["eigenvalue_per_s"]["im"])  # fmt: skip
    z_at, _, _ = dutch_at(ac, k, tau, near)
    assert z_at >= zeta - 1e-12
    if k == 0.0:  # the open loop meets it already: the range's lowest gain, and said so
        assert "target_met_at_lowest_gain" in [w["code"] for w in res["warnings"]]
        assert res["open_loop"]["dutch_roll"]["damping_ratio"] >= zeta
    else:
        z_below, _, _ = dutch_at(ac, k * (1 - TOL), tau, near)
        assert z_below < zeta
    assert_allclose(res["dutch_roll"]["damping_ratio"], z_at, rtol=1e-10)


def table_vi_level1_class3_b(zeta: float, wn: float, phib: float) -> bool:
    """MIL-F-8785C Table VI, Level 1, Class III, Category B (SPEC section 6), read here."""
    zw = 0.15 + (0.014 * (wn * wn * phib - 20.0) if wn * wn * phib > 20.0 else 0.0)
    return zeta >= min(max(0.08, zw / wn), 0.7) and wn >= 0.4


@pytest.mark.parametrize("tau", [None, 2.0])
def test_the_jet_brought_to_level_1_class_iii_b(tau: float | None) -> None:
    ac = with_controls("jet-transport")
    hq = {"class": "III", "category": "B"}
    res = drcore.yaw_damper(ac, target={"level": 1}, washout_s=tau, handling_qualities=hq)
    assert res["open_loop"]["levels"]["dutch_roll"] == 2
    assert res["levels"]["dutch_roll"] == 1
    k = res["gain"]
    dr = res["dutch_roll"]
    near = complex(dr["eigenvalue_per_s"]["re"], dr["eigenvalue_per_s"]["im"])
    assert table_vi_level1_class3_b(*dutch_at(ac, k, tau, near))
    assert not table_vi_level1_class3_b(*dutch_at(ac, k * (1 - TOL), tau, near))
    z, wn, phib = dutch_at(ac, k, tau, near)
    assert_allclose([dr["damping_ratio"], dr["natural_frequency_rad_s"], dr["phi_beta_ratio"]],
                    [z, wn, phib], rtol=1e-9)  # fmt: skip


def test_a_fleet_in_one_call_equals_the_single_calls() -> None:
    n = 25
    cols = fleet_columns(n, seed=21)
    target = {"damping_ratio": 0.25}
    res = drcore.yaw_damper_columns(cols, target=target, washout_s=3.0, errors="collect")
    for i in range(n):
        try:
            one = drcore.yaw_damper(row_of(cols, i), target=target, washout_s=3.0,
                                    locus_points=26)  # fmt: skip
        except drcore.InputError:
            assert i in res["errors"]
            continue
        if one["gain"] is None:
            assert np.isnan(res["gain"][i]) and res["reason"][i] == one["reason"]
        else:
            assert res["gain"][i] == one["gain"]
            assert res["damping_ratio"][i] == one["dutch_roll"]["damping_ratio"]


@pytest.mark.parametrize(("derivs", "got"), [({}, "nothing"), ({"Cn_dr": 0.0}, "0.0")])
def test_no_rudder_is_refused_by_name(derivs: dict[str, float], got: str) -> None:
    ac = drcore.examples()["jet-transport"]
    ac["derivatives"] |= derivs
    with pytest.raises(drcore.InputError) as err:
        drcore.yaw_damper(ac, gain=1.0)
    assert err.value.param == "Cn_dr" and err.value.got == got


@pytest.mark.parametrize(
    ("options", "param"),
    [
        ({}, "gain/target"),
        ({"gain": 1.0, "target": {"damping_ratio": 0.3}}, "gain/target"),
        ({"gain": -1.0}, "gain"),
        ({"target": {"level": 1}}, "handling_qualities"),
        ({"target": {"level": 4}, "handling_qualities": {"class": "I", "category": "A"}},
         "target.level"),
        ({"target": {"zeta": 0.3}}, "target.zeta"),
        ({"target": {"damping_ratio": 1.5}}, "target.damping_ratio"),
        ({"gain": 1.0, "washout_s": 0.0}, "washout_s"),
        ({"gain": 1.0, "gain_range": [1.0, 0.5]}, "gain_range.1"),
        ({"gain": 9.0, "gain_range": [0.0, 2.0]}, "gain"),
        ({"gain": 1.0, "model": "approximate"}, "model"),
        ({"gain": 1.0, "locus_points": 1}, "locus_points"),
    ],
)  # fmt: skip
def test_bad_options_are_refused_by_name(options: dict[str, Any], param: str) -> None:
    with pytest.raises(drcore.InputError) as err:
        drcore.yaw_damper(with_controls("jet-transport"), **options)
    assert err.value.param == param


@pytest.mark.parametrize(
    ("options", "param", "index"),
    [
        ({"gain": [0.5, 3.0, 0.2], "gain_range": [0.1, 2.0]}, "gain", 1),
        ({"gain": [0.5, 0.05, 0.2], "gain_range": [0.1, 2.0]}, "gain", 1),
        ({"gain": [0.5, 0.5]}, "gain", None),
        ({"gain": 0.5, "washout_s": [2.0, 2.0]}, "washout_s", None),
        ({"gain": [0.5, 0.5, 0.5], "target": {"damping_ratio": 0.3}}, "gain/target", None),
    ],
)  # fmt: skip
def test_a_fleets_bad_gain_or_washout_column_is_refused_by_name(
    options: dict[str, Any], param: str, index: int | None
) -> None:
    cols = fleet_columns(3, seed=5)
    with pytest.raises(drcore.InputError) as err:
        drcore.yaw_damper_columns(cols, **options)
    assert err.value.param == param and err.value.index == index


def test_a_fleets_gain_column_inside_a_range_not_from_zero_is_each_rows_closed_loop() -> None:
    cols = fleet_columns(3, seed=5)
    gains = np.array([0.5, 1.5, 0.2])
    res = drcore.yaw_damper_columns(cols, gain=gains, gain_range=[0.1, 2.0], errors="collect")
    for i in range(3):
        one = drcore.yaw_damper(row_of(cols, i), gain=float(gains[i]), gain_range=[0.1, 2.0],
                                locus_points=26)  # fmt: skip
        assert res["gain"][i] == gains[i]
        assert res["damping_ratio"][i] == one["dutch_roll"]["damping_ratio"]


def test_a_fleets_errors_are_by_row() -> None:
    cols = fleet_columns(4, seed=5)
    cols["Cn_dr"] = np.array([-0.1, -0.1, 0.0, -0.1])  # row 2: no rudder (the damper's check)
    cols["span"] = np.where(np.arange(4) == 3, -1.0, cols["span"])  # row 3: an input check
    res = drcore.yaw_damper_columns(cols, gain=0.5, errors="collect")
    assert list(res["errors"]) == [2, 3]
    assert [res["errors"][i].param for i in (2, 3)] == ["Cn_dr", "span"]
    assert np.isnan(res["gain"][2:]).all() and np.isfinite(res["gain"][:2]).all()


def test_an_unreachable_target_is_null_with_the_reason() -> None:
    ac = with_controls("jet-transport")
    res = drcore.yaw_damper(ac, target={"damping_ratio": 0.95})
    assert res["gain"] is None and res["dutch_roll"] is None
    assert res["reason"].startswith("the rudder cannot reach it")
    json.dumps(res, allow_nan=False)


def test_a_short_washout_limits_the_damper() -> None:
    ac = with_controls("jet-transport")
    res = drcore.yaw_damper(ac, target={"damping_ratio": 0.3}, washout_s=0.05)
    assert res["gain"] is None
    assert res["reason"].startswith("the washout limits it")
    plain = drcore.yaw_damper(ac, target={"damping_ratio": 0.3})
    assert plain["gain"] is not None


def test_the_root_locus_starts_at_the_open_loop_and_follows_the_dutch_roll() -> None:
    ac = with_controls("jet-transport")
    res = drcore.yaw_damper(ac, gain=0.5, washout_s=2.0, locus_points=11)
    locus = res["root_locus"]
    assert_allclose(locus["gain"], np.linspace(0.0, 5.0, 11), rtol=1e-15)
    first = locus["dutch_roll"][0]
    opened = res["open_loop"]["dutch_roll"]["eigenvalue_per_s"]
    jet = drcore.evaluate(ac, ["exact"])["methods"]["exact"]["eigenvalue_per_s"]
    for z in (opened, jet):
        assert_allclose([first["re"], first["im"]], [z["re"], z["im"]], rtol=1e-12)
    assert_allclose(locus["washout"][0]["re"], -0.5, rtol=1e-12)
    # Damping rises with the gain over the first part of the locus.
    z = locus["damping_ratio"]
    assert z[0] < z[1] < z[2]
    json.dumps(res, allow_nan=False)


def test_the_open_loop_matches_the_report() -> None:
    ac = with_controls("light-airplane")
    res = drcore.yaw_damper(ac, gain=0.0)
    rep = drcore.evaluate(ac, ["exact"])
    assert_allclose(res["dutch_roll"]["damping_ratio"],
                    rep["methods"]["exact"]["damping_ratio"], rtol=1e-10)  # fmt: skip
    assert_allclose(res["roll"]["time_constant_s"],
                    rep["other_modes"]["roll"]["time_constant_s"], rtol=1e-10)  # fmt: skip


def test_the_constants_are_as_documented() -> None:
    assert ydp.K_MAX == 5.0 and ydp.GAIN_TOL == 1e-9
    assert CONTROL_DERIVATIVES["jet-transport"]["Cn_dr"] < 0.0


def test_the_lapack_steps_of_the_bisection_give_newtons_gain(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """Every bisection step by LAPACK (as for a step Newton does not settle) instead of the
    compiled Newton: the same gains, to the bisection's tolerance, over a random fleet."""
    cols = fleet_columns(40, seed=31)
    target = {"damping_ratio": 0.25}
    newton = drcore.yaw_damper_columns(cols, target=target, washout_s=3.0, errors="collect")

    def unsettled(rows: np.ndarray, *args: Any) -> None:
        args[-1][rows] = True  # ``need``: every step LAPACK's

    monkeypatch.setattr(ydp, "bisect_all", unsettled)
    lapack = drcore.yaw_damper_columns(cols, target=target, washout_s=3.0, errors="collect")
    found = np.isfinite(newton["gain"])
    assert found.sum() >= 20
    np.testing.assert_array_equal(found, np.isfinite(lapack["gain"]))
    assert_allclose(lapack["gain"][found], newton["gain"][found], rtol=2 * ydp.GAIN_TOL)
    assert_allclose(lapack["damping_ratio"][found], newton["damping_ratio"][found], rtol=1e-8)


@pytest.mark.parametrize("name", ["light-airplane", "jet-transport"])
@pytest.mark.parametrize(
    "hq", [{"class": "III", "category": "B"}, {"class": "I", "category": "A"},
           {"class": "IV", "category": "C"}],
)  # fmt: skip
def test_the_open_loops_levels_are_the_reports(name: str, hq: dict[str, str]) -> None:
    ac = with_controls(name)
    res = drcore.yaw_damper(ac, gain=0.0, handling_qualities=hq)
    rep = drcore.evaluate(ac, ["exact"], handling_qualities=hq)["handling_qualities"]
    want = {"dutch_roll": rep["dutch_roll"]["exact"]["level"], "roll": rep["roll"]["level"],
            "spiral": rep["spiral"]["level"]}  # fmt: skip
    got = res["open_loop"]["levels"]
    assert {k: got[k] for k in want} == want
    assert {k: res["levels"][k] for k in want} == want  # K = 0 closes nothing
    assert_allclose(res["open_loop"]["dutch_roll"]["phi_beta_ratio"],
                    rep["dutch_roll"]["exact"]["phi_beta"], rtol=1e-9)  # fmt: skip
