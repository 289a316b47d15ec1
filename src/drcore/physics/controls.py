"""The control inputs of the lateral model (SPEC section 10): B of dx/dtau = A x + B u.

u = (da, dr), aileron and rudder in radians. B's rows are those of Eq. 1's states (beta, pbar,
rbar, xi, phi, psi): the control derivatives scaled as the stability derivatives are (Eq. 4),
R_Y,d = (rho A_w b / 4 m) C_Y,d, R_l,d = (rho A_w b^3 / 8 I_xx) C_l,d and R_n,d = (rho A_w b^3 /
8 I_zz) C_n,d; the full model folds I_xz into the roll and yaw rows as :func:`primed` folds it
into A's. A control whose three derivatives are all absent does not exist; one given in part has
its absent derivatives zero.

:func:`state_space_s` gives the same system in seconds and physical rates, (beta, p, r, phi) in
rad and rad/s: d/dt = (2 V0 / b) d/dtau and p = pbar (2 V0 / b).
"""

from __future__ import annotations

import numpy as np
from numba import njit

from drcore.physics.checks import AREA, CONTROL, IXX, IZZ, SPAN, resolve_condition
from drcore.physics.ratios import Ratios, eq1, primed, state4

__all__ = ["AILERON", "RUDDER", "control_matrix", "has_control", "state_space_s", "system"]

AILERON = 0
RUDDER = 1
"""The columns of B (and of u)."""
_OF = ((CONTROL[0], CONTROL[2], CONTROL[4]), (CONTROL[1], CONTROL[3], CONTROL[5]))
"""Each control's (C_Y, C_l, C_n) places in an input row: the table's order is CY_da, CY_dr,
Cl_da, Cl_dr, Cn_da, Cn_dr."""


@njit(cache=True, error_model="numpy")
def has_control(given: np.ndarray, control: int) -> bool:
    """Whether the aircraft has the control (any of its derivatives given)."""
    yi, li, ni = _OF[control]
    return bool(given[yi] or given[li] or given[ni])


@njit(cache=True, error_model="numpy")
def control_matrix(
    x: np.ndarray, given: np.ndarray, mass: float, rho: float, r: Ratios, out: np.ndarray
) -> None:
    """B (6, 2) of one checked aircraft into ``out``: ``x``, ``given`` its input row, ``mass``
    and ``rho`` as resolved; ``r`` the ratios whose ``ex``, ``ez`` say the model (zero: Eq. 1,
    whose B neglects I_xz as its A does; the full model's: folded in)."""
    span = x[SPAN]
    side = rho * x[AREA] * span / (4.0 * mass)
    lat = rho * x[AREA] * (span * span * span) / 8.0
    roll = lat / x[IXX]
    yaw = lat / x[IZZ]
    d = 1.0 - r.ex * r.ez
    out[:, :] = 0.0
    for j in range(2):
        yi, li, ni = _OF[j]
        ry = side * (x[yi] if given[yi] else 0.0)
        rl = roll * (x[li] if given[li] else 0.0)
        rn = yaw * (x[ni] if given[ni] else 0.0)
        out[0, j] = ry
        out[1, j] = (rl + r.ex * rn) / d
        out[2, j] = (rn + r.ez * rl) / d


@njit(cache=True, error_model="numpy")
def state_space_s(r: Ratios, b6: np.ndarray, a_out: np.ndarray, b_out: np.ndarray) -> None:
    """The (beta, p, r, phi) system in seconds, rad and rad/s: ``a_out`` (4, 4), ``b_out``
    (4, 2), from the primed or Eq. 1 ratios ``r`` (their ``ex``, ``ez`` zero: folded) and B
    (6, 2) of :func:`control_matrix`. With x = T x_s, T = diag(1, ts, ts, 1) and ts = b / 2V0:
    A_s = T^-1 A T / ts and B_s = T^-1 B / ts."""
    state4(r, a_out)
    ts = r.ts
    scale = (1.0, ts, ts, 1.0)
    for i in range(4):
        for j in range(4):
            a_out[i, j] = a_out[i, j] * scale[j] / (scale[i] * ts)
    rows = (0, 1, 2, 4)  # beta, pbar, rbar, phi among Eq. 1's six states
    for i in range(4):
        for j in range(2):
            b_out[i, j] = b6[rows[i], j] / (scale[i] * ts)


@njit(cache=True, error_model="numpy")
def system(
    x: np.ndarray, given: np.ndarray, imperial: bool, full: bool, a_out: np.ndarray,
    b_out: np.ndarray,
) -> tuple[int, Ratios]:  # fmt: skip
    """One aircraft's (beta, p, r, phi) system in seconds (:func:`state_space_s`) of Eq. 1
    (``full`` False) or the full model, from its input row: the code of its failed input check
    (0: none; then ``a_out`` and ``b_out`` are written) and the model's ratios."""
    code, r, cond = resolve_condition(x, given, imperial)
    if code != 0:
        return code, r
    mass, rho, _ = cond
    b6 = np.empty((6, 2))
    model = r if full else eq1(r)
    control_matrix(x, given, mass, rho, model, b6)
    folded = primed(r) if full else model
    state_space_s(folded, b6, a_out, b_out)
    return 0, folded
