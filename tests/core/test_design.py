"""Level boundaries (drcore.design, issue 21 item 2): each boundary found agrees with the change
of Level on a dense sweep (evaluate_columns, a different path: no search) to the sweep's
resolution; the aircraft at the value returned has the Level claimed and, a tolerance back
toward its own value, the current one; and where Table VI's zeta omega_n, Table VII or Table
VIII binds, scipy's roots of the SPEC's matrix (tests/core/reference.py) put the damping rate,
the roll time constant or the spiral time to double on the minimum."""

from __future__ import annotations

import doctest
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest
import scipy.linalg

import drcore
from drcore import design
from drcore.input_table import by_name

from .reference import assert_finite_report, random_columns, reference_matrices, row

JET_HQ = {"class": "III", "category": "B"}  # the README's jet: Level 2
LIGHT_HQ = {"class": "I", "category": "B"}
DENSE = 4001


def _cases() -> list[tuple[str, dict[str, Any], dict[str, str]]]:
    ex = drcore.examples()
    return [("jet", ex["jet-transport"], JET_HQ), ("light", ex["light-airplane"], LIGHT_HQ)]


@pytest.fixture(scope="module")
def answers() -> dict[str, dict[str, Any]]:
    return {name: design.requirements(ac, hq) for name, ac, hq in _cases()}


def _with(ac: dict[str, Any], param: str, value: float) -> dict[str, Any]:
    if by_name(param).derivative:
        return {**ac, "derivatives": {**ac["derivatives"], param: value}}
    return {**ac, param: value}


def _levels(ac: dict[str, Any], hq: dict[str, str], param: str, values: np.ndarray,
            methods: tuple[str, ...]) -> dict[str, np.ndarray]:  # fmt: skip
    """Each mode's Level (NaN: none) along ``values`` of ``param``, by evaluate_columns."""
    cols = {k: v for k, v in ac.items() if k not in ("name", "units", "derivatives")}
    cols |= ac["derivatives"]
    cols[param] = values
    res = drcore.evaluate_columns(cols, ac["units"], ("exact", *methods), handling_qualities=hq)
    out = {m: np.ma.filled(res[m]["hq_level"].astype(float), np.nan) for m in methods}
    for mode in ("roll", "spiral"):
        out[mode] = np.ma.filled(res["handling_qualities"][f"{mode}_level"].astype(float), np.nan)
    return out


def _member(level: np.ndarray, target: int) -> np.ndarray:
    return np.isfinite(level) & (np.nan_to_num(level, nan=9.0) <= target)


def _runs(changed: np.ndarray) -> list[tuple[int, int]]:
    """The runs [start, stop) of True in ``changed``."""
    edges = np.flatnonzero(np.diff(np.concatenate([[0], changed.astype(np.int8), [0]])))
    return list(zip(edges[::2].tolist(), edges[1::2].tolist(), strict=True))


def _step(x: np.ndarray, at: float) -> float:
    """The dense grid's spacing at ``at``."""
    k = int(np.clip(np.searchsorted(x, at), 1, x.size - 1))
    return float(x[k] - x[k - 1])


@pytest.mark.parametrize("case", ["jet", "light"])
@pytest.mark.parametrize("param", design.DEFAULT_PARAMETERS)
def test_boundaries_agree_with_a_dense_sweep(
    case: str, param: str, answers: dict[str, dict[str, Any]]
) -> None:
    """Along each input, the nearest change of Level on a 4001-point sweep (evenly, or evenly
    in the logarithm for the inertias) is where the search put it, to the sweep's spacing."""
    _, ac, hq = next(c for c in _cases() if c[0] == case)
    ans = answers[case]
    spec = by_name(param)
    assert spec.plausible is not None
    x0 = ans["roll"][param]["value"]
    lo, hi = spec.plausible[0]
    lo, hi = min(lo, x0), max(hi, x0)
    positive = spec.domain == "positive"
    x = np.geomspace(lo, hi, DENSE) if positive else np.linspace(lo, hi, DENSE)
    u, u0 = (np.log(x), math.log(x0)) if positive else (x, x0)
    cell = (u[-1] - u[0]) / (design.GRID - 1)
    methods = tuple(ans["methods"])
    levels = _levels(ac, hq, param, x, methods)
    entries = {m: ans["methods"][m]["dutch_roll"][param] for m in methods}
    entries |= {mode: ans[mode][param] for mode in ("roll", "spiral")}
    checked = 0
    for mode, e in entries.items():
        c = e["level"]
        for side in ("better", "worse"):
            if side == "better" and c == 1:
                assert e["better"] is None
                continue
            if side == "worse" and c is None:
                assert e["worse"] is None
                continue
            target = (3 if c is None else c - 1) if side == "better" else c
            inside0 = side == "worse"
            runs = _runs(_member(levels[mode], target) != inside0)
            got = e[side]
            # Each run of the other membership, nearest first: the search finds the first, or
            # steps over runs narrower than its grid's cell (as documented) to a later one.
            runs.sort(key=lambda r: min(abs(u[r[0]] - u0), abs(u[r[1] - 1] - u0)))
            for start, stop in runs:
                edge = x[start] if u[start] > u0 else x[stop - 1]  # its end nearer x0
                if got is not None and abs(got["value"] - edge) <= 1.01 * _step(x, edge):
                    break
                assert u[stop - 1] - u[start] < cell, (mode, side, got, edge)
            else:
                assert got is None, (mode, side, got)
            checked += got is not None
    assert checked or all(e["better"] is None and e["worse"] is None for e in entries.values())


def _boundaries(ans: dict[str, Any]) -> list[tuple[str, str, str, dict[str, Any], str]]:
    """(mode key, input, side, entry, where) of every boundary of an answer."""
    out = []
    for m, res in ans["methods"].items():
        for p, e in res["dutch_roll"].items():
            out += [(m, p, s, e, "dutch_roll") for s in ("better", "worse") if e[s] is not None]
    for mode in ("roll", "spiral"):
        for p, e in ans[mode].items():
            out += [(mode, p, s, e, mode) for s in ("better", "worse") if e[s] is not None]
    return out


def _level_of(rep: dict[str, Any], key: str) -> int | None:
    hq = rep["handling_qualities"]
    mode = hq[key] if key in ("roll", "spiral") else hq["dutch_roll"][key]
    return None if mode is None else mode["level"]  # None: not such a mode (coupled)


@pytest.mark.parametrize("case", ["jet", "light"])
def test_the_level_at_each_boundary_is_as_claimed(
    case: str, answers: dict[str, dict[str, Any]]
) -> None:
    """drcore.evaluate at each value returned gives the Level claimed; a tolerance back toward
    the aircraft's own value, a Level on the aircraft's side of the boundary (the current one,
    or a better one passed on the way to a worse)."""
    _, ac, hq = next(c for c in _cases() if c[0] == case)
    ans = answers[case]
    bounds = _boundaries(ans)
    assert len(bounds) >= 10
    methods = list(ans["methods"])
    for key, p, side, e, _ in bounds:
        v, x0 = e[side]["value"], e["value"]
        rep = drcore.evaluate(_with(ac, p, v), methods, handling_qualities=hq)
        assert _level_of(rep, key) == e[side]["level"], (key, p, side)
        back = v + math.copysign(2 * design.RTOL * max(abs(v), abs(x0), 1e-2), x0 - v)
        rep = drcore.evaluate(_with(ac, p, back), methods, handling_qualities=hq)
        near = _level_of(rep, key)
        level = e[side]["level"]
        if side == "better":
            assert level is not None and (e["level"] is None or level < e["level"])
            assert near is None or near > level, (key, p, side, back)
        else:
            assert level is None or level > e["level"]
            assert near is not None and near <= e["level"], (key, p, side, back)


# Table VI for Category B, every class (SPEC section 6, written out here): per Level the
# minimum zeta, zeta omega_n (rad/s) and omega_n (rad/s), the increment of zeta omega_n per
# (rad/s)^2 of omega_n^2 |phi/beta| above 20; Class III needs no zeta above 0.7. Table VII for
# Class III and Class I in Category B, Table VIII for Category B (s).
TABLE_VI_B = ((0.08, 0.15, 0.4), (0.02, 0.05, 0.4), (0.0, 0.0, 0.4))
INCREMENT = (0.014, 0.009, 0.005)
ROLL_MAX_B = (1.4, 3.0, 10.0)
SPIRAL_MIN_B = (20.0, 8.0, 4.0)


def _scipy_modes(ac: dict[str, Any], near: dict[str, complex]) -> dict[str, Any]:
    """The exact Dutch-roll root (1/s), its |phi/beta|, the roll and spiral roots (1/s), from
    scipy's eigenvalues and eigenvectors of the SPEC's matrix: each the root nearest drcore's
    (``near``; which root is which mode is the identification's rule, SPEC section 2)."""
    a, _ = reference_matrices(ac)
    a[0, 1] = 0.0
    w, v = scipy.linalg.eig(a)
    w = w * (2 * ac["airspeed"] / ac["span"])
    pick = {mode: int(np.argmin(np.abs(w - z))) for mode, z in near.items()}
    k = pick["dutch"]
    return {"dutch": w[k], "phi_beta": abs(v[4, k] / v[0, k]),
            **{m: w[pick[m]].real for m in ("roll", "spiral") if m in pick}}  # fmt: skip


def _per_s(value: dict[str, float] | None) -> complex:
    return complex(value["re"], abs(value["im"])) if value is not None else complex(np.nan)


def _against_scipy(ac: dict[str, Any], hq: dict[str, str], ans: dict[str, Any]) -> set[str]:
    """Each continuous boundary of the exact Dutch roll, roll and spiral against scipy (see
    the test); the governing requirements checked."""
    assert hq["category"] == "B"
    checked: set[str] = set()
    for key, p, side, e, _ in _boundaries(ans):
        b = e[side]
        if key not in ("exact", "roll", "spiral") or b["governing"] == "mode_change":
            continue
        level = b["level"] if side == "better" else e["level"]  # the Level entered or left
        at = _with(ac, p, b["value"])
        rep = drcore.evaluate(at, ["exact"])
        near = {"dutch": _per_s(rep["methods"]["exact"]["eigenvalue_per_s"])}
        for mode in ("roll", "spiral"):
            if rep["other_modes"][mode] is not None:
                near[mode] = _per_s(rep["other_modes"][mode]["eigenvalue_per_s"])
        roots = _scipy_modes(at, near)
        sigma, wn = -roots["dutch"].real, abs(roots["dutch"])
        zeta_min, zw_min, wn_min = TABLE_VI_B[level - 1]
        zw_min += INCREMENT[level - 1] * max(wn * wn * roots["phi_beta"] - 20.0, 0.0)
        zeta_req = max(zeta_min, zw_min / wn)
        if hq["class"] == "III":
            zeta_req = min(zeta_req, 0.7)
        g = b["governing"]
        if g == "zeta_omega_n":
            got, want = sigma, zw_min
        elif g == "zeta":
            got, want = sigma / wn, zeta_req
        elif g == "omega_n":
            got, want = wn, wn_min
        elif g == "roll_time_constant":
            got, want = -1.0 / roots["roll"], ROLL_MAX_B[level - 1]
        else:
            got, want = math.log(2) / roots["spiral"], SPIRAL_MIN_B[level - 1]
        # rtol, and atol for a minimum of 0 (Level 3: zeta > 0).
        np.testing.assert_allclose(got, want, rtol=1e-6, atol=1e-7, err_msg=f"{key} {p} {b}")
        checked.add(b["governing"])
    return checked


@pytest.mark.parametrize("case", ["jet", "light"])
def test_binding_minima_against_scipy(case: str, answers: dict[str, dict[str, Any]]) -> None:
    """At each boundary of the exact Dutch roll, the roll or the spiral, scipy's roots and
    eigenvector of the SPEC's matrix at the value returned put the governing quantity on its
    minimum (Tables VI-VIII written out above, the zeta omega_n increment from scipy's
    |phi/beta|): zeta omega_n = the damping rate, zeta, omega_n, tau_R, ln 2 / the spiral
    root. (A mode_change boundary is a jump, not a minimum reached.)"""
    _, ac, hq = next(c for c in _cases() if c[0] == case)
    checked = _against_scipy(ac, hq, answers[case])
    assert {"zeta_omega_n", "roll_time_constant", "spiral_time_to_double"} <= checked


def test_binding_minima_against_scipy_on_a_random_fleet() -> None:
    """The same on six aircraft of the wide random fleet, each class in Category B."""
    cols = random_columns(6, seed=7)
    checked: set[str] = set()
    for i, cls in enumerate(("I", "II-C", "II-L", "III", "IV", "I")):
        ac, hq = row(cols, i), {"class": cls, "category": "B"}
        checked |= _against_scipy(ac, hq, drcore.requirements(ac, hq))
    assert len(checked) >= 4, checked


def test_the_readme_jet_in_one_call() -> None:
    """The README's question (the jet, Class III, Category B, Level 2: how much more yaw
    damping makes it Level 1?) in one call. Its Newton example held Level 1's required zeta
    fixed (0.1035 at the current omega_n) and overshot to C_n,rbar = -0.22304; with omega_n
    moving along, the boundary (zeta omega_n = 0.15 rad/s) is nearer. The smallest relative
    change of one input is I_zz's."""
    jet = drcore.examples()["jet-transport"]
    ans = drcore.requirements(jet, JET_HQ)
    e = ans["methods"]["exact"]["dutch_roll"]["Cn_rbar"]
    assert e["level"] == 2
    assert e["better"]["level"] == 1 and e["better"]["governing"] == "zeta_omega_n"
    np.testing.assert_allclose(e["better"]["value"], -0.2224887, atol=1e-7)
    small = ans["methods"]["exact"]["smallest_change"]
    assert small["input"] == "izz" and small["level"] == 1
    np.testing.assert_allclose(small["to"], 3.1235305e6, rtol=1e-7)
    rel = 1 - small["to"] / small["from"]
    np.testing.assert_allclose(small["relative_change"], rel, rtol=1e-12)
    # Every other input's Level-1 value is a larger relative change (or none in range).
    for p, entry in ans["methods"]["exact"]["dutch_roll"].items():
        if entry["better"] is not None and entry["value"] != 0 and p != "izz":
            rel = abs(entry["better"]["value"] / entry["value"] - 1)
            assert rel > small["relative_change"], p
    assert ans["standard"] == "MIL-F-8785C" and ans["units"] == "imperial"
    assert ans["kernel_calls"] <= 25  # for 11 inputs, three modes, two methods


def test_another_requirement_set_moves_the_boundary(jet: dict[str, Any]) -> None:
    """The textbook reading of MIL-F-8785C asks Category C, Class III for zeta omega_n 0.15
    rather than 0.10: the jet in Category C is then Level 2 (0.125 rad/s), and its C_n,rbar
    boundary to Level 1 is Category B's; the answer names the set."""
    hq = {"class": "III", "category": "C"}
    default = drcore.requirements(jet, hq, ["Cn_rbar"])
    assert default["standard"] == "MIL-F-8785C"
    assert default["methods"]["exact"]["dutch_roll"]["Cn_rbar"]["level"] == 1
    book = drcore.requirements(jet, {**hq, "requirements": "MIL-F-8785C (textbook)"}, ["Cn_rbar"])
    assert book["standard"] == "MIL-F-8785C (textbook)"
    e = book["methods"]["exact"]["dutch_roll"]["Cn_rbar"]
    assert e["level"] == 2 and e["better"]["governing"] == "zeta_omega_n"
    b = drcore.requirements(jet, JET_HQ, ["Cn_rbar"])["methods"]["exact"]["dutch_roll"]["Cn_rbar"]
    np.testing.assert_allclose(e["better"]["value"], b["better"]["value"], rtol=1e-8)


def test_one_input_takes_a_few_kernel_calls(jet: dict[str, Any]) -> None:
    ans = drcore.requirements(jet, JET_HQ, ["Cn_rbar"])
    assert ans["parameters"] == ["Cn_rbar"] and list(ans["roll"]) == ["Cn_rbar"]
    assert ans["kernel_calls"] <= 12


# The light airplane in SI units (SPEC section 4's values converted: ft 0.3048 m, lbf
# 4.4482216152605 N; a slug 14.593902937 kg; g the imperial 32.174 ft/s^2 converted, not the
# SI standard, which differs by 1.5e-6).
_FT, _LBF, _SLUG = 0.3048, 4.4482216152605, 14.593902937
LIGHT_SI = {
    "units": "si", "wing_area": 185.0 * _FT**2, "span": 33.0 * _FT, "weight": 2800.0 * _LBF,
    "ixx": 1000.0 * _SLUG * _FT**2, "izz": 3500.0 * _SLUG * _FT**2, "airspeed": 180.0 * _FT,
    "density": 0.0023769 * _SLUG / _FT**3, "gravity": 32.174 * _FT,
    "derivatives": drcore.examples()["light-airplane"]["derivatives"],
}  # fmt: skip


def test_other_methods_and_units(light: dict[str, Any]) -> None:
    """Traditional (no gradient: secant steps), and SI units (the SI plausible ranges): the
    Levels at the values returned are as claimed; the same aircraft in SI has its boundaries
    where the imperial one has them, converted (to the tolerance)."""
    params = ["Cn_beta", "Cn_rbar", "izz"]
    for ac in (light, LIGHT_SI):
        ans = drcore.requirements(ac, LIGHT_HQ, params, ["traditional", "exact"])
        assert list(ans["methods"]) == ["traditional", "exact"] and ans["units"] == ac["units"]
        for key, p, side, e, _ in _boundaries(ans):
            rep = drcore.evaluate(_with(ac, p, e[side]["value"]), ["traditional", "exact"],
                                  handling_qualities=LIGHT_HQ)  # fmt: skip
            assert _level_of(rep, key) == e[side]["level"], (ac["units"], key, p, side)
    imp = drcore.requirements(light, LIGHT_HQ, ["Cn_rbar"])["methods"]["exact"]["dutch_roll"]
    si = drcore.requirements(LIGHT_SI, LIGHT_HQ, ["Cn_rbar"])["methods"]["exact"]["dutch_roll"]
    for side in ("better", "worse"):
        if imp["Cn_rbar"][side] is None:
            assert si["Cn_rbar"][side] is None
            continue
        np.testing.assert_allclose(si["Cn_rbar"][side]["value"], imp["Cn_rbar"][side]["value"],
                                   rtol=1e-8)  # fmt: skip


def test_an_aircraft_object_answers_as_its_dict(jet: dict[str, Any]) -> None:
    a = drcore.requirements(drcore.Aircraft.from_dict(jet), JET_HQ, ["Cn_rbar"])
    assert a == drcore.requirements(jet, JET_HQ, ["Cn_rbar"])


def test_degenerate_aircraft_answer_nulls_not_nan(jet: dict[str, Any]) -> None:
    """Directionally unstable (no oscillatory Dutch roll): Level none, a better value where
    C_n,beta restores one, and every number finite."""
    bad = _with(jet, "Cn_beta", -0.05)
    ans = drcore.requirements(bad, JET_HQ)
    assert_finite_report(ans)
    e = ans["methods"]["exact"]["dutch_roll"]["Cn_beta"]
    assert e["level"] is None and e["worse"] is None
    assert e["better"] is not None and e["better"]["value"] > -0.05


def test_the_aircraft_may_carry_its_handling_qualities(jet: dict[str, Any]) -> None:
    a = drcore.requirements({**jet, "handling_qualities": JET_HQ}, None, ["Cn_rbar"])
    b = drcore.requirements(jet, JET_HQ, ["Cn_rbar"])
    assert a["methods"] == b["methods"]


@pytest.mark.parametrize(
    ("kwargs", "field", "said"),
    [
        ({"handling_qualities": None}, "handling_qualities", "class and category"),
        ({"parameters": ["Cn_rbarr"]}, "parameters", "'Cn_rbarr'"),
        ({"parameters": []}, "parameters", "at least one"),
        ({"parameters": ["mass"]}, "parameters", "'mass'"),  # the jet gives its weight
        ({"methods": ["exakt"]}, "methods", "exakt"),
    ],
)
def test_bad_requests_name_the_field(
    jet: dict[str, Any], kwargs: dict[str, Any], field: str, said: str
) -> None:
    args = {"handling_qualities": JET_HQ, **kwargs}
    with pytest.raises(drcore.InputError) as info:
        drcore.requirements(jet, **args)
    assert info.value.param == field
    assert said in str(info.value)


def test_the_docs_example_runs() -> None:
    """docs/design.md's example, as a doctest: its numbers are what drcore says."""
    path = Path(__file__).resolve().parents[2] / "docs" / "design.md"
    result = doctest.testfile(str(path), module_relative=False, optionflags=doctest.ELLIPSIS)
    assert result.attempted >= 8 and result.failed == 0


@pytest.mark.parametrize("seed", [5, 6])
def test_the_levels_claimed_hold_on_a_random_fleet(seed: int) -> None:
    """Over aircraft of the wide random fleet (low roll damping, directional instability, the
    coupled roll-spiral among them), in each class and category: every answer is finite, and
    drcore.evaluate at each value returned has the Level claimed, a tolerance back a Level on
    the current side."""
    cols = random_columns(6, seed=seed)
    for i, (cls, cat) in enumerate(
        [("I", "A"), ("II-L", "C"), ("III", "B"), ("IV", "A"), ("II-C", "C"), ("I", "B")]
    ):
        ac = row(cols, i)
        hq = {"class": cls, "category": cat}
        ans = drcore.requirements(ac, hq)
        assert_finite_report(ans)
        for key, p, side, e, _ in _boundaries(ans):
            v, x0 = e[side]["value"], e["value"]
            rep = drcore.evaluate(_with(ac, p, v), list(ans["methods"]), handling_qualities=hq)
            assert _level_of(rep, key) == e[side]["level"], (i, key, p, side)
            back = v + math.copysign(2 * design.RTOL * max(abs(v), abs(x0), 1e-2), x0 - v)
            rep = drcore.evaluate(_with(ac, p, back), list(ans["methods"]), handling_qualities=hq)
            near = _level_of(rep, key)
            if side == "better":
                assert near is None or near > e[side]["level"], (i, key, p, side)
            else:
                assert near is not None and near <= e["level"], (i, key, p, side)
