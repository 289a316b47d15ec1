"""The traditional sideslip-yaw Dutch-roll approximation (Phillips, Eqs. 6-7)."""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from drcore.modes import TINY, Pair, pair_from_quadratic
from drcore.ratios import Ratios

__all__ = ["VALIDITY_LIMIT", "eigenvector", "roots"]

VALIDITY_LIMIT = 1.0
"""|R_l,pbar| below which roll is not suppressed enough for the approximation to hold."""


def roots(r: Ratios) -> Pair:
    """Eq. 6: lambda = (R_Yb + R_nr)/2 +- i sqrt((1 - R_Yr) R_nb + R_Yb R_nr - ((R_Yb + R_nr)/2)^2).

    Examples
    --------
    >>> import numpy as np
    >>> from drcore.ratios import Ratios
    >>> z = np.zeros(1)
    >>> r = Ratios(Yb=z - 0.1, Yp=z, Yr=z, gy=z, lb=z, lp=z - 1, lr=z, nb=z + 0.01, np=z,
    ...            nr=z - 0.02, ts=z + 0.1, ex=z, ez=z)
    >>> complex(roots(r).lam[0])  # -0.06 + i sqrt(0.01 + 0.002 - 0.0036)
    (-0.060000000000000005+0.0916515138991168j)
    """
    center = 0.5 * (r.Yb + r.nr)
    radicand = (1.0 - r.Yr) * r.nb + r.Yb * r.nr - center**2
    ok = np.isfinite(center) & np.isfinite(radicand)
    return pair_from_quadratic(center, radicand, ok)


def eigenvector(
    r: Ratios, lam: NDArray[np.complex128], mag: NDArray[np.float64] | None = None
) -> tuple[NDArray[np.complex128], NDArray[np.bool_]]:
    """Eq. 7: (beta, pbar, rbar, xi, phi, psi) = (1, 0, Rz, 1/lambda + Rz/lambda^2, 0, Rz/lambda),
    Rz = R_nb / (lambda - R_nr), as a (6, N) array, with the mask of rows where it exists.
    ``mag``, if given, a (6, N) array, receives the components' moduli.
    """
    inv = 1.0 / lam
    den = lam - r.nr
    v = np.empty((6, lam.shape[0]), dtype=np.complex128)
    v[0] = 1.0
    v[1] = v[4] = 0.0
    np.divide(r.nb, den, out=v[2])
    np.multiply(v[2], inv, out=v[5])
    np.multiply(1.0 + v[5], inv, out=v[3])
    ok = (np.abs(den) > TINY) & (np.abs(lam) > TINY)
    if mag is None:
        mag = np.empty(v.shape)
    mag[0] = 1.0
    mag[1] = mag[4] = 0.0  # pbar and phi are exactly zero: no modulus to take
    for i in (2, 3, 5):
        np.abs(v[i], out=mag[i])
    ok &= np.isfinite(mag[2]) & np.isfinite(mag[3])  # a modulus is finite where its number is
    return v, ok
