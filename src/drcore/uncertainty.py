"""P(Level) under uncertainty: a seeded Monte Carlo on the compiled kernel.

Each uncertain input gets a distribution (normal with an absolute or relative standard
deviation, or uniform between bounds), optionally correlated with the others through a Gaussian
copula; N samples of the aircraft are drawn and solved by :func:`drcore.kernel.solve`, the loop
every other entry point runs, asking only for the outputs the answer needs (the Levels, zeta
and omega_n of the asked methods, the other modes' Levels and their one quantity), a chunk of
:data:`CHUNK` rows per call so that memory stays bounded.

The answer per mode (and per method for the Dutch roll): the probability of each Level with its
95% Wilson score interval, quantiles, mean and standard deviation of the mode's quantities, and
which inputs drive the spread of zeta (of the roll time constant, the spiral root, the
roll-spiral damping rate): the squared linear (Pearson) correlation of each input with it over
the samples, normalised to sum to 1, beside the first-order estimate from the exact gradients
(:func:`drcore.sensitivity`) at the nominal aircraft, the shares of (dzeta/dx sd_x)^2.

Samples
-------
Sample i's normal scores come from chunk i // CHUNK's own stream,
``numpy.random.default_rng(SeedSequence(seed).spawn(...)[i // CHUNK])``, so that one seed gives
the same samples whatever N (the first N of a larger run are a smaller run's) and whatever the
designs. A sample whose inputs fail the kernel's checks (a normal I_xx drawn negative, an
altitude outside the standard atmosphere) is not an aircraft: it is left out of every figure,
counted in ``invalid_samples`` and warned of (the distributions are in effect truncated to the
inputs' domains). A sample where a mode does not exist (a non-oscillatory Dutch roll, a roll and
spiral coupled into one oscillation) counts as that mode's ``"none"``, as a sample that meets no
Level does.

Dask
----
:func:`levels_of_samples` takes columns of samples (one's own draws, measured data); its columns
may be dask arrays, as :func:`drcore.evaluate_columns`'s may: each chunk of rows is one task
counting its Levels on the current dask scheduler, and the counts are summed
(:func:`drcore.dask.map_chunks`).
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numba import njit
from numpy.typing import ArrayLike, NDArray

from drcore.errors import InputError
from drcore.evaluate import SWEEP_PARAMETERS
from drcore.input_table import by_name
from drcore.inputs import RAW, Aircraft, Batch, normalize
from drcore.kernel import Solution, solve
from drcore.outputs import DEFAULT_METHODS, SENSITIVE, check_methods
from drcore.physics.checks import GRAVITY
from drcore.physics.sensitivity import PARAMETERS as GRADIENT_INPUTS

__all__ = [
    "CHUNK",
    "MODES",
    "QUANTILES",
    "invalid_samples_warnings",
    "levels_of_samples",
    "uncertainty",
    "wilson",
]

CHUNK = 1 << 18
"""Samples per stream and rows per kernel call (2^18 rows: 56 MB of inputs)."""
QUANTILES = (0.05, 0.25, 0.5, 0.75, 0.95)
"""The quantiles of each quantity the answer gives."""
Z95 = 1.959963984540054
"""The standard normal's 97.5% point: the Wilson interval's z for 95%."""
MODES = ("dutch_roll", "roll", "spiral", "roll_spiral")
"""The modes whose Levels the answer gives: the Dutch roll per method, the others from the
exact solver (MIL-F-8785C Tables VI-VIII and the roll-spiral rule)."""
_OTHER_QUANTITY = {
    "roll": ("time_constant_s", "other.roll.time_constant_s"),
    "spiral": ("eigenvalue_per_s", "other.spiral.eigenvalue_per_s"),
    "roll_spiral": ("damping_rate_per_s", "other.roll_spiral.damping_rate_per_s"),
}
"""Each other mode's quantity (its quantiles and drivers) and the kernel output holding it."""
_DUTCH = (
    ("damping_ratio", "damping_ratio"),
    ("natural_frequency_rad_s", "natural_frequency_rad_s"),
)
_FORMS = {
    frozenset({"sd"}): "normal",
    frozenset({"sd_rel"}): "normal",
    frozenset({"low", "high"}): "uniform",
    frozenset({"half_width_rel"}): "uniform",
}
_FORMS_TEXT = "{'sd': x}, {'sd_rel': x}, {'low': a, 'high': b} or {'half_width_rel': h}"
_TOL = 1e-9
"""How far a correlation matrix may be from symmetric, unit-diagonal and positive
semi-definite (rounding in a matrix written by hand or by another program)."""
F64 = NDArray[np.float64]


@dataclass(frozen=True, slots=True)
class _Input:
    """An uncertain input: its place in an input row and its distribution's parameters per
    design (normal: ``a`` the mean, ``b`` the sd; uniform: ``a`` low, ``b`` high)."""

    name: str
    column: int
    kind: str
    a: F64
    b: F64

    def sd(self) -> F64:
        """The distribution's standard deviation, per design."""
        return self.b if self.kind == "normal" else (self.b - self.a) / math.sqrt(12.0)

    def echo(self, d: int | None) -> dict[str, Any]:
        """The distribution as resolved (absolute, in the aircraft's units), of design ``d``
        (None: every design's, as arrays)."""
        a, b = (self.a, self.b) if d is None else (float(self.a[d]), float(self.b[d]))
        if self.kind == "normal":
            return {"distribution": "normal", "mean": a, "sd": b}
        return {"distribution": "uniform", "low": a, "high": b}


def _finite(value: Any, param: str) -> float:
    if isinstance(value, bool) or not isinstance(value, int | float | np.integer | np.floating):
        raise InputError(param, "a finite number", repr(value)[:60])
    x = float(value)
    if not math.isfinite(x):
        raise InputError(param, "a finite number", repr(value)[:60])
    return x


def _nominal(batch: Batch, name: str) -> F64:
    """Input ``name``'s value per design, its default where a design does not give it; an
    error where it has none (the other of a pair given instead)."""
    spec = by_name(name)
    k = RAW.index(spec.name)
    values = batch.raw[:, k].copy()
    absent = ~batch.given[:, k]
    if absent.any():
        if spec.pair is not None:
            raise InputError(f"uncertain.{name}", f"an input the aircraft gives (it gives "
                             f"'{spec.pair}' instead)", "not given")  # fmt: skip
        if spec.default == "units":
            values[absent] = [GRAVITY[u] for u in np.asarray(batch.units, dtype=object)[absent]]
        else:
            values[absent] = float(spec.default or 0.0)
    return values


def _inputs(batch: Batch, uncertain: Any) -> list[_Input]:
    if not isinstance(uncertain, Mapping) or not uncertain:
        raise InputError("uncertain", "an object of input names to distributions",
                         repr(uncertain)[:60])  # fmt: skip
    out: list[_Input] = []
    seen: set[str] = set()
    for raw_name, form in uncertain.items():
        param = f"uncertain.{raw_name}"
        try:
            spec = by_name(str(raw_name))
        except KeyError:
            spec = None
        if spec is None or spec.name not in SWEEP_PARAMETERS:
            raise InputError(param, "an input of the aircraft (" + ", ".join(
                SWEEP_PARAMETERS) + ")", "an unknown input")  # fmt: skip
        if spec.name in seen:
            raise InputError(param, "each input once (by its name or its AVL alias)", "twice")
        seen.add(spec.name)
        if batch.body_axes is not None and spec.name in ("ixx", "izz", "ixz"):
            raise InputError(param, "an inertia of an aircraft whose inertias are in stability "
                             "axes", "inertia_axes 'body'")  # fmt: skip
        if not isinstance(form, Mapping):
            raise InputError(param, _FORMS_TEXT, repr(form)[:60])
        kind = _FORMS.get(frozenset(form))
        if kind is None:
            raise InputError(param, _FORMS_TEXT, "the fields " + ", ".join(map(repr, form)))
        value = _nominal(batch, spec.name)
        numbers = {key: _finite(v, f"{param}.{key}") for key, v in form.items()}
        if "sd" in numbers or "sd_rel" in numbers or "half_width_rel" in numbers:
            key, x = next(iter(numbers.items()))
            if not x > 0:
                raise InputError(f"{param}.{key}", "a finite number > 0", repr(x))
            if key != "sd" and not np.all(value != 0.0):
                zero = int(np.flatnonzero(value == 0.0)[0])
                raise InputError(f"{param}.{key}", "relative to a non-zero value (give an "
                                 "absolute one)", "an input whose value is 0",
                                 index=zero if batch.n > 1 else None)  # fmt: skip
            spread = np.full(batch.n, x) if key == "sd" else x * np.abs(value)
            if kind == "normal":
                a, b = value, spread
            else:
                a, b = value - spread, value + spread
        else:
            low, high = numbers["low"], numbers["high"]
            if not (low < high and math.isfinite(high - low)):
                raise InputError(f"{param}.high", f"greater than low ({low!r})", repr(high))
            a, b = np.full(batch.n, low), np.full(batch.n, high)
        if not (np.isfinite(a).all() and np.isfinite(b).all()):
            raise InputError(param, "bounds a float can hold", "values that overflow")
        out.append(_Input(spec.name, RAW.index(spec.name), kind, a, b))
    return out


def _correlation(correlation: Any, names: list[str]) -> F64:
    """The correlation matrix of the normal scores, checked: symmetric, unit diagonal, entries
    in [-1, 1], positive semi-definite (within :data:`_TOL`)."""
    k = len(names)
    c = np.eye(k)
    if correlation is None:
        return c
    if isinstance(correlation, Mapping):
        for key, rho in correlation.items():
            parts = [p.strip() for p in str(key).split(",")]
            where = f"correlation.{key}"
            if len(parts) != 2:
                raise InputError(where, "a key 'a,b' naming two uncertain inputs", repr(key)[:60])
            try:
                i, j = (names.index(by_name(p).name) for p in parts)
            except (KeyError, ValueError):
                raise InputError(where, "a pair of the uncertain inputs (" + ", ".join(names)
                                 + ")", repr(key)[:60]) from None  # fmt: skip
            if i == j:
                raise InputError(where, "two different inputs", repr(key)[:60])
            x = _finite(rho, where)
            if not -1.0 <= x <= 1.0:
                raise InputError(where, "a correlation in [-1, 1]", repr(x))
            if c[i, j] != 0.0 and c[i, j] != x:
                raise InputError(where, "each pair once", "it twice, with different values")
            c[i, j] = c[j, i] = x
    else:
        try:
            c = np.array(correlation, dtype=np.float64)
        except (TypeError, ValueError):
            raise InputError("correlation", f"a {k} x {k} matrix of numbers (the uncertain "
                             "inputs in the order given) or pairs {'a,b': rho}",
                             repr(correlation)[:60]) from None  # fmt: skip
        if c.shape != (k, k):
            raise InputError("correlation", f"a {k} x {k} matrix (the uncertain inputs in the "
                             "order given)", f"shape {c.shape}")  # fmt: skip
        if not np.isfinite(c).all():
            raise InputError("correlation", "finite numbers", "a non-finite entry")
        if np.abs(c - c.T).max() > _TOL:
            i, j = (int(t) for t in np.unravel_index(int(np.argmax(np.abs(c - c.T))), c.shape))
            raise InputError("correlation", "a symmetric matrix", f"[{i}][{j}] = {c[i, j]!r} "
                             f"but [{j}][{i}] = {c[j, i]!r}")  # fmt: skip
        if np.abs(np.diag(c) - 1.0).max() > _TOL:
            i = int(np.argmax(np.abs(np.diag(c) - 1.0)))
            raise InputError("correlation", "1 on the diagonal", f"[{i}][{i}] = {c[i, i]!r}")
        if np.abs(c).max() > 1.0 + _TOL:
            raise InputError("correlation", "entries in [-1, 1]", repr(float(np.abs(c).max())))
        c = (c + c.T) / 2.0
    low = float(np.linalg.eigvalsh(c).min())
    if low < -_TOL * k:
        raise InputError(
            "correlation",
            "a positive semi-definite matrix (a possible correlation of these inputs)",
            f"one with eigenvalue {low:.3g}",
        )
    return c


def _factor(c: F64) -> F64 | None:
    """The lower-triangular L with L L^T = c, nearly (None: c is the identity).

    A Cholesky factor is unique, so that one seed gives the same samples on every machine to
    rounding (eigenvectors, which LAPACK may return rotated or signed differently on another
    CPU's kernels, would not). A semi-definite c (a correlation of exactly 1), which has none,
    is first moved into the definite ones by the tolerance it was checked to, and every c the
    same way (so that no path turns on whether a factor exists): (c + e I) / (1 + e), with
    e = 2 k :data:`_TOL`, correlations shrunk by a factor 1 - e at most.
    """
    k = c.shape[0]
    if np.array_equal(c, np.eye(k)):
        return None
    e = 2.0 * k * _TOL
    out: F64 = np.linalg.cholesky((c + e * np.eye(k)) / (1.0 + e))
    return out


@njit(cache=True, error_model="numpy")
def _normal_cdf(y: np.ndarray, out: np.ndarray) -> None:
    """Phi(y) elementwise: a normal score as a uniform one (the Gaussian copula)."""
    for i in range(y.shape[0]):
        out[i] = 0.5 * math.erfc(-y[i] / math.sqrt(2.0))


def wilson(k: ArrayLike, n: ArrayLike, z: float = Z95) -> tuple[F64, F64]:
    """The Wilson score interval of a proportion: ``k`` successes of ``n`` trials (arrays
    broadcast), NaN where ``n`` is 0.

    Examples
    --------
    >>> lo, hi = wilson(50, 100)
    >>> round(float(lo), 4), round(float(hi), 4)
    (0.4038, 0.5962)
    """
    kk = np.asarray(k, dtype=np.float64)
    nn = np.asarray(n, dtype=np.float64)
    with np.errstate(invalid="ignore", divide="ignore"):
        p = kk / nn
        z2n = z * z / nn
        centre = (p + z2n / 2.0) / (1.0 + z2n)
        half = z / (1.0 + z2n) * np.sqrt(p * (1.0 - p) / nn + z2n / (4.0 * nn))
    # At k = 0 and k = n the bounds are 0 and 1 exactly (rounding leaves them 1e-20 off).
    lo = np.where(nn > 0, np.where(kk > 0, np.clip(centre - half, 0.0, 1.0), 0.0), np.nan)
    hi = np.where(nn > 0, np.where(kk < nn, np.clip(centre + half, 0.0, 1.0), 1.0), np.nan)
    return lo, hi


@njit(cache=True, error_model="numpy")
def _chunk_moments(
    raw: np.ndarray, cols: np.ndarray, q: np.ndarray, mx: np.ndarray, vx: np.ndarray,
    cxq: np.ndarray,
) -> tuple[int, float, float]:  # fmt: skip
    """Over the rows where ``q`` is finite: their number, the mean of ``q`` and its sum of
    squared deviations; the means of the inputs x (``raw``'s columns ``cols``), their sums of
    squared deviations and of products with ``q``'s deviations into ``mx``, ``vx``, ``cxq``
    (two passes: no temporaries and no sum of squares of large values)."""
    m, k = raw.shape[0], cols.shape[0]
    n = 0
    mq = 0.0
    for i in range(m):
        if math.isfinite(q[i]):
            n += 1
            mq += q[i]
            for j in range(k):
                mx[j] += raw[i, cols[j]]
    if n == 0:
        return 0, 0.0, 0.0
    mq /= n
    for j in range(k):
        mx[j] /= n
    vq = 0.0
    for i in range(m):
        if math.isfinite(q[i]):
            dq = q[i] - mq
            vq += dq * dq
            for j in range(k):
                dx = raw[i, cols[j]] - mx[j]
                vx[j] += dx * dx
                cxq[j] += dx * dq
    return n, mq, vq


class _Moments:
    """Count, means and co-moments of (x_1 .. x_k, q) per design, merged chunk by chunk
    (Chan, Golub and LeVeque's pairwise update: no sum of squares of large values)."""

    def __init__(self, designs: int, k: int) -> None:
        self.n = np.zeros(designs)
        self.mx = np.zeros((designs, k))
        self.mq = np.zeros(designs)
        self.vx = np.zeros((designs, k))
        self.vq = np.zeros(designs)
        self.cxq = np.zeros((designs, k))

    def add(self, d: int, raw: F64, cols: NDArray[np.int64], q: F64) -> None:
        """Design ``d``'s samples: their inputs ``raw`` (m, fields), the uncertain ones in
        columns ``cols``, and values ``q`` (m,); the rows where ``q`` is not finite left out."""
        k = cols.shape[0]
        mxb, vxb, cxqb = np.zeros(k), np.zeros(k), np.zeros(k)
        nb, mqb, vqb = _chunk_moments(raw, cols, q, mxb, vxb, cxqb)
        if nb == 0:
            return
        na = self.n[d]
        n = na + nb
        ex, eq = mxb - self.mx[d], mqb - self.mq[d]
        w = na * nb / n
        self.vx[d] += vxb + ex * ex * w
        self.vq[d] += vqb + eq * eq * w
        self.cxq[d] += cxqb + ex * eq * w
        self.mx[d] += ex * nb / n
        self.mq[d] += eq * nb / n
        self.n[d] = n

    def shares(self) -> F64:
        """Each input's squared correlation with q, normalised to sum 1 (NaN where q or every
        input is constant over the samples)."""
        with np.errstate(invalid="ignore", divide="ignore"):
            r2 = self.cxq**2 / (self.vx * self.vq[:, None])
            total = r2.sum(axis=1, keepdims=True)
            out: F64 = np.where(np.isfinite(r2 / total), r2 / total, np.nan)
        return out

    def sd(self) -> F64:
        with np.errstate(invalid="ignore", divide="ignore"):
            out: F64 = np.where(self.n > 1, np.sqrt(self.vq / (self.n - 1)), np.nan)
        return out


@dataclass(slots=True)
class _Mode:
    """What is gathered of one mode (of one method, for the Dutch roll) over the samples."""

    level: str
    quantities: tuple[tuple[str, str], ...]
    values: list[F64]
    counts: NDArray[np.int64]
    moments: _Moments


def _wanted(methods: tuple[str, ...], modes: tuple[str, ...]) -> dict[str, _Mode]:
    keys: dict[str, tuple[str, tuple[tuple[str, str], ...]]] = {}
    if "dutch_roll" in modes:
        for m in methods:
            keys[f"{m}.dutch_roll"] = (f"{m}.hq.level",
                                       tuple((q, f"{m}.{o}") for q, o in _DUTCH))  # fmt: skip
    for mode in modes:
        if mode != "dutch_roll":
            keys[mode] = (f"other.hq.{mode}.level", (_OTHER_QUANTITY[mode],))
    return {key: _Mode(level, quantities, [], np.empty(0, np.int64), _Moments(0, 0))
            for key, (level, quantities) in keys.items()}  # fmt: skip


def _check_modes(modes: Iterable[str] | str | None) -> tuple[str, ...]:
    if modes is None:
        return MODES
    if isinstance(modes, str):
        modes = (modes,)
    out: list[str] = []
    for mode in modes:
        if mode not in MODES:
            raise InputError("modes", "a list of " + ", ".join(MODES), repr(mode)[:60])
        if mode not in out:
            out.append(mode)
    if not out:
        raise InputError("modes", "at least one mode", "an empty list")
    return tuple(out)


def _check_samples(samples: Any) -> int:
    if isinstance(samples, bool) or not isinstance(samples, int | np.integer) or samples < 1:
        raise InputError("samples", "an integer >= 1", repr(samples)[:60])
    return int(samples)


def _check_seed(seed: Any) -> int:
    if seed is None:  # drawn, and echoed so that the run can be repeated
        return int(np.random.default_rng().integers(2**53))
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or not 0 <= seed < 2**63:
        raise InputError("seed", "an integer in 0 .. 2^63 - 1", repr(seed)[:60])
    return int(seed)


def _batch(aircraft: Any, units: Any, handling_qualities: Mapping[str, Any] | None) -> Batch:
    if units is None:
        if not isinstance(aircraft, Aircraft | Mapping):
            raise InputError("aircraft", "an aircraft (or columns with units)",
                             type(aircraft).__name__)  # fmt: skip
        batch = normalize([aircraft], handling_qualities=handling_qualities)
    else:
        batch = normalize(aircraft, units, handling_qualities=handling_qualities)
    if batch.hq is None or (batch.hq[:, 0] < 0).any():
        raise InputError("handling_qualities", "MIL-F-8785C {'class', 'category'} (the Levels "
                         "are what is sampled)", "nothing")  # fmt: skip
    return batch


def uncertainty(
    aircraft: Aircraft | Mapping[str, Any],
    handling_qualities: Mapping[str, Any] | None,
    uncertain: Mapping[str, Mapping[str, float]],
    samples: int = 100_000,
    seed: int | None = None,
    *,
    correlation: Sequence[Sequence[float]] | Mapping[str, float] | None = None,
    methods: Iterable[str] | str = DEFAULT_METHODS,
    modes: Iterable[str] | str | None = None,
    units: str | Sequence[str] | NDArray[Any] | None = None,
) -> dict[str, Any]:
    """The probability of each MIL-F-8785C Level when inputs are uncertain, by Monte Carlo.

    Parameters
    ----------
    aircraft : Aircraft or mapping, or columns
        One aircraft (the contract's request shape); or, with ``units``, columns of designs
        (as :func:`drcore.evaluate_columns` takes them): each design gets its own Monte Carlo,
        all on the same normal scores (common random numbers: the designs' differences are not
        sampling noise).
    handling_qualities : mapping or None
        MIL-F-8785C ``{"class", "category", "flight_phase"}`` (None: the aircraft's own).
    uncertain : mapping
        Input name (:data:`drcore.SWEEP_PARAMETERS`, or its AVL alias) to its distribution, in
        the aircraft's units: ``{"sd": x}`` normal about the value, ``{"sd_rel": x}`` normal
        with sd ``x |value|``, ``{"low": a, "high": b}`` uniform, ``{"half_width_rel": h}``
        uniform on ``value (1 +- h)``. Of a pair (weight or mass, density or altitude) only the
        one given.
    samples : int
        N, the samples per design.
    seed : int, optional
        Of the samples (0 .. 2^63 - 1); None: one is drawn, and echoed.
    correlation : matrix or mapping, optional
        Of the normal scores (Gaussian copula; for uniforms, of their scores, not of the values):
        a k x k matrix over the uncertain inputs in the order given, or pairs ``{"a,b": rho}``
        (the rest 0). Symmetric, unit diagonal, positive semi-definite.
    methods : iterable of str
        The Dutch roll's methods.
    modes : iterable of str, optional
        Of :data:`MODES`; default all.
    units : str, optional
        Given: ``aircraft`` is columns of designs, and every figure of the answer is an array
        with one entry per design (NaN where it does not exist; the intervals (designs, 2)).

    Returns
    -------
    dict
        ``samples``, ``seed``, ``invalid_samples`` (samples failing the input checks, left
        out), ``standard`` (the requirement set's name, per design with ``units``),
        ``uncertain`` (each distribution as resolved), ``correlation`` (the matrix),
        ``interval`` (``"wilson"``), ``quantiles`` (their probabilities), ``methods``
        (``{method: {"dutch_roll": mode}}``), ``roll``, ``spiral``, ``roll_spiral`` and
        ``warnings``. A mode: ``p_level`` ``{"1", "2", "3", "none"}`` ("none": no Level met, or
        the mode does not exist), ``interval_95`` (the same keys, ``[lo, hi]``, Wilson score),
        per quantity ``{"quantiles": {"0.05": ..}, "mean", "sd", "samples"}`` (over the samples
        where it exists), ``drivers`` (``{input: share}``, the squared correlation of each
        input with the mode's first quantity over the samples, normalised) and ``first_order``
        (exact and improved: ``{"drivers", "sd"}`` from the gradients at the nominal
        aircraft, sd = sqrt(g^T Sigma g); None for the other methods, the other modes, and
        when an uncertain input (altitude, gravity) has no gradient). None where a figure does
        not exist; never NaN.

    Raises
    ------
    InputError
        Naming the bad field: the aircraft's, ``uncertain.<input>.<field>``, ``correlation``,
        ``samples``, ``seed``.

    Examples
    --------
    >>> from drcore import examples, uncertainty
    >>> jet = examples()["jet-transport"]
    >>> hq = {"class": "III", "category": "B"}
    >>> u = uncertainty(jet, hq, {"Cn_rbar": {"sd_rel": 0.3}}, samples=2000, seed=1,
    ...                 methods=["exact"])
    >>> u["methods"]["exact"]["dutch_roll"]["p_level"]
    {'1': 0.12, '2': 0.8795, '3': 0.0005, 'none': 0.0}
    >>> [round(x, 4) for x in u["methods"]["exact"]["dutch_roll"]["interval_95"]["1"]]
    [0.1065, 0.135]
    """
    chosen = check_methods(methods)
    wanted_modes = _check_modes(modes)
    n = _check_samples(samples)
    the_seed = _check_seed(seed)
    batch = _batch(aircraft, units, handling_qualities)
    inputs = _inputs(batch, uncertain)
    names = [u.name for u in inputs]
    corr = _correlation(correlation, names)
    # Spreads wide enough to overflow an input or a statistic are valid requests: what
    # overflows is not finite, and every figure that is not finite is answered as None.
    with np.errstate(all="ignore"):
        summary = _run(batch, inputs, corr, chosen, wanted_modes, n, the_seed)
        first = _first_order(batch, inputs, corr, chosen)
        return _answer(batch, inputs, corr, chosen, summary, first, n, the_seed, units is None)


def _run(
    batch: Batch, inputs: list[_Input], corr: F64, methods: tuple[str, ...],
    modes: tuple[str, ...], n: int, seed: int,
) -> tuple[dict[str, _Mode], NDArray[np.int64]]:  # fmt: skip
    """The Monte Carlo: every design's samples solved, a chunk at a time; what each mode
    gathers, and each design's number of invalid samples."""
    k = len(inputs)
    designs = batch.n
    gathered = _wanted(methods, modes)
    for mode in gathered.values():
        mode.values = [np.full((designs, n), np.nan) for _ in mode.quantities]
        mode.counts = np.zeros((designs, 4), dtype=np.int64)
        mode.moments = _Moments(designs, k)
    outputs = [o for mode in gathered.values() for o in (mode.level, *(q for _, q in
               mode.quantities))]  # fmt: skip
    # The kernel writes the other modes' quantities from the exact solver only when exact is
    # among its methods (from the full one when full alone is; with neither, not at all: the
    # columns would be whatever the buffer held), and their Levels always from exact.
    solved = methods
    if any(m != "dutch_roll" for m in modes) and "exact" not in methods:
        solved = (*methods, "exact")
    invalid = np.zeros(designs, dtype=np.int64)
    factor = _factor(corr)
    streams = np.random.SeedSequence(seed).spawn(-(-n // CHUNK))
    columns = [u.column for u in inputs]
    cols = np.array(columns, dtype=np.int64)
    # Each input's value is low + scale * score: the mean and sd of a normal (its score), the
    # low bound and width of a uniform (its score's probability).
    low = np.stack([u.a for u in inputs], axis=1)
    scale = np.stack([u.b if u.kind == "normal" else u.b - u.a for u in inputs], axis=1)
    # The rows of one kernel call, reused: the nominal designs' rows are written once per
    # group of designs, and only the uncertain inputs' columns per chunk of samples.
    rows = min(CHUNK, n) * max(1, min(designs, CHUNK // min(CHUNK, n)))
    raw_buf = np.empty((rows, len(RAW)))
    given_buf = np.empty((rows, len(RAW)), dtype=np.bool_)
    filled: tuple[int, int, int] | None = None
    for c, stream in enumerate(streams):
        start = c * CHUNK
        m = min(CHUNK, n - start)
        scores = np.random.default_rng(stream).standard_normal((m, k))
        if factor is not None:
            scores = scores @ factor.T
        for j, u in enumerate(inputs):
            if u.kind == "uniform":  # the score's probability, in place
                col = np.ascontiguousarray(scores[:, j])
                _normal_cdf(col, col)
                scores[:, j] = col
        per_call = max(1, CHUNK // m)
        for d0 in range(0, designs, per_call):
            d1 = min(designs, d0 + per_call)
            g = d1 - d0
            raw = raw_buf[: g * m].reshape(g, m, len(RAW))
            given = given_buf[: g * m].reshape(g, m, len(RAW))
            if filled != (d0, d1, m):
                raw[:] = batch.raw[d0:d1, None, :]
                given[:] = batch.given[d0:d1, None, :]
                given[:, :, columns] = True
                imperial = np.repeat(batch.imperial[d0:d1], m)
                hq = None if batch.hq is None else np.repeat(batch.hq[d0:d1], m, axis=0)
                filled = (d0, d1, m)
            _fill(raw, scores, low[d0:d1], scale[d0:d1], cols)
            sol = solve(raw.reshape(g * m, -1), given.reshape(g * m, -1), imperial, solved,
                        outputs, hq, batch.standards)  # fmt: skip
            _gather(sol, gathered, raw, cols, d0, g, m, start, invalid)
    return gathered, invalid


@njit(cache=True, error_model="numpy")
def _fill(
    raw: np.ndarray, scores: np.ndarray, low: np.ndarray, scale: np.ndarray, cols: np.ndarray
) -> None:
    """The uncertain inputs of ``raw`` (designs, m, fields): input j of design t, sample i is
    ``low[t, j] + scale[t, j] * scores[i, j]``, in column ``cols[j]``."""
    for t in range(raw.shape[0]):
        for i in range(raw.shape[1]):
            for j in range(cols.shape[0]):
                raw[t, i, cols[j]] = low[t, j] + scale[t, j] * scores[i, j]


def _gather(
    sol: Solution, gathered: dict[str, _Mode], raw: F64, cols: NDArray[np.int64], d0: int,
    g: int, m: int, start: int, invalid: NDArray[np.int64],
) -> None:  # fmt: skip
    """One kernel call's rows (``g`` designs of ``m`` samples, their inputs ``raw`` (g, m,
    fields), the uncertain ones in columns ``cols``) into what each mode gathers."""
    valid = (sol.status == 0).reshape(g, m)
    everywhere = bool(valid.all())
    n_valid = valid.sum(axis=1)
    invalid[d0 : d0 + g] += m - n_valid
    for mode in gathered.values():
        level = sol.column(mode.level).reshape(g, m)
        if not everywhere:
            level = np.where(valid, level, 0.0)
        # The Levels are the codes 1.0, 2.0, 3.0 the kernel writes, or NaN where none is met.
        met = np.zeros(g, dtype=np.int64)
        for L in range(3):
            count = np.count_nonzero(level == L + 1, axis=1)
            mode.counts[d0 : d0 + g, L] += count
            met += count
        mode.counts[d0 : d0 + g, 3] += n_valid - met
        for store, (_, name) in zip(mode.values, mode.quantities, strict=True):
            col = sol.column(name).reshape(g, m)
            store[d0 : d0 + g, start : start + m] = col if everywhere else np.where(
                valid, col, np.nan)  # fmt: skip
        q = mode.values[0][d0 : d0 + g, start : start + m]
        for t in range(g):
            mode.moments.add(d0 + t, raw[t], cols, q[t])


def _copula_pearson(corr: F64, inputs: list[_Input]) -> F64:
    """The correlation of the values from that of their normal scores: rho for two normals,
    (6/pi) asin(rho/2) for two uniforms, rho sqrt(3/pi) for one of each."""
    kinds = np.array([u.kind == "uniform" for u in inputs])
    both = kinds[:, None] & kinds[None, :]
    one = kinds[:, None] ^ kinds[None, :]
    out = np.where(both, 6.0 / math.pi * np.arcsin(corr / 2.0), corr)
    out = np.where(one, corr * math.sqrt(3.0 / math.pi), out)
    np.fill_diagonal(out, 1.0)
    result: F64 = out
    return result


def _first_order(
    batch: Batch, inputs: list[_Input], corr: F64, methods: tuple[str, ...]
) -> dict[str, tuple[F64, F64]]:
    """Per method with gradients: the first-order shares (designs, k) and sd (designs,) of
    zeta, from d zeta / d x at the nominal aircraft."""
    sensitive = tuple(m for m in methods if m in SENSITIVE)
    if not sensitive or any(u.name not in GRADIENT_INPUTS for u in inputs):
        return {}
    wanted = [f"{m}.d.damping_ratio.{u.name}" for m in sensitive for u in inputs]
    sol = solve(batch.raw, batch.given, batch.imperial, sensitive, wanted, batch.hq,
                batch.standards)  # fmt: skip
    sd = np.stack([u.sd() for u in inputs], axis=1)  # (designs, k)
    pearson = _copula_pearson(corr, inputs)
    out: dict[str, tuple[F64, F64]] = {}
    for m in sensitive:
        grad = np.stack([sol.column(f"{m}.d.damping_ratio.{u.name}") for u in inputs], axis=1)
        gs = grad * sd
        with np.errstate(invalid="ignore", divide="ignore"):
            shares = gs**2 / (gs**2).sum(axis=1, keepdims=True)
            var = np.einsum("di,ij,dj->d", gs, pearson, gs)
            total = np.sqrt(np.where(var >= 0.0, var, np.nan))
        out[m] = (np.where(np.isfinite(shares), shares, np.nan), total)
    return out


def _quantiles(values: F64) -> tuple[F64, F64, F64, NDArray[np.int64]]:
    """Per design: the quantiles (designs, len(QUANTILES)), mean and sd of the finite values,
    and their number."""
    designs = values.shape[0]
    qs = np.full((designs, len(QUANTILES)), np.nan)
    mean, sd = np.full(designs, np.nan), np.full(designs, np.nan)
    count = np.zeros(designs, dtype=np.int64)
    for d in range(designs):
        v = values[d][np.isfinite(values[d])]
        count[d] = v.size
        if v.size:
            qs[d] = np.quantile(v, QUANTILES)
            mean[d] = v.mean()
            sd[d] = v.std(ddof=1) if v.size > 1 else np.nan
    return qs, mean, sd, count


_LEVEL_KEYS = ("1", "2", "3", "none")


def _scalar(x: Any) -> float | None:
    v = float(x)
    return v if math.isfinite(v) else None


def _answer(
    batch: Batch, inputs: list[_Input], corr: F64, methods: tuple[str, ...],
    gathered: tuple[dict[str, _Mode], NDArray[np.int64]], first: dict[str, tuple[F64, F64]],
    n: int, seed: int, single: bool,
) -> dict[str, Any]:  # fmt: skip
    modes, invalid = gathered
    names = [u.name for u in inputs]

    def out(a: F64) -> Any:  # a figure per design: one aircraft's as a float or None
        return _scalar(a[0]) if single else a

    def pair(lo: F64, hi: F64) -> Any:
        if single:
            a, b = _scalar(lo[0]), _scalar(hi[0])
            return None if a is None or b is None else [a, b]
        return np.stack([lo, hi], axis=1)

    def summary(key: str, mode: _Mode) -> dict[str, Any]:
        valid = mode.counts.sum(axis=1)
        with np.errstate(invalid="ignore", divide="ignore"):
            p = mode.counts / valid[:, None]
        res: dict[str, Any] = {
            "p_level": {L: out(p[:, j]) for j, L in enumerate(_LEVEL_KEYS)},
            "interval_95": {
                L: pair(*wilson(mode.counts[:, j], valid)) for j, L in enumerate(_LEVEL_KEYS)
            },
        }
        for store, (q, _) in zip(mode.values, mode.quantities, strict=True):
            qs, mean, sd, count = _quantiles(store)
            res[q] = {
                "quantiles": {f"{p_:g}": out(qs[:, j]) for j, p_ in enumerate(QUANTILES)},
                "mean": out(mean),
                "sd": out(sd),
                "samples": int(count[0]) if single else count,
            }
        shares = mode.moments.shares()
        res["drivers"] = {name: out(shares[:, j]) for j, name in enumerate(names)}
        method = key.partition(".")[0]
        fo = first.get(method) if key.endswith(".dutch_roll") else None
        res["first_order"] = (
            None
            if fo is None
            else {
                "drivers": {name: out(fo[0][:, j]) for j, name in enumerate(names)},
                "sd": out(fo[1]),
            }
        )
        return res

    answer: dict[str, Any] = {
        "samples": n,
        "seed": seed,
        "invalid_samples": int(invalid[0]) if single else invalid,
        "uncertain": {u.name: u.echo(0 if single else None) for u in inputs},
        "correlation": corr.tolist(),
        "interval": "wilson",
        "quantiles": list(QUANTILES),
        "methods": {m: {} for m in methods},
    }
    assert batch.hq is not None  # checked by _batch
    names_of_sets = [batch.standards[int(p)].name for p in batch.hq[:, 3].tolist()]
    answer["standard"] = names_of_sets[0] if single else names_of_sets
    if single:
        answer = {"name": batch.names[0], "units": batch.units[0], **answer}
    for key, mode in modes.items():
        if key.endswith(".dutch_roll"):
            answer["methods"][key.partition(".")[0]]["dutch_roll"] = summary(key, mode)
        else:
            answer[key] = summary(key, mode)
    answer["warnings"] = invalid_samples_warnings(invalid, n, single)
    return answer


def invalid_samples_warnings(
    invalid: NDArray[np.int64], n: int, single: bool
) -> list[dict[str, str]]:
    """The answer's warnings: ``invalid_samples`` when a design had any (``invalid``, per
    design, of ``n`` samples each), naming the worst design's count. The client joins a
    fleet's answers from several requests with it.

    Examples
    --------
    >>> import numpy as np
    >>> [w["code"] for w in invalid_samples_warnings(np.array([0, 3]), 100, False)]
    ['invalid_samples']
    """
    if not invalid.any():
        return []
    worst = int(invalid.max())
    return [{
        "code": "invalid_samples",
        "message": f"{worst} of {n} samples{'' if single else ' of a design'} failed the "
        "input checks (an input drawn outside its domain, such as a negative inertia) and "
        "are left out of every figure: the distributions are in effect truncated.",
    }]  # fmt: skip


def levels_of_samples(
    columns: Mapping[str, ArrayLike | None],
    units: str,
    handling_qualities: Mapping[str, Any],
    methods: Iterable[str] | str = DEFAULT_METHODS,
) -> dict[str, Any]:
    """P(Level) of given samples (columns of aircraft, a row a sample: measured data, another
    sampler's draws): per method the Dutch roll's ``{"p_level", "interval_95", "samples"}``,
    and the same of ``roll``, ``spiral``, ``roll_spiral``. A sample that fails the input checks
    raises, as :func:`drcore.evaluate_columns` does.

    Columns may be dask arrays (and numpy arrays of the same length, and scalars): each chunk of
    rows is then one task counting its Levels (on any dask scheduler), and the counts are
    summed; the answer is computed, not lazy.

    Examples
    --------
    >>> import numpy as np
    >>> from drcore import examples
    >>> jet = examples()["jet-transport"]
    >>> cols = {k: v for k, v in jet.items() if k not in ("name", "units", "derivatives")}
    >>> cols.update(jet["derivatives"], Cn_rbar=np.linspace(-0.4, -0.1, 5))
    >>> r = levels_of_samples(cols, "imperial", {"class": "III", "category": "B"}, ["exact"])
    >>> r["methods"]["exact"]["dutch_roll"]["p_level"]
    {'1': 0.6, '2': 0.4, '3': 0.0, 'none': 0.0}
    """
    chosen = check_methods(methods)
    if any(type(c).__module__.startswith("dask.") for c in columns.values()):
        counts = _dask_counts(columns, units, handling_qualities, chosen)
    else:
        counts = _level_counts(columns, units, handling_qualities, chosen)
    n = int(next(iter(counts.values())).sum())
    answer: dict[str, Any] = {"samples": n, "methods": {m: {} for m in chosen}}
    for key, count in counts.items():
        lo, hi = wilson(count, n)
        res = {
            "p_level": {L: _scalar(count[j] / n) for j, L in enumerate(_LEVEL_KEYS)},
            "interval_95": {L: [float(lo[j]), float(hi[j])] for j, L in enumerate(_LEVEL_KEYS)},
            "samples": n,
        }
        if key.endswith(".dutch_roll"):
            answer["methods"][key.partition(".")[0]]["dutch_roll"] = res
        else:
            answer[key] = res
    return answer


def _level_counts(
    columns: Mapping[str, Any], units: str, handling_qualities: Mapping[str, Any],
    methods: tuple[str, ...],
) -> dict[str, NDArray[np.int64]]:  # fmt: skip
    """Each mode's count of samples at Levels 1, 2, 3 and none."""
    batch = normalize(columns, units, handling_qualities=handling_qualities)
    gathered = _wanted(methods, MODES)
    outputs = [mode.level for mode in gathered.values()]
    sol = solve(batch.raw, batch.given, batch.imperial, methods, outputs, batch.hq,
                batch.standards)  # fmt: skip
    out: dict[str, NDArray[np.int64]] = {}
    for key, mode in gathered.items():
        level = sol.column(mode.level)
        counts = np.array([np.count_nonzero(level == L) for L in (1, 2, 3)], dtype=np.int64)
        out[key] = np.append(counts, batch.n - counts.sum())
    return out


def _dask_counts(
    columns: Mapping[str, Any], units: str, handling_qualities: Mapping[str, Any],
    methods: tuple[str, ...],
) -> dict[str, NDArray[np.int64]]:  # fmt: skip
    """:func:`_level_counts` of each chunk of dask columns, as dask tasks, summed."""
    from drcore import dask

    results = dask.map_chunks(_level_counts, columns, units, handling_qualities, methods)
    return {key: sum((r[key] for r in results), np.zeros(4, np.int64)) for key in results[0]}
