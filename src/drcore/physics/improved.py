"""W. F. Phillips' improved closed-form Dutch-roll approximation (Eqs. 28-35).

A Taylor expansion of the sideslip-yaw-roll characteristic equation in 1 / R_l,pbar: it adds the
Dutch-roll stability ratio R_Ds to the frequency, and the coupling and phase-divergence ratios
R_Dc, R_Dp to the damping.
"""

from __future__ import annotations

from typing import NamedTuple

from numba import njit

from drcore.physics.modes import (
    ROUNDING,
    Pair,
    Vector,
    closed_form_eigenvector,
    pair_from_quadratic,
)
from drcore.physics.ratios import Ratios

__all__ = ["VALIDITY_LIMIT", "Components", "components", "eigenvector", "roots"]

VALIDITY_LIMIT = 0.3
"""|R_l,pbar| below which the expansion in 1/R_l,pbar fails (the damping can change sign)."""


class Components(NamedTuple):
    """The ratios of Eqs. 29-31 and the damping rates of Eqs. 33 and 35, in 1/s, positive
    damping: ``yaw + coupling + phase`` is the improved damping rate."""

    R_Ds: float
    R_Dc: float
    R_Dp: float
    yaw: float
    coupling: float
    phase: float


@njit(cache=True, error_model="numpy")
def components(r: Ratios) -> Components:
    """Eqs. 29-31, and the damping components of Eqs. 33 and 35.

    R_Ds = {R_lb [R_gy - (1 - R_Yr) R_np] - R_Yb R_lr R_np} / R_lp            (29)
    R_Dc = R_lr R_np / R_lp                                                  (30)
    R_Dp = R_gy (R_lr R_nb - R_lb R_nr) / (R_lp (R_nb + R_Yb R_nr)) - R_Ds / R_lp   (31, as printed)
    sigma_yaw = -(V0/b)(R_Yb + R_nr), sigma_c = (V0/b) R_Dc, sigma_p = -(V0/b) R_Dp   (33, 35)

    A zero R_lp or R_nb + R_Yb R_nr gives infinities or NaN, which :func:`roots` refuses.
    """
    ds = (r.lb * (r.gy - (1.0 - r.Yr) * r.np) - r.Yb * r.lr * r.np) / r.lp
    dc = r.lr * r.np / r.lp
    dp = r.gy * (r.lr * r.nb - r.lb * r.nr) / (r.lp * (r.nb + r.Yb * r.nr)) - ds / r.lp
    half_rate = 0.5 / r.ts  # V0 / b
    return Components(ds, dc, dp, -half_rate * (r.Yb + r.nr), half_rate * dc, -half_rate * dp)


@njit(cache=True, error_model="numpy")
def roots(r: Ratios, c: Components) -> Pair:
    """Eq. 28: lambda = (R_Yb + R_nr - R_Dc + R_Dp)/2
    +- i sqrt((1 - R_Yr) R_nb + R_Yb R_nr + R_Ds - ((R_Yb + R_nr)/2)^2).

    Rows where R_lp or R_nb + R_Yb R_nr vanish cannot be evaluated: their ``ok`` is False.

    Examples
    --------
    >>> from drcore.physics.ratios import ratios
    >>> r = ratios(2000.0, 120.0, 126000.0 / 32.174, 1.15e5, 4.07e6, 0.0, 778.5, 0.0007382,
    ...            32.174, -0.812, 0.0, 0.0, -0.177, -0.312, 0.153, 0.129, -0.011, -0.165)
    >>> lam = roots(r, components(r)).lam  # the jet; the paper prints -0.00957 + 0.11140i
    >>> round(lam.real, 4), round(lam.imag, 4)
    (-0.0096, 0.1114)
    """
    center = 0.5 * (r.Yb + r.nr - c.R_Dc + c.R_Dp)
    half = 0.5 * (r.Yb + r.nr)
    radicand = (1.0 - r.Yr) * r.nb + r.Yb * r.nr + c.R_Ds - half * half
    center_size = 0.5 * (abs(r.Yb) + abs(r.nr) + abs(c.R_Dc) + abs(c.R_Dp))
    size = abs((1.0 - r.Yr) * r.nb) + abs(r.Yb * r.nr) + abs(c.R_Ds) + half * half
    # Eq. 31's denominator R_nb + R_Yb R_nr against its terms (ROUNDING), not against zero.
    ok = (
        abs(r.lp) > 0.0
        and abs(r.nb + r.Yb * r.nr) > ROUNDING * (abs(r.nb) + abs(r.Yb * r.nr))
        and abs(c.coupling) < 1e308
        and abs(c.phase) < 1e308
    )
    return pair_from_quadratic(center, center_size, radicand, size, ok)


@njit(cache=True, error_model="numpy")
def eigenvector(r: Ratios, lam: complex) -> tuple[Vector, bool]:
    """Eqs. 12-13 at the improved root:
    (1, Rx, Rz, (1 + Rz/lambda)/lambda, Rx/lambda, Rz/lambda)."""
    return closed_form_eigenvector(r, lam)
