"""From a verdict to a design: the Level boundaries of one aircraft along each input.

:func:`requirements` answers, for each input and each mode, the input's value at which the
mode reaches the next better Level and the value at which it falls to the next worse one,
holding the others, with the requirement that binds there; and the smallest change of one
input that makes the Dutch roll Level 1.

Every number comes from the compiled kernel (:func:`drcore.kernel.solve`): the Levels, the
values and minima of MIL-F-8785C Tables VI-VIII at each point, and the exact gradients of zeta
and omega_n (SPEC section 9). This module only places the points: a coarse grid across the
input's plausible range (one kernel call for every input at once), then a bracketed Newton
iteration on each boundary's margin (one kernel call per iteration for every boundary at once).
The requirement set (:mod:`drcore.standards`, the aircraft's or MIL-F-8785C) is read only through
the kernel's outputs named in :func:`_hq_outputs` and read by :func:`_margins`, and, in
:func:`_increment_from`, its table's cell saying where the zeta omega_n increment starts
(beyond it the margin's slope is unknown): the one place that knows the table's layout.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from drcore.errors import InputError
from drcore.evaluate import _check_parameters as check_parameters
from drcore.input_table import RAW, SENSITIVITY, STABILITY, by_name
from drcore.inputs import Aircraft, Batch, normalize
from drcore.kernel import Solution, solve
from drcore.outputs import SENSITIVE, check_methods
from drcore.physics import handling
from drcore.standards import RequirementSet, requirement_set

__all__ = [
    "DEFAULT_METHODS",
    "DEFAULT_PARAMETERS",
    "GOVERNING",
    "GRID",
    "MODES",
    "PARAMETERS",
    "RTOL",
    "requirements",
]

F64 = NDArray[np.float64]

PARAMETERS = tuple(p for p in SENSITIVITY if by_name(p).plausible is not None)
"""The inputs whose boundaries can be found: those with a plausible range (the range searched)."""
DEFAULT_PARAMETERS = (*STABILITY, "ixx", "izz")
"""The nine stability derivatives and the two moments of inertia."""
DEFAULT_METHODS = ("exact", "improved")
"""The methods with exact gradients (Newton's steps); traditional and full are searched by
the secant steps alone."""
MODES = ("dutch_roll", "roll", "spiral")
GOVERNING = ("zeta", "zeta_omega_n", "omega_n", "roll_time_constant", "spiral_time_to_double",
             "mode_change")  # fmt: skip
"""The names of the requirements that can bind at a boundary: Table VI's minimum zeta, the
minimum zeta omega_n (as the zeta it requires), the minimum omega_n; Table VII's maximum roll
time constant; Table VIII's minimum spiral time to double (each reached: the quantity is on
its minimum there); and ``mode_change``, where the Level changes by a jump because the mode
changes its kind (the Dutch roll no longer oscillatory, the roll and spiral merged into a
coupled oscillation) or the roots their names (the roll and the spiral, the Dutch roll and a
coupled roll-spiral pair exchanged by the identification, SPEC section 2)."""
JUMP = 1e-6
"""A margin that changes by more than this across a converged bracket jumps there (a
continuous one changes by its slope times the tolerance, some 1e-9)."""
GRID = 64
"""Points of the coarse grid across each input's plausible range (evenly, or evenly in the
logarithm for a positive input, whose range spans decades)."""
RTOL = 1e-9
"""A boundary is found to within RTOL relative (or RTOL times the range's width near zero)."""
MAX_ITERATIONS = 40
"""Kernel calls of the refinement at most (sections alone narrow a grid cell 16^20 times)."""
SECTIONS = 15
"""Points placed across a bracket at once where Newton's and the secant's steps fail (a
kernel call costs about as much for 15 rows as for one)."""
_G_ZETA, _G_ZW, _G_WN, _G_ROLL, _G_SPIRAL, _G_MODE = range(6)
_TIE = 1e-12  # relative: the zeta_omega_n / omega_n term is the required zeta (not a tie)


def _hq_outputs(methods: tuple[str, ...]) -> list[str]:
    """The kernel outputs the margins read: Table VI's values and minima per method, and the
    exact solver's roll and spiral against Tables VII and VIII."""
    out: list[str] = []
    for m in methods:
        out += [f"{m}.hq.level", f"{m}.oscillatory", f"{m}.hq.damping_ratio.value",
                f"{m}.hq.natural_frequency.value", f"{m}.hq.omega_n2_phi_beta"]  # fmt: skip
        for q in ("damping_ratio", "zeta_omega_n", "natural_frequency"):
            out += [f"{m}.hq.{q}.min{k}" for k in (1, 2, 3)]
    for mode, value in (("roll", "time_constant_s"), ("spiral", "time_to_double_s")):
        out += [f"other.hq.{mode}.level", f"other.hq.{mode}.{value}"]
        out += [f"other.hq.{mode}.limit{k}" for k in (1, 2, 3)]
    return out


@dataclass(frozen=True, slots=True)
class _Points:
    """The kernel's verdict at N points: per key (a method's Dutch roll, then roll, spiral)
    the Level (NaN: none), and per key and Level the margin (> 0 where met; NaN where it does
    not exist), its slope along the point's input (NaN where unknown) and the governing
    requirement's code; and whether the mode is one the tables rate (an oscillatory Dutch
    roll; a roll or spiral that is not part of a coupled oscillation)."""

    level: F64  # (K, N)
    margin: F64  # (K, 3, N)
    slope: F64  # (K, 3, N)
    governing: NDArray[np.int64]  # (K, 3, N)
    rated: NDArray[np.bool_]  # (K, N)


def _margins(sol: Solution, methods: tuple[str, ...], params: tuple[str, ...],
             param_of_row: NDArray[np.int64], keys: frozenset[int] | None,
             slopes: bool, increment_from: float) -> _Points:  # fmt: skip
    """Each Level's margin at each point, from the kernel's values and minima.

    Dutch roll: min(zeta - required zeta, omega_n / min omega_n - 1), Level L met iff both are
    >= 0 (as the kernel decides); roll: the maximum time constant less tau_R (s); spiral:
    1 / the minimum time to double less 1 / its time to double (taken as 0 where it
    converges, which meets every Level).
    Only ``keys`` (default all) are read; the others' are NaN, as the slopes without
    ``slopes`` (and where omega_n^2 |phi/beta| exceeds ``increment_from``)."""
    n = param_of_row.size
    nk = len(methods) + 2
    level = np.full((nk, n), np.nan)
    margin = np.full((nk, 3, n), np.nan)
    slope = np.full((nk, 3, n), np.nan)
    gov = np.zeros((nk, 3, n), dtype=np.int64)
    rated = np.zeros((nk, n), dtype=np.bool_)
    col = sol.column
    used = [j for j in np.unique(param_of_row).tolist() if j >= 0]
    for k, m in enumerate(methods):
        if keys is not None and k not in keys:
            continue
        level[k] = col(f"{m}.hq.level")
        rated[k] = col(f"{m}.oscillatory") > 0.5
        z, w = col(f"{m}.hq.damping_ratio.value"), col(f"{m}.hq.natural_frequency.value")
        incremented = col(f"{m}.hq.omega_n2_phi_beta") > increment_from
        if slopes and m in SENSITIVE:  # each row's gradient along its own input
            dz, dw = np.full(n, np.nan), np.full(n, np.nan)
            for j in used:
                rows = param_of_row == j
                dz[rows] = col(f"{m}.d.damping_ratio.{params[j]}")[rows]
                dw[rows] = col(f"{m}.d.natural_frequency_rad_s.{params[j]}")[rows]
        else:
            dz = dw = np.full(n, np.nan)
        for j in range(3):
            zr, zw = col(f"{m}.hq.damping_ratio.min{j + 1}"), col(f"{m}.hq.zeta_omega_n.min{j + 1}")
            wm = col(f"{m}.hq.natural_frequency.min{j + 1}")
            with np.errstate(invalid="ignore", divide="ignore"):
                cz, cw = z - zr, w / wm - 1.0
                by_zw = (zw > 0.0) & (np.abs(zw / w - zr) <= _TIE * zr)
                zeta_binds = cz <= cw
                margin[k, j] = np.where(zeta_binds, cz, cw)
                # d(required zeta)/dx = -zw/w^2 dw/dx where zw/w is it and zw is constant
                # (no increment: the increment's |phi/beta| has no gradient here).
                dzr = np.where(by_zw, np.where(incremented, np.nan, -zw / (w * w) * dw), 0.0)
                slope[k, j] = np.where(zeta_binds, dz - dzr, dw / wm)
            gov[k, j] = np.where(zeta_binds, np.where(by_zw, _G_ZW, _G_ZETA), _G_WN)
    for k, (mode, value, g) in enumerate(
        (("roll", "time_constant_s", _G_ROLL), ("spiral", "time_to_double_s", _G_SPIRAL)),
        start=len(methods),
    ):
        if keys is not None and k not in keys:
            continue
        level[k] = col(f"other.hq.{mode}.level")
        v = col(f"other.hq.{mode}.{value}")
        for j in range(3):
            limit = col(f"other.hq.{mode}.limit{j + 1}")
            if mode == "roll":
                margin[k, j] = limit - v
            else:  # a convergent spiral (no time to double) meets every Level
                with np.errstate(divide="ignore", invalid="ignore"):
                    inv = np.where(np.isfinite(v), 1.0 / v, np.where(level[k] == 1.0, 0.0, np.nan))
                    margin[k, j] = 1.0 / limit - inv
            gov[k, j] = g
    bad = sol.status != 0  # a point the kernel refused meets no Level
    level[:, bad] = np.nan
    margin[:, :, bad] = np.nan
    gov[np.isnan(margin)] = _G_MODE
    rated[len(methods) :] = np.isfinite(margin[len(methods) :, 0])
    rated[:, bad] = False
    return _Points(level, margin, slope, gov, rated)


@dataclass(slots=True)
class _Search:
    """The aircraft's row, and how to place a value of each input in it."""

    batch: Batch
    methods: tuple[str, ...]  # the reported methods, whose Dutch roll is searched
    solved: tuple[str, ...]  # and exact among them, for the roll and spiral
    params: tuple[str, ...]
    calls: int = 0
    wanted: list[str] = field(default_factory=list)
    standard: RequirementSet = field(default_factory=requirement_set)
    inc_from: float = float("nan")  # set from the table in __post_init__

    def __post_init__(self) -> None:
        self.wanted = _hq_outputs(self.methods)
        assert self.batch.hq is not None
        if self.batch.standards:
            self.standard = self.batch.standards[int(self.batch.hq[0, 3])]
        self.inc_from = self.increment_from()

    def increment_from(self) -> float:
        """omega_n^2 |phi/beta| (rad/s)^2 beyond which the aircraft's requirement set raises
        the minimum zeta omega_n: its table's cell (the one reading of the table's layout,
        :mod:`drcore.physics.handling`)."""
        cls, cat, phase = (int(c) for c in self.batch.hq[0, :3])  # type: ignore[index]
        row = handling.combination(cls, cat, phase)
        return float(self.standard.table[row, handling.RQ_INC_FROM])

    def points(self, param: NDArray[np.int64], values: F64,
               keys: frozenset[int] | None = None, slopes: bool = False) -> _Points:  # fmt: skip
        """One kernel call: the aircraft with input ``params[param[i]]`` at ``values[i]`` (as
        it is where ``param[i]`` is -1); the verdicts of ``keys`` only (default all), and with
        ``slopes`` the gradients of the methods that have them, along these points' inputs
        only (they cost the most: 6.4 ms for 350 points with all eleven, 1.4 ms without)."""
        n = values.size
        raw = np.repeat(self.batch.raw[:1], n, axis=0)
        given = np.repeat(self.batch.given[:1], n, axis=0)
        for j, p in enumerate(self.params):
            rows = param == j
            if not rows.any():
                continue
            k = RAW.index(p)
            raw[rows, k] = values[rows]
            given[rows, k] = True
            pair = by_name(p).pair
            if pair is not None:  # the other of an exactly-one choice, not given with it
                raw[rows, RAW.index(pair)] = np.nan
                given[rows, RAW.index(pair)] = False
        assert self.batch.hq is not None
        hq = np.repeat(self.batch.hq[:1], n, axis=0)
        wanted = self.wanted
        if slopes:
            used = [self.params[j] for j in np.unique(param).tolist() if j >= 0]
            wanted = wanted + [
                f"{m}.d.{q}.{p}" for k, m in enumerate(self.methods)
                if m in SENSITIVE and (keys is None or k in keys)
                for q in ("damping_ratio", "natural_frequency_rad_s") for p in used
            ]  # fmt: skip
        sol = solve(raw, given, np.repeat(self.batch.imperial[:1], n), self.solved, wanted,
                    hq=hq, standards=self.batch.standards)  # fmt: skip
        self.calls += 1
        return _margins(sol, self.methods, self.params, param, keys, slopes, self.inc_from)


def _met(level: F64, target: NDArray[np.int64]) -> NDArray[np.bool_]:
    """Whether each point meets Level ``target`` (1-3): its Level is that or better."""
    with np.errstate(invalid="ignore"):
        return np.isfinite(level) & (level <= target)


def _pick(pts: _Points, key: NDArray[np.int64], target: NDArray[np.int64],
          rows: NDArray[np.int64]) -> tuple[F64, F64]:  # fmt: skip
    """The margin and slope of points ``rows``, each for its own key and target Level."""
    return pts.margin[key, target - 1, rows], pts.slope[key, target - 1, rows]


@dataclass(frozen=True, slots=True)
class _Brackets:
    """Boundaries to find, one per entry: along input ``param`` between ``a`` (on the side
    of the aircraft's value: its membership of Level ``target`` of mode ``key``) and ``b``
    (the other), whose verdicts are rows ``rows_a`` and ``rows_b`` of the grid's call;
    ``floor`` the scale of the tolerance near zero; ``task`` the boundary it may be."""

    param: NDArray[np.int64]
    key: NDArray[np.int64]
    target: NDArray[np.int64]
    a: F64
    b: F64
    rows_a: NDArray[np.int64]
    rows_b: NDArray[np.int64]
    floor: F64
    task: NDArray[np.int64]


def _refine(search: _Search, br: _Brackets, ends: _Points) -> tuple[F64, F64, NDArray[np.int64]]:
    """Each bracket narrowed to RTOL, all brackets in one kernel call a step; the final b
    (on the far side) and the Level and governing requirement there.

    A step is Newton's from the end whose slope is known and whose margin is the smaller, where
    it stays inside; else the secant's, where both margins are known; else, and whenever the
    last step halved neither the bracket nor the step (a jump in the margin: a mode that
    appears or vanishes, or a poor secant), :data:`SECTIONS` points across it at once. A step
    shorter than the tolerance is made the tolerance, toward the other end, so that the bracket
    closes from both sides.
    """
    param, key, target, floor = br.param, br.key, br.target, br.floor
    a, b, rows_a, rows_b = br.a.copy(), br.b.copy(), br.rows_a, br.rows_b
    fa, sa = (x.copy() for x in _pick(ends, key, target, rows_a))
    fb, sb = (x.copy() for x in _pick(ends, key, target, rows_b))
    b_level = ends.level[key, rows_b].copy()
    b_gov = ends.governing[key, target - 1, rows_b].copy()
    a_met = _met(ends.level[key, rows_a], target)
    a_rated, b_rated = ends.rated[key, rows_a].copy(), ends.rated[key, rows_b].copy()
    # The latest point of each bracket (Newton's origin) and the one before (the secant's).
    cur_a = np.abs(fa) <= np.abs(fb)  # whether the latest point is the end a
    cx, cf, cs = np.where(cur_a, a, b), np.where(cur_a, fa, fb), np.where(cur_a, sa, sb)
    px, pf = np.where(cur_a, b, a), np.where(cur_a, fb, fa)
    width0 = np.full(a.size, np.inf)
    step0 = np.full(a.size, np.inf)

    def tolerance(i: NDArray[np.int64]) -> F64:
        return RTOL * np.maximum(np.maximum(np.abs(a[i]), np.abs(b[i])), floor[i])

    active = np.abs(b - a) > tolerance(np.arange(a.size))
    for _ in range(MAX_ITERATIONS):
        if not active.any():
            break
        i = np.flatnonzero(active)
        tol, ai, bi = tolerance(i), a[i], b[i]
        lo, hi = np.minimum(ai, bi), np.maximum(ai, bi)
        with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
            newton = cx[i] - cf[i] / cs[i]
            secant = cx[i] - cf[i] * (cx[i] - px[i]) / (cf[i] - pf[i])
            falsi = bi - fb[i] * (bi - ai) / (fb[i] - fa[i])

        ok_n, ok_s, ok_f = (np.isfinite(x) & (x > lo) & (x < hi) for x in (newton, secant, falsi))
        x = np.where(ok_n, newton, np.where(ok_s, secant, falsi))
        inside = ok_n | ok_s | ok_f
        other = np.where(cur_a[i], bi, ai)
        short = np.abs(x - cx[i]) < tol
        x = np.where(short, cx[i] + 0.9 * tol * np.sign(other - cx[i]), x)
        x = np.minimum(np.maximum(x, lo + 0.5 * tol), hi - 0.5 * tol)
        # Slow: neither the bracket nor the step has halved since the last step (Newton's
        # and the secant's converging steps shrink while the bracket's far end stays).
        step = np.abs(x - cx[i])
        slow = (np.abs(bi - ai) > 0.5 * width0[i]) & (step > 0.5 * step0[i])
        sections = ~inside | slow
        width0[i], step0[i] = np.abs(bi - ai), np.where(sections, np.inf, step)
        # The points of each bracket, in order from a to b: one, or SECTIONS evenly.
        m = np.where(sections, SECTIONS, 1)
        start = np.concatenate([[0], np.cumsum(m)[:-1]])
        owner = np.repeat(np.arange(i.size), m)
        pos = np.arange(owner.size) - start[owner]
        t = (pos + 1.0) / (SECTIONS + 1.0)
        xs = np.where(sections[owner], ai[owner] + (bi - ai)[owner] * t, x[owner])
        pts = search.points(param[i][owner], xs, frozenset(np.unique(key[i]).tolist()), True)
        rows = np.arange(owner.size)
        kk, tt = key[i][owner], target[i][owner]
        met = _met(pts.level[kk, rows], tt)
        f, s = _pick(pts, kk, tt, rows)
        # Each bracket's first point across (it becomes b; the one before it, a), or, where
        # none is across, its last point becomes a.
        across = np.where(met != a_met[i][owner], pos, SECTIONS + 1)
        first = np.full(i.size, SECTIONS + 1)
        np.minimum.at(first, owner, across)
        crossed = first <= SECTIONS
        new_b = start + np.minimum(first, m - 1)
        new_a = np.where(crossed, start + first - 1, start + m - 1)
        moved_a = ~crossed | (first > 0)
        ib, rb = i[crossed], new_b[crossed]
        b[ib], fb[ib], sb[ib] = xs[rb], f[rb], s[rb]
        b_level[ib] = pts.level[kk[rb], rb]
        b_gov[ib] = pts.governing[kk[rb], tt[rb] - 1, rb]
        b_rated[ib] = pts.rated[kk[rb], rb]
        ia, ra = i[moved_a], new_a[moved_a]
        a[ia], fa[ia], sa[ia] = xs[ra], f[ra], s[ra]
        a_rated[ia] = pts.rated[kk[ra], ra]
        # The latest point: the one step's, or after sections the nearer end to the root.
        px[i], pf[i] = cx[i], cf[i]
        one = ~sections
        cx[i[one]], cf[i[one]], cs[i[one]] = xs[start[one]], f[start[one]], s[start[one]]
        cur_a[i[one]] = ~crossed[one]
        j = i[sections]
        near_a = np.abs(fa[j]) <= np.abs(fb[j])
        cur_a[j] = near_a
        cx[j] = np.where(near_a, a[j], b[j])
        cf[j] = np.where(near_a, fa[j], fb[j])
        cs[j] = np.where(near_a, sa[j], sb[j])
        px[j], pf[j] = np.where(near_a, b[j], a[j]), np.where(near_a, fb[j], fa[j])
        active[i] = np.abs(b[i] - a[i]) > tolerance(i)
    # Where the mode changes its kind across the boundary, or the margin jumps, that governs.
    with np.errstate(invalid="ignore"):
        jump = ~(np.abs(fb - fa) <= JUMP) | (a_rated != b_rated)
    return b, b_level, np.where(jump, _G_MODE, b_gov)


def _grid(p: str, x0: float, imperial: bool) -> tuple[F64, float, float]:
    spec = by_name(p)
    assert spec.plausible is not None
    lo, hi = spec.plausible[0 if imperial else 1]
    lo, hi = min(lo, x0), max(hi, x0)
    spaced = np.geomspace if spec.domain == "positive" else np.linspace
    return spaced(lo, hi, GRID), lo, hi


def _check_parameters(parameters: Iterable[str] | None) -> tuple[str, ...]:
    return check_parameters(parameters, PARAMETERS, DEFAULT_PARAMETERS)


def _distance(param: str, x: float, x0: float) -> float:
    """How far ``x`` is from the aircraft's ``x0``: in ratio for a positive input (searched in
    the logarithm), in difference for the others."""
    if by_name(param).domain == "positive":
        return abs(float(np.log(x / x0)))
    return abs(x - x0)


def _level(x: float) -> int | None:
    return int(x) if np.isfinite(x) else None


def _brackets(tasks: list[tuple[int, int, int]], grids: list[tuple[F64, float, float]],
              x0: F64, pts: _Points, now: F64, params: tuple[str, ...]) -> _Brackets:  # fmt: skip
    """Each task's brackets from the grid: the first change of membership on either side of
    the aircraft's value, its near end the last grid point (or the value itself) still on the
    value's side."""
    cols: dict[str, list[Any]] = {f: [] for f in _Brackets.__slots__}
    for n_task, (k, j, t) in enumerate(tasks):
        g, lo, hi = grids[j]
        first = 1 + j * GRID
        inside0 = bool(_met(now[k : k + 1], np.array([t]))[0])
        changed = _met(pts.level[k, first : first + GRID], np.full(GRID, t)) != inside0
        above = np.flatnonzero(changed & (g > x0[j]))
        below = np.flatnonzero(changed & (g < x0[j]))
        for far, step in ((above[:1], -1), (below[-1:], 1)):
            if not far.size:
                continue
            f_i, n_i = int(far[0]), int(far[0]) + step
            on_side = 0 <= n_i < GRID and (g[n_i] - x0[j]) * (g[f_i] - x0[j]) > 0
            positive = by_name(params[j]).domain == "positive"
            for name, v in (
                ("param", j), ("key", k), ("target", t),
                ("a", float(g[n_i]) if on_side else float(x0[j])), ("b", float(g[f_i])),
                ("rows_a", first + n_i if on_side else 0), ("rows_b", first + f_i),
                ("floor", 0.0 if positive else 1e-3 * (hi - lo)), ("task", n_task),
            ):  # fmt: skip
                cols[name].append(v)
    ints = ("param", "key", "target", "rows_a", "rows_b", "task")
    arrays: dict[str, Any] = {
        f: np.array(v, dtype=np.int64 if f in ints else np.float64) for f, v in cols.items()
    }
    return _Brackets(**arrays)


def requirements(
    aircraft: Aircraft | Mapping[str, Any],
    handling_qualities: Mapping[str, Any] | None,
    parameters: Iterable[str] | None = None,
    methods: Iterable[str] | str = DEFAULT_METHODS,
) -> dict[str, Any]:
    """The Level boundaries of one aircraft along each input, holding the others.

    For each input, method and mode: the current value and Level; ``better``, the input's
    value nearest the current one (either direction; in ratio for a positive input, in
    difference for a derivative; within the input's plausible range for the aircraft's units,
    widened to the current value) at which the mode reaches a better Level, with that Level
    and the requirement that binds there (:data:`GOVERNING`); ``worse``, the same for a worse
    Level than the current one; None where no value in the range does. ``smallest_change``:
    of the inputs searched, the one whose Level-1 value of the Dutch roll is the smallest
    relative change from its current value (an input at 0 has none), None when the Dutch roll
    is Level 1 or no input reaches it.

    Found by a grid of :data:`GRID` values per input (all in one kernel call), then Newton's
    method on each boundary's margin with the exact gradients (SPEC section 9), bracketed, to
    :data:`RTOL` (all boundaries in one kernel call a step): each value returned is on the far
    side of its boundary, so that the aircraft evaluated at it has the Level stated. A window
    of another Level narrower than a grid cell may be stepped over. Body-axis inertias are
    searched as the stability-axis values the kernel uses.

    Parameters
    ----------
    aircraft : Aircraft or mapping
        One aircraft (the contract's request shape).
    handling_qualities : mapping or None
        MIL-F-8785C ``{"class", "category", "flight_phase"}``; None: the aircraft's own
        (one of them is required).
    parameters : iterable of str, optional
        Inputs among :data:`PARAMETERS`; default :data:`DEFAULT_PARAMETERS` (the nine
        stability derivatives, ``ixx``, ``izz``).
    methods : iterable of str
        Methods whose Dutch roll is searched; default ``("exact", "improved")``. The roll and
        spiral are the exact solver's, whatever the methods.

    Returns
    -------
    dict
        ``name``, ``units``, ``standard``, ``parameters``, ``methods``: ``{method:
        {"dutch_roll": {input: entry}, "smallest_change": {"input", "from", "to",
        "relative_change", "level"} | None}}``, ``roll`` and ``spiral``: ``{input: entry}``,
        an entry ``{"value", "level", "better": {"value", "level", "governing"} | None,
        "worse": ...}`` (a Level None: none met), and ``kernel_calls``.

    Raises
    ------
    InputError
        A bad aircraft, no handling qualities, an unknown input or method.

    Examples
    --------
    >>> import drcore
    >>> jet = drcore.examples()["jet-transport"]
    >>> r = drcore.requirements(jet, {"class": "III", "category": "B"}, ["Cn_rbar"])
    >>> e = r["methods"]["exact"]["dutch_roll"]["Cn_rbar"]
    >>> e["level"], e["better"]["level"], e["better"]["governing"], round(e["better"]["value"], 5)
    (2, 1, 'zeta_omega_n', -0.22249)
    """
    reported = check_methods(methods)
    params = _check_parameters(parameters)
    own = (
        aircraft.get("handling_qualities") if isinstance(aircraft, Mapping)
        else getattr(aircraft, "handling_qualities", None)
    )  # fmt: skip
    if handling_qualities is None and own is None:
        raise InputError("handling_qualities", "MIL-F-8785C class and category", "none")
    if not isinstance(aircraft, Aircraft | Mapping):
        raise InputError("aircraft", "an aircraft", type(aircraft).__name__)
    batch = normalize([aircraft], handling_qualities=handling_qualities)
    solved = check_methods(("exact", *reported))
    search = _Search(batch, reported, solved, params)
    imperial = bool(batch.imperial[0])
    x0 = np.array([float(batch.raw[0, RAW.index(p)]) for p in params])
    for p, x in zip(params, x0.tolist(), strict=True):
        if not np.isfinite(x):  # the other of its pair given (mass for weight, altitude ...)
            raise InputError("parameters", "inputs the aircraft gives", repr(p))
    grids = [_grid(p, float(x0[j]), imperial) for j, p in enumerate(params)]
    # One call: the aircraft as it is (no input changed: -1), then every input's grid.
    param = np.concatenate([[-1], *[np.full(GRID, j) for j in range(len(params))]])
    values = np.concatenate([[np.nan], *[g for g, _, _ in grids]])
    pts = search.points(param.astype(np.int64), values)
    keys = pts.level.shape[0]
    now = pts.level[:, 0]
    # The boundaries to find: per key and input, the Level whose set the point leaves or
    # enters (worse: its own; better: the next; Level 1 for the smallest change).
    tasks: list[tuple[int, int, int]] = []  # (key, input, target Level)
    for k in range(keys):
        c = now[k]
        targets = set()
        if np.isfinite(c):
            targets.add(int(c))  # worse: leaving Level c
            if c > 1:
                targets.add(int(c) - 1)
        else:
            targets.add(3)
        if k < len(reported) and c != 1.0:
            targets.add(1)
        tasks += [(k, j, t) for j in range(len(params)) for t in sorted(targets)]
    br = _brackets(tasks, grids, x0, pts, now, params)
    b, b_level, b_gov = _refine(search, br, pts)
    found: dict[tuple[int, int, int], dict[str, Any]] = {}
    for r, n_task in enumerate(br.task.tolist()):
        k, j, t = tasks[n_task]
        dist = _distance(params[j], float(b[r]), float(x0[j]))
        best = found.get((k, j, t))
        if best is not None and best["distance"] <= dist:
            continue
        # The Level at the boundary's far side, and the requirement that binds there: the
        # one of the Level entered or left (its minimum is what is crossed).
        found[(k, j, t)] = {"distance": dist, "value": float(b[r]),
                            "level": _level(float(b_level[r])),
                            "governing": GOVERNING[int(b_gov[r])]}  # fmt: skip

    def entry(k: int, j: int) -> dict[str, Any]:
        c = now[k]
        better = found.get((k, j, int(c) - 1 if np.isfinite(c) else 3))
        worse = found.get((k, j, int(c))) if np.isfinite(c) else None
        if np.isfinite(c) and c == 1.0:
            better = None
        return {
            "value": float(x0[j]),
            "level": _level(float(c)),
            "better": None if better is None else _strip(better),
            "worse": None if worse is None else _strip(worse),
        }

    out_methods: dict[str, Any] = {}
    for k, m in enumerate(reported):
        smallest = None
        if now[k] != 1.0:
            cands = []
            for j, p in enumerate(params):
                hit = found.get((k, j, 1))
                if hit is not None and x0[j] != 0.0:
                    cands.append((abs(hit["value"] - x0[j]) / abs(x0[j]), p, j, hit))
            if cands:
                rel, p, j, hit = min(cands, key=lambda c: c[0])
                smallest = {"input": p, "from": float(x0[j]), "to": hit["value"],
                            "relative_change": float(rel), "level": hit["level"]}  # fmt: skip
        out_methods[m] = {
            "dutch_roll": {p: entry(k, j) for j, p in enumerate(params)},
            "smallest_change": smallest,
        }
    nm = len(reported)
    return {
        "name": batch.names[0],
        "units": batch.units[0],
        "standard": search.standard.name,
        "parameters": list(params),
        "methods": out_methods,
        "roll": {p: entry(nm, j) for j, p in enumerate(params)},
        "spiral": {p: entry(nm + 1, j) for j, p in enumerate(params)},
        "kernel_calls": search.calls,
    }


def _strip(found: dict[str, Any]) -> dict[str, Any]:
    return {"value": found["value"], "level": found["level"], "governing": found["governing"]}
