"""Transfer functions and the frequency response of the lateral model (SPEC section 10).

G(s) = C (s I - A_s)^-1 B_s over the (beta, p, r, phi) system in seconds of
:func:`drcore.physics.controls.system`, s in 1/s, the outputs in rad or rad/s per rad of
deflection. The coefficients are compiled, one aircraft at a time in a loop over a fleet
(:func:`coefficient_rows`), by Faddeev-LeVerrier on the 4x4 A_s: with M_0 = I,
c_k = -tr(A M_(k-1)) / k and M_k = A M_(k-1) + c_k I, the characteristic polynomial is
s^4 + c_1 s^3 + ... + c_4 and adj(s I - A) = sum_k s^(3-k) M_k, so the numerator of output i
over input j has the coefficients (M_k B)_ij, highest power first; the constant terms, where
the recurrence's sums cancel, by determinants instead (:func:`coefficients`). Real arithmetic,
no eigenvectors.

The poles and zeros are the roots of these polynomials, by numpy in stacked calls (the
eigenvalues of the companion matrices, as :func:`numpy.roots` forms them, one call per
polynomial degree for a whole fleet: :func:`roots`); the gain is scipy.signal.tf2zpk's k, the
numerator's leading coefficient over the denominator's (1). The frequency response is compiled
again (:func:`frequency_rows`): the magnitude from the coefficients, the phase unwrapped from
the roots, each factor's change of angle from a reference frequency, so that it is continuous
whatever the grid.
"""

from __future__ import annotations

import contextlib
import math

import numpy as np
from numba import njit
from numpy.typing import NDArray

from drcore.physics.controls import has_control, system

__all__ = [
    "DEFAULT_POINTS",
    "INPUTS",
    "OUTPUTS",
    "ROOT_RTOL",
    "WIDEN",
    "coefficient_rows",
    "coefficients",
    "default_frequencies",
    "frequency_rows",
    "ordered",
    "roots",
    "trimmed",
]

OUTPUTS = ("beta", "p", "r", "phi")
"""The outputs, the rows of C = I: sideslip (rad), roll and yaw rate (rad/s), bank (rad)."""
INPUTS = ("aileron", "rudder")
"""The inputs, the columns of B_s (rad)."""
DEFAULT_POINTS = 200
"""Frequencies of the default grid."""
WIDEN = 100.0
"""The default grid runs log-evenly from the smallest non-zero pole's modulus over this to the
largest's times this: two decades either side, continuous in the poles (no rounding to whole
decades, whose choice would turn on a pole's last bit)."""


@njit(cache=True, error_model="numpy")
def _det(u: np.ndarray) -> float:
    """det(u) of a small square matrix by Gaussian elimination with partial pivoting; ``u`` is
    overwritten."""
    n = u.shape[0]
    d = 1.0
    for c in range(n):
        p = c
        for r in range(c + 1, n):
            if abs(u[r, c]) > abs(u[p, c]):
                p = r
        if u[p, c] == 0.0:
            return 0.0
        if p != c:
            for k in range(n):
                u[c, k], u[p, k] = u[p, k], u[c, k]
            d = -d
        d *= u[c, c]
        for r in range(c + 1, n):
            f = u[r, c] / u[c, c]
            for k in range(c, n):
                u[r, k] -= f * u[c, k]
    return d


@njit(cache=True, error_model="numpy")
def coefficients(a: np.ndarray, b: np.ndarray, den: np.ndarray, num: np.ndarray) -> None:
    """The characteristic polynomial of ``a`` (n, n) into ``den`` (n + 1,) and the numerators
    of C (s I - a)^-1 ``b`` (n, m) into ``num`` (n, m, n): output, input, then the coefficients
    of s^(n-1) .. s^0; both highest power first. Faddeev-LeVerrier but for the constant terms,
    where its sums cancel (to 2e-9 of c_n for a spiral root 2e4 times smaller than the roll's):
    c_n = det(-a) and M_(n-1) b = adj(-a) b, whose i-th row is (-1)^(n-1) det(a with its
    column i replaced by b) (Cramer), by elimination with pivoting, accurate to the
    determinants' condition and defined for a singular ``a``."""
    n, nu = a.shape[0], b.shape[1]
    m = np.eye(n)
    am = np.empty((n, n))
    den[0] = 1.0
    for k in range(1, n):
        for i in range(n):
            for j in range(nu):
                acc = 0.0
                for q in range(n):
                    acc += m[i, q] * b[q, j]
                num[i, j, k - 1] = acc
        tr = 0.0
        for i in range(n):
            for j in range(n):
                acc = 0.0
                for q in range(n):
                    acc += a[i, q] * m[q, j]
                am[i, j] = acc
            tr += am[i, i]
        c = -tr / k
        den[k] = c
        m[:, :] = am
        for i in range(n):
            m[i, i] += c
    sign = 1.0 if n % 2 == 0 else -1.0
    u = a.copy()
    den[n] = sign * _det(u)
    for j in range(nu):
        for i in range(n):
            u[:, :] = a
            u[:, i] = b[:, j]
            num[i, j, n - 1] = -sign * _det(u)


@njit(cache=True, error_model="numpy")
def coefficient_rows(
    raw: np.ndarray, given: np.ndarray, imperial: np.ndarray, full: bool, codes: np.ndarray,
    den: np.ndarray, num: np.ndarray, has: np.ndarray,
) -> None:  # fmt: skip
    """For each aircraft i of the input rows ``raw`` (N, fields): the code of its failed input
    check (0: none) into ``codes[i]``, the denominator (5,) and numerators (4, 2, 4) of
    :func:`coefficients` of its (beta, p, r, phi) system of Eq. 1 (``full`` False) or of the
    full model into ``den[i]`` and ``num[i]`` (NaN where a check failed), and whether it has
    the aileron and the rudder into ``has[i]`` (2,)."""
    a = np.empty((4, 4))
    b = np.empty((4, 2))
    for i in range(raw.shape[0]):
        code, _ = system(raw[i], given[i], imperial[i], full, a, b)
        codes[i] = code
        has[i, 0] = has_control(given[i], 0)
        has[i, 1] = has_control(given[i], 1)
        if code != 0 or not (np.isfinite(a).all() and np.isfinite(b).all()):
            den[i, :] = np.nan
            num[i, :, :, :] = np.nan
            continue
        coefficients(a, b, den[i], num[i])


def trimmed(p: NDArray[np.float64]) -> NDArray[np.float64]:
    """A polynomial's coefficients without their leading exact zeros (as scipy.signal's
    ``normalize`` drops them); ``[0.0]`` for the zero polynomial. Exact zeros only: those of
    the structure (a row of B that is zero, a derivative given as 0), never a small value."""
    nz = np.flatnonzero(p)
    return p[nz[0] :] if nz.size else p[-1:] * 0.0


def roots(polys: NDArray[np.float64]) -> tuple[NDArray[np.complex128], NDArray[np.int64]]:
    """The roots of each polynomial of ``polys`` (k, n + 1) (coefficients highest power first,
    leading exact zeros allowed), as :func:`numpy.roots` finds them: trailing exact zeros are
    roots at 0, the rest the eigenvalues of the companion matrix of what lies between; one
    stacked :func:`numpy.linalg.eigvals` call for all polynomials of the same shape. Returns
    the roots (k, n), each row's first ``count[t]`` (its degree) in :func:`ordered`'s order (by
    modulus, near-ties by real part, a conjugate pair's upper first), then NaN; NaN too for a
    polynomial that is not finite or whose matrix LAPACK fails on."""
    k, width = polys.shape
    n = width - 1
    out = np.full((k, n), np.nan + 0j)
    nonzero = polys != 0.0  # NaN counts: a polynomial that is not finite keeps its roots NaN
    some = nonzero.any(axis=1)
    lead = np.argmax(nonzero, axis=1)
    trail = n - np.argmax(nonzero[:, ::-1], axis=1)
    count = np.where(some, n - lead, 0).astype(np.int64)
    for first, last in {(int(a), int(b)) for a, b in zip(lead[some], trail[some], strict=True)}:
        rows = np.flatnonzero(some & (lead == first) & (trail == last))
        degree = last - first
        if degree > 0:
            core = polys[rows, first : last + 1]
            comp = np.zeros((rows.size, degree, degree))
            with np.errstate(all="ignore"):
                comp[:, 0, :] = -core[:, 1:] / core[:, :1]
            idx = np.arange(1, degree)
            comp[:, idx, idx - 1] = 1.0
            finite = np.isfinite(comp).all(axis=(1, 2))
            comp[~finite] = np.eye(degree)
            try:
                w = np.linalg.eigvals(comp).astype(np.complex128)
            except np.linalg.LinAlgError:
                w = np.full((rows.size, degree), np.nan + 0j)
                for g in range(rows.size):  # only when LAPACK failed on some matrix
                    with contextlib.suppress(np.linalg.LinAlgError):
                        w[g] = np.linalg.eigvals(comp[g])
            w[~finite] = np.nan
            out[rows, :degree] = w
        out[rows, degree : n - first] = 0.0
    return ordered(out), count


ROOT_RTOL = 1e-6
"""Two roots whose moduli (or, then, real parts) differ by less than this fraction of the
larger modulus are tied in :func:`ordered`'s order. Far above the spread between machines'
LAPACK roots (a few ulps for a simple root; some 1e-8 of its size for a double root, which
rounding splits by sqrt(eps)) and far below a difference that distinguishes two modes."""


def _before(a: NDArray[np.complex128], b: NDArray[np.complex128]) -> NDArray[np.bool_]:
    """Whether root ``a`` comes before root ``b`` (elementwise): the smaller modulus, then the
    smaller real part, then the larger imaginary part, each of the first two a tie when within
    :data:`ROOT_RTOL` of the larger modulus; a root that is not finite after one that is."""
    with np.errstate(invalid="ignore"):
        ma = np.where(np.isfinite(a), np.abs(a), np.inf)
        mb = np.where(np.isfinite(b), np.abs(b), np.inf)
        finite = np.isfinite(ma) & np.isfinite(mb)
        tol = ROOT_RTOL * np.where(finite, np.maximum(ma, mb), 0.0)
        dm = np.where(finite, ma - mb, 0.0)
        dr = np.where(finite, a.real - b.real, 0.0)
        upper = a.imag > b.imag
        by_real = np.where(dr < -tol, True, np.where(dr > tol, False, upper))
        by_modulus = np.where(dm < -tol, True, np.where(dm > tol, False, by_real))
        return np.where(finite, by_modulus, ma < mb)


def ordered(z: NDArray[np.complex128]) -> NDArray[np.complex128]:
    """Each row of roots ``z`` (k, n) in the stated order: by modulus, smallest first; roots
    whose moduli agree to :data:`ROOT_RTOL` of the larger (``-a`` and ``a``, a pair and a real
    root on one circle) by real part, the more negative first; and those whose real parts agree
    too (a conjugate pair) the upper first (the order of a Bode plot's break frequencies); NaN
    last. A plain sort by modulus would decide two such roots by their last bits, which
    another machine's LAPACK gives otherwise; the tolerance makes a decision turn only on a
    difference that a few ulps cannot reverse (roots equal to ``ROOT_RTOL`` of their size, a
    double root, may come in either order: they are the same root to that tolerance). The
    rows are sorted by modulus (a conjugate pair, of one modulus exactly, the upper first);
    a row where two neighbours other than a conjugate pair are tied (rare: a structure, such as
    -a and a) is then put in order by an odd-even transposition sort of n rounds, each a
    vectorized compare-and-swap of neighbours by the order above, over those rows at once.

    Examples
    --------
    >>> import numpy as np
    >>> ordered(np.array([[2.0 + 0j, -2.0 + 1e-15j, -1.0 - 1.0j, -1.0 + 1.0j]]))[0].tolist()
    [(-1+1j), (-1-1j), (-2+1e-15j), (2+0j)]
    """
    z = np.asarray(z, dtype=np.complex128)
    key = np.where(np.isfinite(z), np.abs(z), np.inf)
    by_modulus = np.lexsort((-np.nan_to_num(z.imag), key), axis=1)
    out = np.take_along_axis(z, by_modulus, axis=1)
    key = np.take_along_axis(key, by_modulus, axis=1)
    with np.errstate(invalid="ignore"):
        near = ((key[:, 1:] - key[:, :-1]) <= ROOT_RTOL * key[:, 1:]) & np.isfinite(key[:, 1:])
    pair = out[:, 1:] == np.conj(out[:, :-1])
    rows = np.flatnonzero((near & ~pair).any(axis=1))
    if rows.size:
        out[rows] = _transposition_sort(out[rows])
    return out


def _transposition_sort(z: NDArray[np.complex128]) -> NDArray[np.complex128]:
    """Each row of ``z`` in :func:`ordered`'s order, by :func:`_before`: n rounds of
    compare-and-swap of neighbours, the even pairs then the odd ones."""
    out = z.copy()
    n = out.shape[1]
    for sweep in range(n):
        for i in range(sweep % 2, n - 1, 2):
            swap = _before(out[:, i + 1], out[:, i])
            if swap.any():
                left = out[swap, i].copy()
                out[swap, i] = out[swap, i + 1]
                out[swap, i + 1] = left
    return out


@njit(cache=True, error_model="numpy")
def default_frequencies(poles: np.ndarray, out: np.ndarray) -> None:
    """The default grid into ``out`` (points,), rad/s: log-even from the smallest finite
    non-zero modulus of ``poles`` over :data:`WIDEN` to the largest times it (0.01 to 100 rad/s
    when there is none; moduli outside 1e-100 .. 1e100 are left out, so that the grid stays
    finite); one point: their geometric mean."""
    lo = math.inf
    hi = 0.0
    for p in poles:
        m = abs(p)
        if 1e-100 <= m <= 1e100:
            lo = min(lo, m)
            hi = max(hi, m)
    if hi == 0.0:
        lo = hi = 1.0
    a = math.log10(lo / WIDEN)
    z = math.log10(hi * WIDEN)
    n = out.shape[0]
    for k in range(n):
        out[k] = 10.0 ** (a + (z - a) * k / (n - 1)) if n > 1 else 10.0 ** (0.5 * (a + z))


@njit(cache=True, error_model="numpy")
def _horner(p: np.ndarray, s: complex) -> complex:
    acc = 0j
    for c in p:
        acc = acc * s + c
    return acc


@njit(cache=True, error_model="numpy")
def _phase_from(
    zeros: np.ndarray, poles: np.ndarray, w0: float, w: float
) -> float:  # fmt: skip
    """The continuous change of arg G(j w) from ``w0`` to ``w`` (rad): each factor (j w - z)
    moves along a line that does not pass through z, by less than a half turn, which the angle
    of (j w - z) / (j w0 - z) gives exactly."""
    d = 0.0
    for z in zeros:
        q = (1j * w - z) / (1j * w0 - z)
        d += math.atan2(q.imag, q.real)
    for p in poles:
        q = (1j * w - p) / (1j * w0 - p)
        d -= math.atan2(q.imag, q.real)
    return d


@njit(cache=True, error_model="numpy")
def frequency_rows(
    num: np.ndarray, den: np.ndarray, zeros: np.ndarray, nzeros: np.ndarray, poles: np.ndarray,
    w: np.ndarray, mag_db: np.ndarray, phase_deg: np.ndarray,
) -> None:  # fmt: skip
    """For each function t: ``num[t]`` (4,) and ``den[t]`` (5,) its coefficients (leading zeros
    allowed), ``zeros[t, :nzeros[t]]`` and ``poles[t]`` its roots, ``w[t]`` (F,) frequencies
    (rad/s): 20 log10 |G(j w)| into ``mag_db[t]`` and the phase of G(j w) (deg) into
    ``phase_deg[t]``, unwrapped: arg G at the first frequency where G is finite and non-zero, in
    (-180, 180], and from it the continuous change of :func:`_phase_from`. NaN where G(j w) is
    zero or not finite (a zero or a pole on the axis; the zero function everywhere)."""
    for t in range(num.shape[0]):
        ref = -1
        ref_phase = 0.0
        for k in range(w.shape[1]):
            g = _horner(num[t], 1j * w[t, k]) / _horner(den[t], 1j * w[t, k])
            m = abs(g)
            if math.isfinite(m) and m > 0.0:
                mag_db[t, k] = 20.0 * math.log10(m)
                if ref < 0:
                    ref = k
                    ref_phase = math.atan2(g.imag, g.real)
                d = _phase_from(zeros[t, : nzeros[t]], poles[t], w[t, ref], w[t, k])
                phase_deg[t, k] = math.degrees(ref_phase + d)
            else:
                mag_db[t, k] = np.nan
                phase_deg[t, k] = np.nan
