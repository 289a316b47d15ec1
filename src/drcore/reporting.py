"""From the kernel's columns to the contract's JSON-ready report dicts.

Columns are turned into Python lists once each (``tolist`` is a C loop); NaN, the kernel's mark of
a quantity that does not exist, becomes None. The per-row work is only dict assembly.
"""

from __future__ import annotations

import contextlib
import gc
from collections.abc import Iterator, Sequence
from typing import Any, cast

import numpy as np
from numpy.typing import NDArray

from drcore import improved as _improved
from drcore import traditional as _traditional
from drcore.kernel import (
    APPROXIMATIONS,
    COMPONENT_FIELDS,
    ERROR_FIELDS,
    FLOAT_FIELDS,
    WARNING_CODES,
    Columns,
    Solution,
)
from drcore.modes import phase_degrees
from drcore.report import DutchRollReport

__all__ = ["complexes", "floats", "gc_paused", "reports", "warning_entries", "warning_message"]


def floats(col: NDArray[Any]) -> list[float | None]:
    """A float column as Python floats, None where NaN."""
    values: list[float | None] = col.tolist()
    bad = ~np.isfinite(col)
    if bad.any():
        for i in np.flatnonzero(bad).tolist():
            values[i] = None
    return values


def complexes(col: NDArray[Any]) -> list[dict[str, float] | None]:
    """A complex column as ``{"re", "im"}`` dicts, None where NaN."""
    out: list[dict[str, float] | None] = [
        {"re": a, "im": b} for a, b in zip(col.real.tolist(), col.imag.tolist(), strict=True)
    ]
    bad = ~np.isfinite(col)
    if bad.any():
        for i in np.flatnonzero(bad).tolist():
            out[i] = None
    return out


def _eigenvectors(v: NDArray[np.complex128]) -> list[dict[str, Any] | None]:
    """(6, N) eigenvectors as one ``{state: {re, im, magnitude, phase_deg}}`` dict per column."""
    parts = [
        (
            row.real.tolist(),
            row.imag.tolist(),
            np.abs(row).tolist(),
            phase_degrees(row).tolist(),
        )
        for row in v
    ]
    b, p, r, x, f, s = parts
    out: list[dict[str, Any] | None] = [
        {
            "beta": {"re": b0, "im": b1, "magnitude": b2, "phase_deg": b3},
            "pbar": {"re": p0, "im": p1, "magnitude": p2, "phase_deg": p3},
            "rbar": {"re": r0, "im": r1, "magnitude": r2, "phase_deg": r3},
            "xi": {"re": x0, "im": x1, "magnitude": x2, "phase_deg": x3},
            "phi": {"re": f0, "im": f1, "magnitude": f2, "phase_deg": f3},
            "psi": {"re": s0, "im": s1, "magnitude": s2, "phase_deg": s3},
        }
        for (b0, b1, b2, b3, p0, p1, p2, p3, r0, r1, r2, r3, x0, x1, x2, x3, f0, f1, f2, f3, s0, s1,
             s2, s3) in zip(*b, *p, *r, *x, *f, *s, strict=True)
    ]  # fmt: skip
    missing = ~np.isfinite(v).all(axis=0)
    if missing.any():
        for i in np.flatnonzero(missing).tolist():
            out[i] = None
    return out


def _mode_results(m: str, cols: Columns, n: int) -> list[dict[str, Any]]:
    ev = complexes(cols["eigenvalue"])
    columns: list[list[Any]] = [
        ev,
        complexes(cols["eigenvalue_per_s"]),
        complexes(cols["other_root"]),
        cols["evaluable"].tolist(),
        cols["oscillatory"].tolist(),
        *(floats(cols[k]) for k in FLOAT_FIELDS),
        _eigenvectors(cols["eigenvector"]),
        floats(cols["phi_beta_ratio"]),
        cols["within_validity"].tolist(),
    ]
    results = [
        {
            "evaluable": ok,
            "eigenvalue": lam,
            "eigenvalue_per_s": lam_s,
            "roots": [lam, lam2] if ok else None,
            "oscillatory": osc if ok else None,
            "damping_rate_per_s": sigma,
            "damped_frequency_rad_s": wd,
            "natural_frequency_rad_s": wn,
            "damping_ratio": zeta,
            "period_s": period,
            "time_to_half_s": half,
            "time_to_double_s": double,
            "eigenvector": vec,
            "phi_beta_ratio": pbr,
            "within_validity": within,
        }
        for (lam, lam_s, lam2, ok, osc, sigma, wd, wn, zeta, period, half, double, vec, pbr,
             within) in zip(*columns, strict=True)
    ]  # fmt: skip
    if m in APPROXIMATIONS:
        if "error_eigenvalue" in cols:
            e_lam, e_sigma, e_wd = (floats(cols[k]) for k in ERROR_FIELDS)
            for res, a, b, c in zip(results, e_lam, e_sigma, e_wd, strict=True):
                res["error_vs_exact"] = (
                    {"eigenvalue": a, "damping_rate": b, "damped_frequency": c}
                    if a is not None
                    else None
                )
        else:
            for res in results:
                res["error_vs_exact"] = None
    if m == "improved":
        comps = [floats(cols[k]) for k in COMPONENT_FIELDS]
        for res, *c in zip(results, *comps, strict=True):
            res["components"] = (
                dict(zip(COMPONENT_FIELDS, c, strict=True)) if res["evaluable"] else None
            )
    return results


def _other_mode_reports(sol: Solution) -> list[dict[str, Any]]:
    om = sol.other_modes
    if om is None:
        return [{} for _ in range(sol.n)]
    source = sol.other_modes_source
    neutral = {
        "eigenvalues": [{"re": 0.0, "im": 0.0}, {"re": 0.0, "im": 0.0}],
        "states": ["xi", "psi"],
    }
    keys = (
        "eigenvalue",
        "eigenvalue_per_s",
        "time_constant_s",
        "time_to_half_s",
        "time_to_double_s",
    )
    single = [floats(om[f"{name}_{k}"]) for name in ("roll", "spiral") for k in keys]
    out: list[dict[str, Any]] = [
        {
            "source": source,
            "roll": {
                "eigenvalue": {"re": r0, "im": 0.0},
                "eigenvalue_per_s": {"re": r1, "im": 0.0},
                "time_constant_s": r2,
                "time_to_half_s": r3,
                "time_to_double_s": r4,
            },
            "spiral": {
                "eigenvalue": {"re": s0, "im": 0.0},
                "eigenvalue_per_s": {"re": s1, "im": 0.0},
                "time_constant_s": s2,
                "time_to_half_s": s3,
                "time_to_double_s": s4,
            },
            "roll_spiral": None,
            "neutral": neutral,
        }
        for r0, r1, r2, r3, r4, s0, s1, s2, s3, s4 in zip(*single, strict=True)
    ]
    # Rows without a real roll and spiral: a coupled pair, or no exact solution at all.
    odd = ~(om["ok"] & ~om["coupled"])
    if odd.any():
        rs_ev = complexes(om["roll_spiral_eigenvalue"])
        rs_ev_s = complexes(om["roll_spiral_eigenvalue_per_s"])
        rs_f = [(k, floats(om[f"roll_spiral_{k}"])) for k in FLOAT_FIELDS]
        coupled = om["coupled"].tolist()
        for i in np.flatnonzero(odd).tolist():
            rep = out[i]
            rep["roll"] = rep["spiral"] = None
            if coupled[i]:
                rep["roll_spiral"] = {
                    "eigenvalue": rs_ev[i],
                    "eigenvalue_per_s": rs_ev_s[i],
                    **{k: v[i] for k, v in rs_f},
                }
    return out


def warning_message(code: str, lp: float) -> str:
    """The human sentence for a warning code; ``lp`` is the row's R_l,pbar."""
    a = abs(lp)
    if code == "traditional_outside_validity":
        return (
            f"|R_l,pbar| = {a:.4g} < {_traditional.VALIDITY_LIMIT}: roll is not damped enough "
            "for the sideslip-yaw approximation to hold"
        )
    if code == "improved_outside_validity":
        return (
            f"|R_l,pbar| = {a:.4g} < {_improved.VALIDITY_LIMIT}: the expansion in 1/R_l,pbar "
            "fails here; the improved damping may even have the wrong sign"
        )
    return {
        "non_oscillatory": "the Dutch-roll roots are two real roots: the mode does not oscillate",
        "divergent": "the Dutch-roll root has a positive real part: the motion grows",
        "not_evaluable": (
            "the method cannot be evaluated for this aircraft (the improved formulas divide by "
            "R_l,pbar and by R_n,beta + R_Y,beta R_n,rbar); its quantities are null"
        ),
        "roll_spiral_coupled": (
            "the roll and spiral roots have merged into a coupled roll-spiral oscillation"
        ),
        "eigenvector_unavailable": "no eigenvector could be formed for this root",
    }[code]


_PER_ROW_MESSAGE = frozenset(("traditional_outside_validity", "improved_outside_validity"))
Entry = tuple[str, str, tuple[str, ...]]


def warning_entries(sol: Solution) -> list[list[Entry]]:
    """Each row's warnings as (code, message, methods), in the order of ``WARNING_CODES``."""
    per_row: list[list[Entry]] = [[] for _ in range(sol.n)]
    for code in WARNING_CODES:
        per_method = sol.warnings.get(code)
        if not per_method:
            continue
        names = list(per_method)
        # Which methods a row's warning names, as bits: one tuple per combination, not per row.
        sig = np.zeros(sol.n, dtype=np.int64)
        for j, m in enumerate(names):
            sig |= per_method[m].astype(np.int64) << j
        rows = np.flatnonzero(sig)
        combos: dict[int, tuple[str, ...]] = {}
        if code in _PER_ROW_MESSAGE:
            messages = [warning_message(code, x) for x in sol.ratios.lp[rows].tolist()]
        else:
            messages = [warning_message(code, 0.0)] * rows.size
        for i, bits, message in zip(rows.tolist(), sig[rows].tolist(), messages, strict=True):
            methods = combos.get(bits)
            if methods is None:
                methods = combos[bits] = tuple(m for j, m in enumerate(names) if bits >> j & 1)
            per_row[i].append((code, message, methods))
    return per_row


def _row_warnings(sol: Solution) -> list[list[dict[str, Any]]]:
    return [
        [{"code": c, "message": msg, "methods": list(ms)} for c, msg, ms in row]
        for row in warning_entries(sol)
    ]


@contextlib.contextmanager
def gc_paused() -> Iterator[None]:
    """Hold the cyclic garbage collector while building many small acyclic objects.

    Tens of dicts per report and no cycles among them: the collector would only rescan the
    growing heap again and again (a third of the time for a large batch).
    """
    enabled = gc.isenabled()
    gc.disable()
    try:
        yield
    finally:
        if enabled:
            gc.enable()


def reports(
    sol: Solution, names: Sequence[str | None], units: Sequence[str]
) -> list[DutchRollReport]:
    """The contract's report dicts, one per row of ``sol``."""
    with gc_paused():
        return _reports(sol, names, units)


def _reports(
    sol: Solution, names: Sequence[str | None], units: Sequence[str]
) -> list[DutchRollReport]:
    named = sol.ratios.as_named()
    ratio_keys = list(named)
    ratio_rows = zip(*(v.tolist() for v in named.values()), strict=True)
    methods = list(sol.methods)
    per_method = [_mode_results(m, cols, sol.n) for m, cols in sol.methods.items()]
    others = _other_mode_reports(sol)
    warns = _row_warnings(sol)
    out = [
        {
            "name": name,
            "units": unit,
            "ratios": dict(zip(ratio_keys, ratios, strict=True)),
            "roll_damping_ratio": ratios[5],
            "time_scale_s": ts,
            "methods": dict(zip(methods, modes, strict=True)),
            "other_modes": other,
            "warnings": warn,
        }
        for name, unit, ratios, ts, other, warn, *modes in zip(
            names,
            units,
            ratio_rows,
            sol.ratios.ts.tolist(),
            others,
            warns,
            *per_method,
            strict=True,
        )
    ]
    return cast(list[DutchRollReport], out)
