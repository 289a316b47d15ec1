"""The exact solver against LAPACK (through scipy, on matrices built independently of drcore),
its mode identification, and its fallback."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

import drcore
from drcore import exact, improved, traditional
from drcore.aircraft import normalize_columns
from drcore.modes import Pair
from drcore.ratios import compute_ratios

from .reference import random_columns, reference_matrices, reference_roots, row, with_derivs

N = 3000


@pytest.fixture(scope="module")
def fleet() -> tuple[dict[str, np.ndarray], dict[str, dict[str, np.ndarray]]]:
    cols = random_columns(N, seed=1)
    return cols, drcore.evaluate_columns(cols, "imperial", ["exact"])


def _nonzero(roots: np.ndarray) -> np.ndarray:
    """The four roots of the (beta, pbar, rbar, phi) block: drop the two neutral ones."""
    order = np.argsort(np.abs(roots))
    return roots[order[2:]]


def test_dutch_roll_equals_lapack_within_1e_10(fleet) -> None:  # type: ignore[no-untyped-def]
    cols, res = fleet
    ex = res["exact"]
    assert ex["evaluable"].all()
    worst = 0.0
    for i in range(N):
        roots = _nonzero(reference_roots(row(cols, i)))
        lam = complex(ex["eigenvalue"][i])
        rel = np.min(np.abs(roots - lam)) / abs(lam)
        worst = max(worst, rel)
        # The reported root is one of a conjugate pair, or a real root, of LAPACK's four.
        assert np.min(np.abs(roots - np.conj(lam))) / abs(lam) < 1e-10
    assert worst < 1e-10


def test_the_fleet_exercises_every_identification_path(fleet) -> None:  # type: ignore[no-untyped-def]
    cols, res = fleet
    ex = res["exact"]
    r = compute_ratios(normalize_columns(cols, "imperial"))
    estimate, _ = improved.roots(r)
    sol = exact.solve(r, estimate)
    assert sol.lapack.mean() < 0.5  # Newton serves most rows
    assert sol.lapack.any()
    assert ex["warn_roll_spiral_coupled"].sum() > 10
    assert (~ex["oscillatory"]).sum() > 10


def test_roll_spiral_and_coupled_pair_match_lapack(fleet) -> None:  # type: ignore[no-untyped-def]
    cols, _ = fleet
    r = compute_ratios(normalize_columns(cols, "imperial"))
    estimate, _ = improved.roots(r)
    sol = exact.solve(r, estimate)
    for i in range(0, N, 7):
        roots = _nonzero(reference_roots(row(cols, i)))
        got = np.array([sol.dutch.lam[i], sol.dutch.lam2[i], sol.roll[i], sol.spiral[i]])
        scale = 1.0 + np.max(np.abs(roots))
        # Every LAPACK root is matched by exactly one of ours.
        for z in roots:
            assert np.min(np.abs(got - z)) < 1e-9 * scale
        if sol.coupled[i]:
            assert abs(sol.roll[i].imag) > 0 and sol.roll[i] == np.conj(sol.spiral[i])
        else:
            assert sol.roll[i].imag == 0 and sol.spiral[i].imag == 0
            assert abs(sol.roll[i] - r.lp[i]) <= abs(sol.spiral[i] - r.lp[i])


def test_fallback_gives_the_newton_answer() -> None:
    """Forcing every row through LAPACK changes nothing but the last digits."""
    cols = random_columns(500, seed=2)
    r = compute_ratios(normalize_columns(cols, "imperial"))
    est, _ = improved.roots(r)
    newton = exact.solve(r, est)
    forced = exact.solve(r, Pair(est.lam, est.lam2, np.zeros_like(est.oscillatory), est.ok))
    assert forced.lapack.all()
    same = newton.dutch.ok & ~newton.lapack
    assert same.sum() > 100
    assert_allclose(forced.dutch.lam[same], newton.dutch.lam[same], rtol=1e-10)
    assert_allclose(forced.roll[same], newton.roll[same], rtol=1e-9)
    assert_allclose(forced.spiral[same], newton.spiral[same], rtol=1e-6, atol=1e-12)


def test_rows_slow_to_converge_take_extra_steps_not_the_fallback(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """Small |R_l,pbar| makes the closed-form seed poor: NEWTON_STEPS are not enough there, a
    few more on those rows alone are, and give LAPACK's roots."""
    cols = random_columns(3000, seed=3)
    cols["Cl_pbar"] = cols["Cl_pbar"] * 0.15
    r = compute_ratios(normalize_columns(cols, "imperial"))
    est, _ = improved.roots(r)
    sol = exact.solve(r, est)
    monkeypatch.setattr(exact, "EXTRA_STEPS", 0)
    without = exact.solve(r, est)
    taken = without.lapack & ~sol.lapack  # rows the extra steps took from the fallback
    assert taken.sum() > 20
    assert_allclose(sol.dutch.lam[taken], without.dutch.lam[taken], rtol=1e-10)
    assert_allclose(sol.roll[taken], without.roll[taken], rtol=1e-9)
    assert not (sol.lapack & ~without.lapack).any()


# Directionally unstable (C_n,beta < 0): roots -1.645 +- 1.516i, -0.1716 and 0.000676. The
# estimate lies nearer the two real roots, which are the Dutch roll; the complex pair is the
# coupled roll-spiral mode, although Newton, given enough steps, converges on it.
UNSTABLE = {
    "units": "imperial", "wing_area": 295.9745167272247, "span": 48.15415640040164,
    "weight": 2462.8792455132334, "ixx": 540.4557048666423, "izz": 5050.323566396569,
    "airspeed": 336.8681800879647, "density": 0.0035782106879354474,
    "derivatives": {
        "CY_beta": -1.1973289997569974, "CY_pbar": 0.0, "CY_rbar": 0.3875180889524107,
        "Cl_beta": 0.010780399668888996, "Cl_pbar": -0.08263646783500822,
        "Cl_rbar": 0.33890170505459194, "Cn_beta": -0.007749910054429987,
        "Cn_pbar": -0.09854166030068995, "Cn_rbar": -0.3422030959210724,
    },
}  # fmt: skip


def test_newton_accepts_only_the_pair_nearest_the_estimate() -> None:
    for rep in (drcore.evaluate(UNSTABLE, ["exact"]), drcore.evaluate_batch([UNSTABLE])[0]):
        ex, om = rep["methods"]["exact"], rep["other_modes"]
        assert not ex["oscillatory"]
        assert ex["eigenvalue"]["re"] == pytest.approx(0.000676152, rel=1e-6)
        assert om["roll_spiral"]["eigenvalue"]["im"] == pytest.approx(1.515831, rel=1e-6)
        codes = {w["code"] for w in rep["warnings"]}
        assert {"non_oscillatory", "divergent", "roll_spiral_coupled"} <= codes


@pytest.mark.parametrize("scale", [1.0, 0.15])
def test_identification_does_not_depend_on_the_solver(scale: float) -> None:
    """Every row Newton serves names the Dutch roll LAPACK's identification names."""
    cols = random_columns(4000, seed=7)
    cols["Cl_pbar"] = cols["Cl_pbar"] * scale
    r = compute_ratios(normalize_columns(cols, "imperial"))
    est, _ = improved.roots(r)
    newton = exact.solve(r, est)
    forced = exact.solve(r, Pair(est.lam, est.lam2, np.zeros_like(est.oscillatory), est.ok))
    served = ~newton.lapack
    assert served.sum() > 1000
    assert_allclose(newton.dutch.lam[served], forced.dutch.lam[served], rtol=1e-9)
    assert (newton.coupled[served] == forced.coupled[served]).all()


def test_a_seed_that_leads_newton_to_the_roll_root_falls_back() -> None:
    jet = drcore.examples()["jet-transport"]
    cols = {k: v for k, v in jet.items() if k not in ("name", "units", "derivatives")}
    r = compute_ratios(normalize_columns({**cols, **jet["derivatives"]}, "imperial"))
    # A seed beside the roll root: Newton converges to that real root, which is refused.
    seed = r.lp + 1e-3j
    est = traditional.roots(r)
    pair = Pair(lam=seed, lam2=np.conj(seed), oscillatory=est.oscillatory, ok=est.ok)
    sol = exact.solve(r, pair)
    assert sol.lapack[0]
    # Identification in the fallback is by nearness to the estimate, so give it the real one.
    sol = exact.solve(r, est)
    assert_allclose(sol.dutch.lam, [-0.009633510023 + 0.111268901182j], rtol=1e-9)


COUPLED = {"Cl_beta": -0.1222, "Cl_pbar": -0.0564, "Cl_rbar": 0.0051, "Cn_beta": 0.0564,
           "Cn_pbar": 0.0182}  # fmt: skip


def test_coupled_roll_spiral_is_reported_as_one_mode() -> None:
    ac = with_derivs(drcore.examples()["light-airplane"], **COUPLED)
    roots = _nonzero(reference_roots(ac))
    assert (np.abs(roots.imag) > 1e-6).all(), "the fixture must have two complex pairs"
    rep = drcore.evaluate(ac)
    om = rep["other_modes"]
    assert om["roll"] is None and om["spiral"] is None
    rs = om["roll_spiral"]
    dr = rep["methods"]["exact"]["eigenvalue"]
    dr_z, rs_z = (
        complex(dr["re"], dr["im"]),
        complex(rs["eigenvalue"]["re"], rs["eigenvalue"]["im"]),
    )
    assert rs_z.imag > 0 and dr_z.imag > 0
    # Both pairs are LAPACK's; the Dutch roll is the one nearer the closed-form estimate.
    for z in (dr_z, rs_z):
        assert np.min(np.abs(roots - z)) < 1e-10
    est = rep["methods"]["traditional"]["eigenvalue"]
    est_z = complex(est["re"], est["im"])
    assert abs(dr_z - est_z) < abs(rs_z - est_z)
    assert "roll_spiral_coupled" in [w["code"] for w in rep["warnings"]]
    assert rs["period_s"] > 0 and rs["damping_ratio"] is not None


def test_directionally_unstable_dutch_roll_is_two_real_roots() -> None:
    ac = with_derivs(drcore.examples()["jet-transport"], Cn_beta=-0.05)
    rep = drcore.evaluate(ac, methods=["traditional"])
    tr = rep["methods"]["traditional"]
    assert tr["oscillatory"] is False
    assert tr["period_s"] is None and tr["damped_frequency_rad_s"] is None
    lam, other = (complex(z["re"], z["im"]) for z in tr["roots"])
    assert lam.imag == 0 and other.imag == 0 and lam.real > other.real
    assert tr["time_to_double_s"] == pytest.approx(np.log(2) / (lam.real / rep["time_scale_s"]))
    assert {"non_oscillatory", "divergent"} <= {w["code"] for w in rep["warnings"]}


@pytest.mark.parametrize("seed", [3, 4])
def test_exact_eigenvectors_have_small_residual(seed: int) -> None:
    cols = random_columns(300, seed=seed)
    res = drcore.evaluate_columns(cols, "imperial", ["exact"])["exact"]
    states = ("beta", "pbar", "rbar", "xi", "phi", "psi")
    for i in range(300):
        a, _ = reference_matrices(row(cols, i))
        a[0, 1] = 0.0
        lam = complex(res["eigenvalue"][i])
        v = np.array([complex(res[f"eigenvector_{s}"][i]) for s in states])
        assert np.linalg.norm(v) == pytest.approx(1.0, abs=1e-12)
        tops = np.abs(v) >= np.abs(v).max() * (1 - 1e-12)
        assert any(z.imag == 0 and z.real > 0 for z in v[tops])
        scale = np.linalg.norm(a, 2) + abs(lam)
        assert np.linalg.norm((a - lam * np.eye(6)) @ v) < 1e-9 * scale


def test_quartic_is_the_characteristic_polynomial() -> None:
    cols = random_columns(50, seed=5, ixz=True)
    r = compute_ratios(normalize_columns(cols, "imperial"))
    from drcore.ratios import state_matrix

    coef = np.stack(exact.quartic(r), axis=-1)
    for i in range(50):
        assert_allclose(np.poly(state_matrix(r, 4)[i])[1:], coef[i], rtol=1e-10, atol=1e-14)
