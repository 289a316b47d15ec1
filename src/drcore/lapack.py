"""The LAPACK pass: the four non-zero roots of Eq. 1 and of the full model, by
``numpy.linalg.eigvals`` in one stacked call, for the few aircraft whose exact roots
Newton-Bairstow does not settle (:func:`drcore.kernel.solve` then runs them through the loop
again with these roots).
"""

from __future__ import annotations

import contextlib

import numpy as np
from numba import njit
from numpy.typing import NDArray

from drcore.physics.checks import resolve
from drcore.physics.ratios import eq1, primed, state4


def _lapack_roots(
    raw: NDArray[np.float64], given: NDArray[np.bool_], imperial: NDArray[np.bool_],
    rows: NDArray[np.intp],
) -> NDArray[np.complex128]:  # fmt: skip
    """The four non-zero roots of both models for the aircraft ``rows``, (k, 2, 4), by LAPACK;
    NaN for a matrix LAPACK fails on."""
    a = np.empty((rows.size, 2, 4, 4))
    _matrices(raw, given, imperial, rows.astype(np.int64), a)
    with np.errstate(all="ignore"):
        finite = np.isfinite(a).all(axis=(2, 3))
        a[~finite] = np.eye(4)
        try:
            w = np.linalg.eigvals(a)
        except np.linalg.LinAlgError:
            w = np.full((rows.size, 2, 4), np.nan + 0j)
            for t, m in np.ndindex(rows.size, 2):  # only when LAPACK failed on some matrix
                with contextlib.suppress(np.linalg.LinAlgError):
                    w[t, m] = np.linalg.eigvals(a[t, m])
    w = np.asarray(w, dtype=np.complex128)
    w[~finite] = np.nan
    return w


@njit(cache=True, error_model="numpy")
def _matrices(
    raw: np.ndarray, given: np.ndarray, imperial: np.ndarray, rows: np.ndarray, a: np.ndarray
) -> None:
    """The (beta, pbar, rbar, phi) blocks of Eq. 1 (a[t, 0]) and of the full model (a[t, 1])
    for the aircraft ``rows``."""
    for t in range(rows.shape[0]):
        i = rows[t]
        _, r = resolve(raw[i], given[i], imperial[i])
        state4(eq1(r), a[t, 0])
        state4(primed(r), a[t, 1])
