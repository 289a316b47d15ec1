"""The exact linearized lateral eigenproblem (Eq. 1, and the full model of SPEC section 5).

The 6x6 matrix has two zero roots (xi, psi); the other four are those of the quartic
det(lambda I - A4) for the (beta, pbar, rbar, phi) block, multiplied out in closed form below (it is
Eq. 15 cleared of its denominators). The Dutch-roll quadratic factor is found by Newton's method
on that quartic in Bairstow's real form, seeded by the closed-form estimate; deflating it leaves
roll and spiral as the roots of a real quadratic. Any aircraft where Newton does not converge,
lands on real roots, or leaves a complex remainder (roll and spiral merged into a pair) is solved
by LAPACK instead, for that aircraft only, and its modes are identified by nearness to the
estimate.
"""

from __future__ import annotations

import contextlib
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from drcore.modes import Pair, join_complex
from drcore.ratios import Ratios, state_matrix

__all__ = ["EXTRA_STEPS", "NEWTON_STEPS", "ExactSolution", "quartic", "solve"]

NEWTON_STEPS = 3
EXTRA_STEPS = 4
"""Further steps, at most, for the rows that have not converged in NEWTON_STEPS, each taken
while a row has not converged, before the fallback."""
# The last Newton correction relative to the root; convergence is quadratic, so the error left is
# of its square times a factor of order one for separated roots: ~1e-14.
_CONVERGED = 1e-7
_REAL = 1e-9  # |Im| below this fraction of the root's size is a real root

C128 = NDArray[np.complex128]
F64 = NDArray[np.float64]
B = NDArray[np.bool_]


@dataclass(frozen=True, slots=True)
class ExactSolution:
    """All non-zero roots of N aircraft, identified.

    ``dutch`` is the Dutch-roll pair. Where ``coupled`` is False, ``roll`` and ``spiral`` are real
    roots (stored as complex with zero imaginary part); where True they have merged into a coupled
    roll-spiral oscillation, ``roll`` its upper root and ``spiral`` the lower. ``lapack`` marks the
    rows the fallback solved.
    """

    dutch: Pair
    roll: C128
    spiral: C128
    coupled: B
    lapack: B


def quartic(r: Ratios) -> tuple[F64, F64, F64, F64]:
    """Coefficients of lambda^4 + a3 lambda^3 + a2 lambda^2 + a1 lambda + a0 = det(lambda I - A4).

    Examples
    --------
    >>> import numpy as np
    >>> from drcore.ratios import Ratios, state_matrix
    >>> rng = np.random.default_rng(1)
    >>> r = Ratios(*rng.normal(size=(11, 3)), ex=np.zeros(3), ez=np.zeros(3))
    >>> np.allclose(np.poly(state_matrix(r, 4)[0])[1:], [c[0] for c in quartic(r)])
    True
    """
    yr1 = 1.0 - r.Yr
    a3 = -(r.Yb + r.lp + r.nr)
    a2 = r.Yb * (r.lp + r.nr) + r.lp * r.nr - r.lr * r.np + yr1 * r.nb - r.Yp * r.lb
    a1 = (
        r.Yb * (r.lr * r.np - r.lp * r.nr)
        + r.Yp * (r.lb * r.nr - r.lr * r.nb)
        + yr1 * (r.lb * r.np - r.lp * r.nb)
        - r.gy * r.lb
    )
    a0 = r.gy * (r.lb * r.nr - r.lr * r.nb)
    return a3, a2, a1, a0


def _bairstow(
    coef: tuple[F64, F64, F64, F64], r: F64, s: F64, steps: int
) -> tuple[F64, F64, F64, F64]:
    """Newton's method for the quadratic factor x^2 - r x - s of the quartic (Bairstow).

    Real arithmetic throughout: the same quadratic convergence as Newton on a complex root, at
    a third of the cost. Returns r, s and the last corrections dr, ds.

    In place in a few buffers, a third faster than fresh temporaries; the sums are associated
    as ``b2 = (a2 + r b3) + s`` and so on, as ``drcore.scalar`` computes them, bit for bit.
    """
    mul = np.multiply
    b, c = np.zeros((4, *r.shape)), np.zeros((3, *r.shape))
    t, inv, dr, ds = np.zeros((4, *r.shape))
    r = r.copy()
    s = s.copy()
    for _ in range(steps):
        _divide(coef, b, r, s, t)  # the quartic by the factor: remainder b1 x + b0
        _divide(b[:3], c, r, s, t)  # and again, for the derivatives
        b1, b0 = b[2], b[3]
        c3, c2, c1 = c
        mul(c2, c2, out=inv)
        inv -= mul(c3, c1, out=t)
        np.divide(1.0, inv, out=inv)
        mul(b0, c3, out=dr)
        dr -= mul(b1, c2, out=t)
        dr *= inv
        mul(b1, c1, out=ds)
        ds -= mul(b0, c2, out=t)
        ds *= inv
        r += dr
        s += ds
    return r, s, dr, ds


def _divide(coef: Sequence[F64] | F64, out: F64, r: F64, s: F64, t: F64) -> None:
    """Synthetic division of the monic polynomial with coefficients ``coef`` (highest first,
    the leading 1 left out) by x^2 - r x - s, into the rows of ``out``:
    out[0] = coef[0] + r, out[1] = (coef[1] + r out[0]) + s,
    out[j] = (coef[j] + r out[j-1]) + s out[j-2]. ``t`` is scratch."""
    np.add(coef[0], r, out=out[0])
    for j in range(1, len(out)):
        np.multiply(r, out[j - 1], out=out[j])
        out[j] += coef[j]
        out[j] += s if j == 1 else np.multiply(s, out[j - 2], out=t)


def _converged(u: F64, v: F64, du: F64, dv: F64) -> B:
    """The last corrections small against |lambda| and |lambda|^2 (squares, not roots)."""
    prod = -v
    return np.asarray((du * du <= _CONVERGED**2 * np.abs(prod)) & (np.abs(dv) <= _CONVERGED * prod))


def solve(r: Ratios, estimate: Pair) -> ExactSolution:
    """Identify the Dutch-roll, roll and spiral roots of N aircraft.

    Parameters
    ----------
    r : Ratios
        Ratios with the product of inertia already folded in (``ratios.primed``) for the full
        model, or with it and R_Y,pbar zeroed (``ratios.eq1``) for Eq. 1.
    estimate : Pair
        A closed-form Dutch-roll estimate (improved where it can be evaluated, else traditional):
        the seed, and the yardstick for identification in the fallback.

    Examples
    --------
    >>> import drcore
    >>> rep = drcore.evaluate(drcore.Aircraft.from_dict(drcore.examples()["jet-transport"]),
    ...                       methods=["exact"])
    >>> ev = rep["methods"]["exact"]["eigenvalue"]
    >>> round(ev["re"], 4), round(ev["im"], 4)  # the paper prints -0.00964 + 0.11129i
    (-0.0096, 0.1113)
    """
    coef = quartic(r)
    seed = estimate.lam
    # The Dutch-roll factor x^2 - 2 Re(lam) x + |lam|^2.
    u, v, du, dv = _bairstow(coef, 2.0 * seed.real, -(seed.real**2 + seed.imag**2), NEWTON_STEPS)
    # A poor seed (small |R_l,pbar|) needs a step or two more: taken on those rows alone, one
    # at a time while they have not converged (about one row in eight needs one, one in 270 a
    # second), it spares them the fallback's cost.
    slow = np.flatnonzero(~_converged(u, v, du, dv))
    a3, a2, a1, a0 = coef
    for _ in range(EXTRA_STEPS):
        if not slow.size:
            break
        sub = (a3[slow], a2[slow], a1[slow], a0[slow])
        su, sv, sdu, sdv = _bairstow(sub, u[slow], v[slow], 1)
        u[slow], v[slow], du[slow], dv[slow] = su, sv, sdu, sdv
        slow = slow[~_converged(su, sv, sdu, sdv)]
    converged = np.ones(u.shape, dtype=bool)  # every row but those left failing their last test
    converged[slow] = False
    prod = -v
    omega2 = prod - 0.25 * u * u
    size2 = np.abs(prod)  # |lambda|^2: squares compared, not roots (sqrt is the costly pass)
    # Deflate: the remainder is x^2 + b1 x + b0; b0 from a0 = prod * b0 rather than from a2
    # keeps the small spiral root accurate.
    b1 = a3 + u
    b0 = a0 / prod
    disc = b1 * b1 - 4.0 * b0
    big = -0.5 * (b1 + np.copysign(np.sqrt(np.abs(disc)), b1))
    small = b0 / big
    good = (
        estimate.oscillatory
        & converged
        & (omega2 > _REAL**2 * size2)
        & (disc >= 0.0)
        & np.isfinite(big)
        & np.isfinite(small)
        & (np.abs(big) > 0.0)
    )
    lam = join_complex(0.5 * u, np.sqrt(np.abs(omega2)))
    # The Dutch roll is the pair nearer the estimate, as the fallback decides it: Newton may
    # converge on a complex pair that is the coupled roll-spiral mode (say C_n,beta < 0, where
    # the Dutch roll is two real roots), and how far it wanders must not decide the answer.
    good &= 2.0 * np.abs(lam - seed) <= np.abs(small - seed) + np.abs(big - seed)
    near = np.abs(small - r.lp) < np.abs(big - r.lp)  # roll is the root nearer R_l,pbar
    roll = np.zeros(lam.shape, dtype=np.complex128)
    spiral = np.zeros(lam.shape, dtype=np.complex128)
    if near.all():  # the usual case, without the cost of a select
        roll.real = small
        spiral.real = big
    else:
        roll.real = np.where(near, small, big)
        spiral.real = np.where(near, big, small)
    bad = ~good
    if bad.any():
        lam[bad] = roll[bad] = spiral[bad] = 0.0
    out = ExactSolution(
        dutch=Pair(lam=lam, lam2=np.conj(lam), oscillatory=good.copy(), ok=good.copy()),
        roll=roll,
        spiral=spiral,
        coupled=np.zeros(lam.shape[0], dtype=bool),
        lapack=bad,
    )
    if bad.any():
        _fallback(r, estimate, np.flatnonzero(bad), out)
    return out


# The six ways to split four roots into a Dutch-roll pair (I, J) and the rest (K, L).
_I = np.array([0, 0, 0, 1, 1, 2])
_J = np.array([1, 2, 3, 2, 3, 3])
_K = np.array([2, 1, 1, 0, 0, 0])
_L = np.array([3, 3, 2, 3, 2, 1])


def _is_pair(a: NDArray[Any], b: NDArray[Any], scale: F64) -> B:
    tol = _REAL * scale
    both_real = (np.abs(a.imag) <= tol) & (np.abs(b.imag) <= tol)
    conjugate = (np.abs(a - np.conj(b)) <= tol) & (np.abs(a.imag) > tol)
    return np.asarray(both_real | conjugate)


def _fallback(r: Ratios, estimate: Pair, idx: NDArray[np.intp], out: ExactSolution) -> None:
    """LAPACK on the (beta, pbar, rbar, phi) block for rows ``idx``; fills ``out`` in place."""
    sub = Ratios(*(getattr(r, f)[idx] for f in Ratios.__slots__))
    a = state_matrix(sub, 4)
    try:
        w = np.linalg.eigvals(a)
    except np.linalg.LinAlgError:
        w = np.full((idx.size, 4), np.nan + 0j)
        for j in range(idx.size):  # only when LAPACK failed on some matrix of the stack
            with contextlib.suppress(np.linalg.LinAlgError):
                w[j] = np.linalg.eigvals(a[j])
    finite = np.isfinite(w).all(axis=-1)
    w = np.where(finite[:, None], w, 0.0)
    scale = 1.0 + np.abs(w).max(axis=-1)
    e1 = np.where(estimate.ok[idx], estimate.lam[idx], 0.0)
    e2 = np.where(estimate.ok[idx], estimate.lam2[idx], 0.0)
    wi, wj, wk, wl = w[:, _I], w[:, _J], w[:, _K], w[:, _L]
    cost = np.minimum(
        np.abs(wi - e1[:, None]) + np.abs(wj - e2[:, None]),
        np.abs(wi - e2[:, None]) + np.abs(wj - e1[:, None]),
    )
    valid = _is_pair(wi, wj, scale[:, None]) & _is_pair(wk, wl, scale[:, None])
    cost = np.where(valid, cost, np.inf)
    best = np.argmin(cost, axis=-1)[:, None]
    ok = finite & np.isfinite(np.take_along_axis(cost, best, axis=-1)[:, 0])
    p, q, k, m = (np.take_along_axis(x, best, axis=-1)[:, 0] for x in (wi, wj, wk, wl))

    sc = scale
    osc = np.abs(p.imag) > _REAL * sc
    # Upper root of a complex pair; of two real roots the one with the larger real part.
    first = np.where(osc, p.imag >= q.imag, p.real >= q.real)
    lam = np.where(first, p, q)
    lam2 = np.where(first, q, p)
    lam = np.where(osc, lam.real + 1j * np.abs(lam.imag), lam.real + 0j)
    lam2 = np.where(osc, np.conj(lam), lam2.real + 0j)

    coupled = np.abs(k.imag) > _REAL * sc
    k_first = np.where(coupled, k.imag >= m.imag, np.abs(k - sub.lp) <= np.abs(m - sub.lp))
    roll = np.where(k_first, k, m)
    spiral = np.where(k_first, m, k)
    roll = np.where(coupled, roll.real + 1j * np.abs(roll.imag), roll.real + 0j)
    spiral = np.where(coupled, np.conj(roll), spiral.real + 0j)

    out.dutch.lam[idx] = np.where(ok, lam, 0.0)
    out.dutch.lam2[idx] = np.where(ok, lam2, 0.0)
    out.dutch.oscillatory[idx] = ok & osc
    out.dutch.ok[idx] = ok
    out.roll[idx] = np.where(ok, roll, 0.0)
    out.spiral[idx] = np.where(ok, spiral, 0.0)
    out.coupled[idx] = ok & coupled
