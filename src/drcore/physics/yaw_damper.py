"""The yaw damper (SPEC section 10), compiled per aircraft: the closed loop's matrices, its roots
named and followed in the gain, and the smallest gain that meets a target.

The rudder is driven from the yaw rate through a washout, dr = -sgn(C_n,dr) K (tau s / (tau s +
1)) r, K >= 0 in rad of rudder per rad/s of yaw rate. With the washout's state w (w' = (r - w) /
tau, so that r - w is the washed-out rate) the closed loop over (beta, p, r, phi, w) in seconds is

    x' = (A_s + K b e_r^T) x - K b w,    w' = (r - w) / tau,

b = -sgn(C_n,dr) B_s[:, rudder] (:func:`drcore.physics.controls.system`); without a washout the
four states and A_s + K b e_r^T alone. The xi and psi states of Eq. 1 only add two zero roots,
which no gain moves (nothing feeds back from heading or lateral position): they are left out.

The scan's roots are LAPACK's (``numpy.linalg.eigvals``), one stacked call over every aircraft
and gain, on the matrices built here (:func:`closed_loop`): numba reaches LAPACK only through
SciPy, which drcore does not need at run time, and a 5x5 real matrix's roots by LAPACK are
backward stable where a polynomial's roots from its coefficients are not (the spiral's small
root sits below the Dutch roll's by three orders). The bisection (:func:`bisect_all`) follows
the Dutch roll by Newton's method on det(A - lambda I) here, LAPACK's roots (:func:`bisect`)
only for a step Newton does not settle. Everything else, the naming of the roots, the damping,
the Levels, is here.

Naming (:func:`track`): at K = 0 the four roots are named as the exact solver names them
(:func:`drcore.physics.exact.identify`: the Dutch-roll pair nearest the closed-form estimate,
roll the real root nearer R_l,pbar), and the washout's root is -1/tau; at each next gain the
new roots take the names of the previous ones by the least total distance over every
assignment (24 or 120 of them): the locus followed continuously in K, at the grid's spacing.
"""

from __future__ import annotations

import itertools
import math

import numpy as np
from numba import njit

from drcore.physics import controls, exact, handling, improved, traditional
from drcore.physics.checks import CN_DR
from drcore.physics.modes import Pair, quantities
from drcore.physics.ratios import Ratios

__all__ = [
    "F_NAMES",
    "GAIN_TOL",
    "K_MAX",
    "NO_DUTCH_ROLL",
    "NO_RUDDER",
    "Z_NAMES",
    "assign",
    "closed_loop",
    "modes",
    "prepare",
    "track",
]

K_MAX = 5.0
"""The default upper end of the gain range (rad of rudder per rad/s of yaw rate, i.e. s): at
5 s a yaw rate of 5 deg/s, a Dutch roll of a few degrees of sideslip, asks for 25 deg of rudder,
the whole travel of a transport's rudder (about +-25 to 30 deg). A gain beyond it saturates the
rudder on ordinary motions, where the linear closed loop no longer describes the aircraft."""
GAIN_TOL = 1e-9
"""The bisection stops when its bracket is within this fraction of its upper end: the gain found
meets the target and a gain this fraction lower (to the bracket's width) does not."""
REAL = 1e-6
"""|Im| below this fraction of the closed loop's size (1 + the largest |root|) is a real root:
a double root (the Dutch roll at the edge of oscillating) is split by rounding by up to sqrt(eps)
~1.5e-8 of that size, as two real roots or a conjugate pair as the last bits fall; 1e-6 is well
above that noise (as :data:`drcore.physics.exact.REAL`)."""
NO_RUDDER = -1
"""Status of an aircraft without a rudder's yawing moment (C_n,dr absent or zero)."""
NO_DUTCH_ROLL = -2
"""Status of an aircraft whose open-loop roots cannot be named (not finite)."""
NAN = math.nan

# The names of the closed loop's roots, in the order of a row of the tracked roots.
DR, DR2, ROLL, SPIRAL, WASHOUT = range(5)
# The indices as int64 where they are passed to a compiled function: a module int is a literal
# type, and the callee would be compiled once per value passed.
_DR: int = np.int64(DR)  # type: ignore[assignment]
_DR2: int = np.int64(DR2)  # type: ignore[assignment]
_ROLL: int = np.int64(ROLL)  # type: ignore[assignment]
_SPIRAL: int = np.int64(SPIRAL)  # type: ignore[assignment]

PERM4 = np.array(list(itertools.permutations(range(4))), dtype=np.int64)
PERM5 = np.array(list(itertools.permutations(range(5))), dtype=np.int64)

F_NAMES = (
    "gain",
    "oscillatory",
    "damping_rate_per_s",
    "damped_frequency_rad_s",
    "natural_frequency_rad_s",
    "damping_ratio",
    "period_s",
    "time_to_half_s",
    "time_to_double_s",
    "phi_beta_ratio",
    "roll_time_constant_s",
    "spiral_time_to_double_s",
    "spiral_time_to_half_s",
    "coupled",
    "roll_spiral_damping_ratio",
    "roll_spiral_natural_frequency_rad_s",
    "dutch_roll_level",
    "roll_level",
    "spiral_level",
    "roll_spiral_level",
)
"""The real outputs of :func:`modes`, in order (NaN where a quantity does not exist)."""
Z_NAMES = ("dutch_roll", "dutch_roll_partner", "roll", "spiral", "washout")
"""The complex outputs of :func:`modes`: the named roots per s."""


@njit(cache=True, error_model="numpy")
def prepare(
    x: np.ndarray, given: np.ndarray, imperial: bool, full: bool, a_out: np.ndarray,
    b_out: np.ndarray,
) -> tuple[int, Ratios]:  # fmt: skip
    """One aircraft's open loop in seconds, A_s into ``a_out`` (4, 4), and the rudder's column
    signed so that a positive gain opposes the yaw rate, b = -sgn(C_n,dr) B_s[:, rudder], into
    ``b_out`` (4,): the code of its failed input check (or :data:`NO_RUDDER`), and the model's
    ratios."""
    b2 = np.empty((4, 2))
    code, r = controls.system(x, given, imperial, full, a_out, b2)
    if code != 0:
        return code, r
    if not (given[CN_DR] and x[CN_DR] != 0.0):
        return NO_RUDDER, r
    sign = -1.0 if x[CN_DR] > 0.0 else 1.0
    for i in range(4):
        b_out[i] = sign * b2[i, controls.RUDDER]
    return 0, r


@njit(cache=True, error_model="numpy")
def closed_loop(a4: np.ndarray, b: np.ndarray, k: float, tau: float, out: np.ndarray) -> int:
    """The closed loop at gain ``k`` into ``out`` (at least 5x5; the rest zero): with a washout
    (``tau`` > 0) over (beta, p, r, phi, w), else over the four states. Returns the order."""
    out[:, :] = 0.0
    for i in range(4):
        for j in range(4):
            out[i, j] = a4[i, j]
        out[i, 2] += k * b[i]
    if not tau > 0.0:
        return 4
    for i in range(4):
        out[i, 4] = -k * b[i]
    out[4, 2] = 1.0 / tau
    out[4, 4] = -1.0 / tau
    return 5


@njit(cache=True, error_model="numpy")
def _size(w: np.ndarray, n: int) -> float:
    s = 0.0
    for j in range(n):
        s = max(s, abs(w[j]))
    return 1.0 + s


@njit(cache=True, error_model="numpy")
def _partner(lab: np.ndarray, a: int, b: int, n: int, tol: float) -> None:
    """Where ``lab[a]`` or ``lab[b]`` is complex, the root nearest its conjugate (among ``a``
    and the names after it) swapped into the other's place."""
    src, into = a, b
    if not abs(lab[a].imag) > tol:
        src, into = b, a
        if not abs(lab[b].imag) > tol:
            return
    z = lab[src]
    best, pick = math.inf, into
    for j in range(a, n):
        if j == src:
            continue
        d = abs(lab[j] - z.conjugate())
        if d < best:
            best, pick = d, j
    if pick != into:
        lab[into], lab[pick] = lab[pick], lab[into]


@njit(cache=True, error_model="numpy")
def _tidy(lab: np.ndarray, n: int) -> None:
    """The named roots put in their reported form: the Dutch roll's upper root first (Im >= 0),
    or of two real roots the larger; a coupled roll-spiral pair's upper root as roll."""
    tol = REAL * _size(lab, n)
    # A complex root's partner is its conjugate: where the roots of two pairs were named
    # across them (after the Dutch roll's pair has split into two real roots and each has met
    # another real root), the conjugate takes the partner's name.
    _partner(lab, _DR, _DR2, n, tol)
    _partner(lab, _ROLL, _SPIRAL, n, tol)
    a, c = lab[DR], lab[DR2]
    if abs(a.imag) > tol or abs(c.imag) > tol:
        if a.imag < c.imag:
            lab[DR], lab[DR2] = c, a
    elif a.real < c.real:
        lab[DR], lab[DR2] = c, a
    a, c = lab[ROLL], lab[SPIRAL]
    if (abs(a.imag) > tol or abs(c.imag) > tol) and a.imag < c.imag:
        lab[ROLL], lab[SPIRAL] = c, a


@njit(cache=True, error_model="numpy")
def assign(prev: np.ndarray, w: np.ndarray, n: int, out: np.ndarray) -> None:
    """The roots ``w`` (n of them) named after ``prev`` by the least total distance over every
    assignment; into ``out``, tidied (:func:`_tidy`). On a tie (a double root, where either
    assignment gives the same values) the first assignment in the table's order is kept."""
    perms = PERM5 if n == 5 else PERM4
    dist = np.empty((5, 5))
    for j in range(n):
        for m in range(n):
            dist[j, m] = abs(w[m] - prev[j])
    best = math.inf
    pick = 0
    for t in range(perms.shape[0]):
        c = 0.0
        for j in range(n):
            c += dist[j, perms[t, j]]
        if c < best:
            best = c
            pick = t
    for j in range(n):
        out[j] = w[perms[pick, j]]
    _tidy(out, n)


@njit(cache=True, error_model="numpy")
def open_loop(r: Ratios, w4: np.ndarray, out: np.ndarray) -> bool:
    """The open loop's four roots ``w4`` (per s) named as the exact solver names them, into
    ``out`` (Dutch roll, its partner, roll, spiral); False where they cannot be."""
    est_i = improved.roots(r, improved.components(r))
    est = est_i if (est_i.ok and est_i.oscillatory) else traditional.roots(r)
    ts = r.ts
    wd = np.empty(4, dtype=np.complex128)
    for j in range(4):
        wd[j] = w4[j] * ts  # dimensionless, as the exact solver's
    e = exact.identify(r, est, wd)
    if not e.dutch.ok:
        return False
    inv = 1.0 / ts
    out[DR] = e.dutch.lam * inv
    out[DR2] = e.dutch.lam2 * inv
    out[ROLL] = e.roll * inv
    out[SPIRAL] = e.spiral * inv
    return True


@njit(cache=True, error_model="numpy")
def phi_beta(m: np.ndarray, n: int, lam: complex) -> float:
    """|phi/beta| of the eigenvector of the closed loop ``m`` (n x n) at its root ``lam``: the
    null vector of m - lam I by Gaussian elimination with complete pivoting (the last pivot,
    rounding's zero, left out; its variable 1), NaN where beta vanishes."""
    a = np.empty((n, n), dtype=np.complex128)
    for i in range(n):
        for j in range(n):
            a[i, j] = m[i, j]
        a[i, i] -= lam
    col = np.arange(n)
    for s in range(n - 1):
        bi, bj, big = s, s, -1.0
        for i in range(s, n):
            for j in range(s, n):
                v = abs(a[i, j])
                if v > big:
                    big, bi, bj = v, i, j
        if not big > 0.0:
            break
        for j in range(n):
            a[s, j], a[bi, j] = a[bi, j], a[s, j]
        for i in range(n):
            a[i, s], a[i, bj] = a[i, bj], a[i, s]
        col[s], col[bj] = col[bj], col[s]
        for i in range(s + 1, n):
            f = a[i, s] / a[s, s]
            for j in range(s, n):
                a[i, j] -= f * a[s, j]
    y = np.zeros(n, dtype=np.complex128)
    y[n - 1] = 1.0
    for s in range(n - 2, -1, -1):
        acc = 0j
        for j in range(s + 1, n):
            acc += a[s, j] * y[j]
        y[s] = -acc / a[s, s] if abs(a[s, s]) > 0.0 else 0j
    v = np.empty(n, dtype=np.complex128)
    for s in range(n):
        v[col[s]] = y[s]
    beta: float = abs(v[0])
    phi: float = abs(v[3])
    if not (beta > 0.0 and math.isfinite(beta) and math.isfinite(phi)):
        return NAN
    return phi / beta


@njit(cache=True, error_model="numpy")
def _dutch(lab: np.ndarray, n: int) -> Pair:
    tol = REAL * _size(lab, n)
    a = lab[DR]
    if not (math.isfinite(a.real) and math.isfinite(a.imag)):
        return Pair(0j, 0j, False, False)
    return Pair(a, lab[DR2], abs(a.imag) > tol, True)


@njit(cache=True, error_model="numpy")
def meets(kind: int, value: float, zeta: float, wn: float, phib: float, req: np.ndarray) -> bool:
    """Whether a Dutch roll of damping ``zeta``, natural frequency ``wn`` (rad/s) and |phi/beta|
    ``phib`` meets the target: ``kind`` 1, a damping ratio of at least ``value``; 2, Level
    ``value`` or better of Table VI of the aircraft's requirement set (``req``: its row for
    the aircraft's class, category and phase, :mod:`drcore.standards`)."""
    if not math.isfinite(zeta):
        return False
    if kind == 1:
        return zeta >= value
    m = handling.dutch_roll_minima(req, wn, phib)
    lev = handling.dutch_roll_level(zeta, wn, m)
    return math.isfinite(lev) and lev <= value


@njit(cache=True, error_model="numpy")
def dutch_quantities(
    a4: np.ndarray, b: np.ndarray, k: float, tau: float, lab: np.ndarray, m: np.ndarray
) -> tuple[float, float, float]:
    """The Dutch roll's damping ratio, natural frequency (rad/s) and |phi/beta| at gain ``k``
    from its named roots ``lab`` (``m`` a 5x5 work array)."""
    n = closed_loop(a4, b, k, tau, m)
    p = _dutch(lab, n)
    q = quantities(p, 1.0)
    phib = phi_beta(m, n, p.lam) if p.ok else NAN
    return q.damping_ratio, q.natural_frequency, phib


@njit(cache=True, error_model="numpy")
def track(
    a4: np.ndarray, b: np.ndarray, tau: float, gains: np.ndarray, roots: np.ndarray,
    first: np.ndarray, kind: int, value: float, req: np.ndarray, named: np.ndarray,
    zeta: np.ndarray, wn: np.ndarray, phib: np.ndarray,
) -> int:  # fmt: skip
    """Follow the named roots ``first`` (at K = 0: the open loop's, with the washout's -1/tau)
    over ``gains`` (increasing) whose roots are ``roots`` (m, 5); write them named into
    ``named`` (m, 5) with the Dutch roll's damping, frequency and |phi/beta|. Returns the first
    gain's index that meets the target (``kind`` 0: none asked), or -1."""
    n = 5 if tau > 0.0 else 4
    prev = first.copy()
    work = np.empty((5, 5))
    hit = -1
    for t in range(gains.shape[0]):
        assign(prev, roots[t], n, named[t])
        for j in range(n, 5):
            named[t, j] = complex(NAN, NAN)
        z, w, pb = dutch_quantities(a4, b, gains[t], tau, named[t], work)
        zeta[t], wn[t], phib[t] = z, w, pb
        if hit < 0 and kind > 0 and meets(kind, value, z, w, pb, req):
            hit = t
        for j in range(n):
            prev[j] = named[t, j]
    return hit


@njit(cache=True, error_model="numpy")
def between(
    lo: np.ndarray, hi: np.ndarray, k_lo: float, k_hi: float, k: float, w: np.ndarray, n: int,
    out: np.ndarray,
) -> None:  # fmt: skip
    """The roots ``w`` at gain ``k`` inside [``k_lo``, ``k_hi``] named after the straight line
    between the named roots ``lo`` and ``hi`` of the bracket's ends."""
    f = (k - k_lo) / (k_hi - k_lo) if k_hi > k_lo else 0.0
    prev = np.empty(5, dtype=np.complex128)
    for j in range(n):
        prev[j] = lo[j] + (hi[j] - lo[j]) * f
    assign(prev, w, n, out)
    for j in range(n, 5):
        out[j] = complex(NAN, NAN)


@njit(cache=True, error_model="numpy")
def modes(
    a4: np.ndarray, b: np.ndarray, k: float, tau: float, lab: np.ndarray, req: np.ndarray,
    fout: np.ndarray, zout: np.ndarray,
) -> None:  # fmt: skip
    """Every output of :data:`F_NAMES` and :data:`Z_NAMES` of the loop closed at gain ``k``
    from its named roots ``lab`` (per s); the Levels where ``req`` (the set's row) is not NaN."""
    work = np.empty((5, 5))
    n = closed_loop(a4, b, k, tau, work)
    fout[:] = NAN
    for j in range(5):
        zout[j] = lab[j] if j < n else complex(NAN, NAN)
    fout[0] = k
    p = _dutch(lab, n)
    q = quantities(p, 1.0)
    if p.ok:
        fout[1] = 1.0 if p.oscillatory else 0.0
        fout[2], fout[3], fout[4], fout[5] = (q.damping_rate, q.damped_frequency,
                                              q.natural_frequency, q.damping_ratio)  # fmt: skip
        fout[6], fout[7], fout[8] = q.period, q.time_to_half, q.time_to_double
        fout[9] = phi_beta(work, n, p.lam)
    tol = REAL * _size(lab, n)
    roll, spiral = lab[ROLL], lab[SPIRAL]
    coupled = abs(roll.imag) > tol
    fout[13] = 1.0 if coupled else 0.0
    if coupled:
        rs = quantities(Pair(roll, spiral, True, True), 1.0)
        fout[14], fout[15] = rs.damping_ratio, rs.natural_frequency
    else:
        zout[ROLL] = complex(roll.real, 0.0)
        zout[SPIRAL] = complex(spiral.real, 0.0)
        fout[10] = -1.0 / roll.real if roll.real < 0.0 else NAN
        fout[11] = math.log(2.0) / spiral.real if spiral.real > 0.0 else NAN
        fout[12] = math.log(2.0) / -spiral.real if spiral.real < 0.0 else NAN
    if math.isnan(req[handling.RQ_ZETA]):  # no Levels asked for
        return
    if p.ok:
        mins = handling.dutch_roll_minima(req, fout[4], fout[9])
        fout[16] = handling.dutch_roll_level(fout[5], fout[4], mins)
    if coupled:
        fout[19] = handling.level_at_least(-roll.real, handling.roll_spiral_minima(req))
    else:
        fout[17] = handling.level_at_most(fout[10], handling.roll_maxima(req))
        fout[18] = handling.spiral_level(spiral.real, handling.spiral_minima(req))[0]


# The loops over aircraft: each pass is one compiled loop over the rows it is given, between
# the stacked LAPACK calls of drcore.yaw_damper's driver.


@njit(cache=True, error_model="numpy")
def build(
    raw: np.ndarray, given: np.ndarray, imperial: np.ndarray, full: bool, tau: np.ndarray,
    gains: np.ndarray, extra: np.ndarray, a4: np.ndarray, b: np.ndarray, status: np.ndarray,
    mats: np.ndarray,
) -> None:  # fmt: skip
    """Every aircraft's open loop (A_s, b) and the matrices whose roots the scan needs, into
    ``mats`` (N, m + 2, 5, 5): the open loop (4x4) first, the loop closed at each of ``gains``
    (N, m), and at the gain ``extra`` (the one asked for; 0 where none). A failed check leaves
    zero matrices and its code in ``status``."""
    for i in range(raw.shape[0]):
        code, _ = prepare(raw[i], given[i], imperial[i], full, a4[i], b[i])
        status[i] = code
        if code != 0:
            mats[i] = 0.0
            continue
        closed_loop(a4[i], b[i], 0.0, NAN, mats[i, 0])
        m = gains.shape[1]
        for t in range(m):
            closed_loop(a4[i], b[i], gains[i, t], tau[i], mats[i, t + 1])
        k = extra[i] if extra[i] >= 0.0 else 0.0
        closed_loop(a4[i], b[i], k, tau[i], mats[i, m + 1])


@njit(cache=True, error_model="numpy")
def scan(
    raw: np.ndarray, given: np.ndarray, imperial: np.ndarray, full: bool, tau: np.ndarray,
    gains: np.ndarray, extra: np.ndarray, kind: int, value: float, req: np.ndarray,
    a4: np.ndarray, b: np.ndarray, status: np.ndarray, w: np.ndarray, opened: np.ndarray,
    named: np.ndarray, zeta: np.ndarray, wn: np.ndarray, phib: np.ndarray, hit: np.ndarray,
    final: np.ndarray, k_final: np.ndarray, lo: np.ndarray, hi: np.ndarray, k_lo: np.ndarray,
    k_hi: np.ndarray, active: np.ndarray,
) -> None:  # fmt: skip
    """Name every aircraft's roots ``w`` (N, m + 2, 5, per s) of :func:`build`'s matrices: the
    open loop's into ``opened``, the scan's into ``named`` (with the Dutch roll's damping,
    frequency and |phi/beta|), the asked gain's into ``final`` (``k_final``). For a target:
    ``hit`` the first gain of the scan that meets it (-1: none); where one after the first does,
    the bracket ([``k_lo``, ``k_hi``], named roots ``lo``, ``hi``) for the bisection, ``active``;
    where the first does, ``final`` is its roots."""
    m = gains.shape[1]
    first = np.empty(5, dtype=np.complex128)
    for i in range(raw.shape[0]):
        active[i] = False
        hit[i] = -1
        k_final[i] = NAN
        final[i] = complex(NAN, NAN)
        if status[i] != 0:
            continue
        _, r = prepare(raw[i], given[i], imperial[i], full, a4[i], b[i])
        if not open_loop(r, w[i, 0], opened[i]):
            status[i] = NO_DUTCH_ROLL
            continue
        n = 5 if tau[i] > 0.0 else 4
        for j in range(4):
            first[j] = opened[i, j]
        first[WASHOUT] = complex(-1.0 / tau[i], 0.0) if n == 5 else complex(NAN, NAN)
        opened[i, WASHOUT] = complex(NAN, NAN)
        h = track(a4[i], b[i], tau[i], gains[i], w[i, 1 : m + 1], first, kind, value, req[i],
                  named[i], zeta[i], wn[i], phib[i])  # fmt: skip
        hit[i] = h
        if extra[i] >= 0.0:
            k = extra[i]
            j = 0
            while j < m and gains[i, j] <= k:
                j += 1
            # The asked gain between the scan's j - 1 and j (K = 0's open loop below the first).
            if j == 0:
                between(first, named[i, 0], 0.0, gains[i, 0], k, w[i, m + 1], n, final[i])
            elif j == m:
                between(named[i, m - 1], named[i, m - 1], gains[i, m - 1], gains[i, m - 1], k,
                        w[i, m + 1], n, final[i])  # fmt: skip
            else:
                between(named[i, j - 1], named[i, j], gains[i, j - 1], gains[i, j], k,
                        w[i, m + 1], n, final[i])  # fmt: skip
            k_final[i] = k
        elif h == 0:
            final[i] = named[i, 0]
            k_final[i] = gains[i, 0]
        elif h > 0:
            lo[i] = named[i, h - 1]
            hi[i] = named[i, h]
            k_lo[i] = gains[i, h - 1]
            k_hi[i] = gains[i, h]
            active[i] = True


@njit(cache=True, error_model="numpy")
def midpoints(
    rows: np.ndarray, a4: np.ndarray, b: np.ndarray, tau: np.ndarray, k_lo: np.ndarray,
    k_hi: np.ndarray, mats: np.ndarray,
) -> None:  # fmt: skip
    """The loop closed at the middle of each bracket of the aircraft ``rows``, into ``mats``."""
    for t in range(rows.shape[0]):
        i = rows[t]
        closed_loop(a4[i], b[i], 0.5 * (k_lo[i] + k_hi[i]), tau[i], mats[t])


@njit(cache=True, error_model="numpy")
def _advance(
    i: int, k: float, lab: np.ndarray, met: bool, lo: np.ndarray, hi: np.ndarray,
    k_lo: np.ndarray, k_hi: np.ndarray, active: np.ndarray, final: np.ndarray,
    k_final: np.ndarray,
) -> None:  # fmt: skip
    """The bracket of aircraft ``i`` halved at ``k`` (named roots ``lab``, meeting the target
    or not); a bracket narrower than :data:`GAIN_TOL` of its upper end ends there."""
    if met:
        hi[i] = lab
        k_hi[i] = k
    else:
        lo[i] = lab
        k_lo[i] = k
    if not k_hi[i] - k_lo[i] > GAIN_TOL * k_hi[i]:
        active[i] = False
        final[i] = hi[i]
        k_final[i] = k_hi[i]


@njit(cache=True, error_model="numpy")
def bisect(
    rows: np.ndarray, a4: np.ndarray, b: np.ndarray, tau: np.ndarray, kind: int, value: float,
    req: np.ndarray, w: np.ndarray, lo: np.ndarray, hi: np.ndarray, k_lo: np.ndarray,
    k_hi: np.ndarray, active: np.ndarray, final: np.ndarray, k_final: np.ndarray,
) -> None:  # fmt: skip
    """One bisection step for each aircraft of ``rows`` from LAPACK's roots ``w`` at its
    bracket's middle (:func:`midpoints`), named after the bracket's ends (:func:`between`):
    for the steps :func:`bisect_all`'s Newton did not settle."""
    lab = np.empty(5, dtype=np.complex128)
    work = np.empty((5, 5))
    for t in range(rows.shape[0]):
        i = rows[t]
        n = 5 if tau[i] > 0.0 else 4
        k = 0.5 * (k_lo[i] + k_hi[i])
        between(lo[i], hi[i], k_lo[i], k_hi[i], k, w[t], n, lab)
        z, wn, pb = dutch_quantities(a4[i], b[i], k, tau[i], lab, work)
        met = meets(kind, value, z, wn, pb, req[i])
        _advance(i, k, lab, met, lo, hi, k_lo, k_hi, active, final, k_final)


NEWTON_STEPS = 10
"""Newton steps at most for a root at a bisection's gain (from the bracket's ends' straight
line, some 1e-3 of the root away at the first step and less after: three or four suffice)."""
NEWTON_TOL = 1e-12
"""A Newton correction within this fraction of the root (and 1e-15 of the loop's size) ends
it: convergence is quadratic, so what is left is of the order of its square."""


@njit(cache=True, error_model="numpy")
def _trace_inverse(m: np.ndarray, n: int, lam: complex) -> tuple[complex, bool]:
    """trace((m - lam I)^-1) of the n x n ``m``, by LU with partial pivoting; False where a
    pivot vanishes."""
    a = np.empty((n, n), dtype=np.complex128)
    for i in range(n):
        for j in range(n):
            a[i, j] = m[i, j]
        a[i, i] -= lam
    perm = np.arange(n)
    for s in range(n):
        p, big = s, -1.0
        for i in range(s, n):
            v = abs(a[i, s])
            if v > big:
                big, p = v, i
        if not big > 0.0:
            return 0j, False
        if p != s:
            for j in range(n):
                a[s, j], a[p, j] = a[p, j], a[s, j]
            perm[s], perm[p] = perm[p], perm[s]
        for i in range(s + 1, n):
            a[i, s] /= a[s, s]
            for j in range(s + 1, n):
                a[i, j] -= a[i, s] * a[s, j]
    total = 0j
    y = np.empty(n, dtype=np.complex128)
    for k in range(n):  # column k of the inverse: P A = L U, solve for e_k
        for i in range(n):
            acc = 1.0 + 0j if perm[i] == k else 0j
            for j in range(i):
                acc -= a[i, j] * y[j]
            y[i] = acc
        for i in range(n - 1, -1, -1):
            acc = y[i]
            for j in range(i + 1, n):
                acc -= a[i, j] * y[j]
            y[i] = acc / a[i, i]
        total += y[k]
    return total, True


@njit(cache=True, error_model="numpy")
def newton_root(m: np.ndarray, n: int, lam0: complex, size: float) -> tuple[complex, bool]:
    """A root of the n x n ``m`` by Newton's method on det(m - lam I) from ``lam0``:
    lam <- lam + 1 / trace((m - lam I)^-1); and whether it settled (:data:`NEWTON_TOL`)."""
    lam = lam0
    for _ in range(NEWTON_STEPS):
        t, ok = _trace_inverse(m, n, lam)
        if not (ok and abs(t) > 0.0):
            return lam, False
        step = 1.0 / t
        lam = lam + step
        if not (math.isfinite(lam.real) and math.isfinite(lam.imag)):
            return lam, False
        if abs(step) <= NEWTON_TOL * abs(lam) + 1e-15 * size:
            return lam, True
    return lam, False


@njit(cache=True, error_model="numpy")
def _separation(pred: np.ndarray, n: int, j: int) -> float:
    d = math.inf
    for m in range(n):
        if m != j:
            d = min(d, abs(pred[m] - pred[j]))
    return d


@njit(cache=True, error_model="numpy")
def _newton_dutch(m: np.ndarray, n: int, pred: np.ndarray, lab: np.ndarray) -> bool:
    """The Dutch roll's roots of ``m`` by Newton from their predictions ``pred`` (the other
    names kept as predicted) into ``lab``; False unless each settled nearer its own prediction
    than half the distance to any other (the naming by distance, with a margin)."""
    for j in range(5):
        lab[j] = pred[j]
    size = _size(pred, n)
    tol = REAL * size
    lam, ok = newton_root(m, n, pred[DR], size)
    if not (ok and abs(lam - pred[DR]) < 0.5 * _separation(pred, n, _DR)):
        return False
    if abs(lam.imag) > tol:
        lab[DR] = complex(lam.real, abs(lam.imag))
        lab[DR2] = lab[DR].conjugate()
        # A complex root from a real pair's prediction: the pair has merged inside the
        # bracket, which the naming by distance decides, not Newton (LAPACK's step).
        was_complex: bool = abs(pred[DR].imag) > tol
        return was_complex
    lam2, ok = newton_root(m, n, pred[DR2], size)
    if not (ok and abs(lam2 - pred[DR2]) < 0.5 * _separation(pred, n, _DR2)):
        return False
    if not (abs(lam2.imag) <= tol and abs(lam2 - lam) > tol):
        return False
    lab[DR] = complex(max(lam.real, lam2.real), 0.0)
    lab[DR2] = complex(min(lam.real, lam2.real), 0.0)
    return True


@njit(cache=True, error_model="numpy")
def bisect_all(
    rows: np.ndarray, a4: np.ndarray, b: np.ndarray, tau: np.ndarray, kind: int, value: float,
    req: np.ndarray, lo: np.ndarray, hi: np.ndarray, k_lo: np.ndarray, k_hi: np.ndarray,
    active: np.ndarray, final: np.ndarray, k_final: np.ndarray, need: np.ndarray,
) -> None:  # fmt: skip
    """The whole bisection of each aircraft of ``rows``, in this one loop: at each middle the
    Dutch roll's roots by Newton (:func:`_newton_dutch`) from the bracket's ends' straight
    line. An aircraft whose step Newton does not settle stops there with ``need`` set: that
    step is LAPACK's (:func:`midpoints`, :func:`bisect`), and this loop goes on after it."""
    lab = np.empty(5, dtype=np.complex128)
    pred = np.empty(5, dtype=np.complex128)
    work = np.empty((5, 5))
    for t in range(rows.shape[0]):
        i = rows[t]
        need[i] = False
        while active[i]:
            k = 0.5 * (k_lo[i] + k_hi[i])
            n = closed_loop(a4[i], b[i], k, tau[i], work)
            for j in range(5):
                pred[j] = 0.5 * (lo[i, j] + hi[i, j]) if j < n else complex(NAN, NAN)
            if not _newton_dutch(work, n, pred, lab):
                need[i] = True
                break
            p = _dutch(lab, n)
            q = quantities(p, 1.0)
            pb = phi_beta(work, n, p.lam)
            met = meets(kind, value, q.damping_ratio, q.natural_frequency, pb, req[i])
            _advance(i, k, lab, met, lo, hi, k_lo, k_hi, active, final, k_final)


@njit(cache=True, error_model="numpy")
def rename(
    rows: np.ndarray, tau: np.ndarray, w: np.ndarray, hi: np.ndarray, final: np.ndarray
) -> None:
    """Every root at the gain a bisection ended on, LAPACK's ``w``, named after the bracket's
    upper end (whose Dutch roll is Newton's, the rest the straight line's)."""
    for t in range(rows.shape[0]):
        i = rows[t]
        n = 5 if tau[i] > 0.0 else 4
        assign(hi[i], w[t], n, final[i])
        for j in range(n, 5):
            final[i, j] = complex(NAN, NAN)


@njit(cache=True, error_model="numpy")
def finish(
    a4: np.ndarray, b: np.ndarray, tau: np.ndarray, status: np.ndarray, req: np.ndarray,
    final: np.ndarray, k_final: np.ndarray, opened: np.ndarray, fout: np.ndarray,
    zout: np.ndarray, f_open: np.ndarray, z_open: np.ndarray,
) -> None:  # fmt: skip
    """Every aircraft's outputs (:func:`modes`) closed at its gain ``k_final`` (NaN: none) and
    open (K = 0)."""
    for i in range(a4.shape[0]):
        fout[i] = NAN
        zout[i] = complex(NAN, NAN)
        f_open[i] = NAN
        z_open[i] = complex(NAN, NAN)
        if status[i] != 0:
            continue
        modes(a4[i], b[i], 0.0, NAN, opened[i], req[i], f_open[i], z_open[i])
        if k_final[i] >= 0.0:
            modes(a4[i], b[i], k_final[i], tau[i], final[i], req[i], fout[i], zout[i])
