"""Dimensionless ratios of the lateral equations (Phillips, Eq. 4) and the state matrix of Eq. 1."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from drcore.aircraft import Inputs

__all__ = ["RATIO_NAMES", "Ratios", "compute_ratios", "eq1", "primed", "state_matrix"]

F64 = NDArray[np.float64]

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


@dataclass(frozen=True, slots=True)
class Ratios:
    """The ratios of Eq. 4 for N aircraft, each an array of shape (N,).

    ``Yb`` is R_Y,beta, ``lp`` is R_l,pbar and so on: the paper's subscripts, shortened. ``ts`` is
    b / (2 V0), seconds per unit of dimensionless time; ``ex`` = I_xz/I_xx and ``ez`` = I_xz/I_zz.
    """

    Yb: F64
    Yp: F64
    Yr: F64
    gy: F64
    lb: F64
    lp: F64
    lr: F64
    nb: F64
    np: F64
    nr: F64
    ts: F64
    ex: F64
    ez: F64

    def as_named(self) -> dict[str, F64]:
        """The ten ratios by the contract's names."""
        values = (
            self.Yb,
            self.Yp,
            self.Yr,
            self.gy,
            self.lb,
            self.lp,
            self.lr,
            self.nb,
            self.np,
            self.nr,
        )
        return dict(zip(RATIO_NAMES, values, strict=True))


def compute_ratios(inp: Inputs) -> Ratios:
    """Eq. 4 over arrays.

    Examples
    --------
    >>> from drcore import examples
    >>> from drcore.aircraft import normalize_columns
    >>> ac = examples()["jet-transport"]
    >>> cols = {k: v for k, v in ac.items() if k not in ("derivatives", "name", "units")}
    >>> r = compute_ratios(normalize_columns({**cols, **ac["derivatives"]}, "imperial"))
    >>> round(float(r.lp[0]), 4)
    -0.8652
    """
    # The thirteen columns are rows of one array: one allocation, large enough for huge pages.
    out = np.empty((len(Ratios.__slots__), inp.n))
    Yb, Yp, Yr, gy, lb, lp, lr, nb, np_, nr, ts, ex, ez = out
    mul, div = np.multiply, np.divide
    with np.errstate(all="ignore"):
        side = inp.density * inp.wing_area * inp.span / (4.0 * inp.mass)
        # b^3 as two products, not NumPy's power: plain floats give the same bits (drcore.scalar).
        lat = inp.density * inp.wing_area * (inp.span * inp.span * inp.span) / 8.0
        roll = lat / inp.ixx
        yaw = lat / inp.izz
        mul(side, inp.CY_beta, out=Yb)
        mul(side, inp.CY_pbar, out=Yp)
        mul(side, inp.CY_rbar, out=Yr)
        div(inp.gravity * inp.span, 2.0 * inp.airspeed**2, out=gy)
        mul(roll, inp.Cl_beta, out=lb)
        mul(roll, inp.Cl_pbar, out=lp)
        mul(roll, inp.Cl_rbar, out=lr)
        mul(yaw, inp.Cn_beta, out=nb)
        mul(yaw, inp.Cn_pbar, out=np_)
        mul(yaw, inp.Cn_rbar, out=nr)
        div(inp.span, 2.0 * inp.airspeed, out=ts)
        div(inp.ixz, inp.ixx, out=ex)
        div(inp.ixz, inp.izz, out=ez)
    return Ratios(Yb, Yp, Yr, gy, lb, lp, lr, nb, np_, nr, ts, ex, ez)


def eq1(r: Ratios) -> Ratios:
    """The ratios as Eq. 1 uses them: C_Y,pbar and I_xz neglected."""
    zero = np.zeros_like(r.Yp)
    return Ratios(
        Yb=r.Yb, Yp=zero, Yr=r.Yr, gy=r.gy, lb=r.lb, lp=r.lp, lr=r.lr, nb=r.nb, np=r.np,
        nr=r.nr, ts=r.ts, ex=zero, ez=zero,
    )  # fmt: skip


def primed(r: Ratios) -> Ratios:
    """Fold the product of inertia into the moment ratios (SPEC section 5).

    Solving ``pbar^ - ex rbar^ = L``, ``rbar^ - ez pbar^ = N`` for the rates gives Eq. 1's shape
    with R_l,x' = (R_l,x + ex R_n,x) / (1 - ex ez) and R_n,x' = (R_n,x + ez R_l,x) / (1 - ex ez).
    """
    d = 1.0 - r.ex * r.ez
    return Ratios(
        Yb=r.Yb,
        Yp=r.Yp,
        Yr=r.Yr,
        gy=r.gy,
        lb=(r.lb + r.ex * r.nb) / d,
        lp=(r.lp + r.ex * r.np) / d,
        lr=(r.lr + r.ex * r.nr) / d,
        nb=(r.nb + r.ez * r.lb) / d,
        np=(r.np + r.ez * r.lp) / d,
        nr=(r.nr + r.ez * r.lr) / d,
        ts=r.ts,
        ex=np.zeros_like(r.ex),
        ez=np.zeros_like(r.ez),
    )


def state_matrix(r: Ratios, order: int = 6) -> NDArray[np.float64]:
    """The (N, 6, 6) matrix of Eq. 1 (state beta, pbar, rbar, xi, phi, psi), with R_Y,pbar kept.

    ``order=4`` gives the (beta, pbar, rbar, phi) block that carries every non-zero root.
    """
    n = r.Yb.shape[0]
    if order == 4:
        a = np.zeros((n, 4, 4))
        a[:, 0, :] = np.stack([r.Yb, r.Yp, r.Yr - 1.0, r.gy], axis=-1)
        a[:, 1, :3] = np.stack([r.lb, r.lp, r.lr], axis=-1)
        a[:, 2, :3] = np.stack([r.nb, r.np, r.nr], axis=-1)
        a[:, 3, 1] = 1.0
        return a
    a = np.zeros((n, 6, 6))
    a[:, 0, 0] = r.Yb
    a[:, 0, 1] = r.Yp
    a[:, 0, 2] = r.Yr - 1.0
    a[:, 0, 4] = r.gy
    a[:, 1, :3] = np.stack([r.lb, r.lp, r.lr], axis=-1)
    a[:, 2, :3] = np.stack([r.nb, r.np, r.nr], axis=-1)
    a[:, 3, 0] = 1.0
    a[:, 3, 5] = 1.0
    a[:, 4, 1] = 1.0
    a[:, 5, 2] = 1.0
    return a
