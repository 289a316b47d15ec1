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
    "normalize_eigenvectors",
    "pair_from_quadratic",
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
    evaluated; there the values are placeholders (zeros) and must not be read.
    """

    lam: C128
    lam2: C128
    oscillatory: B
    ok: B


def pair_from_quadratic(center: F64, radicand: F64, ok: B) -> Pair:
    """Roots center +- i sqrt(radicand), or center +- sqrt(-radicand) when radicand < 0."""
    osc = radicand > 0.0
    root = np.sqrt(np.abs(radicand))
    lam = center + 1j * root
    lam2 = center - 1j * root
    real = ~osc
    if real.any():
        lam[real] = center[real] + root[real]
        lam2[real] = center[real] - root[real]
    bad = ~(ok & np.isfinite(lam) & np.isfinite(lam2))
    if bad.any():
        lam[bad] = 0.0
        lam2[bad] = 0.0
    return Pair(lam=lam, lam2=lam2, oscillatory=osc & ok, ok=ok)


def closed_form_eigenvector(r: Ratios, lam: C128) -> tuple[C128, B]:
    """Eqs. 12-13: the eigenvector (beta = 1) of Eq. 1 for a root ``lam``, as a (6, N) array.

    Exact for an exact root, and the paper's approximation for an approximate one. With primed
    ratios (``ratios.primed``) it serves the full model too: R_Y,pbar only enters the sideslip
    equation, which Eqs. 12-13 do not use. Returns the vectors and a mask of rows where the
    formula holds (D and lambda not vanishing); elsewhere the caller takes a null vector.
    """
    a = r.lp - lam
    c = r.nr - lam
    coupling = r.lr * r.np
    d = a * c - coupling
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
    scale = np.abs(a * c) + np.abs(coupling)
    ok = (np.abs(d) > SINGULAR_D * scale) & (np.abs(lam) > TINY)
    # beta = 1 is a poor anchor when the mode hardly moves beta: then the null vector is better.
    ok &= (np.abs(v[3]) < ANCHOR) & (np.abs(v[4]) < ANCHOR) & (np.abs(v[5]) < ANCHOR)
    ok &= (np.abs(rx) < ANCHOR) & (np.abs(rz) < ANCHOR)
    return v, ok


def null_vectors(r: Ratios, lam: C128) -> C128:
    """Null vectors, (6, k), of (A - lam I) for the few rows where Eqs. 12-13 do not apply."""
    a = state_matrix(r).astype(np.complex128)
    a -= lam[:, None, None] * np.eye(6)
    _, _, vh = np.linalg.svd(a)
    return np.asarray(vh[:, -1, :].conj().T, dtype=np.complex128)


def finish_eigenvectors(r: Ratios, lam: C128, v: C128, ok: B, need: B) -> tuple[C128, B]:
    """Fill the rows of ``v`` the closed form could not give (``need & ~ok``) with null vectors.

    Returns the vectors and the mask of rows that have one.
    """
    todo = need & ~ok
    if todo.any():
        idx = np.flatnonzero(todo)
        sub = Ratios(*(getattr(r, f)[idx] for f in Ratios.__slots__))
        nv = null_vectors(sub, lam[idx])
        good = np.isfinite(nv).all(axis=0)
        v[:, idx[good]] = nv[:, good]
        ok = ok.copy()
        ok[idx[good]] = True
    return v, ok & need


def normalize_eigenvectors(v: C128, ok: B) -> C128:
    """Unit 2-norm, then rotated so the largest-magnitude component is real and positive, as the
    paper prints them. ``v`` is (6, N); columns where ``ok`` is False, or that cannot be
    normalized, come back as NaN.
    """
    n = v.shape[1]
    mag = np.abs(v)
    best = mag.max(axis=0)
    top = mag == best
    # Relative to the largest component, squares cannot overflow whatever the scale of v.
    rel = mag / best
    norm2 = (rel * rel).sum(axis=0)
    # The index of the largest component, by arithmetic (argmax along a short axis is slow).
    k = top[1] * 1
    for j in range(2, 6):
        k += top[j] * j
    ties = top.sum(axis=0) > 1
    if ties.any():  # equal magnitudes to the last bit: keep the first, as argmax would
        cols = np.flatnonzero(ties)
        k[cols] = np.argmax(top[:, cols], axis=0)
    flat = k * n + np.arange(n)
    big = v.ravel()[flat]
    out: C128 = v * (big.conj() / (best * best * np.sqrt(norm2)))
    out.ravel()[flat] = 1.0 / np.sqrt(norm2)  # the reference component, exactly real
    good = ok & (best > 0.0) & (best < np.inf) & np.isfinite(norm2)
    if not good.all():
        out[:, ~good] = np.nan
    return out
