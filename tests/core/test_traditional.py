"""The traditional approximation (Eqs. 6-7) against the 2x2 sideslip-yaw eigenproblem it is."""

from __future__ import annotations

import numpy as np
import pytest
import scipy.linalg
from numpy.testing import assert_allclose

import drcore

from .reference import random_columns, reference_matrices, row

STATES = ("beta", "pbar", "rbar", "xi", "phi", "psi")


def test_roots_are_the_sideslip_yaw_eigenvalues() -> None:
    cols = random_columns(500, seed=21)
    res = drcore.evaluate_columns(cols, "imperial", ["traditional"])["traditional"]
    for i in range(500):
        a, _ = reference_matrices(row(cols, i))
        two = a[np.ix_([0, 2], [0, 2])]
        roots = scipy.linalg.eigvals(two)
        lam = complex(res["eigenvalue"][i])
        assert np.min(np.abs(roots - lam)) < 1e-12
        if res["oscillatory"][i]:
            assert lam.imag > 0
        else:
            assert lam.real == pytest.approx(max(roots.real), abs=1e-12)


def test_eigenvector_is_eq_7() -> None:
    light = drcore.examples()["light-airplane"]
    tr = drcore.evaluate(light, methods=["traditional"])["methods"]["traditional"]
    lam = complex(tr["eigenvalue"]["re"], tr["eigenvalue"]["im"])
    a, _ = reference_matrices(light)
    rz = a[2, 0] / (lam - a[2, 2])
    v = np.array([1, 0, rz, 1 / lam + rz / lam**2, 0, rz / lam])
    v = v / np.linalg.norm(v)
    v = v * np.conj(v[0]) / abs(v[0])  # beta is the largest component for this aircraft
    got = np.array(
        [complex(tr["eigenvector"][s]["re"], tr["eigenvector"][s]["im"]) for s in STATES]
    )
    assert_allclose(got, v, atol=1e-12)
    assert (
        tr["eigenvector"]["pbar"]["magnitude"] == 0 and tr["eigenvector"]["phi"]["magnitude"] == 0
    )


def test_dimensional_quantities() -> None:
    jet = drcore.examples()["jet-transport"]
    tr = drcore.evaluate(jet, methods=["traditional"])["methods"]["traditional"]
    k = 2 * jet["airspeed"] / jet["span"]
    lam = complex(tr["eigenvalue"]["re"], tr["eigenvalue"]["im"])
    assert tr["eigenvalue_per_s"]["re"] == pytest.approx(k * lam.real, rel=1e-12)
    assert tr["damping_rate_per_s"] == pytest.approx(-k * lam.real, rel=1e-12)
    assert tr["damped_frequency_rad_s"] == pytest.approx(k * lam.imag, rel=1e-12)
    assert tr["natural_frequency_rad_s"] == pytest.approx(k * abs(lam), rel=1e-12)
    assert tr["damping_ratio"] == pytest.approx(-lam.real / abs(lam), rel=1e-12)
    assert tr["period_s"] == pytest.approx(2 * np.pi / (k * lam.imag), rel=1e-12)
    assert tr["time_to_half_s"] == pytest.approx(np.log(2) / (-k * lam.real), rel=1e-12)
    assert tr["time_to_double_s"] is None
