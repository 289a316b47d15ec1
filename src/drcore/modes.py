"""What every solver shares: a root pair, its eigenvector in closed form, and the eigenvector
normalization the paper prints.

All functions work on stacks of N aircraft; nothing here loops over aircraft. Eigenvectors are
(6, N) arrays, one contiguous row per state (beta, pbar, rbar, xi, phi, psi): elementwise work
on rows is several times faster than reductions along a short trailing axis.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from drcore.ratios import Ratios, state_matrix

__all__ = [
    "ANCHOR",
    "SINGULAR_D",
    "STATES",
    "TINY",
    "Pair",
    "closed_form_eigenvector",
    "finish_eigenvectors",
    "join_complex",
    "normalize_eigenvectors",
    "pair_from_quadratic",
    "phase_degrees",
]

STATES = ("beta", "pbar", "rbar", "xi", "phi", "psi")

SINGULAR_D = 1e-12
"""|D| of Eqs. 12-13 below this fraction of its terms: the closed form does not hold."""
TINY = 1e-300
"""A root or denominator this small is zero."""
ANCHOR = 1e8
"""A closed-form component (beta = 1) this large: beta hardly moves, use the null vector."""

C128 = NDArray[np.complex128]
F64 = NDArray[np.float64]
B = NDArray[np.bool_]


@dataclass(frozen=True, slots=True)
class Pair:
    """A Dutch-roll root pair for N aircraft.

    ``lam`` is the reported root: the upper one (Im >= 0) of a complex pair, or, when the pair
    is two real roots (``oscillatory`` False), the one with the larger real part, which governs
    the motion. ``lam2`` is its partner. ``ok`` is False where the method could not be
    evaluated; there the values are placeholders (zeros, NaN once the kernel has blanked them)
    and must not be read.
    """

    lam: C128
    lam2: C128
    oscillatory: B
    ok: B


def join_complex(re: F64, im: F64) -> C128:
    """re + i im, built in place (``re + 1j * im`` costs two more passes)."""
    out = np.empty(re.shape, dtype=np.complex128)
    out.real = re
    out.imag = im
    return out


def pair_from_quadratic(center: F64, radicand: F64, ok: B) -> Pair:
    """Roots center +- i sqrt(radicand), or center +- sqrt(-radicand) when radicand < 0."""
    osc = radicand > 0.0
    root = np.sqrt(np.abs(radicand))
    lam = join_complex(center, root)
    lam2 = np.conj(lam)
    real = ~osc
    if real.any():
        lam[real] = center[real] + root[real]
        lam2[real] = center[real] - root[real]
    bad = ~(ok & np.isfinite(center) & np.isfinite(root))
    if bad.any():
        lam[bad] = 0.0
        lam2[bad] = 0.0
    return Pair(lam=lam, lam2=lam2, oscillatory=osc & ok, ok=ok)


def phase_degrees(v: C128) -> F64:
    """Phases in degrees, in (-180, 180]: a negative real component is at +180 whatever the sign
    of its zero imaginary part, and a zero component (or a zero imaginary part of a positive
    one) at +0, so that rounding's signed zeros never show."""
    with np.errstate(invalid="ignore"):
        ph = np.degrees(np.angle(v))
    ph[ph == -180.0] = 180.0
    ph[v == 0] = 0.0
    ph += 0.0  # -0.0 to 0.0
    return np.asarray(ph, dtype=np.float64)


def closed_form_eigenvector(r: Ratios, lam: C128, mag: F64 | None = None) -> tuple[C128, B]:
    """Eqs. 12-13: the eigenvector (beta = 1) of Eq. 1 for a root ``lam``, as a (6, N) array.

    Exact for an exact root, and the paper's approximation for an approximate one. With primed
    ratios (``ratios.primed``) it serves the full model too: R_Y,pbar only enters the sideslip
    equation, which Eqs. 12-13 do not use. Returns the vectors and a mask of rows where the
    formula holds (D and lambda not vanishing); elsewhere the caller takes a null vector.
    ``mag``, if given, a (6, N) array, receives the components' moduli, which
    :func:`normalize_eigenvectors` would otherwise compute again.
    """
    a = r.lp - lam
    c = r.nr - lam
    coupling = r.lr * r.np
    ac = a * c
    d = ac - coupling
    inv_d = 1.0 / d
    inv = 1.0 / lam
    v = np.empty((6, lam.shape[0]), dtype=np.complex128)
    v[0] = 1.0
    rx = v[1]
    rz = v[2]
    np.multiply(r.nb * r.lr - r.lb * c, inv_d, out=rx)  # Eq. 13
    np.multiply(r.lb * r.np - r.nb * a, inv_d, out=rz)
    np.multiply(rx, inv, out=v[4])  # phi = Rx / lambda
    np.multiply(rz, inv, out=v[5])  # psi = Rz / lambda
    np.multiply(1.0 + v[5], inv, out=v[3])  # xi = (1 + Rz/lambda) / lambda
    scale = np.abs(ac) + np.abs(coupling)
    abs_lam = np.abs(lam)
    ok = (np.abs(d) > SINGULAR_D * scale) & (abs_lam > TINY)
    # beta = 1 is a poor anchor when the mode hardly moves beta: then the null vector is better.
    if mag is None:
        mag = np.empty(v.shape)
    mag[0] = 1.0  # |beta|
    np.abs(v[1:4], out=mag[1:4])
    np.divide(mag[1], abs_lam, out=mag[4])  # |phi| = |Rx| / |lambda|, a modulus fewer to take
    np.divide(mag[2], abs_lam, out=mag[5])
    ok &= mag[1:].max(axis=0) < ANCHOR
    return v, ok


def null_vectors(r: Ratios, lam: C128) -> C128:
    """Null vectors, (6, k), of (A - lam I) for the few rows where Eqs. 12-13 do not apply."""
    a = state_matrix(r).astype(np.complex128)
    a -= lam[:, None, None] * np.eye(6)
    _, _, vh = np.linalg.svd(a)
    return np.asarray(vh[:, -1, :].conj().T, dtype=np.complex128)


def finish_eigenvectors(
    r: Ratios, lam: C128, v: C128, ok: B, need: B, mag: F64 | None = None
) -> tuple[C128, B]:
    """Fill the rows of ``v`` the closed form could not give (``need & ~ok``) with null vectors
    (and their moduli into ``mag``, if given).

    Returns the vectors and the mask of rows that have one.
    """
    todo = need & ~ok
    if todo.any():
        idx = np.flatnonzero(todo)
        sub = Ratios(*(getattr(r, f)[idx] for f in Ratios.__slots__))
        nv = null_vectors(sub, lam[idx])
        good = np.isfinite(nv).all(axis=0)
        v[:, idx[good]] = nv[:, good]
        if mag is not None:
            mag[:, idx] = np.abs(v[:, idx])
        ok = ok.copy()
        ok[idx[good]] = True
    return v, ok & need


_SAFE = 1e150
"""Columns whose largest component lies in [1 / _SAFE, _SAFE] sum plain squares: finite, normal."""

# The lowest set bit of a 6-bit code: of the largest components, the first (as argmax would).
_FIRST = np.array([0] + [(c & -c).bit_length() - 1 for c in range(1, 64)], dtype=np.intp)


def normalize_eigenvectors(v: C128, ok: B, out: C128 | None = None, mag: F64 | None = None) -> C128:
    """Unit 2-norm, then rotated so the largest-magnitude component is real and positive, as the
    paper prints them. ``v`` is (6, N); columns where ``ok`` is False, or that cannot be
    normalized, come back as NaN. ``out``, if given, is a (6, N) array to write into; ``mag``,
    if given, holds ``abs(v)`` and is used up.
    """
    # Columns that overflow or vanish are found and redone below, not warned about.
    with np.errstate(all="ignore"):
        return _normalize(v, ok, out, mag)


def _normalize(
    v: C128, ok: B, out: C128 | None, mag: F64 | None, k: NDArray[np.intp] | None = None
) -> C128:
    n = v.shape[1]
    mag = np.abs(v) if mag is None else mag
    best = mag.max(axis=0)
    if k is None:
        # Which components are largest, as bits of a code (argmax along a short axis is slow).
        top = (mag == best).view(np.uint8)
        code = top[0].copy()
        for j in range(1, 6):
            code |= top[j] << j
        k = _FIRST[code]
    cols = np.arange(n)
    # A flat gather is three times faster than a two-index one.
    big = v.reshape(-1)[k * n + cols] if v.flags.c_contiguous else v[k, cols]
    mag *= mag
    norm = np.sqrt(mag.sum(axis=0))
    g = 1.0 / (best * norm)  # conj(big) g has modulus 1 / |v|
    if out is None:
        out = np.empty_like(v)
    np.multiply(v, join_complex(big.real * g, big.imag * -g), out=out)
    out[k, cols] = best / norm  # the reference component, exactly real
    good = ok & (best > 0.0) & (best < np.inf)
    odd = good & ~((best >= 1.0 / _SAFE) & (best <= _SAFE))
    if odd.any():
        # Huge or tiny components, whose squares over- or underflow: the same normalization of
        # the columns scaled to a largest component of modulus 1, by real divisions part by
        # part (NumPy divides a complex by a real through the reciprocal, which overflows for
        # a subnormal ``best``), with the reference components already chosen.
        idx = np.flatnonzero(odd)
        b = best[idx]
        vs = join_complex(v.real[:, idx] / b, v.imag[:, idx] / b)
        out[:, idx] = _normalize(vs, good[idx], None, None, k[idx])
    if not good.all():
        out[:, ~good] = np.nan
    return out
