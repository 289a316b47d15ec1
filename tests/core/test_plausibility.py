"""Plausibility warnings (the inputs issue, part 3): each on the unit or sign mistake it is for,
and none on real aircraft but what is true of them."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import drcore
from drcore.input_table import COMBINATIONS, INPUTS
from drcore.physics import plausibility
from drcore.physics.atmosphere import SLUG_PER_FT3, density_si, speed_of_sound_si, temperature_si

from .reference import random_columns, row, with_derivs

FT = 0.3048
LBF = 4.4482216152605
SLUG_FT2 = 1.3558179483314004
PLAUSIBILITY = set(plausibility.CODES)

JET = drcore.examples()["jet-transport"]
LIGHT = drcore.examples()["light-airplane"]
# Nelson, Flight Stability and Automatic Control (2nd ed.), App. B: the 747 at Mach 0.8 and
# 40,000 ft, derivatives per radian in stability axes.
B747: dict[str, Any] = {
    "name": "747", "units": "imperial", "wing_area": 5500.0, "span": 195.68,
    "weight": 636636.0, "ixx": 1.82e7, "izz": 4.97e7, "ixz": 9.7e5, "airspeed": 774.0,
    "altitude": 40000.0,
    "derivatives": {"CY_beta": -0.90, "CY_pbar": 0.0, "CY_rbar": 0.0, "Cl_beta": -0.16,
                    "Cl_pbar": -0.34, "Cl_rbar": 0.13, "Cn_beta": 0.16, "Cn_pbar": -0.026,
                    "Cn_rbar": -0.28},
}  # fmt: skip
LIGHT_SI: dict[str, Any] = {
    "units": "si", "wing_area": 185 * FT * FT, "span": 33 * FT, "mass": 2800 * LBF / 9.80665,
    "ixx": 1000 * SLUG_FT2, "izz": 3500 * SLUG_FT2, "airspeed": 180 * FT, "density": 1.225,
    "derivatives": LIGHT["derivatives"],
}  # fmt: skip
JET_SI: dict[str, Any] = {
    "units": "si", "wing_area": 2000 * FT * FT, "span": 120 * FT, "weight": 126000 * LBF,
    "ixx": 1.15e5 * SLUG_FT2, "izz": 4.07e6 * SLUG_FT2, "airspeed": 778.5 * FT,
    "altitude": 35000 * FT, "derivatives": JET["derivatives"],
}  # fmt: skip


def _plausibility(rep: dict[str, Any]) -> dict[str, list[dict[str, Any]]]:
    out: dict[str, list[dict[str, Any]]] = {}
    for w in rep["warnings"]:
        if w["code"] in PLAUSIBILITY:
            out.setdefault(w["code"], []).append(w)
    return out


@pytest.mark.parametrize(
    ("aircraft", "methods", "expected"),
    [
        (JET, None, {}),
        (LIGHT, None, {}),
        (LIGHT_SI, None, {}),
        (JET_SI, None, {}),
        (JET, ["full"], {}),
        # The 747: its I_xz is true of it, and neglected by the default methods.
        (B747, None, {"ixz_ignored": [["ixz"]]}),
        (B747, ["full"], {}),
        (B747, ["exact", "full"], {"ixz_ignored": [["ixz"]]}),
    ],
    ids=["jet", "light", "light-si", "jet-si", "jet-full", "747", "747-full", "747-exact+full"],
)
def test_real_aircraft_trigger_only_what_is_true_of_them(
    aircraft: dict[str, Any], methods: list[str] | None, expected: dict[str, list[list[str]]]
) -> None:
    rep = drcore.evaluate(aircraft, methods) if methods else drcore.evaluate(aircraft)
    got = {code: [w["inputs"] for w in ws] for code, ws in _plausibility(rep).items()}
    assert got == expected


def test_the_747_ixz_warning_names_the_methods_that_neglect_it() -> None:
    [w] = _plausibility(drcore.evaluate(B747, ["exact", "improved", "full"]))["ixz_ignored"]
    assert w["methods"] == ["exact", "improved"]
    assert "ixz (in stability axes) = 970000 slug ft^2" in w["message"] and "'full'" in w["message"]


MISTAKES = [
    # density in kg/m^3 under imperial units
    ({**JET, "density": 1.225}, "implausible_input", ["density"],
     ["1.225 slug/ft^3", "515.4 times sea level", "is it in kg/m^3? units is 'imperial'"]),
    # an SI aircraft labelled imperial
    ({**LIGHT_SI, "units": "imperial"}, "implausible_input", ["density"], ["is it in kg/m^3?"]),
    # altitude typed in feet under SI
    ({**JET_SI, "altitude": 35000.0}, "implausible_input", ["altitude"],
     ["altitude 35000 m", "-450 .. 30000 m", "is it in ft? units is 'si'"]),
    # mass typed into weight, in either system
    ({**JET, "weight": 126000 / 32.174}, "implausible_combination", ["izz", "weight", "span"],
     ["k_z / b", "0.05 .. 0.6"]),
    ({**JET_SI, "weight": 126000 * LBF / 9.80665}, "implausible_combination",
     ["izz", "weight", "span"], ["k_z / b"]),
    # beta-derivatives per degree
    (with_derivs(JET, CY_beta=-0.812 / 57.3, Cl_beta=-0.177 / 57.3, Cn_beta=0.129 / 57.3),
     "derivative_per_degree", ["CY_beta", "Cl_beta", "Cn_beta"],
     ["CY_beta = -0.01417", "are they per degree?"]),
    # a roll-damping sign error
    (with_derivs(JET, Cl_pbar=0.312), "unusual_derivative_sign", ["Cl_pbar"],
     ["Cl_pbar = 0.312 > 0", "roll damping"]),
    (with_derivs(JET, Cl_pbar=0.312), "roll_divergent", ["Cl_pbar"], ["+11.19 1/s"]),
    (with_derivs(JET, Cn_rbar=0.165), "unusual_derivative_sign", ["Cn_rbar"], ["yaw damping"]),
    (with_derivs(JET, CY_beta=0.812), "unusual_derivative_sign", ["CY_beta"], ["> 0"]),
    # a divergent spiral: informational, with its time to double
    (with_derivs(JET, Cl_beta=-0.02), "spiral_divergent", [], ["time to double"]),
    # C_Y,pbar beside methods that neglect it
    (with_derivs(JET, CY_pbar=0.1), "cy_pbar_ignored", ["CY_pbar"], ["CY_pbar = 0.1"]),
    # airspeed in m/s under imperial: Mach 0.24 there is plausible, but the lift is not
    ({**JET, "airspeed": 778.5 * FT}, "implausible_combination",
     ["weight", "density", "airspeed", "wing_area"], ["lift coefficient"]),
    # Mach 3.6
    ({**JET, "airspeed": 3500.0}, "implausible_combination", ["airspeed", "density"],
     ["Mach number", "0.008 .. 3"]),
]  # fmt: skip


@pytest.mark.parametrize(
    ("aircraft", "code", "inputs", "said"),
    MISTAKES,
    ids=[f"{m[1]}-{'-'.join(m[2]) or 'none'}-{k}" for k, m in enumerate(MISTAKES)],
)
def test_each_mistake_is_warned_of(
    aircraft: dict[str, Any], code: str, inputs: list[str], said: list[str]
) -> None:
    rep = drcore.evaluate(aircraft)
    found = _plausibility(rep).get(code, [])
    assert inputs in [w["inputs"] for w in found], found
    w = next(w for w in found if w["inputs"] == inputs)
    assert all(s in w["message"] for s in said), w["message"]


def test_each_input_range_warns_outside_and_not_inside() -> None:
    """Every input with a range, in both unit systems: just inside is quiet, just outside warned
    (the derivatives' sign and size rules aside, whose ranges this moves the value within)."""
    for system, base in ((0, JET), (1, JET_SI)):
        for spec in INPUTS:
            if spec.plausible is None:
                continue
            lo, hi = spec.plausible[system]
            for value, warned in ((lo * 1.01 if lo > 0 else lo * 0.99, False), (hi * 1.02, True)):
                ac = _with(base, spec.name, value)
                codes = _plausibility(drcore.evaluate(ac))
                named = [w["inputs"] for w in codes.get("implausible_input", [])]
                assert ([spec.name] in named) is warned, (system, spec.name, value, named)


def _with(base: dict[str, Any], name: str, value: float) -> dict[str, Any]:
    ac = dict(base)
    if name in ac.get("derivatives", {}) or name.startswith("C"):
        return with_derivs(ac, **{name: value})
    pair = {"weight": "mass", "mass": "weight", "density": "altitude", "altitude": "density"}
    if name in pair:
        ac.pop(pair[name], None)
    ac[name] = value
    return ac


def test_the_combinations_are_the_formulas() -> None:
    """Mach number, radii of gyration, wing loading and lift coefficient, computed here from
    the inputs and the 1976 atmosphere, against the columns."""
    cols = random_columns(200, seed=4)
    answer = drcore.evaluate_columns(cols, "imperial")["plausibility"]
    mass = cols["weight"] / 32.174
    rho_si = cols["density"] * SLUG_PER_FT3
    # The standard atmosphere's temperature at the density: its altitude found by bisection.
    z = np.array([_altitude_of(r) for r in rho_si])
    sound = np.array([speed_of_sound_si(temperature_si(h)) for h in z]) / FT
    want = {
        "mach_number": cols["airspeed"] / sound,
        "radius_x": np.sqrt(cols["ixx"] / mass) / cols["span"],
        "radius_z": np.sqrt(cols["izz"] / mass) / cols["span"],
        "wing_loading": cols["weight"] / cols["wing_area"],
        "lift_coefficient": cols["weight"]
        / (0.5 * cols["density"] * cols["airspeed"] ** 2 * cols["wing_area"]),
    }
    assert [c.name for c in COMBINATIONS][1:] == list(want)[1:]
    for k, v in want.items():
        np.testing.assert_allclose(np.ma.getdata(answer[k]), v, rtol=1e-9, err_msg=k)


def _altitude_of(rho: float) -> float:
    lo, hi = -20000.0, 86000.0  # the first layer continued below -5 km, as drcore does
    for _ in range(100):
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if density_si(mid) > rho else (lo, mid)
    return 0.5 * (lo + hi)


def test_columns_rows_and_the_sweep_agree() -> None:
    """The columns' warn_<code> flags are the row reports' plausibility warnings, row for row;
    the sweep lists each code once with its number of points."""
    cols = random_columns(120, seed=8, ixz=True)
    cols["density"][::7] *= SLUG_PER_FT3  # kg/m^3 values
    cols["Cl_pbar"][3::11] *= -1.0
    answer = drcore.evaluate_columns(cols, "imperial")["plausibility"]
    reports = drcore.evaluate_batch([row(cols, i) for i in range(120)])
    for code in plausibility.CODES:
        flags = [code in _plausibility(rep) for rep in reports]
        np.testing.assert_array_equal(answer[f"warn_{code}"], flags, err_msg=code)
    assert answer["warn_implausible_input"].sum() >= 120 // 7
    s = drcore.sweep(JET, "density", [0.0007382, 1.225, 1.0])
    [w] = [w for w in s["warnings"] if w["code"] == "implausible_input"]
    assert w["points"] == 2 and w["inputs"] == ["density"]


def test_fields_that_do_not_ask_compute_no_plausibility() -> None:
    answer = drcore.evaluate_columns(
        {k: np.array([v]) for k, v in row_columns(JET).items()}, "imperial",
        fields=["damping_ratio"],
    )  # fmt: skip
    assert "plausibility" not in answer
    narrow = drcore.evaluate_columns(
        {k: np.array([v]) for k, v in row_columns(JET).items()}, "imperial",
        fields=["warn_roll_divergent"],
    )  # fmt: skip
    assert list(narrow["plausibility"]) == ["warn_roll_divergent"]


def row_columns(ac: dict[str, Any]) -> dict[str, float]:
    top = {k: v for k, v in ac.items() if k not in ("name", "units", "derivatives")}
    return {**top, **ac["derivatives"]}


def test_the_readme_example_is_what_drcore_says() -> None:
    from pathlib import Path

    readme = (Path(__file__).resolve().parents[2] / "README.md").read_text(encoding="utf-8")
    [w] = _plausibility(drcore.evaluate({**JET, "density": 1.225}))["implausible_input"]
    assert f'"message": "{w["message"]}"' in readme


def test_a_slow_uav_is_plausible() -> None:
    """A hand-launched UAV at 6 m/s: Mach 0.018, inside the range (the review's case)."""
    uav = {
        "units": "si", "wing_area": 0.3, "span": 1.5, "mass": 0.6, "ixx": 0.03, "izz": 0.06,
        "airspeed": 6.0, "altitude": 100.0, "derivatives": LIGHT["derivatives"],
    }  # fmt: skip
    assert "implausible_combination" not in _plausibility(drcore.evaluate(uav))
