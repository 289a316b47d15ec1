"""The exact solver against LAPACK (through scipy, on matrices built independently of drcore),
its mode identification, and its fallback."""

from __future__ import annotations

import numpy as np
import pytest
from numpy.testing import assert_allclose

import drcore
from drcore import kernel
from drcore.inputs import normalize
from drcore.physics import checks, exact, improved, traditional
from drcore.physics.modes import Pair
from drcore.physics.ratios import Ratios, eq1, primed, state4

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


def _ratios(cols: dict[str, np.ndarray]) -> list[Ratios]:
    """Eq. 1's ratios of each row, by the kernel's own resolve."""
    batch = normalize(cols, "imperial")
    out = []
    for i in range(batch.n):
        code, r = checks.resolve(batch.raw[i], batch.given[i], bool(batch.imperial[i]))
        assert code == 0
        out.append(eq1(r))
    return out


def _estimate(r: Ratios) -> Pair:
    return kernel._estimate(improved.roots(r, improved.components(r)), traditional.roots(r))


def _lapack(r: Ratios, est: Pair) -> exact.Exact:
    a = np.empty((4, 4))
    state4(r, a)
    return exact.identify(r, est, np.linalg.eigvals(a).astype(np.complex128))


def _solve(r: Ratios) -> tuple[exact.Exact, bool]:
    """The kernel's way: Newton, else LAPACK; and whether LAPACK decided."""
    est = _estimate(r)
    sol, ok = exact.newton(r, est)
    return (sol, False) if ok else (_lapack(r, est), True)


def test_the_fleet_exercises_every_identification_path(fleet) -> None:  # type: ignore[no-untyped-def]
    cols, res = fleet
    ex = res["exact"]
    lapack = np.array([_solve(r)[1] for r in _ratios(cols)])
    assert lapack.mean() < 0.5  # Newton serves most rows
    assert lapack.any()
    assert ex["warn_roll_spiral_coupled"].sum() > 10
    assert (~ex["oscillatory"]).sum() > 10


def test_roll_spiral_and_coupled_pair_match_lapack(fleet) -> None:  # type: ignore[no-untyped-def]
    cols, _ = fleet
    rs = _ratios(cols)
    for i in range(0, N, 7):
        sol, _ = _solve(rs[i])
        roots = _nonzero(reference_roots(row(cols, i)))
        got = np.array([sol.dutch.lam, sol.dutch.lam2, sol.roll, sol.spiral])
        scale = 1.0 + np.max(np.abs(roots))
        # Every LAPACK root is matched by exactly one of ours.
        for z in roots:
            assert np.min(np.abs(got - z)) < 1e-9 * scale
        if sol.coupled:
            assert abs(sol.roll.imag) > 0 and sol.roll == np.conj(sol.spiral)
        else:
            assert sol.roll.imag == 0 and sol.spiral.imag == 0
            assert abs(sol.roll - rs[i].lp) <= abs(sol.spiral - rs[i].lp)


@pytest.mark.parametrize("scale", [1.0, 0.15])
def test_newton_and_lapack_name_the_same_roots(scale: float) -> None:
    """Every row Newton serves names the Dutch roll, roll and spiral that LAPACK's roots, through
    the identification, name; at small |R_l,pbar| (poor seeds) too."""
    cols = random_columns(2000, seed=7)
    cols["Cl_pbar"] = cols["Cl_pbar"] * scale
    served = 0
    for r in _ratios(cols):
        est = _estimate(r)
        newton, ok = exact.newton(r, est)
        if not ok:
            continue
        served += 1
        forced = _lapack(r, est)
        assert forced.dutch.ok and forced.coupled == newton.coupled
        assert_allclose(newton.dutch.lam, forced.dutch.lam, rtol=1e-9)
        assert_allclose(newton.roll, forced.roll, rtol=1e-9)
        assert_allclose(newton.spiral, forced.spiral, rtol=1e-6, atol=1e-12)
    assert served > 500


def test_a_seed_that_leads_newton_to_the_roll_root_falls_back() -> None:
    jet = drcore.examples()["jet-transport"]
    cols = {k: v for k, v in jet.items() if k not in ("name", "units", "derivatives")}
    (r,) = _ratios({**cols, **jet["derivatives"]})
    # A seed beside the roll root: Newton converges to that real root, which is refused.
    seed = complex(r.lp, 1e-3)
    _, ok = exact.newton(r, Pair(seed, seed.conjugate(), True, True))
    assert not ok
    # Identification in the fallback is by nearness to the estimate, so give it the real one.
    sol = _lapack(r, traditional.roots(r))
    assert_allclose(sol.dutch.lam, -0.009633510023 + 0.111268901182j, rtol=1e-9)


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
    batch = normalize(cols, "imperial")
    a = np.empty((4, 4))
    for i in range(50):
        _, r = checks.resolve(batch.raw[i], batch.given[i], True)
        r = primed(r)
        state4(r, a)
        assert_allclose(np.poly(a)[1:], exact.quartic(r), rtol=1e-10, atol=1e-14)
