"""How well the improved formula's failure is predicted without solving the eigenproblem.

A failure is what ``approximation_disagrees`` says: the improved root more than 10% from the
exact one, or damping of the other sign. Candidate predictors use only the improved root and
the ratios: |R_l,pbar| (the paper's validity limit), |lambda| / |R_l,pbar| (how far the roll
mode is from the Dutch roll, the expansion's assumption), |R_Ds| against the traditional
stiffness, and the relative Newton step of the improved root on Eq. 1's quartic
(:func:`drcore.physics.exact.newton_step`). Prints recall (failures caught) and the false-alarm
rate (good points flagged) on wide random fleets and on sweeps of both paper aircraft.

    python bench/criterion.py [n]
"""

from __future__ import annotations

import sys
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

import drcore
from drcore.inputs import normalize
from drcore.kernel import solve
from drcore.physics.checks import resolve
from drcore.physics.exact import newton_step
from drcore.physics.ratios import eq1
from tests.core.reference import random_columns


def _features(cols: dict[str, Any]) -> tuple[dict[str, np.ndarray], np.ndarray]:
    b = normalize(cols, "imperial")
    s = solve(b.raw, b.given, b.imperial, ("exact", "improved"))
    c = s.column
    lam = c("improved.eigenvalue.re") + 1j * c("improved.eigenvalue.im")
    agree = c("improved.agrees_with_exact")
    lp, nb, yb = c("ratios.R_l_pbar"), c("ratios.R_n_beta"), c("ratios.R_Y_beta")
    nr, yr = c("ratios.R_n_rbar"), c("ratios.R_Y_rbar")
    step = np.array(
        [newton_step(eq1(resolve(b.raw[i], b.given[i], b.imperial[i])[1]), lam[i])
         for i in range(b.n)]
    )  # fmt: skip
    feats = {
        "|R_l,pbar| < t": -np.abs(lp),
        "|lambda|/|R_l,pbar| > t": np.abs(lam) / np.abs(lp),
        "|R_Ds|/|(1-R_Yr)R_nb+R_Yb R_nr| > t": np.abs(c("improved.components.R_Ds"))
        / np.abs((1 - yr) * nb + yb * nr),
        "newton step > t": step,
    }
    return feats, agree


def _line(name: str, t: float, flag: np.ndarray, fail: np.ndarray) -> str:
    caught = (flag & fail).sum() / max(fail.sum(), 1)
    alarms = (flag & ~fail).sum() / max((~fail).sum(), 1)
    return f"  {name:40s} t={t:<7.3g} caught {caught:6.1%}  false alarms {alarms:6.1%}"


def _report(title: str, cols: dict[str, Any], thresholds: dict[str, list[float]]) -> None:
    feats, agree = _features(cols)
    ok = np.isfinite(agree) & np.all([np.isfinite(f) for f in feats.values()], axis=0)
    fail = agree[ok] == 0.0
    print(f"{title}: {ok.sum()} points, {fail.sum()} failures ({fail.mean():.1%})")
    for name, f in feats.items():
        f = f[ok]
        for t in thresholds[name]:
            sign = -1.0 if name.startswith("|R_l,pbar|") else 1.0
            print(_line(name, t, f > sign * t, fail))


def _sweep(ac: dict[str, Any], param: str, values: np.ndarray) -> dict[str, Any]:
    cols: dict[str, Any] = {
        k: v for k, v in ac.items() if k not in ("name", "units", "derivatives")
    }
    cols.update(ac["derivatives"])
    cols[param] = values
    return cols


def main() -> None:
    n = int(sys.argv[1]) if len(sys.argv) > 1 else 200_000
    thresholds = {
        "|R_l,pbar| < t": [0.3, 1.0],
        "|lambda|/|R_l,pbar| > t": [0.3, 0.5],
        "|R_Ds|/|(1-R_Yr)R_nb+R_Yb R_nr| > t": [0.5, 1.0],
        "newton step > t": [0.03, 0.05, 0.07],
    }
    _report(f"random fleet (seed 11, n={n})", random_columns(n, seed=11), thresholds)
    _report(f"random fleet (seed 12, n={n})", random_columns(n, seed=12), thresholds)
    ex = drcore.examples()
    sweeps: dict[str, Any] = {}
    for _name, ac in ex.items():
        for param, lo, hi in (("Cn_beta", -0.05, 0.3), ("Cl_pbar", -1.0, -0.01),
                              ("Cl_beta", -0.4, 0.05), ("Cn_pbar", -0.15, 0.05)):  # fmt: skip
            one = _sweep(ac, param, np.linspace(lo, hi, 2000))
            for k, v in one.items():
                sweeps.setdefault(k, []).append(np.broadcast_to(v, (2000,)))
    _report("sweeps of both paper aircraft (8 x 2000 points)",
            {k: np.concatenate(v) for k, v in sweeps.items()}, thresholds)  # fmt: skip


if __name__ == "__main__":
    main()
