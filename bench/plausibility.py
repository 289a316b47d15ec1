"""What the plausibility warnings cost the kernel: ``evaluate_columns`` on 100,000 aircraft on
one thread with every default column, against the same call with the plausibility group left
out (``fields`` naming every other column), interleaved, best of ``--repeat``. Prints one JSON
line: ``with_vs_without`` (no target; the inputs issue asks for the warnings, this is their
price).

    python bench/plausibility.py [--n 100000] [--repeat 7]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numba

sys.path.insert(0, str(Path(__file__).resolve().parent))

from core import random_fleet

import drcore
from drcore.report.table import METHOD_COLUMNS, OTHER_MODE_COLUMNS, RATIO_COLUMNS


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--n", type=int, default=100_000)
    parser.add_argument("--repeat", type=int, default=7)
    args = parser.parse_args()
    numba.set_num_threads(1)
    cols = random_fleet(args.n)
    others = [
        *(c.name for m in drcore.DEFAULT_METHODS for c in METHOD_COLUMNS[m]),
        *(c.name for c in (*OTHER_MODE_COLUMNS, *RATIO_COLUMNS)),
    ]
    calls = {
        "with": lambda: drcore.evaluate_columns(cols, "imperial"),
        "without": lambda: drcore.evaluate_columns(cols, "imperial", fields=others),
    }
    best = {k: float("inf") for k in calls}
    for f in calls.values():
        f()  # compiled and cached
    for _ in range(args.repeat):
        for k, f in calls.items():
            t = time.perf_counter()
            f()
            best[k] = min(best[k], time.perf_counter() - t)
    print(json.dumps({
        "n": args.n,
        "with_ms": round(best["with"] * 1e3, 1),
        "without_ms": round(best["without"] * 1e3, 1),
        "with_vs_without": round(best["with"] / best["without"], 3),
    }))  # fmt: skip


if __name__ == "__main__":
    main()
