"""The response of the linear lateral model (SPEC sections 8 and 10), for one aircraft: free
after an initial disturbance, and forced by a piecewise-constant aileron or rudder input.

x(tau) = exp(A tau) x0 with A the 6x6 matrix of Eq. 1 (or, from primed ratios, the full model's
E^-1 A), tau = 2 V0 t / b. exp(A dtau) is formed once, by scaling and squaring a Taylor series
(real arithmetic, no eigenvectors: the two zero roots of xi and psi form a Jordan block, which
an eigen-decomposition cannot represent), and the state is then stepped by it, so every sample
is exact to rounding however long the record. With an input held over a step, the step is exp
of the augmented matrix [[A h, B h], [0, 0]] (its top rows give x and the input's share), and
the free response is the forced one with no input: one path.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from drcore.physics.ratios import Ratios, state4

__all__ = ["SNAP", "TAYLOR_TERMS", "expm", "forced_response", "matrix6", "response_deg"]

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
def _augmented(a: np.ndarray, b: np.ndarray, h: float) -> tuple[np.ndarray, np.ndarray]:
    """(Phi, Gamma) of one step ``h`` with the input held: the top rows of exp([[A h, B h],
    [0, 0]]), so that x(tau + h) = Phi x(tau) + Gamma u exactly for a constant u."""
    n, m = a.shape[0], b.shape[1]
    aug = np.zeros((n + m, n + m))
    aug[:n, :n] = a * h
    aug[:n, n:] = b * h
    e = expm(aug)
    return e[:n, :n].copy(), e[:n, n:].copy()


@njit(cache=True, error_model="numpy")
def _advance(phi: np.ndarray, gamma: np.ndarray, x: np.ndarray, u: np.ndarray) -> np.ndarray:
    y: np.ndarray = _matvec(phi, x) + _matvec(gamma, u)
    return y


@njit(cache=True, error_model="numpy")
def forced_response(
    r: Ratios, b6: np.ndarray, x0: np.ndarray, dtau: float, breaks: np.ndarray,
    levels: np.ndarray, out: np.ndarray,
) -> bool:  # fmt: skip
    """The states at tau = 0, dtau, 2 dtau, ... into the rows of ``out`` (num, 6), from ``x0``,
    of dx/dtau = A x + B u (SPEC section 10) with ``b6`` B (6, 2) and u piecewise constant:
    ``levels[0]`` (2,) before ``breaks[0]``, ``levels[k]`` from ``breaks[k - 1]`` to
    ``breaks[k]`` (ascending, in tau), the last level after the last break. The free response
    is this one with zero levels. Exact for such an input: each step is exp of the augmented
    matrix, and a step that a break falls inside is taken in two (or more) exact pieces, to the
    break and on, so the answer is continuous in where the break falls. False where the matrix
    or the response is not finite."""
    a = np.empty((6, 6))
    matrix6(r, a)
    if not (np.isfinite(a).all() and np.isfinite(b6).all()):
        return False
    phi, gamma = _augmented(a, b6, dtau)
    nb = breaks.shape[0]
    seg = 0  # the level in force
    x = x0.copy()
    num = out.shape[0]
    for k in range(num):
        out[k, :] = x
        if k == num - 1:
            break
        t0 = k * dtau
        t1 = (k + 1) * dtau
        t = t0
        split = False
        # A break before the step's end is reached inside it: to the break, then on.
        while seg < nb and breaks[seg] < t1:
            h = breaks[seg] - t
            if h > 0.0:
                p1, g1 = _augmented(a, b6, h)
                x = _advance(p1, g1, x, levels[seg])
                t = breaks[seg]
            seg += 1
            split = True
        if split:
            p2, g2 = _augmented(a, b6, t1 - t)
            x = _advance(p2, g2, x, levels[seg])
        else:
            x = _advance(phi, gamma, x, levels[seg])
    return bool(np.isfinite(out).all())


SNAP = 1e-9
"""A break within this fraction of a step of a sample is, for the input series only, on it:
the series shows the level from the break on (right-continuous) whatever the rounding of the
sample's time; the states do not depend on it."""


@njit(cache=True, error_model="numpy")
def response_deg(
    r: Ratios, b6: np.ndarray, x0_deg: np.ndarray, t_num: float, t_den: float,
    breaks_s: np.ndarray, levels_deg: np.ndarray, out: np.ndarray,
) -> bool:  # fmt: skip
    """SPEC sections 8 and 10 in engineering units: from the initial (beta deg, p deg/s, r deg/s,
    phi deg) and the input of :func:`forced_response` (``breaks_s`` in s, ``levels_deg`` (k, 2)
    of (aileron, rudder) in deg), the rows of ``out`` (num, 8) are t (s), beta, p, r, phi, psi
    (deg, deg/s) and the aileron and rudder (deg) at t = 0, dt, 2 dt, ... with dt = ``t_num /
    t_den``; with p = pbar (2 V0 / b) and tau = t (2 V0 / b). Sample k's time is (k t_num) /
    t_den, one rounding where ``t_num`` and ``t_den`` are whole numbers small enough that
    k t_num is exact: the double nearest the decimal time (0.3 s, where k dt would give
    3 * 0.1 = 0.30000000000000004)."""
    dt = t_num / t_den
    n = out.shape[0]
    x0 = np.zeros(6)
    x0[0] = math.radians(x0_deg[0])
    x0[1] = math.radians(x0_deg[1]) * r.ts
    x0[2] = math.radians(x0_deg[2]) * r.ts
    x0[4] = math.radians(x0_deg[3])
    states = np.empty((n, 6))
    levels = np.radians(levels_deg)
    if not forced_response(r, b6, x0, dt / r.ts, breaks_s / r.ts, levels, states):
        return False
    deg = 180.0 / math.pi
    seg = 0
    nb = breaks_s.shape[0]
    for k in range(n):
        t = (k * t_num) / t_den
        while seg < nb and breaks_s[seg] <= t + SNAP * dt:
            seg += 1
        out[k, 0] = t
        out[k, 1] = states[k, 0] * deg
        out[k, 2] = states[k, 1] / r.ts * deg
        out[k, 3] = states[k, 2] / r.ts * deg
        out[k, 4] = states[k, 4] * deg
        out[k, 5] = states[k, 5] * deg
        out[k, 6] = levels_deg[seg, 0]
        out[k, 7] = levels_deg[seg, 1]
    return True
