"""The yaw damper (SPEC section 10): the closed loop at a gain, the smallest gain that meets a
target, and the root locus, for one aircraft (:func:`yaw_damper`) or a fleet of them in columns
(:func:`yaw_damper_columns`), on one path.

Every number is computed by the compiled per-aircraft functions of
:mod:`drcore.physics.yaw_damper`, each pass one compiled loop over the aircraft; between the
passes, one stacked ``numpy.linalg.eigvals`` call gives the roots of every matrix the pass built:
every aircraft's open loop and its loop closed at each gain of the scan; then the bisection,
one compiled loop with Newton's roots, and LAPACK's stacked for the steps Newton does not settle;
then every root at the gain found. One aircraft is N = 1 of the same passes.
"""

from __future__ import annotations

import contextlib
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from drcore.errors import InputError
from drcore.inputs import Aircraft, Batch, add_failed_checks, normalize
from drcore.physics import handling
from drcore.physics import yaw_damper as yd
from drcore.physics.checks import CN_DR as _CN_DR

__all__ = ["DEFAULT_GAIN_RANGE", "yaw_damper", "yaw_damper_columns"]

DEFAULT_GAIN_RANGE = (0.0, yd.K_MAX)
"""[0, K_max] (rad of rudder per rad/s of yaw rate): :data:`drcore.physics.yaw_damper.K_MAX`."""
MODELS = ("exact", "full")
F = {name: j for j, name in enumerate(yd.F_NAMES)}
Z = {name: j for j, name in enumerate(yd.Z_NAMES)}

F64 = NDArray[np.float64]
C128 = NDArray[np.complex128]


def _eigvals(mats: F64, order: NDArray[np.int64]) -> C128:
    """The roots of each matrix of ``mats`` (..., 5, 5) of order ``order`` (4 or 5; the rest of
    the 5x5 unused), in one stacked LAPACK call per order; NaN past the order and for a matrix
    that is not finite or that LAPACK fails on."""
    out = np.full(mats.shape[:-1], complex(np.nan, np.nan))
    for n in (4, 5):
        sel = order == n
        if not sel.any():
            continue
        a = np.ascontiguousarray(mats[sel][..., :n, :n])
        with np.errstate(all="ignore"):
            finite = np.isfinite(a).all(axis=(-2, -1))
            a[~finite] = np.eye(n)
            try:
                w = np.linalg.eigvals(a)
            except np.linalg.LinAlgError:
                w = np.full(a.shape[:-1], complex(np.nan, np.nan))
                for t in range(a.shape[0]):  # only when LAPACK failed on some matrix
                    with contextlib.suppress(np.linalg.LinAlgError):
                        w[t] = np.linalg.eigvals(a[t])
        w = np.asarray(w, dtype=np.complex128)
        w[~finite] = np.nan
        block = out[sel]
        block[:, :n] = w
        out[sel] = block
    return out


@dataclass(frozen=True, slots=True)
class _Solved:
    status: NDArray[np.int64]
    gains: F64
    named: C128
    zeta: F64
    wn: F64
    fout: F64
    zout: C128
    f_open: F64
    z_open: C128
    hit: NDArray[np.int64]
    washout_hit: NDArray[np.int64]


def _scan(
    batch: Batch, full: bool, tau: F64, gains: F64, extra: F64, kind: int, value: float,
    codes: F64,
) -> tuple[Any, ...]:  # fmt: skip
    """:func:`~drcore.physics.yaw_damper.build`, LAPACK, :func:`~...scan` and the bisection."""
    n, m = gains.shape
    a4 = np.empty((n, 4, 4))
    b = np.empty((n, 4))
    status = np.empty(n, dtype=np.int64)
    mats = np.empty((n, m + 2, 5, 5))
    yd.build(batch.raw, batch.given, batch.imperial, full, tau, gains, extra, a4, b, status, mats)
    order = np.where(tau > 0.0, 5, 4)[:, None].repeat(m + 2, axis=1)
    order[:, 0] = 4
    w = _eigvals(mats, order)
    del mats
    opened = np.full((n, 5), complex(np.nan, np.nan))
    named = np.full((n, m, 5), complex(np.nan, np.nan))
    zeta, wn, phib = (np.full((n, m), np.nan) for _ in range(3))
    hit = np.empty(n, dtype=np.int64)
    final = np.empty((n, 5), dtype=np.complex128)
    k_final = np.empty(n)
    lo, hi = np.empty((n, 5), dtype=np.complex128), np.empty((n, 5), dtype=np.complex128)
    k_lo, k_hi = np.empty(n), np.empty(n)
    active = np.empty(n, dtype=np.bool_)
    yd.scan(batch.raw, batch.given, batch.imperial, full, tau, gains, extra, kind, value, codes,
            a4, b, status, w, opened, named, zeta, wn, phib, hit, final, k_final, lo, hi, k_lo,
            k_hi, active)  # fmt: skip
    bisected = np.flatnonzero(active).astype(np.int64)
    need = np.zeros(n, dtype=np.bool_)
    while active.any():
        # Every aircraft's bisection in one compiled loop; a step its Newton does not settle
        # is LAPACK's, stacked, and the loop goes on.
        rows = np.flatnonzero(active).astype(np.int64)
        yd.bisect_all(rows, a4, b, tau, kind, value, codes, lo, hi, k_lo, k_hi, active, final,
                      k_final, need)  # fmt: skip
        rows = np.flatnonzero(need & active).astype(np.int64)
        if rows.size:
            mid = np.empty((rows.size, 5, 5))
            yd.midpoints(rows, a4, b, tau, k_lo, k_hi, mid)
            wm = _eigvals(mid, np.where(tau[rows] > 0.0, 5, 4))
            yd.bisect(rows, a4, b, tau, kind, value, codes, wm, lo, hi, k_lo, k_hi, active,
                      final, k_final)  # fmt: skip
    if bisected.size:  # every root at the gain found, LAPACK's, named
        at = np.empty((bisected.size, 5, 5))
        yd.midpoints(bisected, a4, b, tau, k_final, k_final, at)
        yd.rename(bisected, tau, _eigvals(at, np.where(tau[bisected] > 0.0, 5, 4)), hi, final)
    return status, a4, b, opened, named, zeta, wn, hit, final, k_final


def _solve(
    batch: Batch, full: bool, tau: F64, gain: F64 | None, kind: int, value: float,
    lo: F64, hi: F64, points: int,
) -> _Solved:  # fmt: skip
    n = batch.n
    codes = _requirement_rows(batch)
    gains = lo[:, None] + (hi - lo)[:, None] * np.linspace(0.0, 1.0, points)[None, :]
    extra = np.full(n, -1.0) if gain is None else gain
    status, a4, b, opened, named, zeta, wn, hit, final, k_final = _scan(
        batch, full, tau, gains, extra, kind, value, codes
    )
    # A target missed with a washout: the same scan without it says whether the washout is
    # what limits the damper.
    washout_hit = np.full(n, -1, dtype=np.int64)
    missed = (hit < 0) & (tau > 0.0) & (status == 0) & (kind > 0)
    again = np.flatnonzero(missed)
    if again.size:
        c = again.size
        sub = Batch(batch.raw[again], batch.given[again], batch.imperial[again], [None] * c,
                    [batch.units[i] for i in again], {},
                    None if batch.hq is None else batch.hq[again],
                    standards=batch.standards)  # fmt: skip
        res = _scan(sub, full, np.full(c, np.nan), gains[again], np.full(c, -1.0), kind, value,
                    codes[again])  # fmt: skip
        washout_hit[again] = res[7]
    fout = np.empty((n, len(yd.F_NAMES)))
    zout = np.empty((n, 5), dtype=np.complex128)
    f_open = np.empty((n, len(yd.F_NAMES)))
    z_open = np.empty((n, 5), dtype=np.complex128)
    yd.finish(a4, b, tau, status, codes, final, k_final, opened, fout, zout, f_open, z_open)
    return _Solved(status, gains, named, zeta, wn, fout, zout, f_open, z_open, hit, washout_hit)


# --- the options, checked ---------------------------------------------------------------------


GAIN_MAX = 1e4
"""The largest gain or end of a gain range (s): 2,000 times :data:`DEFAULT_GAIN_RANGE`'s."""
WASHOUT_RANGE = (1e-3, 1e4)
"""The washout's time constants taken (s): a washout faster than a millisecond passes nothing
the airframe responds to, and its root (-1/tau) would dwarf the others, whose naming by
distance it would then decide; one slower than 1e4 s is none."""


def _finite(name: str, value: Any, low: float = 0.0, strict: bool = False,
            high: float = GAIN_MAX) -> float:  # fmt: skip
    ok = not isinstance(value, bool) and isinstance(value, int | float | np.floating | np.integer)
    if ok:
        x = float(value)
        ok = math.isfinite(x) and (x > low if strict else x >= low) and x <= high
    if not ok:
        expected = f"a finite number {'>' if strict else '>='} {low:g} and <= {high:g}"
        raise InputError(name, expected, repr(value)[:60])
    return float(value)


def _target(target: Any) -> tuple[int, float]:
    if target is None:
        return 0, 0.0
    if not isinstance(target, Mapping) or len(target) != 1:
        raise InputError("target", "{'damping_ratio': z} or {'level': n}", repr(target)[:60])
    ((key, value),) = target.items()
    if key == "damping_ratio":
        z = _finite("target.damping_ratio", value)
        if not z < 1.0:
            raise InputError("target.damping_ratio", "a damping ratio in [0, 1)", repr(value))
        return 1, z
    if key == "level":
        if value not in (1, 2, 3) or isinstance(value, bool):
            raise InputError("target.level", "1, 2 or 3", repr(value)[:60])
        return 2, float(value)
    raise InputError(f"target.{key}", "'damping_ratio' or 'level'", "an unknown field")


def _range(gain_range: Any, gain: float | None) -> tuple[float, float]:
    if gain_range is None:
        top = DEFAULT_GAIN_RANGE[1] if gain is None else max(DEFAULT_GAIN_RANGE[1], gain)
        return DEFAULT_GAIN_RANGE[0], top
    if isinstance(gain_range, str | bytes | Mapping) or not isinstance(gain_range, Sequence):
        raise InputError("gain_range", "[low, high]", repr(gain_range)[:60])
    if len(gain_range) != 2:
        raise InputError("gain_range", "[low, high], two numbers", repr(gain_range)[:60])
    low = _finite("gain_range.0", gain_range[0])
    high = _finite("gain_range.1", gain_range[1], low, strict=True)
    if gain is not None and not low <= gain <= high:
        raise InputError("gain", f"within gain_range [{low:g}, {high:g}]", repr(gain))
    return low, high


def _options(
    gain: Any, target: Any, washout_s: Any, gain_range: Any, model: Any, points: Any,
    gain_column: bool = False,
) -> tuple[float | None, int, float, float, float, float, bool, int]:  # fmt: skip
    """The options checked; with ``gain_column`` the gain stands for a column, whose gains
    are each checked against the range by the caller."""
    if (gain is None) == (target is None):
        raise InputError("gain/target", "exactly one of 'gain' or 'target'",
                         "neither" if gain is None else "both")  # fmt: skip
    k = None if gain is None else _finite("gain", gain)
    kind, value = _target(target)
    tau = (
        math.nan
        if washout_s is None
        else _finite("washout_s", washout_s, WASHOUT_RANGE[0], high=WASHOUT_RANGE[1])
    )
    low, high = _range(gain_range, None if gain_column else k)
    if model not in MODELS:
        raise InputError("model", "'exact' or 'full'", repr(model)[:60])
    if isinstance(points, bool) or not isinstance(points, int) or not 2 <= points <= 1001:
        raise InputError("locus_points", "an integer in 2 .. 1001", repr(points)[:60])
    return k, kind, value, tau, low, high, model == "full", points


def _levels_given(batch: Batch, kind: int) -> None:
    """A Level as the target needs every aircraft's class and category."""
    if kind == 2 and (batch.hq is None or bool((batch.hq[:, 0] < 0).any())):
        raise InputError("handling_qualities", "given with target.level (the Level's class "
                         "and category)", "nothing")  # fmt: skip


def _errors(batch: Batch, status: NDArray[np.int64]) -> None:
    """The yaw damper's own refusals (no rudder) beside the input checks', as InputErrors."""
    add_failed_checks(batch, np.where(status > 0, status, 0))
    multi = batch.n > 1
    cn = batch.raw[:, _CN_DR]
    for i in np.flatnonzero(status == yd.NO_RUDDER).tolist():
        got = "nothing" if not batch.given[i, _CN_DR] else repr(float(cn[i]))
        batch.errors.setdefault(i, InputError(
            "Cn_dr", "given and non-zero (the yaw damper moves the rudder, whose yawing moment "
            "per radian it needs)", got, index=i if multi else None))  # fmt: skip


# --- the answers ------------------------------------------------------------------------------


def _num(x: float) -> float | None:
    return float(x) if math.isfinite(x) else None


def _cplx(z: complex) -> dict[str, float] | None:
    if not (math.isfinite(z.real) and math.isfinite(z.imag)):
        return None
    return {"re": float(z.real) + 0.0, "im": float(z.imag) + 0.0}


def _level(x: float) -> int | None:
    return int(x) if math.isfinite(x) else None


def _modes(f: F64, z: C128, with_levels: bool) -> dict[str, Any]:
    """The closed (or open) loop's modes from one row of :func:`modes`' outputs."""
    dr = _cplx(complex(z[Z["dutch_roll"]]))
    coupled = f[F["coupled"]] == 1.0
    out: dict[str, Any] = {
        "dutch_roll": None if dr is None else {
            "eigenvalue_per_s": dr,
            "roots_per_s": [dr, _cplx(complex(z[Z["dutch_roll_partner"]]))],
            "oscillatory": bool(f[F["oscillatory"]] == 1.0),
            **{k: _num(f[F[k]]) for k in (
                "damping_rate_per_s", "damped_frequency_rad_s", "natural_frequency_rad_s",
                "damping_ratio", "period_s", "time_to_half_s", "time_to_double_s",
                "phi_beta_ratio")},
        },
        "roll": None if coupled else {
            "eigenvalue_per_s": _cplx(complex(z[Z["roll"]])),
            "time_constant_s": _num(f[F["roll_time_constant_s"]]),
        },
        "spiral": None if coupled else {
            "eigenvalue_per_s": _cplx(complex(z[Z["spiral"]])),
            "time_to_double_s": _num(f[F["spiral_time_to_double_s"]]),
            "time_to_half_s": _num(f[F["spiral_time_to_half_s"]]),
        },
        "roll_spiral": None if not coupled else {
            "eigenvalue_per_s": _cplx(complex(z[Z["roll"]])),
            "damping_ratio": _num(f[F["roll_spiral_damping_ratio"]]),
            "natural_frequency_rad_s": _num(f[F["roll_spiral_natural_frequency_rad_s"]]),
        },
    }  # fmt: skip
    if with_levels:
        out["levels"] = {m: _level(f[F[f"{m}_level"]])
                         for m in ("dutch_roll", "roll", "spiral", "roll_spiral")}  # fmt: skip
    return out


def _requirement_rows(batch: Batch) -> F64:
    """Each aircraft's row of its requirement set's table (:mod:`drcore.standards`) for its
    class, category and phase; NaN where it asked for no Levels."""
    out = np.full((batch.n, handling.RQ_WIDTH), np.nan)
    if batch.hq is not None:
        hq = batch.hq
        asked = np.flatnonzero(hq[:, 0] >= 0)
        if asked.size:
            tables = np.stack([s.table for s in batch.standards])
            combos = (hq[asked, 0] * len(handling.CATEGORIES) + hq[asked, 1]) * len(
                handling.PHASES
            ) + hq[asked, 2]
            out[asked] = tables[hq[asked, 3], combos]
    return out


def _minima(req: F64, f: F64) -> dict[str, list[float | None]]:
    """Table VI's minima for Levels 1-3 at the Dutch roll of ``f`` (its omega_n and |phi/beta|
    give the zeta omega_n increment): the damping ratio alone (before the zeta omega_n
    minimum is folded into it), zeta omega_n and omega_n."""
    wn, phib = float(f[F["natural_frequency_rad_s"]]), float(f[F["phi_beta_ratio"]])
    at = handling.dutch_roll_minima(req, wn if math.isfinite(wn) else 1.0,
                                    phib if math.isfinite(phib) else 0.0)  # fmt: skip
    alone = handling.dutch_roll_minima(req, math.inf, 0.0)
    return {
        "damping_ratio": [_num(x) for x in alone.zeta],
        "zeta_omega_n_rad_s": [_num(x) for x in at.zeta_omega_n],
        "natural_frequency_rad_s": [_num(x) for x in at.omega_n],
    }


def _reason(s: _Solved, i: int, kind: int, tau: float) -> str | None:
    if kind == 0 or s.hit[i] >= 0:
        return None
    if s.washout_hit[i] >= 0:
        k = s.gains[i, s.washout_hit[i]]
        return (f"the washout limits it: without the washout a gain of {k:.4g} s meets the "
                f"target, with a {tau:g} s washout no gain in the range does")  # fmt: skip
    zeta = s.zeta[i]
    if np.isfinite(zeta).any():
        j = int(np.nanargmax(zeta))
        best = f"the largest damping ratio is {zeta[j]:.4g}, at K = {s.gains[i, j]:.4g} s"
    else:
        best = "the Dutch roll does not oscillate at any gain"
    lo, hi = s.gains[i, 0], s.gains[i, -1]
    return f"the rudder cannot reach it: over gains {lo:g} .. {hi:g} s {best}"


_MESSAGES = {
    "dutch_roll_non_oscillatory": "At this gain the Dutch roll's pair is two real roots "
    "(over-damped): its damping ratio is that of the two roots' product.",
    "roll_spiral_coupled": "At this gain roll and spiral are one oscillatory pair (reported as "
    "roll_spiral).",
    "roll_divergent": "At this gain the roll mode diverges.",
    "spiral_divergent": "At this gain the spiral diverges (slowly: see its time to double).",
    "dutch_roll_divergent": "At this gain the Dutch roll diverges.",
    "target_met_at_lowest_gain": "The lowest gain of the range already meets the target: the "
    "gain is that end of the range.",
    "not_evaluable": "The open loop's roots could not be named (not finite): nothing to follow.",
}
"""The yaw damper's warnings, by code."""


def _warnings(s: _Solved, i: int, kind: int) -> list[dict[str, str]]:
    f = s.fout[i]
    codes: list[str] = []
    if math.isfinite(f[0]):
        coupled = f[F["coupled"]] == 1.0
        if f[F["oscillatory"]] == 0.0 and math.isfinite(f[F["damping_ratio"]]):
            codes.append("dutch_roll_non_oscillatory")
        if s.zout[i, Z["dutch_roll"]].real > 0.0:
            codes.append("dutch_roll_divergent")
        if coupled:
            codes.append("roll_spiral_coupled")
        elif s.zout[i, Z["roll"]].real > 0.0:
            codes.append("roll_divergent")
        if not coupled and s.zout[i, Z["spiral"]].real > 0.0:
            codes.append("spiral_divergent")
    if kind > 0 and s.hit[i] == 0:
        codes.append("target_met_at_lowest_gain")
    if s.status[i] == yd.NO_DUTCH_ROLL:
        codes.append("not_evaluable")
    return [{"code": c, "message": _MESSAGES[c]} for c in codes]


def _locus(s: _Solved, i: int, tau: float) -> dict[str, Any]:
    named = s.named[i]
    series: dict[str, Any] = {"gain": s.gains[i].tolist()}
    for j, name in enumerate(yd.Z_NAMES):
        if name == "washout" and not tau > 0.0:
            series[name] = None
            continue
        series[name] = [_cplx(complex(z)) for z in named[:, j]]
    series["damping_ratio"] = [_num(x) for x in s.zeta[i]]
    series["natural_frequency_rad_s"] = [_num(x) for x in s.wn[i]]
    return series


def yaw_damper(
    aircraft: Aircraft | Mapping[str, Any],
    gain: float | None = None,
    target: Mapping[str, Any] | None = None,
    washout_s: float | None = None,
    *,
    gain_range: Sequence[float] | None = None,
    model: str = "exact",
    handling_qualities: Mapping[str, Any] | None = None,
    locus_points: int = 51,
) -> dict[str, Any]:
    """One aircraft with a yaw damper (SPEC section 10): the loop closed at ``gain``, or the
    smallest gain that meets ``target``; and the root locus over ``gain_range``.

    The rudder follows the washed-out yaw rate, dr = -sgn(C_n,dr) K (tau s / (tau s + 1)) r,
    so that a positive K opposes the yaw rate whatever the rudder's sign convention.

    Parameters
    ----------
    aircraft : Aircraft or mapping
        In the contract's request shape, with the rudder's ``Cn_dr`` (non-zero; ``CY_dr`` and
        ``Cl_dr`` absent are zero).
    gain : float, optional
        K >= 0, rad of rudder per rad/s of yaw rate (s). Exactly one of ``gain`` and ``target``.
    target : mapping, optional
        ``{"damping_ratio": z}`` or ``{"level": n}`` (MIL-F-8785C Table VI, Level n or better,
        for the ``handling_qualities`` class and category): the smallest K in ``gain_range``
        whose closed-loop Dutch roll meets it. The range is scanned at ``locus_points`` gains
        (a window that meets it narrower than their spacing can be missed) and the first gain
        that meets it bisected to :data:`~drcore.physics.yaw_damper.GAIN_TOL` of itself.
    washout_s : float, optional
        The washout's time constant tau (s, > 0); absent, no washout.
    gain_range : [low, high], optional
        Default [0, 5] s (:data:`~drcore.physics.yaw_damper.K_MAX`; widened to ``gain``).
    model : {"exact", "full"}
        Eq. 1 or the full model with I_xz and C_Y,pbar.
    handling_qualities : mapping, optional
        MIL-F-8785C ``{"class", "category", "flight_phase"}``: the answer's ``levels``.
    locus_points : int
        Gains of the scan and of the root locus, evenly over the range, 2 .. 1001.

    Returns
    -------
    dict
        ``gain`` (null with ``reason`` when no gain in the range meets the target), the
        closed loop's ``dutch_roll`` (eigenvalue per s, damping ratio, natural frequency,
        |phi/beta|), ``roll``, ``spiral`` (or ``roll_spiral`` when they couple), ``washout``,
        ``levels`` (with ``handling_qualities``); ``open_loop`` the same at K = 0;
        ``root_locus`` the named roots per s at each gain of the scan; ``warnings``.

    Raises
    ------
    InputError
        For a bad aircraft or option, and for ``Cn_dr`` absent or zero (no rudder).

    Examples
    --------
    >>> import drcore
    >>> from drcore.examples import CONTROL_DERIVATIVES
    >>> jet = drcore.examples()["jet-transport"]
    >>> jet["derivatives"] |= CONTROL_DERIVATIVES["jet-transport"]
    >>> res = drcore.yaw_damper(jet, target={"damping_ratio": 0.3}, washout_s=2.0)
    >>> round(res["gain"], 3), round(res["dutch_roll"]["damping_ratio"], 6)
    (0.599, 0.3)
    """
    k, kind, value, tau, low, high, full, points = _options(
        gain, target, washout_s, gain_range, model, locus_points
    )
    batch = normalize([aircraft], handling_qualities=handling_qualities)
    _levels_given(batch, kind)
    one = np.ones(1)
    s = _solve(batch, full, one * tau, None if k is None else one * k, kind, value, one * low,
               one * high, points)  # fmt: skip
    _errors(batch, s.status)
    if batch.errors:
        raise batch.errors[0]
    with_levels = batch.hq is not None and bool(batch.hq[0, 0] >= 0)
    found = math.isfinite(s.fout[0, 0])
    closed = _modes(s.fout[0], s.zout[0], with_levels) if found else dict.fromkeys(
        ("dutch_roll", "roll", "spiral", "roll_spiral"))  # fmt: skip
    if with_levels and not found:
        closed["levels"] = None
    warnings = _warnings(s, 0, kind)
    hq_out = None
    if with_levels and batch.hq is not None:
        cls, cat, phase, standard = (int(c) for c in batch.hq[0])
        hq_out = {"standard": batch.standards[standard].name, "class": handling.CLASSES[cls],
                  "category": handling.CATEGORIES[cat],
                  "flight_phase": handling.PHASES[phase] or None,
                  "dutch_roll_minima": _minima(_requirement_rows(batch)[0], s.fout[0] if found
                                               else s.f_open[0])}  # fmt: skip
    return {
        "name": batch.names[0],
        "units": batch.units[0],
        "model": model,
        "washout_s": None if not tau > 0.0 else tau,
        "gain_range": [low, high],
        "target": None if target is None else dict(target),
        "gain": _num(s.fout[0, 0]),
        "reason": _reason(s, 0, kind, tau),
        **closed,
        "washout": None if not (found and tau > 0.0) else {
            "eigenvalue_per_s": _cplx(complex(s.zout[0, Z["washout"]]))},
        "handling_qualities": hq_out,
        "open_loop": _modes(s.f_open[0], s.z_open[0], with_levels),
        "root_locus": _locus(s, 0, tau),
        "warnings": warnings,
    }  # fmt: skip


def yaw_damper_columns(
    columns: Mapping[str, ArrayLike | None],
    units: str | Sequence[str] | NDArray[Any] = "imperial",
    gain: float | ArrayLike | None = None,
    target: Mapping[str, Any] | None = None,
    washout_s: float | ArrayLike | None = None,
    *,
    gain_range: Sequence[float] | None = None,
    model: str = "exact",
    handling_qualities: Mapping[str, Any] | None = None,
    locus_points: int = 26,
    errors: str = "raise",
) -> dict[str, Any]:
    """:func:`yaw_damper` for a fleet given as columns (:func:`drcore.evaluate_columns`'
    form): the gain each design needs for ``target`` (or each closed at ``gain``, one or a
    column), in one call of the same compiled passes.

    ``washout_s`` is one value or a column (NaN: no washout for that row). The answer is
    columns, NaN where a quantity does not exist: ``gain``, ``reason`` (a list, None where a
    gain was found), the closed loop's ``dutch_roll_*``, ``roll_*``, ``spiral_*`` and (with
    ``handling_qualities``) the Levels, named as :data:`drcore.physics.yaw_damper.F_NAMES`
    and ``Z_NAMES``; with ``errors="collect"`` a bad row is NaN throughout and its
    :class:`InputError` under ``"errors"``.

    Examples
    --------
    >>> import numpy as np, drcore
    >>> from drcore.examples import CONTROL_DERIVATIVES
    >>> jet = drcore.examples()["jet-transport"]
    >>> cols = {k: v for k, v in jet.items() if k not in ("name", "units", "derivatives")}
    >>> cols |= jet["derivatives"] | CONTROL_DERIVATIVES["jet-transport"]
    >>> cols["Cn_dr"] = np.array([-0.1, -0.05])
    >>> res = drcore.yaw_damper_columns(cols, target={"damping_ratio": 0.3}, washout_s=2.0)
    >>> np.round(res["gain"], 3)
    array([0.599, 1.195])
    """
    if errors not in ("raise", "collect"):
        raise InputError("errors", "'raise' or 'collect'", repr(errors)[:60])
    column = gain is not None and np.ndim(gain) > 0
    scalar_gain = 0.0 if column else gain
    scalar_tau = washout_s if washout_s is None or np.ndim(washout_s) == 0 else 1.0
    _, kind, value, _, low, high, full, points = _options(
        scalar_gain, target, scalar_tau, gain_range, model, locus_points, gain_column=column
    )
    batch = normalize(columns, units, collect=True, handling_qualities=handling_qualities,
                      check=False)  # fmt: skip
    _levels_given(batch, kind)
    n = batch.n
    tau = np.full(n, np.nan)
    if washout_s is not None:
        tau = _per_row("washout_s", washout_s, n)
        lo_w, hi_w = WASHOUT_RANGE
        bad = ~(np.isnan(tau) | ((tau >= lo_w) & (tau <= hi_w)))
        if bad.any():
            j = int(np.flatnonzero(bad)[0])
            raise InputError("washout_s", f"in {lo_w:g} .. {hi_w:g} (NaN: none)", repr(tau[j]),
                             index=j)  # fmt: skip
    k = None
    if gain is not None:
        k = _per_row("gain", gain, n)
        bad = ~(np.isfinite(k) & (k >= 0.0) & (k <= GAIN_MAX))
        if bad.any():
            j = int(np.flatnonzero(bad)[0])
            raise InputError("gain", f"in 0 .. {GAIN_MAX:g}", repr(k[j]), index=j)
        if gain_range is None:
            high = max(high, float(k.max()) if n else high)
        elif np.ndim(gain) > 0:
            # A column's gains each inside the range given (a number's was checked above).
            bad = (k < low) | (k > high)
            if bad.any():
                j = int(np.flatnonzero(bad)[0])
                raise InputError("gain", f"within gain_range [{low:g}, {high:g}]",
                                 repr(float(k[j])), index=j)  # fmt: skip
    lo, hi = np.full(n, low), np.full(n, high)
    s = _solve(batch, full, tau, k, kind, value, lo, hi, points)
    _errors(batch, s.status)
    if batch.errors and errors == "raise":
        raise batch.errors[min(batch.errors)]
    bad_rows = np.array(sorted(batch.errors), dtype=np.int64)
    fout, zout = s.fout.copy(), s.zout.copy()
    fout[bad_rows] = np.nan
    zout[bad_rows] = complex(np.nan, np.nan)
    out: dict[str, Any] = {name: fout[:, j] for j, name in enumerate(yd.F_NAMES)}
    out |= {f"{name}_per_s": zout[:, j] for j, name in enumerate(yd.Z_NAMES)}
    out["reason"] = [None if i in batch.errors else _reason(s, i, kind, float(tau[i]))
                     for i in range(n)]  # fmt: skip
    if errors == "collect":
        out["errors"] = dict(sorted(batch.errors.items()))
    return out


def _per_row(name: str, value: ArrayLike, n: int) -> F64:
    """``value``, one number or a column of ``n``, as ``n`` floats; another length is an
    InputError naming ``name``."""
    try:
        x = np.asarray(value, dtype=np.float64)
    except (TypeError, ValueError):
        raise InputError(name, "a number or a column of numbers", repr(value)[:60]) from None
    if x.ndim > 1 or (x.ndim == 1 and x.shape[0] not in (1, n)):
        raise InputError(name, f"one number or a column of {n} (like the other columns)",
                         f"shape {x.shape}")  # fmt: skip
    return np.broadcast_to(x, (n,)).copy()
