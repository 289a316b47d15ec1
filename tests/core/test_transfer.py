"""Transfer functions and the frequency response (SPEC section 10), against scipy.signal's
ss2tf / tf2zpk and numpy's solve of C (j w I - A)^-1 B on the matrices built here from the raw
inputs (test_controls' reference system), and against the exact coefficients of those float
matrices in rational arithmetic (determinants at five points, interpolated: no recurrence)."""

from __future__ import annotations

import math
from fractions import Fraction
from typing import Any

import numpy as np
import pytest
import scipy.signal
from numpy.testing import assert_allclose

import drcore
from drcore.examples import CONTROL_DERIVATIVES
from drcore.inputs import normalize
from drcore.physics import transfer

from .test_controls import fleet, reference_system, with_controls

OUTPUTS = ("beta", "p", "r", "phi")
INPUTS = ("aileron", "rudder")


def _det(m: list[list[Fraction]]) -> Fraction:
    m = [row[:] for row in m]
    n, d = len(m), Fraction(1)
    for c in range(n):
        p = next((r for r in range(c, n) if m[r][c] != 0), None)
        if p is None:
            return Fraction(0)
        if p != c:
            m[c], m[p], d = m[p], m[c], -d
        d *= m[c][c]
        for r in range(c + 1, n):
            f = m[r][c] / m[c][c]
            for k in range(c, n):
                m[r][k] -= f * m[c][k]
    return d


def _through(values: list[Fraction]) -> list[Fraction]:
    """The coefficients (highest first) of the polynomial through (k, values[k]), exactly."""
    n = len(values)
    coef = [Fraction(0)] * n
    for i, y in enumerate(values):
        basis, denom = [Fraction(1)], Fraction(1)
        for j in range(n):
            if j != i:
                basis = [a - j * b for a, b in zip([*basis, 0], [0, *basis], strict=True)]
                denom *= i - j
        for k in range(n):
            coef[k] += y * basis[k] / denom
    return coef


def exact_coefficients(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """det(s I - A) and N_ij(s) = det(s I - A + b_j e_i^T) - det(s I - A) (the determinant
    lemma) of the float matrices, in exact rational arithmetic, rounded once: (5,), (4, 2, 5)."""
    fa = [[Fraction(float(x)) for x in row] for row in a]

    def char(s: int) -> list[list[Fraction]]:
        return [[(s if i == j else 0) - fa[i][j] for j in range(4)] for i in range(4)]

    dets = [_det(char(s)) for s in range(5)]
    num = np.empty((4, 2, 5))
    for j in range(2):
        bj = [Fraction(float(x)) for x in b[:, j]]
        for i in range(4):
            vals = []
            for s in range(5):
                m = char(s)
                for r in range(4):
                    m[r][i] += bj[r]
                vals.append(_det(m) - dets[s])
            num[i, j] = [float(c) for c in _through(vals)]
    return np.array([float(c) for c in _through(dets)]), num


def rows_of(aircraft: list[dict[str, Any]], full: bool) -> tuple[np.ndarray, ...]:
    """The compiled loop over a fleet, in one call."""
    batch = normalize(aircraft)
    n = len(aircraft)
    codes, den = np.zeros(n, dtype=np.int64), np.empty((n, 5))
    num, has = np.empty((n, 4, 2, 4)), np.zeros((n, 2), dtype=np.bool_)
    transfer.coefficient_rows(batch.raw, batch.given, batch.imperial, full, codes, den, num, has)
    return codes, den, num, has


def padded(numerator: list[float]) -> np.ndarray:
    return np.concatenate([np.zeros(5 - len(numerator)), numerator])


def scipy_trimmed(num: np.ndarray) -> np.ndarray:
    """ss2tf's numerator without its leading terms that are rounding noise of zero (they come
    from poly(A - b c) - poly(A)); tf2zpk would warn of them."""
    big = np.flatnonzero(np.abs(num) > 1e-12 * np.abs(num).max())
    return num[big[0] :]


def as_complex(roots: list[dict[str, float]]) -> np.ndarray:
    return np.array([complex(z["re"], z["im"]) for z in roots])


def assert_same_roots(have: np.ndarray, want: np.ndarray, rtol: float) -> None:
    assert have.size == want.size
    scale = max(np.abs(want).max(), 1e-300) if want.size else 1.0
    left = list(want)
    for z in have:
        k = int(np.argmin(np.abs(np.array(left) - z)))
        assert abs(left[k] - z) <= rtol * max(abs(z), 1e-3 * scale), (have, want)
        left.pop(k)


CASES = [(n, f) for n in ("light-airplane", "jet-transport") for f in (False, True)]


@pytest.mark.parametrize(("name", "full"), CASES, ids=[f"{n}-{f}" for n, f in CASES])
def test_the_paper_aircraft_against_scipy_and_exact_coefficients(name: str, full: bool) -> None:
    ac = with_controls(name)
    if full:
        ac["ixz"] = 0.08 * math.sqrt(ac["ixx"] * ac["izz"])
        ac["derivatives"]["CY_pbar"] = -0.05
    got = drcore.transfer_functions(ac, model="full" if full else "exact")
    assert got["model"] == ("full" if full else "exact")
    assert [(f["output"], f["input"]) for f in got["functions"]] == [
        (o, i) for o in OUTPUTS for i in INPUTS
    ]
    a, b = reference_system(ac, full)
    exact_den, exact_num = exact_coefficients(a, b)
    for f in got["functions"]:
        i, j = OUTPUTS.index(f["output"]), INPUTS.index(f["input"])
        num, den = scipy.signal.ss2tf(a, b, np.eye(4), np.zeros((4, 2)), input=j)
        # 1e-10 relative in every coefficient, against scipy and against the exact values.
        assert_allclose(f["denominator"], den, rtol=1e-10, atol=0)
        assert_allclose(f["denominator"], exact_den, rtol=1e-12, atol=0)
        assert_allclose(padded(f["numerator"]), exact_num[i, j], rtol=1e-10, atol=0)
        ref = scipy_trimmed(num[i])
        assert len(f["numerator"]) == ref.size
        # scipy's terms that should be zero (p's constant term: p = s phi) are rounding noise.
        assert_allclose(f["numerator"], ref, rtol=1e-10, atol=1e-12 * np.abs(ref).max())
        z, p, k = scipy.signal.tf2zpk(ref, den)
        assert_allclose(f["gain"], k, rtol=1e-10)
        assert_same_roots(as_complex(f["poles"]), p, rtol=1e-9)
        assert_same_roots(as_complex(f["zeros"]), z, rtol=1e-8)
        # The poles are A's eigenvalues.
        assert_same_roots(as_complex(f["poles"]), np.linalg.eigvals(a), rtol=1e-9)


@pytest.mark.parametrize("full", [False, True], ids=["exact", "full"])
def test_a_random_fleet_in_one_call(full: bool) -> None:
    fl = fleet(300, seed=3)
    codes, den, num, has = rows_of(fl, full)
    assert (codes == 0).all() and has.all()
    poles, count = transfer.roots(den)  # the fleet's poles in one stacked call
    assert (count == 4).all()
    for t, ac in enumerate(fl):
        a, b = reference_system(ac, full)
        assert_same_roots(poles[t], np.linalg.eigvals(a), rtol=1e-8)
        for j in range(2):
            rnum, rden = scipy.signal.ss2tf(a, b, np.eye(4), np.zeros((4, 2)), input=j)
            assert_allclose(den[t], rden, rtol=1e-10, atol=0)
            for i in range(4):
                # scipy's terms that should be zero are rounding noise: 1e-12 of the largest.
                assert_allclose(np.concatenate([[0.0], num[t, i, j]]), rnum[i], rtol=1e-10,
                                atol=1e-12 * np.abs(rnum[i]).max())  # fmt: skip
        if t % 10 == 0:  # every tenth against the exact coefficients, to 1e-10 each
            exact_den, exact_num = exact_coefficients(a, b)
            assert_allclose(den[t], exact_den, rtol=1e-12, atol=0)
            assert_allclose(num[t], exact_num[..., 1:], rtol=1e-10, atol=0)


@pytest.mark.parametrize("name", ["light-airplane", "jet-transport"])
def test_the_frequency_response_is_c_solve_b(name: str) -> None:
    ac = with_controls(name)
    w = np.logspace(-3, 2, 301)
    got = drcore.transfer_functions(ac, frequencies_rad_s=w.tolist())
    assert got["frequencies_rad_s"] == w.tolist()
    a, b = reference_system(ac, False)
    g = np.array([np.linalg.solve(1j * x * np.eye(4) - a, b) for x in w])  # (F, 4, 2)
    for f in got["functions"]:
        i, j = OUTPUTS.index(f["output"]), INPUTS.index(f["input"])
        h = g[:, i, j]
        if f["numerator"] == [0.0]:
            assert f["magnitude_db"] == [None] * w.size
            continue
        assert_allclose(10 ** (np.array(f["magnitude_db"]) / 20), np.abs(h), rtol=1e-10)
        phase = np.array(f["phase_deg"])
        # The phase is G's angle, unwrapped: a whole number of turns from numpy's, continuous.
        turns = (phase - np.degrees(np.angle(h))) / 360.0
        assert_allclose(turns, np.round(turns), atol=1e-9)
        assert np.abs(np.diff(phase)).max() < 90.0  # no turn lost or gained between samples
        assert -180.0 < phase[0] <= 180.0
        # scipy's frequency response of the same numerator and denominator.
        _, hs = scipy.signal.freqs(f["numerator"], f["denominator"], worN=w)
        assert_allclose(np.abs(hs), np.abs(h), rtol=1e-9)


def test_the_phase_is_continuous_on_a_coarse_grid() -> None:
    """Unwrapped from the roots, not by jumps between samples: three points a decade apart
    still give the dense grid's values."""
    ac = with_controls("jet-transport")
    dense = np.logspace(-2, 2, 401)
    fine = drcore.transfer_functions(ac, ["r"], ["rudder"], frequencies_rad_s=dense.tolist())
    coarse = drcore.transfer_functions(ac, ["r"], ["rudder"],
                                       frequencies_rad_s=[0.01, 1.0, 100.0])  # fmt: skip
    f, c = fine["functions"][0], coarse["functions"][0]
    assert_allclose(c["phase_deg"], [f["phase_deg"][k] for k in (0, 200, 400)], rtol=1e-12)


def test_the_default_grid_spans_two_decades_beyond_the_poles() -> None:
    ac = with_controls("light-airplane")
    got = drcore.transfer_functions(ac, ["beta"], ["rudder"])
    w = np.array(got["frequencies_rad_s"])
    mod = np.abs(as_complex(got["functions"][0]["poles"]))
    assert w.size == transfer.DEFAULT_POINTS
    assert_allclose([w[0], w[-1]], [mod.min() / 100, mod.max() * 100], rtol=1e-12)
    assert_allclose(np.diff(np.log10(w)), np.log10(w[1] / w[0]), rtol=1e-9)


def test_the_gain_is_the_leading_coefficient_and_the_roots_are_ordered() -> None:
    got = drcore.transfer_functions(with_controls("jet-transport"), ["phi"], ["aileron"])
    f = got["functions"][0]
    # phi's row of B is zero: phi/aileron is of degree 2 (p / s through the kinematics).
    assert len(f["numerator"]) == 3 and f["gain"] == f["numerator"][0]
    mod = np.abs(as_complex(f["poles"]))
    assert (np.diff(mod) >= 0).all()


def test_a_zero_numerator_is_a_zero_function() -> None:
    ac = drcore.examples()["jet-transport"]
    ac["derivatives"] |= {"CY_da": 0.0, "Cl_da": 0.0, "Cn_da": 0.0}
    got = drcore.transfer_functions(ac, frequencies_rad_s=[0.5])
    for f in got["functions"]:
        assert f["input"] == "aileron"
        assert f["numerator"] == [0.0] and f["zeros"] == [] and f["gain"] == 0.0
        assert f["magnitude_db"] == [None] and f["phase_deg"] == [None]
        assert all(p is not None for p in f["poles"])


def test_inputs_default_to_the_controls_the_aircraft_has() -> None:
    ac = drcore.examples()["light-airplane"]
    ac["derivatives"]["Cn_dr"] = CONTROL_DERIVATIVES["light-airplane"]["Cn_dr"]
    got = drcore.transfer_functions(ac, outputs=["r", "beta"])
    pairs = [(f["output"], f["input"]) for f in got["functions"]]
    assert pairs == [("r", "rudder"), ("beta", "rudder")]


@pytest.mark.parametrize(
    ("kwargs", "param"),
    [
        ({"model": "improved"}, "model"),
        ({"outputs": ["psi"]}, "outputs.0"),
        ({"outputs": "beta"}, "outputs"),
        ({"outputs": []}, "outputs"),
        ({"outputs": ["p", "p"]}, "outputs"),
        ({"inputs": ["elevator"]}, "inputs.0"),
        ({"frequencies_rad_s": [1.0, -1.0]}, "frequencies_rad_s.1"),
        ({"frequencies_rad_s": [math.inf]}, "frequencies_rad_s.0"),
        ({"frequencies_rad_s": []}, "frequencies_rad_s"),
    ],
)
def test_bad_requests_are_refused_by_name(kwargs: dict[str, Any], param: str) -> None:
    with pytest.raises(drcore.InputError) as err:
        drcore.transfer_functions(with_controls("jet-transport"), **kwargs)
    assert err.value.param == param


def test_a_missing_control_is_named() -> None:
    ac = drcore.examples()["jet-transport"]
    with pytest.raises(drcore.InputError) as err:
        drcore.transfer_functions(ac)
    assert err.value.param == "derivatives.Cl_da"
    ac["derivatives"]["Cl_da"] = -0.06
    with pytest.raises(drcore.InputError) as err:
        drcore.transfer_functions(ac, inputs=["aileron", "rudder"])
    assert err.value.param == "derivatives.Cn_dr"
    assert err.value.expected == "the rudder's derivatives (CY_dr, Cl_dr, Cn_dr): at least one"


def test_the_documentation_s_examples_run() -> None:
    """docs/controls.md's examples, executed: the figures it shows are these."""
    import doctest
    from pathlib import Path

    doc = Path(__file__).resolve().parents[2] / "docs" / "controls.md"
    result = doctest.testfile(str(doc), module_relative=False, optionflags=doctest.ELLIPSIS)
    assert result.failed == 0 and result.attempted >= 8


# --- the order of the roots: a stated convention that a few ulps do not reverse ---------------

ON_ONE_CIRCLE = {
    # The stated order written out: by modulus; moduli that agree by real part, the more
    # negative first; a conjugate pair the upper first.
    "minus a and a": [-0.5, 0.5],
    "a pair and a real root of one modulus": [-1.0, -0.6 + 0.8j, -0.6 - 0.8j],
    "a real root between a pair and its mirror": [-0.3 + 0.4j, -0.3 - 0.4j, 0.5],
    "four on the unit circle": [-1.0, 1j, -1j, 1.0],
    "a tie behind a smaller root": [-0.01, -2.0, 1.5 + 1.3228756555322954j,
                                    1.5 - 1.3228756555322954j],
    "the jet's poles (no tie)": [-0.0079, -0.125 + 1.4437j, -0.125 - 1.4437j, -11.255],
}  # fmt: skip


def _ulps(x: np.ndarray, k: np.ndarray) -> np.ndarray:
    """``x`` moved by ``k`` units in its last place (0 stays 0: LAPACK's real roots are real)."""
    return x + k * np.spacing(x) * (x != 0.0)


def _perturbed(roots: np.ndarray, rng: np.random.Generator, rows: int) -> np.ndarray:
    """``rows`` copies of ``roots``, each part moved by up to 4 ulps (what another machine's
    LAPACK gives for a simple root), conjugates kept conjugate, each row shuffled."""
    re = _ulps(np.tile(roots.real, (rows, 1)), rng.integers(-4, 5, (rows, roots.size)))
    im = _ulps(np.tile(roots.imag, (rows, 1)), rng.integers(-4, 5, (rows, roots.size)))
    z = re + 1j * im
    for j, r in enumerate(roots):  # a lower root is its upper's conjugate, as LAPACK gives it
        upper = np.flatnonzero(np.isclose(roots, np.conj(r)) & (roots.imag > 0))
        if r.imag < 0 and upper.size:
            z[:, j] = np.conj(z[:, upper[0]])
    return rng.permuted(z, axis=1)


@pytest.mark.parametrize("case", list(ON_ONE_CIRCLE))
def test_roots_come_in_the_stated_order_however_their_last_bits_fall(case: str) -> None:
    want = np.array(ON_ONE_CIRCLE[case], dtype=np.complex128)
    rng = np.random.default_rng(22)
    z = _perturbed(want, rng, 400)
    got = transfer.ordered(z)
    # Each sorted root is the root written at its place, to the perturbation (4 ulps).
    assert_allclose(got, np.broadcast_to(want, got.shape), rtol=1e-14, atol=0)
    # The rows are the perturbed roots themselves, reordered: nothing lost or made.
    assert_allclose(np.sort_complex(got), np.sort_complex(z), rtol=0, atol=0)


def test_a_plain_sort_by_modulus_would_reverse_them() -> None:
    """What the convention mends: by the exact modulus, -a and a come in the order of their
    last bits."""
    z = _perturbed(np.array([-0.5, 0.5], dtype=np.complex128), np.random.default_rng(1), 400)
    plain = np.take_along_axis(z, np.argsort(np.abs(z), axis=1, kind="stable"), axis=1)
    firsts = set(np.sign(plain[:, 0].real).tolist())
    assert firsts == {-1.0, 1.0}
    assert set(np.sign(transfer.ordered(z)[:, 0].real).tolist()) == {-1.0}


@pytest.mark.parametrize("case", list(ON_ONE_CIRCLE))
def test_the_roots_of_a_polynomial_perturbed_in_its_last_bits(case: str) -> None:
    """The polynomial's coefficients moved by a few ulps (a coefficient computed on another
    CPU), its roots by numpy's companion matrix: the same order, the roots to 1e-9."""
    want = np.array(ON_ONE_CIRCLE[case], dtype=np.complex128)
    poly = np.real(np.poly(want))
    rng = np.random.default_rng(5)
    k = rng.integers(-4, 5, (200, poly.size))
    k[:, 0] = 0
    polys = np.zeros((200, 5))
    polys[:, 5 - poly.size :] = _ulps(np.tile(poly, (200, 1)), k)
    got, count = transfer.roots(polys)
    assert (count == want.size).all()
    assert_allclose(got[:, : want.size], np.broadcast_to(want, (200, want.size)), rtol=1e-9,
                    atol=1e-12)  # fmt: skip


def test_roots_not_finite_come_last() -> None:
    z = np.array([[np.nan + 0j, 2.0, complex(np.nan, np.nan), -1.0]])
    got = transfer.ordered(z)[0]
    assert got[:2].tolist() == [-1.0, 2.0] and np.isnan(got[2:]).all()


def test_the_sort_by_modulus_first_is_the_full_order() -> None:
    """ordered sorts by modulus and sends only the rows with a tie other than a conjugate pair
    to the transposition sort: on a fleet's roots (pairs, NaN past the degree) and on the tied
    rows, the same rows as the transposition sort of every row gives."""
    from .test_transfer_columns import fleet_columns  # here: that module imports this one

    got = drcore.transfer_functions_columns(fleet_columns(300, seed=9), errors="collect")
    roots = [got["functions"][0]["poles"], *(f["zeros"] for f in got["functions"])]
    rng = np.random.default_rng(3)
    tied = [_perturbed(np.array(v, dtype=np.complex128), rng, 50)
            for v in ON_ONE_CIRCLE.values() if len(v) == 4]  # fmt: skip
    for z in [*roots, *tied]:
        assert np.array_equal(transfer.ordered(z), transfer._transposition_sort(z), equal_nan=True)
