"""The free response (SPEC section 8) against SciPy's matrix exponential, and the mode shape."""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Any

import numpy as np
import pytest
import scipy.linalg

import drcore


def _matrix(rep: dict[str, Any], full: bool = False) -> np.ndarray:
    r = rep["ratios"]
    a = np.zeros((6, 6))
    a[0, :] = [r["R_Y_beta"], r["R_Y_pbar"] if full else 0.0, r["R_Y_rbar"] - 1, 0, r["R_gy"], 0]
    a[1, :3] = [r["R_l_beta"], r["R_l_pbar"], r["R_l_rbar"]]
    a[2, :3] = [r["R_n_beta"], r["R_n_pbar"], r["R_n_rbar"]]
    a[3, 0] = a[3, 5] = a[4, 1] = a[5, 2] = 1.0
    return a


@pytest.mark.parametrize("name", ["jet-transport", "light-airplane"])
def test_against_scipy_expm(name: str) -> None:
    ac = drcore.examples()[name]
    rep = drcore.evaluate(ac)
    ts = rep["time_scale_s"]
    a = _matrix(rep)
    x0_deg = {"beta_deg": 1.5, "p_deg_s": -2.0, "r_deg_s": 0.5, "phi_deg": 3.0}
    got = drcore.response(ac, x0_deg, duration_s=20.0, num=41)
    x0 = np.zeros(6)
    x0[0], x0[1] = math.radians(1.5), math.radians(-2.0) * ts
    x0[2], x0[4] = math.radians(0.5) * ts, math.radians(3.0)
    assert got["t_s"] == pytest.approx(np.linspace(0.0, 20.0, 41).tolist(), abs=1e-12)
    for k, t in enumerate(got["t_s"]):
        x = scipy.linalg.expm(a * t / ts) @ x0
        deg = math.degrees
        want = [deg(x[0]), deg(x[1] / ts), deg(x[2] / ts), deg(x[4]), deg(x[5])]
        have = [got[q][k] for q in ("beta_deg", "p_deg_s", "r_deg_s", "phi_deg", "psi_deg")]
        assert have == pytest.approx(want, rel=1e-7, abs=1e-9)


@pytest.mark.parametrize(
    ("duration", "num"),
    [(30.0, 301), (2.5, 11), (0.1, 7), (0.7, 100_001), (1e-14, 3), (123.456, 1000), (1e300, 4)],
)
def test_the_times_are_the_decimal_ones(duration: float, num: int) -> None:
    """Each sample's time is the double nearest k duration / (num - 1) taken exactly from the
    duration's decimal (Fraction: exact rationals, float() rounded once), so that 0.3 s prints
    as 0.3, not as 3 * 0.1 = 0.30000000000000004."""
    got = drcore.response(drcore.examples()["jet-transport"], duration_s=duration, num=num)["t_s"]
    d = Fraction(repr(duration))
    want = [float(d * k / (num - 1)) for k in range(num)]
    if duration == 1e300:  # beyond exact whole numbers: duration * k / (num - 1), within an ulp
        np.testing.assert_allclose(got, want, rtol=2.3e-16, atol=0.0)
    else:
        assert got == want
    assert got[-1] == duration


def test_the_default_record_prints_short() -> None:
    got = drcore.response(drcore.examples()["jet-transport"])["t_s"]
    assert [repr(t) for t in got[:4]] == ["0.0", "0.1", "0.2", "0.3"]
    assert repr(got[7]) == "0.7" and got[-1] == 30.0


def test_full_model_equals_exact_without_ixz() -> None:
    jet = drcore.examples()["jet-transport"]
    a = drcore.response(jet, model="exact", num=11)
    b = drcore.response(jet, model="full", num=11)
    assert a["beta_deg"] == pytest.approx(b["beta_deg"], rel=1e-12, abs=1e-15)


@pytest.mark.parametrize(
    ("kwargs", "param"),
    [
        ({"model": "traditional"}, "model"),
        ({"initial": {"theta_deg": 1.0}}, "initial.theta_deg"),
        ({"initial": {"beta_deg": math.inf}}, "initial.beta_deg"),
        ({"duration_s": 0.0}, "duration_s"),
        ({"num": 1}, "num"),
    ],
)
def test_bad_requests(kwargs: dict[str, Any], param: str) -> None:
    with pytest.raises(drcore.InputError) as info:
        drcore.response(drcore.examples()["jet-transport"], **kwargs)
    assert info.value.param == param


def test_mode_shape_is_the_reports_eigenvector() -> None:
    light = drcore.examples()["light-airplane"]
    shape = drcore.mode_shape(light)
    vec = drcore.evaluate(light, ["exact"])["methods"]["exact"]["eigenvector"]
    assert vec is not None
    for s, c in shape["components"].items():
        assert c == {"magnitude": vec[s]["magnitude"], "phase_deg": vec[s]["phase_deg"]}
    # The paper's light airplane, exact: phi = 0.09389 + 0.48749i.
    assert shape["components"]["phi"]["magnitude"] == pytest.approx(0.49645, abs=1e-3)
