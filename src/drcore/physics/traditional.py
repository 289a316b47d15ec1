"""The traditional sideslip-yaw Dutch-roll approximation (Phillips, Eqs. 6-7)."""

from __future__ import annotations

import math

from numba import njit

from drcore.physics.modes import (
    ROUNDING,
    ZERO_ROOT,
    Pair,
    Vector,
    block_scale,
    modulus,
    pair_from_quadratic,
    reciprocal,
)
from drcore.physics.ratios import Ratios

__all__ = ["VALIDITY_LIMIT", "eigenvector", "roots"]

VALIDITY_LIMIT = 1.0
"""|R_l,pbar| below which roll is not suppressed enough for the approximation to hold."""


@njit(cache=True, error_model="numpy")
def roots(r: Ratios) -> Pair:
    """Eq. 6: lambda = (R_Yb + R_nr)/2 +- i sqrt((1 - R_Yr) R_nb + R_Yb R_nr - ((R_Yb + R_nr)/2)^2).

    Examples
    --------
    >>> from drcore.physics.ratios import Ratios
    >>> r = Ratios(-0.1, 0.0, 0.0, 0.0, 0.0, -1.0, 0.0, 0.01, 0.0, -0.02, 0.1, 0.0, 0.0)
    >>> roots(r).lam  # -0.06 + i sqrt(0.01 + 0.002 - 0.0036)
    (-0.060000000000000005+0.0916515138991168j)
    """
    center = 0.5 * (r.Yb + r.nr)
    radicand = (1.0 - r.Yr) * r.nb + r.Yb * r.nr - center * center
    size = abs((1.0 - r.Yr) * r.nb) + abs(r.Yb * r.nr) + center * center
    # ``ok`` as pair_from_quadratic tests it anyway: a bool, not the literal True, which would
    # compile it again for this caller alone.
    ok = math.isfinite(center)
    return pair_from_quadratic(center, 0.5 * (abs(r.Yb) + abs(r.nr)), radicand, size, ok)


@njit(cache=True, error_model="numpy")
def eigenvector(r: Ratios, lam: complex) -> tuple[Vector, bool]:
    """Eq. 7: (beta, pbar, rbar, xi, phi, psi) = (1, 0, Rz, 1/lambda + Rz/lambda^2, 0, Rz/lambda),
    Rz = R_nb / (lambda - R_nr); and whether it exists (neither lambda nor lambda - R_nr zero,
    the latter against its terms, :data:`~drcore.physics.modes.ROUNDING`)."""
    den = lam - r.nr
    size = modulus(lam)
    ok = modulus(den) > ROUNDING * (size + abs(r.nr)) and size > ZERO_ROOT * block_scale(r)
    if not ok:
        return (0j, 0j, 0j, 0j, 0j, 0j), False
    inv = reciprocal(lam)
    rz = r.nb * reciprocal(den)
    psi = rz * inv
    return (1.0 + 0j, 0j, rz, (1.0 + psi) * inv, 0j, psi), True
