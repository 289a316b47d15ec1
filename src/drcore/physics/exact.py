"""The exact linearized lateral eigenproblem (Eq. 1, and the full model of SPEC section 5).

The 6x6 matrix has two zero roots (xi, psi); the other four are those of the quartic
det(lambda I - A4) of the (beta, pbar, rbar, phi) block, multiplied out in closed form below (it
is Eq. 15 cleared of its denominators). The Dutch-roll quadratic factor is found by Newton's
method on that quartic in Bairstow's real form, seeded by the closed-form estimate; deflating it
leaves roll and spiral as the roots of a real quadratic. An aircraft where Newton does not
converge, lands on real roots or on a pair that is not the one nearest the estimate, or leaves a
complex remainder (roll and spiral merged into a pair) is handed to LAPACK instead
(:func:`drcore.kernel.solve` gathers those rows), and :func:`identify` names its roots by
nearness to the estimate.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from drcore.physics.modes import ZERO_ROOT, Pair, block_scale, modulus, reciprocal, snap
from drcore.physics.ratios import Ratios

__all__ = ["MAX_STEPS", "Exact", "bairstow", "identify", "newton", "newton_step", "quartic"]

MAX_STEPS = 7
"""Newton steps at most before the aircraft is handed to LAPACK (three suffice for a seed from
the improved formula; a poor seed, at small |R_l,pbar|, takes one or two more)."""
# The last Newton correction relative to the root; convergence is quadratic, so the error left is
# of its square times a factor of order one for separated roots: ~1e-14.
CONVERGED = 1e-7
POLISH_STEPS = 3
"""Newton steps at most that polish each of LAPACK's roots on the quartic (two suffice from a
root good to rounding; the third where the first lands within rounding of a zero root)."""
POLISH_LIMIT = 1e-6
"""A polishing step larger than this fraction of the matrix's size is not taken."""
REAL = 1e-6
"""|Im| below this fraction of the state matrix's size (:func:`~drcore.physics.modes.block_scale`)
is a real root. A double root (a Dutch roll at the edge of oscillating, roll meeting spiral)
is computed split by up to sqrt(eps) ~ 1.5e-8 of that size, as two real roots or as a
conjugate pair depending on the last bits (and on OpenBLAS's CPU-specific kernels): 1e-6
lies well above that noise, and is a period of some 6e6 units of b / 2 V0."""


class Exact(NamedTuple):
    """The identified roots of one aircraft: the Dutch-roll pair; roll and spiral, real unless
    ``coupled`` (then ``roll`` is the upper root of the coupled roll-spiral pair and ``spiral``
    its conjugate)."""

    dutch: Pair
    roll: complex
    spiral: complex
    coupled: bool


@njit(cache=True, error_model="numpy")
def quartic(r: Ratios) -> tuple[float, float, float, float]:
    """Coefficients of lambda^4 + a3 lambda^3 + a2 lambda^2 + a1 lambda + a0 = det(lambda I - A4).

    Examples
    --------
    >>> import numpy as np
    >>> from drcore.physics.ratios import Ratios, state4
    >>> r = Ratios(*np.random.default_rng(1).normal(size=11), 0.0, 0.0)
    >>> a = np.empty((4, 4)); state4(r, a)
    >>> bool(np.allclose(np.poly(a)[1:], quartic(r)))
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
    # Zero exactly when the spiral is neutral (R_lb R_nr = R_lr R_nb), and then a zero root,
    # whatever rounding gives the difference (modes.ROUNDING).
    a0 = r.gy * snap(r.lb * r.nr - r.lr * r.nb, abs(r.lb * r.nr) + abs(r.lr * r.nb))
    return a3, a2, a1, a0


@njit(cache=True, error_model="numpy")
def newton_step(r: Ratios, lam: complex) -> float:
    """|p(lambda) / p'(lambda)| / |lambda| for the quartic p of Eq. 1: how far one Newton step
    would move an approximate root ``lam``, relative to its size (NaN where it cannot be formed).

    An a-posteriori check of a closed form from its own root and the model it approximates,
    with no eigenproblem solved: the improved formula fails (more than 10% from exact, or the
    other sign of damping) where this exceeds about 5% (README, "When to trust the improved
    formula").
    """
    a3, a2, a1, a0 = quartic(r)
    p = (((lam + a3) * lam + a2) * lam + a1) * lam + a0
    dp = ((4.0 * lam + 3.0 * a3) * lam + 2.0 * a2) * lam + a1
    size = modulus(lam)
    if not (modulus(dp) > 0.0 and size > 0.0):
        return math.nan
    return modulus(p * reciprocal(dp)) / size


@njit(cache=True, error_model="numpy")
def bairstow(
    a3: float, a2: float, a1: float, a0: float, u: float, v: float
) -> tuple[float, float, float, float]:
    """One Newton step for the quadratic factor x^2 - u x - v of the quartic (Bairstow): real
    arithmetic, the quadratic convergence of Newton on a complex root. Returns the new u, v
    and the corrections du, dv."""
    # Synthetic division by the factor: remainder b1 x + b0; and again, for the derivatives.
    b3 = a3 + u
    b2 = (a2 + u * b3) + v
    b1 = (a1 + u * b2) + v * b3
    b0 = (a0 + u * b1) + v * b2
    c3 = b3 + u
    c2 = (b2 + u * c3) + v
    c1 = (b1 + u * c2) + v * c3
    inv = 1.0 / (c2 * c2 - c3 * c1)
    du = (b0 * c3 - b1 * c2) * inv
    dv = (b1 * c1 - b0 * c2) * inv
    return u + du, v + dv, du, dv


@njit(cache=True, error_model="numpy")
def newton(r: Ratios, estimate: Pair) -> tuple[Exact, bool]:
    """The roots by Newton-Bairstow from the closed-form ``estimate``, and whether they hold;
    where they do not, the aircraft needs LAPACK."""
    none = Exact(Pair(0j, 0j, False, False), 0j, 0j, False)
    if not estimate.oscillatory:
        return none, False
    a3, a2, a1, a0 = quartic(r)
    seed = estimate.lam
    u = 2.0 * seed.real
    v = -(seed.real * seed.real + seed.imag * seed.imag)
    converged = False
    for _ in range(MAX_STEPS):
        u, v, du, dv = bairstow(a3, a2, a1, a0, u, v)
        prod = -v  # |lambda|^2: squares compared, not roots
        if du * du <= CONVERGED * CONVERGED * abs(prod) and abs(dv) <= CONVERGED * prod:
            converged = True
            break
    prod = -v
    omega2 = prod - 0.25 * u * u
    scale = block_scale(r)
    # Deflate: the remainder is x^2 + b1 x + b0; b0 from a0 = prod * b0 rather than from a2
    # keeps the small spiral root accurate.
    b1 = a3 + u
    b0 = a0 / prod
    disc = b1 * b1 - 4.0 * b0
    big = -0.5 * (b1 + math.copysign(math.sqrt(abs(disc)), b1))
    small = b0 / big
    good = (
        converged
        and omega2 > REAL * REAL * scale * scale
        and disc >= 0.0
        and math.isfinite(big)
        and math.isfinite(small)
        and abs(big) > 0.0
    )
    if not good:
        return none, False
    zero = ZERO_ROOT * scale
    lam = complex(_zeroed(0.5 * u, zero), math.sqrt(abs(omega2)))
    small = _zeroed(small, zero)
    # The Dutch roll is the pair nearer the estimate, as identify decides it: Newton may converge
    # on a complex pair that is the coupled roll-spiral mode, and how far it wanders must not
    # decide the answer.
    if not 2.0 * modulus(lam - seed) <= modulus(small - seed) + modulus(big - seed):
        return none, False
    if abs(small - r.lp) < abs(big - r.lp):  # roll is the root nearer R_l,pbar
        roll, spiral = small, big
    else:
        roll, spiral = big, small
    dutch = Pair(lam, lam.conjugate(), True, True)
    return Exact(dutch, complex(roll, 0.0), complex(spiral, 0.0), False), True


@njit(cache=True, error_model="numpy")
def _polish(a3: float, a2: float, a1: float, a0: float, x: complex, scale: float) -> complex:
    """A root ``x`` of the quartic after up to :data:`POLISH_STEPS` Newton steps; as it is where
    a step would move it by more than :data:`POLISH_LIMIT` of ``scale`` (a multiple root, where
    Newton is slow and LAPACK's root is as good)."""
    for _ in range(POLISH_STEPS):
        p = (((x + a3) * x + a2) * x + a1) * x + a0
        dp = ((4.0 * x + 3.0 * a3) * x + 2.0 * a2) * x + a1
        if not modulus(dp) > 0.0:
            break
        step = p * reciprocal(dp)
        if not modulus(step) <= POLISH_LIMIT * scale:
            break
        x = x - step
        if modulus(step) <= CONVERGED * CONVERGED * modulus(x):
            break
    return x


@njit(cache=True, error_model="numpy")
def _zeroed(x: float, zero: float) -> float:
    """``x``, or 0 within ``zero`` of it (:data:`~drcore.physics.modes.ZERO_ROOT`)."""
    return 0.0 if abs(x) <= zero else x


@njit(cache=True, error_model="numpy")
def _is_pair(a: complex, b: complex, tol: float) -> bool:
    both_real = abs(a.imag) <= tol and abs(b.imag) <= tol
    conjugate = abs(a - b.conjugate()) <= tol and abs(a.imag) > tol
    return both_real or conjugate


# The six ways to split four roots into a Dutch-roll pair (I, J) and the rest (K, L).
_SPLITS = ((0, 1, 2, 3), (0, 2, 1, 3), (0, 3, 1, 2), (1, 2, 0, 3), (1, 3, 0, 2), (2, 3, 0, 1))


@njit(cache=True, error_model="numpy")
def identify(r: Ratios, estimate: Pair, w: np.ndarray) -> Exact:
    """Name the four non-zero roots ``w`` (LAPACK's, of the (beta, pbar, rbar, phi) block): the
    Dutch roll is the pair, real or conjugate, nearest the estimate; roll is the real root nearer
    R_l,pbar, unless the other two are a conjugate pair (coupled roll-spiral)."""
    none = Exact(Pair(0j, 0j, False, False), 0j, 0j, False)
    for j in range(4):
        if not (math.isfinite(w[j].real) and math.isfinite(w[j].imag)):
            return none
    scale = block_scale(r)
    # Each root polished on the quartic, so that what LAPACK's CPU-specific kernels leave in
    # its last bits is gone; then a part within ZERO_ROOT of the scale is zero (the rounding of
    # an exact zero), a part within REAL of it real (a double root's split): neither decides
    # anything.
    a3, a2, a1, a0 = quartic(r)
    zero = ZERO_ROOT * scale
    w = w.copy()
    for j in range(4):
        x = _polish(a3, a2, a1, a0, w[j], scale)
        w[j] = complex(_zeroed(x.real, zero), _zeroed(x.imag, REAL * scale))
    e1 = estimate.lam if estimate.ok else 0j
    e2 = estimate.lam2 if estimate.ok else 0j
    tol = REAL * scale
    best = -1
    cost = math.inf
    for s in range(6):
        i, j, k, m = _SPLITS[s]
        if not (_is_pair(w[i], w[j], tol) and _is_pair(w[k], w[m], tol)):
            continue
        c = min(abs(w[i] - e1) + abs(w[j] - e2), abs(w[i] - e2) + abs(w[j] - e1))
        if c < cost:
            cost = c
            best = s
    if best < 0 or not math.isfinite(cost):
        return none
    i, j, k, m = _SPLITS[best]
    p, q, kk, mm = w[i], w[j], w[k], w[m]
    osc = abs(p.imag) > tol
    first = p.imag >= q.imag if osc else p.real >= q.real
    lam, lam2 = (p, q) if first else (q, p)
    if osc:
        lam = complex(lam.real, abs(lam.imag))
        lam2 = lam.conjugate()
    else:
        lam, lam2 = complex(lam.real, 0.0), complex(lam2.real, 0.0)
    coupled = abs(kk.imag) > tol
    k_first = kk.imag >= mm.imag if coupled else abs(kk - r.lp) <= abs(mm - r.lp)
    roll, spiral = (kk, mm) if k_first else (mm, kk)
    if coupled:
        roll = complex(roll.real, abs(roll.imag))
        spiral = roll.conjugate()
    else:
        roll, spiral = complex(roll.real, 0.0), complex(spiral.real, 0.0)
    return Exact(Pair(lam, lam2, osc, True), roll, spiral, coupled)
