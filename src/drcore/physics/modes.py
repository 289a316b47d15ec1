"""What every solver shares: a root pair, its eigenvector (Eqs. 12-13, or the null vector of
the state matrix), the normalization the paper prints, and the dimensional quantities of a root
(SPEC section 3)."""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from drcore.physics.ratios import Ratios

__all__ = [
    "ANCHOR",
    "NAN",
    "PARALLEL",
    "ROUNDING",
    "SINGULAR_D",
    "STATES",
    "TINY",
    "ZERO_ROOT",
    "Pair",
    "Quantities",
    "Vector",
    "block_scale",
    "closed_form_eigenvector",
    "modulus",
    "normalize",
    "null_vector",
    "pair_from_quadratic",
    "phase_degrees",
    "quantities",
    "reciprocal",
    "snap",
]

STATES = ("beta", "pbar", "rbar", "xi", "phi", "psi")

ROUNDING = 1e-12
"""A sum or difference within this fraction of the size of its terms is zero. Such a quantity
can be exactly zero for the aircraft given (C_n,beta = C_n,rbar = 0 makes the traditional
radicand a square, Eq. 1's constant term and one root zero): the computed value is then a few
ulps (2.2e-16) of the terms, with a sign that depends on the order of the operations and on
the instruction set (a fused multiply-add or not), that is on the machine. Every decision that
a zero would turn (oscillatory or not, divergent or not, a vanishing denominator) compares the
value with its terms' size, never with zero: 1e-12 is some 4,500 ulps, so that rounding cannot
cross it, and a quantity that small against its own terms is zero to the data's precision
(inputs carry no more than 12 digits)."""
SINGULAR_D = 1e-12
"""|D| of Eqs. 12-13 below this fraction of the size of its factors: the closed form does not
hold (:data:`ROUNDING`; the factors' size, (|R_lp| + |lambda|)(|R_nr| + |lambda|) +
|R_lr R_np|, not their computed product, since R_nr - lambda itself can cancel)."""
ZERO_ROOT = 1e-9
"""A root within this fraction of the state matrix's size (:func:`block_scale`) is zero. LAPACK's
roots carry an absolute error of a few ulps of the matrix's size (times the root's condition
number), which OpenBLAS's CPU-specific kernels change; a root of exactly zero (a neutral
spiral, a Dutch-roll pair with a zero root) then comes out as +-1e-17 or so, and its sign would
decide divergence. 1e-9 leaves a margin of some 10^6 over that, and is a time constant of
10^9 units of b / 2 V0 (centuries): neutral for every purpose."""
PARALLEL = 1e-9
"""Rows of the state matrix whose angle's sine is below this are parallel (:func:`null_vector`):
two rows that are exactly parallel come out at a few ulps times the rows' condition."""
TINY = 1e-300
"""A denominator this small is zero."""
ANCHOR = 1e8
"""A closed-form component (beta = 1) this large: beta hardly moves, use the null vector."""
NAN = math.nan
LN2 = math.log(2.0)
SAFE_SQUARE = (1e-290, 1e290)
"""A squared modulus in this open range neither over- nor underflowed, and its square root
and reciprocal are exact to rounding: |z| and 1/z are then formed from it."""

Vector = tuple[complex, complex, complex, complex, complex, complex]
"""(beta, pbar, rbar, xi, phi, psi)."""


class Pair(NamedTuple):
    """A Dutch-roll root pair.

    ``lam`` is the reported root: the upper one (Im >= 0) of a complex pair, or, when the pair
    is two real roots (``oscillatory`` False), the one with the larger real part, which governs
    the motion. ``lam2`` is its partner. Where ``ok`` is False the method could not be evaluated
    and both are zero.
    """

    lam: complex
    lam2: complex
    oscillatory: bool
    ok: bool


@njit(cache=True, error_model="numpy")
def snap(x: float, size: float) -> float:
    """``x``, or 0 where it is within :data:`ROUNDING` of ``size``, the size of the terms it was
    summed from: an exact zero's rounding noise, whose sign the machine decides."""
    return 0.0 if abs(x) <= ROUNDING * size else x


@njit(cache=True, error_model="numpy")
def pair_from_quadratic(
    center: float, center_size: float, radicand: float, radicand_size: float, ok: bool
) -> Pair:
    """Roots center +- i sqrt(radicand), or center +- sqrt(-radicand) when radicand < 0.

    ``center_size`` and ``radicand_size`` are the sizes of the terms each was summed from: a
    value within :data:`ROUNDING` of them is zero (a double root, a zero real part, a zero
    root), whatever the sign rounding gave it."""
    center = snap(center, center_size)
    radicand = snap(radicand, radicand_size)
    root = math.sqrt(abs(radicand))
    ok = ok and math.isfinite(center) and math.isfinite(root)
    if not ok:
        return Pair(0j, 0j, False, False)
    if radicand > 0.0:
        return Pair(complex(center, root), complex(center, -root), True, True)
    size = abs(center) + root
    return Pair(
        complex(snap(center + root, size), 0.0),
        complex(snap(center - root, size), 0.0),
        False,
        True,
    )


@njit(cache=True, error_model="numpy")
def _safe(q: float) -> bool:
    """Whether the squared modulus ``q`` is in :data:`SAFE_SQUARE`."""
    return q > SAFE_SQUARE[0] and q < SAFE_SQUARE[1]


@njit(cache=True, error_model="numpy")
def modulus(z: complex) -> float:
    """|z|: the square root of the squares where they can neither over- nor underflow (hypot,
    the costly part of every norm here, only beyond)."""
    q = _square(z)
    if _safe(q):
        return math.sqrt(q)
    return abs(z)


@njit(cache=True, error_model="numpy")
def reciprocal(z: complex) -> complex:
    """1 / z, as conj(z) / |z|^2 where the square is safe (complex division beyond)."""
    q = _square(z)
    if _safe(q):
        s = 1.0 / q
        return complex(z.real * s, -z.imag * s)
    return 1.0 / z


@njit(cache=True, error_model="numpy")
def block_scale(r: Ratios) -> float:
    """The size of Eq. 1's (beta, pbar, rbar, phi) block: a root this much smaller than it
    (:data:`ZERO_ROOT`) is zero, whichever solver gave it (the block's entries bound its roots,
    and LAPACK's error is relative to them)."""
    return 1.0 + max(
        abs(r.Yb), abs(r.Yp), abs(r.Yr), r.gy, abs(r.lb), abs(r.lp), abs(r.lr), abs(r.nb),
        abs(r.np), abs(r.nr),
    )  # fmt: skip


@njit(cache=True, error_model="numpy")
def _kinematics(beta: complex, pbar: complex, rbar: complex, lam: complex) -> Vector:
    """The whole eigenvector from its rates: phi = pbar / lambda, psi = rbar / lambda,
    xi = (beta + psi) / lambda (the last three rows of Eq. 1)."""
    inv = reciprocal(lam)
    psi = rbar * inv
    return (beta, pbar, rbar, (beta + psi) * inv, pbar * inv, psi)


@njit(cache=True, error_model="numpy")
def closed_form_eigenvector(r: Ratios, lam: complex) -> tuple[Vector, bool]:
    """Eqs. 12-13: the eigenvector (beta = 1) for a root ``lam``, and whether the formula holds
    (D and lambda not vanishing, beta a fair anchor).

    D  = (R_lp - lambda)(R_nr - lambda) - R_lr R_np
    Rx = (R_nb R_lr - R_lb (R_nr - lambda)) / D,  Rz = (R_lb R_np - R_nb (R_lp - lambda)) / D

    Exact for an exact root, and the paper's approximation for an approximate one. With primed
    ratios it serves the full model too: R_Y,pbar enters only the sideslip equation.
    """
    a = r.lp - lam
    c = r.nr - lam
    coupling = r.lr * r.np
    d = a * c - coupling
    size = modulus(lam)
    factors = (abs(r.lp) + size) * (abs(r.nr) + size) + abs(coupling)
    if not (modulus(d) > SINGULAR_D * factors and size > ZERO_ROOT * block_scale(r)):
        return (0j, 0j, 0j, 0j, 0j, 0j), False
    inv_d = reciprocal(d)
    rx = (r.nb * r.lr - r.lb * c) * inv_d
    rz = (r.lb * r.np - r.nb * a) * inv_d
    v = _kinematics(1.0 + 0j, rx, rz, lam)
    big = max(_square(v[1]), _square(v[2]), _square(v[3]), _square(v[4]), _square(v[5]))
    return v, big < ANCHOR * ANCHOR


@njit(cache=True, error_model="numpy")
def _cross(
    a0: complex, a1: complex, a2: complex, b0: complex, b1: complex, b2: complex
) -> tuple[complex, complex, complex, float]:
    """a x b and its size relative to |a| |b| (the sine of the rows' angle)."""
    c0 = a1 * b2 - a2 * b1
    c1 = a2 * b0 - a0 * b2
    c2 = a0 * b1 - a1 * b0
    na = _square(a0) + _square(a1) + _square(a2)
    nb = _square(b0) + _square(b1) + _square(b2)
    nc = _square(c0) + _square(c1) + _square(c2)
    return c0, c1, c2, math.sqrt(nc / (na * nb)) if na * nb > 0.0 else 0.0


@njit(cache=True, error_model="numpy")
def null_vector(r: Ratios, lam: complex) -> tuple[Vector, bool]:
    """The eigenvector of the state matrix at an exact root ``lam``, when beta = 1 is a poor
    anchor: with phi = pbar/lambda the sideslip, roll and yaw rows of (A - lambda I) act on
    (beta, pbar, rbar) alone; their null vector is the cross product of the two rows that are
    farthest from parallel (that of the roll and yaw rows is Eqs. 12-13 times D)."""
    if not modulus(lam) > ZERO_ROOT * block_scale(r):
        return (0j, 0j, 0j, 0j, 0j, 0j), False
    y0, y1, y2 = r.Yb - lam, r.Yp + r.gy * reciprocal(lam), complex(r.Yr - 1.0, 0.0)
    l0, l1, l2 = complex(r.lb, 0.0), r.lp - lam, complex(r.lr, 0.0)
    n0, n1, n2 = complex(r.nb, 0.0), complex(r.np, 0.0), r.nr - lam
    best = _cross(l0, l1, l2, n0, n1, n2)
    for cand in (_cross(y0, y1, y2, n0, n1, n2), _cross(y0, y1, y2, l0, l1, l2)):
        if cand[3] > best[3]:
            best = cand
    if not best[3] > PARALLEL:
        return (0j, 0j, 0j, 0j, 0j, 0j), False
    return _kinematics(best[0], best[1], best[2], lam), True


@njit(cache=True, error_model="numpy")
def phase_degrees(z: complex) -> float:
    """The phase in degrees, in (-180, 180]: a negative real component is at +180 whatever the
    sign of its zero imaginary part, and a zero component at +0 (no signed zeros)."""
    if z == 0:
        return 0.0
    ph = math.degrees(math.atan2(z.imag, z.real))
    if ph == -180.0:
        return 180.0
    return ph + 0.0


@njit(cache=True, error_model="numpy")
def _square(z: complex) -> float:
    return z.real * z.real + z.imag * z.imag


@njit(cache=True, error_model="numpy")
def _scaled(z: complex, a: float, b: float) -> complex:
    return complex(z.real * a * b, z.imag * a * b)


@njit(cache=True, error_model="numpy")
def normalize(v: Vector) -> tuple[Vector, bool]:
    """Unit 2-norm, then rotated so that the largest-magnitude component (the first, on a tie)
    is real and positive, as the paper prints them; and whether that was possible.

    Where squares of the components could over- or underflow, they are first scaled by a power
    of two, exactly.
    """
    # The largest component by squared modulus (no square root: hypot is the costly part).
    q0, q1, q2, q3 = _square(v[0]), _square(v[1]), _square(v[2]), _square(v[3])
    q4, q5 = _square(v[4]), _square(v[5])
    best, k = q0, 0
    if q1 > best:
        best, k = q1, 1
    if q2 > best:
        best, k = q2, 2
    if q3 > best:
        best, k = q3, 3
    if q4 > best:
        best, k = q4, 4
    if q5 > best:
        best, k = q5, 5
    if _safe(best):
        # No square over- or underflows: the norm from the squares as they are. Scaling by a
        # power of two (below) would change no digit of the result here.
        return _rotated(v, k, q0 + q1 + q2 + q3 + q4 + q5, best), True
    # The squares over- or underflow: the largest component by modulus.
    top = abs(v[0])
    k = np.int64(0)  # type: ignore[assignment]  # not the literal 0: one _rotated for both calls
    for j in range(1, 6):
        m = abs(v[j])
        if m > top:
            top, k = m, j
    if not (top > 0.0 and top < math.inf):
        return (0j, 0j, 0j, 0j, 0j, 0j), False
    # Every component scaled by a power of two that brings the largest modulus into [0.5, 1),
    # exactly: two factors, each representable even where 2^-e alone is not (a subnormal top).
    e = -math.frexp(top)[1]
    ab = math.ldexp(1.0, e // 2)
    ab2 = math.ldexp(1.0, e - e // 2)
    w = (
        _scaled(v[0], ab, ab2), _scaled(v[1], ab, ab2), _scaled(v[2], ab, ab2),
        _scaled(v[3], ab, ab2), _scaled(v[4], ab, ab2), _scaled(v[5], ab, ab2),
    )  # fmt: skip
    total = _square(w[0]) + _square(w[1]) + _square(w[2]) + _square(w[3]) + _square(w[4])
    return _rotated(w, k, total + _square(w[5]), _square(w[k])), True


@njit(cache=True, error_model="numpy")
def _rotated(w: Vector, k: int, total: float, top2: float) -> Vector:
    """``w`` divided by its norm sqrt(``total``) and turned so that component ``k`` (squared
    modulus ``top2``) is real and positive."""
    norm = math.sqrt(total)
    size = math.sqrt(top2)
    ref = w[k]
    g = 1.0 / (size * norm)  # conj(ref) g has modulus 1 / |w|
    rot = complex(ref.real * g, -ref.imag * g)
    top = complex(size / norm, 0.0)  # the reference component, exactly real
    return (
        top if k == 0 else w[0] * rot,
        top if k == 1 else w[1] * rot,
        top if k == 2 else w[2] * rot,
        top if k == 3 else w[3] * rot,
        top if k == 4 else w[4] * rot,
        top if k == 5 else w[5] * rot,
    )


class Quantities(NamedTuple):
    """SPEC section 3 for one root pair; NaN where a quantity does not exist."""

    per_s: complex
    damping_rate: float
    damped_frequency: float
    natural_frequency: float
    damping_ratio: float
    period: float
    time_to_half: float
    time_to_double: float


@njit(cache=True, error_model="numpy")
def quantities(p: Pair, inv_ts: float) -> Quantities:
    """lambda_s = (2 V0 / b) lambda; sigma = -Re lambda_s; omega_d = Im lambda_s;
    omega_n = |lambda_s| (sqrt(l1 l2) for two real roots, when positive); zeta = sigma / omega_n;
    period 2 pi / omega_d; time to half ln 2 / sigma (sigma > 0), to double ln 2 / -sigma."""
    if not p.ok:
        return Quantities(complex(NAN, NAN), NAN, NAN, NAN, NAN, NAN, NAN, NAN)
    ls = complex(p.lam.real * inv_ts, p.lam.imag * inv_ts)
    sigma = -ls.real
    if p.oscillatory:
        wd = ls.imag
        wn = modulus(ls)
        zeta = sigma / wn if wn > 0.0 else NAN
        if not wn > 0.0:
            wn = NAN
        period = 2.0 * math.pi / wd if wd > 0.0 else NAN
    else:
        wd = NAN
        l2 = p.lam2.real * inv_ts
        prod = ls.real * l2
        if prod > 0.0:
            wn = math.sqrt(prod)
            zeta = -0.5 * (ls.real + l2) / wn
        else:
            wn = NAN
            zeta = NAN
        period = NAN
    half = LN2 / sigma if sigma > 0.0 else NAN
    double = LN2 / -sigma if sigma < 0.0 else NAN
    return Quantities(ls, sigma, wd, wn, zeta, period, half, double)
