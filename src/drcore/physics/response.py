"""The free response of the linear lateral model (SPEC section 8), for one aircraft.

x(tau) = exp(A tau) x0 with A the 6x6 matrix of Eq. 1 (or, from primed ratios, the full model's
E^-1 A), tau = 2 V0 t / b. exp(A dtau) is formed once, by scaling and squaring a Taylor series
(real arithmetic, no eigenvectors: the two zero roots of xi and psi form a Jordan block, which
an eigen-decomposition cannot represent), and the state is then stepped by it, so every sample
is exact to rounding however long the record.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from drcore.physics.ratios import Ratios, state4

__all__ = ["TAYLOR_TERMS", "expm", "free_response", "free_response_deg", "matrix6"]

TAYLOR_TERMS = 18
"""Terms of the Taylor series of exp(B) for ||B||_1 <= 1/2: the truncation is below 1e-21."""


@njit(cache=True, error_model="numpy")
def matrix6(r: Ratios, a: np.ndarray) -> None:
    """Eq. 1's state matrix over (beta, pbar, rbar, xi, phi, psi) into ``a`` (6, 6); R_Y,pbar
    kept (zero for Eq. 1 itself, the full model's with primed ratios): the (beta, pbar, rbar,
    phi) block of :func:`~drcore.physics.ratios.state4`, and xi^ = beta + psi, psi^ = rbar."""
    block = np.empty((4, 4))
    state4(r, block)
    a[:, :] = 0.0
    rows = (0, 1, 2, 4)  # where beta, pbar, rbar, phi sit among the six states
    for i in range(4):
        for j in range(4):
            a[rows[i], rows[j]] = block[i, j]
    a[3, 0] = 1.0
    a[3, 5] = 1.0
    a[5, 2] = 1.0


@njit(cache=True, error_model="numpy")
def _matmul(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a b by loops (numba's @ needs SciPy's BLAS, which drcore does not need at run time)."""
    n, m, p = a.shape[0], a.shape[1], b.shape[1]
    c = np.zeros((n, p))
    for i in range(n):
        for k in range(m):
            aik = a[i, k]
            if aik != 0.0:
                for j in range(p):
                    c[i, j] += aik * b[k, j]
    return c


@njit(cache=True, error_model="numpy")
def _matvec(a: np.ndarray, x: np.ndarray) -> np.ndarray:
    n = a.shape[0]
    y = np.zeros(n)
    for i in range(n):
        acc = 0.0
        for k in range(a.shape[1]):
            acc += a[i, k] * x[k]
        y[i] = acc
    return y


@njit(cache=True, error_model="numpy")
def expm(b: np.ndarray) -> np.ndarray:
    """exp(b) of a small real square matrix: b scaled by 2^-s to ||b||_1 <= 1/2, the Taylor
    series of :data:`TAYLOR_TERMS` terms, squared s times."""
    n = b.shape[0]
    norm = 0.0
    for j in range(n):
        col = 0.0
        for i in range(n):
            col += abs(b[i, j])
        norm = max(norm, col)
    s = 0
    if norm > 0.5:
        s = math.ceil(math.log2(norm / 0.5))
    c = b * (0.5**s)
    e = np.eye(n)
    term = np.eye(n)
    for k in range(1, TAYLOR_TERMS + 1):
        term = _matmul(term, c) / k
        e = e + term
    for _ in range(s):
        e = _matmul(e, e)
    return e


@njit(cache=True, error_model="numpy")
def free_response(r: Ratios, x0: np.ndarray, dtau: float, out: np.ndarray) -> bool:
    """The states at tau = 0, dtau, 2 dtau, ... into the rows of ``out`` (num, 6), from ``x0``;
    False where the matrix or the response is not finite."""
    a = np.empty((6, 6))
    matrix6(r, a)
    if not np.isfinite(a).all():
        return False
    step = expm(a * dtau)
    x = x0.copy()
    for k in range(out.shape[0]):
        out[k, :] = x
        x = _matvec(step, x)
    return bool(np.isfinite(out).all())


@njit(cache=True, error_model="numpy")
def free_response_deg(
    r: Ratios, x0_deg: np.ndarray, t_num: float, t_den: float, out: np.ndarray
) -> bool:
    """SPEC section 8 in engineering units: from the initial (beta deg, p deg/s, r deg/s,
    phi deg), the rows of ``out`` (num, 6) are t (s), beta, p, r, phi, psi (deg, deg/s) at
    t = 0, dt, 2 dt, ... with dt = ``t_num / t_den``; with p = pbar (2 V0 / b) and
    tau = t (2 V0 / b). Sample k's time is (k t_num) / t_den, one rounding where ``t_num`` and
    ``t_den`` are whole numbers small enough that k t_num is exact: the double nearest the
    decimal time (0.3 s, where k dt would give 3 * 0.1 = 0.30000000000000004)."""
    dt = t_num / t_den
    n = out.shape[0]
    x0 = np.zeros(6)
    x0[0] = math.radians(x0_deg[0])
    x0[1] = math.radians(x0_deg[1]) * r.ts
    x0[2] = math.radians(x0_deg[2]) * r.ts
    x0[4] = math.radians(x0_deg[3])
    states = np.empty((n, 6))
    if not free_response(r, x0, dt / r.ts, states):
        return False
    deg = 180.0 / math.pi
    for k in range(n):
        out[k, 0] = (k * t_num) / t_den
        out[k, 1] = states[k, 0] * deg
        out[k, 2] = states[k, 1] / r.ts * deg
        out[k, 3] = states[k, 2] / r.ts * deg
        out[k, 4] = states[k, 4] * deg
        out[k, 5] = states[k, 5] * deg
    return True
