"""Responses to the controls (SPEC section 10): step, pulse and doublet of aileron or rudder,
against the exact solution built here from the raw inputs (test_controls' reference system, psi
added as the integral of r) with scipy.linalg.expm of the augmented matrix, sample by sample
from t = 0 (not stepped), and against scipy.signal.lsim with a zero-order hold where every
change of the input falls on a sample."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
import scipy.linalg
import scipy.signal
from numpy.testing import assert_allclose

import drcore

from .test_controls import fleet, reference_system, with_controls

SERIES = ("beta_deg", "p_deg_s", "r_deg_s", "phi_deg", "psi_deg")


def reference_5(ac: dict[str, Any], full: bool) -> tuple[np.ndarray, np.ndarray]:
    """(A, B) over (beta, p, r, phi, psi) in s, rad, rad/s: psi' = r."""
    a4, b4 = reference_system(ac, full)
    a = np.zeros((5, 5))
    a[:4, :4] = a4
    a[4, 2] = 1.0
    b = np.zeros((5, 2))
    b[:4] = b4
    return a, b


def input_of(spec: dict[str, Any]) -> list[tuple[float, float]]:
    """The input as (time it starts, level in rad) pieces, from the raw request."""
    amp = math.radians(spec.get("amplitude_deg", 1.0))
    t0 = spec.get("start_s", 0.0)
    w = spec.get("width_s", 1.0)
    if spec["shape"] == "step":
        return [(0.0, 0.0), (t0, amp)]
    if spec["shape"] == "pulse":
        return [(0.0, 0.0), (t0, amp), (t0 + w, 0.0)]
    return [(0.0, 0.0), (t0, amp), (t0 + w, -amp), (t0 + 2 * w, 0.0)]


def exact_solution(
    ac: dict[str, Any], full: bool, x0: np.ndarray, spec: dict[str, Any], t: np.ndarray
) -> np.ndarray:
    """x(t) for each t (rows), from t = 0 through each piece by exp([[A h, b h], [0, 0]])."""
    a, b = reference_5(ac, full)
    col = b[:, 0 if spec["control"] == "aileron" else 1]
    pieces = input_of(spec)
    aug = np.zeros((6, 6))
    out = np.empty((t.size, 5))
    for k, tk in enumerate(t):
        x = x0.copy()
        for p, (start, level) in enumerate(pieces):
            end = pieces[p + 1][0] if p + 1 < len(pieces) else math.inf
            if start >= tk:
                break
            h = min(end, tk) - start
            if h <= 0.0:
                continue
            aug[:5, :5], aug[:5, 5] = a * h, col * h
            e = scipy.linalg.expm(aug)
            x = e[:5, :5] @ x + e[:5, 5] * level
        out[k] = x
    return out


def initial(x0_deg: dict[str, float]) -> np.ndarray:
    return np.radians([x0_deg.get(k, 0.0) for k in ("beta_deg", "p_deg_s", "r_deg_s",
                                                     "phi_deg")] + [0.0])  # fmt: skip


def states(got: dict[str, Any]) -> np.ndarray:
    return np.radians(np.array([got[s] for s in SERIES]).T)


def assert_series(have: np.ndarray, want: np.ndarray, rtol: float = 1e-10) -> None:
    """Each state to ``rtol`` of the largest it reaches (a state crossing zero has no relative
    error at the crossing)."""
    for j in range(want.shape[1]):
        scale = np.abs(want[:, j]).max()
        assert_allclose(have[:, j], want[:, j], rtol=rtol, atol=rtol * scale)


INPUTS = [
    {"control": "rudder", "shape": "step", "amplitude_deg": 2.0, "start_s": 1.0},
    {"control": "aileron", "shape": "pulse", "amplitude_deg": -3.0, "width_s": 0.75,
     "start_s": 0.5},
    {"control": "rudder", "shape": "doublet", "amplitude_deg": 1.5, "width_s": 1.0,
     "start_s": 2.0},
    # Off the grid of 0.25 s: every change falls between samples.
    {"control": "aileron", "shape": "doublet", "amplitude_deg": 4.0, "width_s": 0.6180339887,
     "start_s": 0.3141592653},
    {"control": "rudder", "shape": "pulse", "amplitude_deg": 1.0, "width_s": 0.01,
     "start_s": 3.333},
    {"control": "aileron", "shape": "step", "amplitude_deg": 1.0, "start_s": 0.0},
]  # fmt: skip


@pytest.mark.parametrize("spec", INPUTS, ids=lambda s: f"{s['control']}-{s['shape']}")
@pytest.mark.parametrize("full", [False, True], ids=["exact", "full"])
@pytest.mark.parametrize("name", ["light-airplane", "jet-transport"])
def test_the_forced_response_is_the_exact_solution(
    name: str, full: bool, spec: dict[str, Any]
) -> None:
    ac = with_controls(name)
    x0_deg = {"beta_deg": 0.5, "r_deg_s": -0.2}
    got = drcore.response(ac, x0_deg, duration_s=10.0, num=41, model="full" if full else "exact",
                          input=spec)  # fmt: skip
    t = np.array(got["t_s"])
    assert_allclose(t, np.linspace(0.0, 10.0, 41), rtol=1e-15, atol=1e-15)
    assert_series(states(got), exact_solution(ac, full, initial(x0_deg), spec, t))


@pytest.mark.parametrize("full", [False, True], ids=["exact", "full"])
def test_a_random_fleet_with_ixz_matches(full: bool) -> None:
    rng = np.random.default_rng(11)
    for ac in fleet(40, seed=9):
        spec = {
            "control": ("aileron", "rudder")[int(rng.integers(2))],
            "shape": INPUTS[int(rng.integers(3))]["shape"],
            "amplitude_deg": float(rng.uniform(-5, 5)),
            "start_s": float(rng.uniform(0.0, 2.0)),
            "width_s": float(rng.uniform(0.05, 2.0)),
        }
        if spec["shape"] == "step":
            del spec["width_s"]
        ts = ac["span"] / (2 * ac["airspeed"])
        duration = 40 * ts  # a few Dutch-roll periods, short of a divergent mode's overflow
        got = drcore.response(ac, duration_s=duration, num=31, model="full" if full else "exact",
                              input=spec)  # fmt: skip
        t = np.array(got["t_s"])
        assert_series(states(got), exact_solution(ac, full, initial({"beta_deg": 1.0}), spec, t))


@pytest.mark.parametrize("name", ["light-airplane", "jet-transport"])
def test_changes_on_the_grid_agree_with_lsim_zero_order_hold(name: str) -> None:
    ac = with_controls(name)
    spec = {"control": "rudder", "shape": "doublet", "amplitude_deg": 2.0, "width_s": 1.5,
            "start_s": 1.0}  # fmt: skip
    got = drcore.response(ac, {}, duration_s=12.0, num=49, input=spec)
    t = np.array(got["t_s"])
    a, b = reference_5(ac, False)
    u = np.radians(got["rudder_deg"])
    _, _, x = scipy.signal.lsim((a, b[:, 1:], np.eye(5), np.zeros((5, 1))), u, t,
                                X0=np.zeros(5), interp=False)  # fmt: skip
    assert_series(states(got), x)
    # The series of the input itself: 0, then 2 from 1 s, -2 from 2.5 s, 0 from 4 s on.
    edge = t + 1e-9
    want = np.select([edge < 1.0, edge < 2.5, edge < 4.0], [0.0, 2.0, -2.0], 0.0)
    assert got["rudder_deg"] == want.tolist()
    assert "aileron_deg" not in got
    assert got["input"] == spec


def test_the_free_response_is_the_forced_one_with_no_input() -> None:
    ac = with_controls("jet-transport")
    free = drcore.response(ac, num=51)
    zero = drcore.response(ac, num=51, input={"control": "aileron", "shape": "step",
                                              "amplitude_deg": 0.0})  # fmt: skip
    for s in SERIES:
        assert free[s] == zero[s]
    assert zero["aileron_deg"] == [0.0] * 51
    assert "input" not in free and "aileron_deg" not in free


def test_the_response_is_continuous_in_where_a_change_falls() -> None:
    """A change on a sample and one a rounding error either side of it give the same states."""
    ac = with_controls("light-airplane")
    base = {"control": "rudder", "shape": "pulse", "width_s": 0.5}
    on = drcore.response(ac, duration_s=5.0, num=51, input={**base, "start_s": 1.0})
    for nudge in (-1e-13, 1e-13):
        near = drcore.response(ac, duration_s=5.0, num=51, input={**base, "start_s": 1.0 + nudge})
        assert_series(states(near), states(on), rtol=1e-11)
        assert near["rudder_deg"] == on["rudder_deg"]


def test_defaults_are_echoed() -> None:
    ac = with_controls("jet-transport")
    got = drcore.response(ac, num=3, input={"control": "aileron", "shape": "pulse"})
    assert got["input"] == {"control": "aileron", "shape": "pulse", "amplitude_deg": 1.0,
                            "width_s": 1.0, "start_s": 0.0}  # fmt: skip
    step = drcore.response(ac, num=3, input={"control": "rudder", "shape": "step"})
    assert step["input"]["width_s"] is None and step["rudder_deg"] == [1.0, 1.0, 1.0]


@pytest.mark.parametrize(
    ("spec", "param"),
    [
        ({"control": "elevator", "shape": "step"}, "input.control"),
        ({"control": "rudder", "shape": "ramp"}, "input.shape"),
        ({"control": "rudder", "shape": "step", "amplitude_deg": math.nan}, "input.amplitude_deg"),
        ({"control": "rudder", "shape": "step", "amplitude_deg": True}, "input.amplitude_deg"),
        ({"control": "rudder", "shape": "pulse", "width_s": 0.0}, "input.width_s"),
        ({"control": "rudder", "shape": "step", "width_s": 1.0}, "input.width_s"),
        ({"control": "rudder", "shape": "step", "start_s": -1.0}, "input.start_s"),
        ({"control": "rudder", "shape": "step", "gain": 1.0}, "input.gain"),
        ([1, 2], "input"),
    ],
)
def test_bad_inputs_are_refused_by_name(spec: Any, param: str) -> None:
    with pytest.raises(drcore.InputError) as err:
        drcore.response(with_controls("jet-transport"), input=spec)
    assert err.value.param == param


@pytest.mark.parametrize(
    ("control", "param", "names"),
    [("rudder", "derivatives.Cn_dr", "CY_dr, Cl_dr, Cn_dr"),
     ("aileron", "derivatives.Cl_da", "CY_da, Cl_da, Cn_da")],
)  # fmt: skip
def test_a_missing_control_is_named(control: str, param: str, names: str) -> None:
    ac = drcore.examples()["jet-transport"]
    with pytest.raises(drcore.InputError) as err:
        drcore.response(ac, input={"control": control, "shape": "step"})
    assert err.value.param == param
    assert err.value.expected == f"the {control}'s derivatives ({names}): at least one"
