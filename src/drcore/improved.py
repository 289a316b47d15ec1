"""W. F. Phillips' improved closed-form Dutch-roll approximation (Eqs. 28-35).

A Taylor expansion of the sideslip-yaw-roll characteristic equation in 1 / R_l,pbar: it adds the
Dutch-roll stability ratio R_Ds to the frequency, and the coupling and phase-divergence ratios
R_Dc, R_Dp to the damping.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from drcore.modes import Pair, closed_form_eigenvector, pair_from_quadratic
from drcore.ratios import Ratios

__all__ = ["VALIDITY_LIMIT", "Components", "eigenvector", "roots"]

VALIDITY_LIMIT = 0.3
"""|R_l,pbar| below which the expansion in 1/R_l,pbar fails (the damping can change sign)."""

F64 = NDArray[np.float64]


@dataclass(frozen=True, slots=True)
class Components:
    """The ratios of Eqs. 29-31 and the damping rates of Eqs. 33 and 35, in 1/s, positive damping.

    ``yaw + coupling + phase`` is the improved damping rate -(V0/b)(R_Yb + R_nr - R_Dc + R_Dp).
    """

    R_Ds: F64
    R_Dc: F64
    R_Dp: F64
    yaw: F64
    coupling: F64
    phase: F64


def roots(r: Ratios) -> tuple[Pair, Components]:
    """Eqs. 28-31 over arrays.

    R_Ds = {R_lb [R_gy - (1 - R_Yr) R_np] - R_Yb R_lr R_np} / R_lp            (29)
    R_Dc = R_lr R_np / R_lp                                                  (30)
    R_Dp = R_gy (R_lr R_nb - R_lb R_nr) / (R_lp (R_nb + R_Yb R_nr)) - R_Ds / R_lp   (31, as printed)
    lambda = (R_Yb + R_nr - R_Dc + R_Dp)/2
             +- i sqrt((1 - R_Yr) R_nb + R_Yb R_nr + R_Ds - ((R_Yb + R_nr)/2)^2)        (28)

    Rows where R_lp or R_nb + R_Yb R_nr vanish cannot be evaluated: their ``ok`` is False.

    Examples
    --------
    >>> import drcore
    >>> rep = drcore.evaluate(drcore.Aircraft.from_dict(drcore.examples()["jet-transport"]),
    ...                       methods=["improved"])
    >>> ev = rep["methods"]["improved"]["eigenvalue"]
    >>> round(ev["re"], 4), round(ev["im"], 4)  # the paper prints -0.00957 + 0.11140i
    (-0.0096, 0.1114)
    """
    with np.errstate(all="ignore"):
        ds = (r.lb * (r.gy - (1.0 - r.Yr) * r.np) - r.Yb * r.lr * r.np) / r.lp
        dc = r.lr * r.np / r.lp
        denom = r.nb + r.Yb * r.nr
        dp = r.gy * (r.lr * r.nb - r.lb * r.nr) / (r.lp * denom) - ds / r.lp
        center = 0.5 * (r.Yb + r.nr - dc + dp)
        radicand = (1.0 - r.Yr) * r.nb + r.Yb * r.nr + ds - (0.5 * (r.Yb + r.nr)) ** 2
        half_rate = 0.5 / r.ts  # V0 / b
        comp = Components(
            R_Ds=ds,
            R_Dc=dc,
            R_Dp=dp,
            yaw=-half_rate * (r.Yb + r.nr),
            coupling=half_rate * dc,
            phase=-half_rate * dp,
        )
    ok = (
        (np.abs(r.lp) > 0.0)
        & (np.abs(denom) > 0.0)
        & np.isfinite(center)
        & np.isfinite(radicand)
        & np.isfinite(comp.coupling)
        & np.isfinite(comp.phase)
    )
    return pair_from_quadratic(center, radicand, ok), comp


def eigenvector(
    r: Ratios, lam: NDArray[np.complex128], mag: NDArray[np.float64] | None = None
) -> tuple[NDArray[np.complex128], NDArray[np.bool_]]:
    """Eqs. 12-13 at the improved root.

    (1, Rx, Rz, (1 + Rz/lambda)/lambda, Rx/lambda, Rz/lambda), stacked as (N, 6), with a mask.
    """
    return closed_form_eigenvector(r, lam, mag)
