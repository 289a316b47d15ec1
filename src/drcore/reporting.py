"""From the kernel's columns to the contract's JSON-ready report dicts.

Columns are turned into Python lists once each (``tolist`` is a C loop); NaN, the kernel's mark of
a quantity that does not exist, becomes None. The per-row work is only dict assembly.
"""

from __future__ import annotations

from collections.abc import Sequence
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
from drcore.modes import STATES
from drcore.report import DutchRollReport

__all__ = ["complexes", "floats", "reports", "warning_message"]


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
    re = col.real.tolist()
    im = col.imag.tolist()
    out: list[dict[str, float] | None] = [{"re": a, "im": b} for a, b in zip(re, im, strict=True)]
    bad = ~np.isfinite(col)
    if bad.any():
        for i in np.flatnonzero(bad).tolist():
            out[i] = None
    return out


def _eigenvectors(v: NDArray[np.complex128]) -> list[dict[str, Any] | None]:
    v = v.T  # (N, 6): one list of six components per aircraft
    re = v.real.tolist()
    im = v.imag.tolist()
    mag = np.abs(v).tolist()
    phase = np.degrees(np.angle(v)).tolist()
    missing = cast(list[bool], (~np.isfinite(v).all(axis=-1)).tolist())
    out: list[dict[str, Any] | None] = []
    for i, gone in enumerate(missing):
        if gone:
            out.append(None)
            continue
        a, b, c, d = re[i], im[i], mag[i], phase[i]
        out.append(
            {
                s: {"re": a[k], "im": b[k], "magnitude": c[k], "phase_deg": d[k]}
                for k, s in enumerate(STATES)
            }
        )
    return out


def _mode_results(m: str, cols: Columns, n: int) -> list[dict[str, Any]]:
    ev = complexes(cols["eigenvalue"])
    ev_s = complexes(cols["eigenvalue_per_s"])
    other = complexes(cols["other_root"])
    fl = [(k, floats(cols[k])) for k in FLOAT_FIELDS]
    vec = _eigenvectors(cols["eigenvector"])
    pbr = floats(cols["phi_beta_ratio"])
    evaluable = cols["evaluable"].tolist()
    osc = cols["oscillatory"].tolist()
    within = cols["within_validity"].tolist()
    errors = [floats(cols[k]) for k in ERROR_FIELDS] if "error_eigenvalue" in cols else None
    comps = [(k, floats(cols[k])) for k in COMPONENT_FIELDS] if m == "improved" else None
    results: list[dict[str, Any]] = []
    for i in range(n):
        ok = evaluable[i]
        res: dict[str, Any] = {
            "evaluable": ok,
            "eigenvalue": ev[i],
            "eigenvalue_per_s": ev_s[i],
            "roots": [ev[i], other[i]] if ok else None,
            "oscillatory": osc[i] if ok else None,
        }
        for k, values in fl:
            res[k] = values[i]
        res["eigenvector"] = vec[i]
        res["phi_beta_ratio"] = pbr[i]
        res["within_validity"] = within[i]
        if m in APPROXIMATIONS:
            res["error_vs_exact"] = (
                {
                    "eigenvalue": errors[0][i],
                    "damping_rate": errors[1][i],
                    "damped_frequency": errors[2][i],
                }
                if errors is not None and ok and errors[0][i] is not None
                else None
            )
        if comps is not None:
            res["components"] = {k: v[i] for k, v in comps} if ok else None
        results.append(res)
    return results


def _other_mode_reports(sol: Solution) -> list[dict[str, Any]]:
    om = sol.other_modes
    if om is None:
        return [{} for _ in range(sol.n)]
    ok = om["ok"].tolist()
    coupled = om["coupled"].tolist()
    single = {
        name: [
            floats(om[f"{name}_{k}"])
            for k in (
                "eigenvalue",
                "eigenvalue_per_s",
                "time_constant_s",
                "time_to_half_s",
                "time_to_double_s",
            )
        ]
        for name in ("roll", "spiral")
    }
    rs_ev = complexes(om["roll_spiral_eigenvalue"])
    rs_ev_s = complexes(om["roll_spiral_eigenvalue_per_s"])
    rs_f = [(k, floats(om[f"roll_spiral_{k}"])) for k in FLOAT_FIELDS]
    out: list[dict[str, Any]] = []
    for i in range(sol.n):
        rep: dict[str, Any] = {"source": sol.other_modes_source}
        for name in ("roll", "spiral"):
            ev, ev_s, tc, th, td = single[name]
            rep[name] = (
                {
                    "eigenvalue": {"re": ev[i], "im": 0.0},
                    "eigenvalue_per_s": {"re": ev_s[i], "im": 0.0},
                    "time_constant_s": tc[i],
                    "time_to_half_s": th[i],
                    "time_to_double_s": td[i],
                }
                if ok[i] and not coupled[i]
                else None
            )
        rep["roll_spiral"] = (
            {"eigenvalue": rs_ev[i], "eigenvalue_per_s": rs_ev_s[i], **{k: v[i] for k, v in rs_f}}
            if ok[i] and coupled[i]
            else None
        )
        rep["neutral"] = {
            "eigenvalues": [{"re": 0.0, "im": 0.0}, {"re": 0.0, "im": 0.0}],
            "states": ["xi", "psi"],
        }
        out.append(rep)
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


def _row_warnings(sol: Solution) -> list[list[dict[str, Any]]]:
    per_row: list[list[dict[str, Any]]] = [[] for _ in range(sol.n)]
    lp = sol.ratios.lp
    for code in WARNING_CODES:
        per_method = sol.warnings.get(code)
        if not per_method:
            continue
        any_row = np.logical_or.reduce(list(per_method.values()))
        for i in np.flatnonzero(any_row).tolist():
            methods = [m for m, mask in per_method.items() if mask[i]]
            message = warning_message(code, float(lp[i]))
            per_row[i].append({"code": code, "message": message, "methods": methods})
    return per_row


def reports(
    sol: Solution, names: Sequence[str | None], units: Sequence[str]
) -> list[DutchRollReport]:
    """The contract's report dicts, one per row of ``sol``."""
    ratio_lists = [(k, v.tolist()) for k, v in sol.ratios.as_named().items()]
    ts = sol.ratios.ts.tolist()
    modes = [(m, _mode_results(m, cols, sol.n)) for m, cols in sol.methods.items()]
    others = _other_mode_reports(sol)
    warns = _row_warnings(sol)
    out: list[DutchRollReport] = []
    for i in range(sol.n):
        ratios = {k: v[i] for k, v in ratio_lists}
        rep = {
            "name": names[i],
            "units": units[i],
            "ratios": ratios,
            "roll_damping_ratio": ratios["R_l_pbar"],
            "time_scale_s": ts[i],
            "methods": {m: results[i] for m, results in modes},
            "other_modes": others[i],
            "warnings": warns[i],
        }
        out.append(cast(DutchRollReport, rep))
    return out
