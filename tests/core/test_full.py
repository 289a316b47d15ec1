"""The full lateral model (SPEC section 5): I_xz and C_Y,pbar kept."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

import drcore

from .reference import random_columns, reference_matrices, reference_roots, row

STATES = ("beta", "pbar", "rbar", "xi", "phi", "psi")


def test_full_equals_exact_without_ixz_and_cy_pbar() -> None:
    cols = random_columns(2000, seed=11)
    res = drcore.evaluate_columns(cols, "imperial", ["exact", "full"])
    for key in (
        "eigenvalue",
        "damping_ratio",
        "natural_frequency_rad_s",
        *(f"eigenvector_{s}" for s in STATES),
    ):
        assert_allclose(res["full"][key], res["exact"][key], rtol=1e-12, atol=1e-15)


def test_full_matches_the_generalized_eigenproblem() -> None:
    """Against scipy's eig(A, M) on the mass-matrix form: independent of drcore's folding."""
    cols = random_columns(1500, seed=12, ixz=True)
    res = drcore.evaluate_columns(cols, "imperial", ["full"])["full"]
    assert res["evaluable"].all()
    for i in range(1500):
        ac = row(cols, i)
        roots = reference_roots(ac, full=True)
        lam = complex(res["eigenvalue"][i])
        assert np.min(np.abs(roots - lam)) / abs(lam) < 1e-10
        a, m = reference_matrices(ac)
        v = np.array([complex(res[f"eigenvector_{s}"][i]) for s in STATES])
        assert np.linalg.norm(a @ v - lam * (m @ v)) < 1e-9 * (np.linalg.norm(a, 2) + abs(lam))


@pytest.mark.parametrize("ixz_fraction", [-0.2, 0.2])
def test_ixz_moves_the_damping_and_its_sign_matters(ixz_fraction: float) -> None:
    jet = drcore.examples()["jet-transport"]
    ixz = ixz_fraction * np.sqrt(jet["ixx"] * jet["izz"])
    base = drcore.evaluate(jet, methods=["exact", "full"])["methods"]
    tilted = drcore.evaluate({**jet, "ixz": ixz}, methods=["exact", "full"])["methods"]
    # exact neglects I_xz, full does not.
    assert tilted["exact"]["eigenvalue"] == base["exact"]["eigenvalue"]
    z_base = base["full"]["damping_ratio"]
    z_tilt = tilted["full"]["damping_ratio"]
    assert abs(z_tilt - z_base) / z_base > 0.05
    roots = reference_roots({**jet, "ixz": ixz}, full=True)
    lam = complex(tilted["full"]["eigenvalue"]["re"], tilted["full"]["eigenvalue"]["im"])
    assert np.min(np.abs(roots - lam)) < 1e-12


def test_cy_pbar_enters_only_the_full_model() -> None:
    jet = drcore.examples()["jet-transport"]
    ac = {**jet, "derivatives": {**jet["derivatives"], "CY_pbar": 0.3}}
    rep = drcore.evaluate(ac, methods=["exact", "full"])["methods"]
    ref = drcore.evaluate(jet, methods=["exact"])["methods"]
    assert rep["exact"]["eigenvalue"] == ref["exact"]["eigenvalue"]
    assert rep["full"]["eigenvalue"] != ref["exact"]["eigenvalue"]
    lam = complex(rep["full"]["eigenvalue"]["re"], rep["full"]["eigenvalue"]["im"])
    assert np.min(np.abs(reference_roots(ac, full=True) - lam)) < 1e-12
