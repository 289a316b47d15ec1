"""P(Level) under uncertainty against LAPACK (issue 21, item 3). Prints one JSON line.

- ``mc_vs_eigvals``: ``drcore.uncertainty`` of the jet transport (Class III, Category B) with
  C_n,beta, C_n,rbar and C_l,pbar normal (sd 30%, 30%, 20%), 10^6 samples, the Dutch roll's
  Level by the exact method (``methods=["exact"], modes=["dutch_roll"]``: the Level, zeta and
  omega_n quantiles, drivers and the first-order estimate), against ``numpy.linalg.eigvals`` on
  10^5 stacked 6x6 matrices of Eq. 1 (``bench/core.py``'s fleet). Target <= 3.
- ``kernel_vs_eigvals``: the kernel's part alone: ``kernel.solve`` of the same 10^6 rows asking
  for the same three outputs (the rest is sampling, the statistics and the quantiles).

Each time is the best of ``--repeat`` interleaved rounds, on every thread numba has.

``--table`` prints instead the Markdown table of ``docs/uncertainty.md``: how P(Level 1) of the
jet's exact Dutch roll and its 95% interval narrow with N (the same example, seed 0).

    python bench/uncertainty.py [--samples 1000000] [--repeat 3]
    python bench/uncertainty.py --table
"""

from __future__ import annotations

import argparse
import json
import platform
import sys
import time
from pathlib import Path

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE))

import numba  # noqa: E402
import numpy as np  # noqa: E402
from core import best, matrices, random_fleet  # noqa: E402

import drcore  # noqa: E402
from drcore.input_table import RAW  # noqa: E402
from drcore.inputs import normalize  # noqa: E402
from drcore.kernel import solve  # noqa: E402

HQ = {"class": "III", "category": "B"}
UNCERTAIN = {"Cn_beta": {"sd_rel": 0.3}, "Cn_rbar": {"sd_rel": 0.3}, "Cl_pbar": {"sd_rel": 0.2}}
WANTED = ["exact.hq.level", "exact.damping_ratio", "exact.natural_frequency_rad_s"]


def table(jet: dict[str, object]) -> None:
    """The docs' table: P(Level 1), its Wilson interval and the interval's width against N."""
    drcore.uncertainty(jet, HQ, UNCERTAIN, samples=100, seed=0)  # compiled or loaded first
    print("| N | P(Level 1) | 95% interval | width | seconds |")
    print("|---|---|---|---|---|")
    for n in (1_000, 10_000, 100_000, 1_000_000):
        t0 = time.perf_counter()
        u = drcore.uncertainty(jet, HQ, UNCERTAIN, samples=n, seed=0, methods=["exact"],
                               modes=["dutch_roll"])  # fmt: skip
        dt = time.perf_counter() - t0
        dr = u["methods"]["exact"]["dutch_roll"]
        lo, hi = dr["interval_95"]["1"]
        print(f"| {n:,} | {dr['p_level']['1']:.4f} | {lo:.4f} .. {hi:.4f} | {hi - lo:.4f} "
              f"| {dt:.2f} |")  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--samples", type=int, default=1_000_000)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--table", action="store_true")
    args = parser.parse_args()
    jet = drcore.examples()["jet-transport"]
    if args.table:
        table(jet)
        return
    stack = matrices(random_fleet(100_000))

    def mc() -> None:
        drcore.uncertainty(jet, HQ, UNCERTAIN, samples=args.samples, seed=0, methods=["exact"],
                           modes=["dutch_roll"])  # fmt: skip

    # The kernel's rows alone: the jet with the same inputs drawn.
    batch = normalize([jet], handling_qualities=HQ)
    n = args.samples
    raw = np.repeat(batch.raw, n, axis=0)
    rng = np.random.default_rng(0)
    for name, spec in UNCERTAIN.items():
        k = RAW.index(name)
        raw[:, k] *= 1.0 + spec["sd_rel"] * rng.standard_normal(n)
    given = np.repeat(batch.given, n, axis=0)
    imperial = np.repeat(batch.imperial, n)
    assert batch.hq is not None
    hq = np.repeat(batch.hq, n, axis=0)

    def kernel() -> None:
        solve(raw, given, imperial, ("exact",), WANTED, hq)

    def lapack() -> None:
        np.linalg.eigvals(stack)

    mc()  # compiled or loaded before timing
    kernel()
    t_mc, t_kernel, t_eig = best([mc, kernel, lapack], args.repeat)
    result = {
        "samples": n,
        "threads": numba.get_num_threads(),
        "mc_s": round(t_mc, 3),
        "kernel_s": round(t_kernel, 3),
        "eigvals_1e5_s": round(t_eig, 3),
        "mc_vs_eigvals": round(t_mc / t_eig, 2),
        "kernel_vs_eigvals": round(t_kernel / t_eig, 2),
        "target": 3.0,
        "met": t_mc / t_eig <= 3.0,
        "machine": platform.processor() or platform.machine(),
        "date": time.strftime("%Y-%m-%d"),
    }
    print(json.dumps(result))


if __name__ == "__main__":
    main()
