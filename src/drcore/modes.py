"""What every solver shares: a root pair, its eigenvector in closed form, and the dimensional
quantities of SPEC section 3.

All functions work on stacks of N aircraft; nothing here loops over aircraft.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from drcore.ratios import Ratios, state_matrix

__all__ = [
    "STATES",
    "Pair",
    "closed_form_eigenvector",
    "finish_eigenvectors",
    "normalize_eigenvectors",
    "pair_from_quadratic",
]

STATES = ("beta", "pbar", "rbar", "xi", "phi", "psi")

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
    lam = np.where(osc, center + 1j * root, center + root)
    lam2 = np.where(osc, center - 1j * root, center - root)
    return Pair(lam=_clean(lam, ok), lam2=_clean(lam2, ok), oscillatory=osc & ok, ok=ok)


def _clean(z: C128, ok: B) -> C128:
    return np.where(ok & np.isfinite(z), z, 0.0 + 0.0j)


def closed_form_eigenvector(r: Ratios, lam: C128) -> tuple[C128, B]:
    """Eqs. 12-13: the eigenvector (beta = 1) of Eq. 1 for a root ``lam``, stacked as (N, 6).

    Exact for an exact root, and the paper's approximation for an approximate one. With primed
    ratios (``ratios.primed``) it serves the full model too: R_Y,pbar only enters the sideslip
    equation, which Eqs. 12-13 do not use. Returns the vectors and a mask of rows where the formula
    holds (D and lambda not vanishing); elsewhere the caller takes a null vector instead.
    """
    with np.errstate(all="ignore"):
        a = r.lp - lam
        c = r.nr - lam
        d = a * c - r.lr * r.np
        rx = (r.nb * r.lr - r.lb * c) / d
        rz = (r.lb * r.np - r.nb * a) / d
        inv = 1.0 / lam
        v = np.stack(
            [np.ones_like(lam), rx, rz, (1.0 + rz * inv) * inv, rx * inv, rz * inv], axis=-1
        )
        scale = np.abs(a * c) + np.abs(r.lr * r.np)
        ok = (np.abs(d) > 1e-12 * scale) & (np.abs(lam) > 1e-300) & np.isfinite(v).all(axis=-1)
    return v, ok


def null_vectors(r: Ratios, lam: C128) -> C128:
    """Null vectors of (A - lam I) for the few rows where Eqs. 12-13 do not apply, by SVD."""
    a = state_matrix(r).astype(np.complex128)
    a -= lam[:, None, None] * np.eye(6)
    _, _, vh = np.linalg.svd(a)
    return np.asarray(vh[:, -1, :].conj(), dtype=np.complex128)


def finish_eigenvectors(r: Ratios, lam: C128, v: C128, ok: B, need: B) -> tuple[C128, B]:
    """Replace the rows of ``v`` the closed form could not give (``need & ~ok``) by null vectors.

    Returns the vectors and the mask of rows that have one.
    """
    todo = need & ~ok
    if todo.any():
        idx = np.flatnonzero(todo)
        sub = Ratios(*(getattr(r, f)[idx] for f in Ratios.__slots__))
        with np.errstate(all="ignore"):
            nv = null_vectors(sub, lam[idx])
        good = np.isfinite(nv).all(axis=-1)
        v = v.copy()
        v[idx[good]] = nv[good]
        ok = ok.copy()
        ok[idx[good]] = True
    return v, ok & need


def normalize_eigenvectors(v: C128, ok: B) -> C128:
    """Unit 2-norm, then rotated so the largest-magnitude component is real and positive, as the
    paper prints them. Rows where ``ok`` is False come back as zeros.
    """
    with np.errstate(all="ignore"):
        mag2 = v.real * v.real + v.imag * v.imag
        k = np.argmax(mag2, axis=-1)[:, None]
        big = np.take_along_axis(v, k, axis=-1)
        big_mag = np.sqrt(np.take_along_axis(mag2, k, axis=-1))
        norm = np.sqrt(np.sum(mag2, axis=-1, keepdims=True))
        out = v * (np.conj(big) / (big_mag * norm))
        # The reference component is real by construction; drop its rounding residue.
        np.put_along_axis(out, k, big_mag / norm, axis=-1)
    good = ok & np.isfinite(out).all(axis=-1)
    return np.where(good[:, None], out, 0.0 + 0.0j)
