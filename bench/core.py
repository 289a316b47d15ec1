"""Time ``evaluate_columns`` on 100,000 aircraft (exact, traditional, improved, eigenvectors
included) as a ratio to ``numpy.linalg.eigvals`` alone on the same (100000, 6, 6) stack.

Both are timed in the same run, interleaved, best of several repeats, so the machine's drift
cancels. Targets: <= 1.0 (core issue) and <= 0.3 (performance issue). Prints one JSON line.

    python bench/core.py [--n 100000] [--repeat 7]
"""

from __future__ import annotations

import argparse
import json
import platform
import time

import numpy as np
from drcore.aircraft import normalize_columns
from drcore.ratios import compute_ratios, eq1, state_matrix

import drcore
from drcore import exact, improved


def random_fleet(n: int, seed: int = 0) -> dict[str, np.ndarray]:
    """Realistic aircraft around the paper's two examples: log-uniform scale factors."""
    rng = np.random.default_rng(seed)
    base = drcore.examples()["jet-transport"]
    cols: dict[str, np.ndarray] = {}
    for key in ("wing_area", "span", "weight", "ixx", "izz", "airspeed", "density"):
        cols[key] = base[key] * np.exp(rng.uniform(-0.4, 0.4, n))
    for key, value in base["derivatives"].items():
        cols[key] = value * rng.uniform(0.6, 1.4, n) if value else np.zeros(n)
    return cols


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--n", type=int, default=100_000)
    parser.add_argument("--repeat", type=int, default=7)
    args = parser.parse_args()
    cols = random_fleet(args.n)
    r = compute_ratios(normalize_columns(cols, "imperial"))
    a = state_matrix(r)
    methods = ("exact", "traditional", "improved")
    t_lapack: list[float] = []
    t_core: list[float] = []
    drcore.evaluate_columns(cols, "imperial", methods)  # warm caches and imports
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        np.linalg.eigvals(a)
        t1 = time.perf_counter()
        res = drcore.evaluate_columns(cols, "imperial", methods)
        t2 = time.perf_counter()
        t_lapack.append(t1 - t0)
        t_core.append(t2 - t1)
    lapack, core = min(t_lapack), min(t_core)
    # How the exact roots were found: Newton alone, or LAPACK for the rows it could not serve.
    fallback = int(exact.solve(eq1(r), improved.roots(r)[0]).lapack.sum())
    # And what they are worth: against LAPACK's nearest root, on the first 10,000 aircraft.
    lam = np.ma.getdata(res["exact"]["eigenvalue"])[:10_000]
    w = np.linalg.eigvals(a[:10_000])
    worst = float(np.max(np.min(np.abs(w - lam[:, None]), axis=1) / np.abs(lam)))
    print(
        json.dumps(
            {
                "benchmark": "core.evaluate_columns vs numpy.linalg.eigvals",
                "n": args.n,
                "eigvals_s": round(lapack, 4),
                "evaluate_columns_s": round(core, 4),
                "ratio": round(core / lapack, 3),
                "target_core_issue": 1.0,
                "target_performance_issue": 0.3,
                "lapack_fallback_rows": fallback,
                "exact_vs_lapack_max_rel": float(f"{worst:.2g}"),
                "machine": f"{platform.machine()} {platform.processor() or ''}".strip(),
                "numpy": np.__version__,
            }
        )
    )


if __name__ == "__main__":
    main()
