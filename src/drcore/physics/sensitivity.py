"""Sensitivities of the Dutch-roll root (SPEC section 9), for one aircraft.

Exact: for the simple eigenvalue lambda of Eq. 1's (beta, pbar, rbar, phi) block A with right
eigenvector v and left eigenvector w (w^T A = lambda w^T, w the transpose's null vector),
d lambda / d R = w_i v_j / (w^T v) for the ratio R at A[i, j]. Improved: Eqs. 28-31
differentiated by hand, ratio by ratio. Both are then carried to the inputs through Eq. 4 and to
the dimensional quantities through the time scale b / (2 V0).

Ratios are indexed by :data:`RATIOS` (R_Y,pbar is neglected by both methods and I_xz by
Eq. 1, so their sensitivities vanish); inputs by :data:`PARAMETERS`.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from drcore.input_table import RAW, SENSITIVITY
from drcore.physics.checks import (
    AREA,
    D_LB,
    D_LP,
    D_LR,
    D_NB,
    D_NP,
    D_NR,
    D_YB,
    D_YR,
    DENSITY,
    IXX,
    IZZ,
    MASS,
    SPAN,
    SPEED,
    WEIGHT,
)
from drcore.physics.modes import (
    ROUNDING,
    TINY,
    ZERO_ROOT,
    block_scale,
    closed_form_eigenvector,
    null_vector,
    snap,
)
from drcore.physics.ratios import Ratios

__all__ = [
    "PARAMETERS",
    "QUANTITIES",
    "RATIOS",
    "dimensional",
    "exact_dlam",
    "improved_dlam",
    "input_jacobian",
]

RATIOS = ("Yb", "Yr", "gy", "lb", "lp", "lr", "nb", "np", "nr")
"""The ratios Eq. 1 and Eqs. 28-31 depend on, in the order of a gradient."""
(YB, YR, GY, LB, LP, LR, NB, NP, NR) = range(9)
PARAMETERS = SENSITIVITY
"""The inputs a sensitivity can be taken with respect to, in the order of a Jacobian row."""
_AT = {RAW.index(name): j for j, name in enumerate(PARAMETERS)}
"""An input's column in a Jacobian row, by its place in an input row."""
(C_YB, C_YR, C_LB, C_LP, C_LR, C_NB, C_NP, C_NR) = (
    _AT[k] for k in (D_YB, D_YR, D_LB, D_LP, D_LR, D_NB, D_NP, D_NR)
)
(C_IXX, C_IZZ, C_SPEED, C_RHO, C_WEIGHT, C_MASS, C_AREA, C_SPAN) = (
    _AT[k] for k in (IXX, IZZ, SPEED, DENSITY, WEIGHT, MASS, AREA, SPAN)
)
QUANTITIES = ("damping_rate_per_s", "damped_frequency_rad_s", "natural_frequency_rad_s",
              "damping_ratio")  # fmt: skip
"""The differentiated quantities, in the order of :func:`dimensional`'s rows."""
NP_ = len(PARAMETERS)
NAN = math.nan


@njit(cache=True, error_model="numpy")
def exact_dlam(r: Ratios, lam: complex, g: np.ndarray) -> bool:
    """d lambda / d R for the exact root ``lam`` of Eq. 1 (``r`` Eq. 1's ratios) into ``g``
    (9, complex), from the right and left eigenvectors; False where they cannot be formed."""
    v6, ok = closed_form_eigenvector(r, lam)
    if not ok:
        v6, ok = null_vector(r, lam)
    if not ok:
        return False
    v = (v6[0], v6[1], v6[2], v6[4])  # (beta, pbar, rbar, phi)
    # The left eigenvector w = (a, b, c, d): the columns of A - lambda I against it vanish.
    # beta and rbar columns: lb b + nb c = lambda - Yb, lr b + (nr - lambda) c = 1 - Yr (a = 1);
    # phi column: gy a = lambda d.
    det = r.lb * (r.nr - lam) - r.nb * r.lr
    # Against the terms' size (modes.ROUNDING): R_nr - lambda itself can cancel.
    scale = abs(r.lb) * (abs(r.nr) + abs(lam)) + abs(r.nb * r.lr)
    if not (abs(det) > ROUNDING * scale and abs(lam) > ZERO_ROOT * block_scale(r)):
        return False
    yr1 = 1.0 - r.Yr
    b = ((lam - r.Yb) * (r.nr - lam) - r.nb * yr1) / det
    c = (r.lb * yr1 - r.lr * (lam - r.Yb)) / det
    w = (1.0 + 0j, b, c, r.gy / lam)
    wv = w[0] * v[0] + w[1] * v[1] + w[2] * v[2] + w[3] * v[3]
    # w^H v vanishes at a double root: against its terms (modes.ROUNDING), not against zero.
    terms = abs(w[0] * v[0]) + abs(w[1] * v[1]) + abs(w[2] * v[2]) + abs(w[3] * v[3])
    if not abs(wv) > ROUNDING * terms:
        return False
    # Each ratio's place in A: Yb (0,0), Yr (0,2), gy (0,3), lb (1,0), lp (1,1), lr (1,2),
    # nb (2,0), np (2,1), nr (2,2).
    g[YB] = w[0] * v[0] / wv
    g[YR] = w[0] * v[2] / wv
    g[GY] = w[0] * v[3] / wv
    g[LB] = w[1] * v[0] / wv
    g[LP] = w[1] * v[1] / wv
    g[LR] = w[1] * v[2] / wv
    g[NB] = w[2] * v[0] / wv
    g[NP] = w[2] * v[1] / wv
    g[NR] = w[2] * v[2] / wv
    finite = True
    for k in range(9):
        finite = finite and math.isfinite(g[k].real) and math.isfinite(g[k].imag)
    return finite


@njit(cache=True, error_model="numpy")
def improved_dlam(r: Ratios, g: np.ndarray) -> bool:
    """d lambda / d R of the improved upper root (Eqs. 28-31) into ``g``, analytically; False
    where the root is not evaluable or not oscillatory."""
    if not (abs(r.lp) > TINY):
        return False
    s = r.nb + r.Yb * r.nr
    if not (abs(s) > ROUNDING * (abs(r.nb) + abs(r.Yb * r.nr))):  # as improved.roots decides
        return False
    yr1 = 1.0 - r.Yr
    n = r.lb * (r.gy - yr1 * r.np) - r.Yb * r.lr * r.np
    ds = n / r.lp
    q = r.lr * r.nb - r.lb * r.nr
    t = r.gy * q / (r.lp * s)
    dc = r.lr * r.np / r.lp
    half = 0.5 * (r.Yb + r.nr)
    rad = yr1 * r.nb + r.Yb * r.nr + ds - half * half
    if not snap(rad, abs(yr1 * r.nb) + abs(r.Yb * r.nr) + abs(ds) + half * half) > 0.0:
        return False
    im = math.sqrt(rad)
    # R_Ds
    d_ds = np.zeros(9)
    d_ds[LB] = (r.gy - yr1 * r.np) / r.lp
    d_ds[GY] = r.lb / r.lp
    d_ds[YR] = r.lb * r.np / r.lp
    d_ds[NP] = (-r.lb * yr1 - r.Yb * r.lr) / r.lp
    d_ds[YB] = -r.lr * r.np / r.lp
    d_ds[LR] = -r.Yb * r.np / r.lp
    d_ds[LP] = -ds / r.lp
    # R_Dc
    d_dc = np.zeros(9)
    d_dc[LR] = r.np / r.lp
    d_dc[NP] = r.lr / r.lp
    d_dc[LP] = -dc / r.lp
    # R_Dp = T - R_Ds / R_lp, T = gy (lr nb - lb nr) / (lp (nb + Yb nr))
    d_dp = np.zeros(9)
    d_dp[GY] = q / (r.lp * s)
    d_dp[LR] = r.gy * r.nb / (r.lp * s)
    d_dp[NB] = r.gy * r.lr / (r.lp * s) - t / s
    d_dp[LB] = -r.gy * r.nr / (r.lp * s)
    d_dp[NR] = -r.gy * r.lb / (r.lp * s) - t * r.Yb / s
    d_dp[YB] = -t * r.nr / s
    d_dp[LP] = -t / r.lp
    for k in range(9):
        d_dp[k] -= d_ds[k] / r.lp
    d_dp[LP] += ds / (r.lp * r.lp)
    # lambda = (Yb + nr - R_Dc + R_Dp)/2 + i sqrt(rad)
    d_rad = d_ds.copy()
    d_rad[YR] += -r.nb
    d_rad[NB] += yr1
    d_rad[YB] += r.nr - half
    d_rad[NR] += r.Yb - half
    for k in range(9):
        re = 0.5 * (-d_dc[k] + d_dp[k])
        if k in (YB, NR):
            re += 0.5
        g[k] = complex(re, d_rad[k] / (2.0 * im))
    return True


@njit(cache=True, error_model="numpy")
def input_jacobian(
    r: Ratios, mass: float, rho: float, g: float, x: np.ndarray, jac: np.ndarray,
    dts: np.ndarray,
) -> None:  # fmt: skip
    """d R / d input (9 x len(PARAMETERS)) into ``jac`` and d(b/2V0)/d input into ``dts``,
    through Eq. 4, for the input row ``x`` (RAW order) with its resolved mass, density and
    gravity.
    A ratio is a product of powers of the inputs, so d R / d x = R * (power of x) / x; a
    derivative's own ratio is linear in it, so d R / d C = the ratio's factor."""
    jac[:, :] = 0.0
    dts[:] = 0.0
    area, span, ixx, izz, speed = x[AREA], x[SPAN], x[IXX], x[IZZ], x[SPEED]
    side = rho * area * span / (4.0 * mass)
    lat = rho * area * span**3 / 8.0
    roll = lat / ixx
    yaw = lat / izz
    # The derivatives: C_Y,pbar and the ratios Eq. 1 drops stay 0.
    jac[YB, C_YB] = side
    jac[YR, C_YR] = side
    jac[LB, C_LB] = roll
    jac[LP, C_LP] = roll
    jac[LR, C_LR] = roll
    jac[NB, C_NB] = yaw
    jac[NP, C_NP] = yaw
    jac[NR, C_NR] = yaw
    ys = (YB, YR)
    ls = (LB, LP, LR)
    ns = (NB, NP, NR)
    vals = np.array([r.Yb, r.Yr, r.gy, r.lb, r.lp, r.lr, r.nb, r.np, r.nr])
    # ixx, izz: R_l ~ 1/ixx, R_n ~ 1/izz; ixz: Eq. 1 neglects it.
    for k in ls:
        jac[k, C_IXX] = -vals[k] / ixx
    for k in ns:
        jac[k, C_IZZ] = -vals[k] / izz
    # airspeed: only R_gy ~ 1/V^2 (and the time scale ~ 1/V).
    jac[GY, C_SPEED] = -2.0 * r.gy / speed
    dts[C_SPEED] = -r.ts / speed
    # density: every aerodynamic ratio ~ rho.
    for k in (*ys, *ls, *ns):
        jac[k, C_RHO] = vals[k] / rho
    # weight and mass: R_Y ~ 1/m, with m = W / g.
    for k in ys:
        jac[k, C_MASS] = -vals[k] / mass
        jac[k, C_WEIGHT] = -vals[k] / (mass * g)
    # wing area: every aerodynamic ratio ~ A_w.
    for k in (*ys, *ls, *ns):
        jac[k, C_AREA] = vals[k] / area
    # span: R_Y ~ b, R_l and R_n ~ b^3, R_gy ~ b, time scale ~ b.
    for k in ys:
        jac[k, C_SPAN] = vals[k] / span
    for k in (*ls, *ns):
        jac[k, C_SPAN] = 3.0 * vals[k] / span
    jac[GY, C_SPAN] = r.gy / span
    dts[C_SPAN] = r.ts / span


@njit(cache=True, error_model="numpy")
def dimensional(
    lam: complex, ts: float, dlam: np.ndarray, jac: np.ndarray, dts: np.ndarray, out: np.ndarray
) -> None:
    """Rows of :data:`QUANTITIES` by columns of :data:`PARAMETERS` into ``out`` (4 x 18):
    sigma = -Re(lambda)/ts, omega_d = Im(lambda)/ts, omega_n = |lambda|/ts,
    zeta = -Re(lambda)/|lambda|, differentiated through lambda(R(x)) and ts(x)."""
    size = abs(lam)
    for p in range(jac.shape[1]):
        d = 0j
        for k in range(9):
            d += dlam[k] * jac[k, p]
        dt = dts[p]
        dsize = (lam.real * d.real + lam.imag * d.imag) / size
        out[0, p] = -d.real / ts + lam.real / (ts * ts) * dt
        out[1, p] = d.imag / ts - lam.imag / (ts * ts) * dt
        out[2, p] = dsize / ts - size / (ts * ts) * dt
        out[3, p] = -d.real / size + lam.real * dsize / (size * size)


@njit(cache=True, error_model="numpy")
def ranking(d: np.ndarray, x: np.ndarray) -> np.ndarray:
    """The order of the inputs by the effect of a relative change of each, |d sigma / d x| |x|,
    largest first (stable on ties); an input without a finite effect last."""
    effect = np.empty(d.shape[0])
    for j in range(d.shape[0]):
        e = abs(d[j] * x[j])
        effect[j] = e if math.isfinite(e) else -1.0
    return np.argsort(-effect, kind="mergesort")
