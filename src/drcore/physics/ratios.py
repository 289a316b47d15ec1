"""Dimensionless ratios of the lateral equations (Phillips, Eq. 4), the full model's primed
ratios (SPEC section 5) and the (beta, pbar, rbar, phi) block of the state matrix."""

from __future__ import annotations

from typing import NamedTuple

import numpy as np
from numba import njit

__all__ = ["RATIO_NAMES", "Ratios", "eq1", "primed", "ratios", "state4"]

RATIO_NAMES = (
    "R_Y_beta",
    "R_Y_pbar",
    "R_Y_rbar",
    "R_gy",
    "R_l_beta",
    "R_l_pbar",
    "R_l_rbar",
    "R_n_beta",
    "R_n_pbar",
    "R_n_rbar",
)


class Ratios(NamedTuple):
    """The ratios of Eq. 4 for one aircraft: ``Yb`` is R_Y,beta, ``lp`` R_l,pbar and so on.

    ``ts`` is b / (2 V0), seconds per unit of dimensionless time; ``ex`` = I_xz/I_xx and
    ``ez`` = I_xz/I_zz.
    """

    Yb: float
    Yp: float
    Yr: float
    gy: float
    lb: float
    lp: float
    lr: float
    nb: float
    np: float
    nr: float
    ts: float
    ex: float
    ez: float


@njit(cache=True, error_model="numpy")
def ratios(
    area: float,
    span: float,
    mass: float,
    ixx: float,
    izz: float,
    ixz: float,
    airspeed: float,
    density: float,
    gravity: float,
    CY_beta: float,
    CY_pbar: float,
    CY_rbar: float,
    Cl_beta: float,
    Cl_pbar: float,
    Cl_rbar: float,
    Cn_beta: float,
    Cn_pbar: float,
    Cn_rbar: float,
) -> Ratios:
    """Eq. 4: R_Y,x = (rho A_w b / 4 m) C_Y,x, R_gy = g b / (2 V0^2),
    R_l,x = (rho A_w b^3 / 8 I_xx) C_l,x, R_n,x = (rho A_w b^3 / 8 I_zz) C_n,x.

    Examples
    --------
    >>> r = ratios(2000.0, 120.0, 126000.0 / 32.174, 1.15e5, 4.07e6, 0.0, 778.5, 0.0007382,
    ...            32.174, -0.812, 0.0, 0.0, -0.177, -0.312, 0.153, 0.129, -0.011, -0.165)
    >>> round(r.lp, 4)  # the jet transport's roll-damping ratio
    -0.8652
    """
    side = density * area * span / (4.0 * mass)
    lat = density * area * (span * span * span) / 8.0
    roll = lat / ixx
    yaw = lat / izz
    return Ratios(
        side * CY_beta,
        side * CY_pbar,
        side * CY_rbar,
        gravity * span / (2.0 * airspeed * airspeed),
        roll * Cl_beta,
        roll * Cl_pbar,
        roll * Cl_rbar,
        yaw * Cn_beta,
        yaw * Cn_pbar,
        yaw * Cn_rbar,
        span / (2.0 * airspeed),
        ixz / ixx,
        ixz / izz,
    )


@njit(cache=True, error_model="numpy")
def eq1(r: Ratios) -> Ratios:
    """The ratios as Eq. 1 uses them: C_Y,pbar and I_xz neglected."""
    return Ratios(r.Yb, 0.0, r.Yr, r.gy, r.lb, r.lp, r.lr, r.nb, r.np, r.nr, r.ts, 0.0, 0.0)


@njit(cache=True, error_model="numpy")
def primed(r: Ratios) -> Ratios:
    """Fold the product of inertia into the moment ratios (SPEC section 5).

    Solving ``pbar^ - ex rbar^ = L``, ``rbar^ - ez pbar^ = N`` for the rates gives Eq. 1's shape
    with R_l,x' = (R_l,x + ex R_n,x) / (1 - ex ez) and R_n,x' = (R_n,x + ez R_l,x) / (1 - ex ez).
    """
    d = 1.0 - r.ex * r.ez
    return Ratios(
        r.Yb,
        r.Yp,
        r.Yr,
        r.gy,
        (r.lb + r.ex * r.nb) / d,
        (r.lp + r.ex * r.np) / d,
        (r.lr + r.ex * r.nr) / d,
        (r.nb + r.ez * r.lb) / d,
        (r.np + r.ez * r.lp) / d,
        (r.nr + r.ez * r.lr) / d,
        r.ts,
        0.0,
        0.0,
    )


@njit(cache=True, error_model="numpy")
def state4(r: Ratios, out: np.ndarray) -> None:
    """The (beta, pbar, rbar, phi) block of Eq. 1's matrix, which carries every non-zero root,
    written into the (4, 4) array ``out`` (R_Y,pbar kept: zero for Eq. 1 itself)."""
    out[:] = 0.0
    out[0, 0] = r.Yb
    out[0, 1] = r.Yp
    out[0, 2] = r.Yr - 1.0
    out[0, 3] = r.gy
    out[1, 0] = r.lb
    out[1, 1] = r.lp
    out[1, 2] = r.lr
    out[2, 0] = r.nb
    out[2, 1] = r.np
    out[2, 2] = r.nr
    out[3, 1] = 1.0


@njit(cache=True, error_model="numpy")
def stability_axes(
    ixx: np.ndarray, izz: np.ndarray, ixz: np.ndarray, alpha_deg: np.ndarray, rows: np.ndarray
) -> None:
    """SPEC section 7, in place for the aircraft ``rows``: body-axis inertias turned into the
    stability axes (the body x-axis turned by alpha toward the relative wind, about y), with
    I_xz = integral of x z dm:

        I_xx,s = I_xx cos^2 a + I_zz sin^2 a - I_xz sin 2a
        I_zz,s = I_xx sin^2 a + I_zz cos^2 a + I_xz sin 2a
        I_xz,s = (I_xx - I_zz)/2 sin 2a + I_xz cos 2a
    """
    for t in range(rows.shape[0]):
        i = rows[t]
        a = np.deg2rad(alpha_deg[i])
        c2 = np.cos(a) ** 2
        s2 = np.sin(a) ** 2
        sin2a = np.sin(2.0 * a)
        cos2a = np.cos(2.0 * a)
        xx, zz, xz = ixx[i], izz[i], ixz[i]
        ixx[i] = xx * c2 + zz * s2 - xz * sin2a
        izz[i] = xx * s2 + zz * c2 + xz * sin2a
        ixz[i] = 0.5 * (xx - zz) * sin2a + xz * cos2a
