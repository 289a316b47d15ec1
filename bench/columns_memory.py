"""Peak memory of ``evaluate_columns`` on 1,000,000 aircraft: two fields against every default
column. Prints one JSON line.

Peak is tracemalloc's (NumPy's allocations are traced), counted from after the input columns
are built, so it is the evaluation's and its answer's alone.

    python bench/columns_memory.py [--n 1000000] [--fields damping_ratio,natural_frequency_rad_s]
"""

from __future__ import annotations

import argparse
import datetime
import json
import tracemalloc
from typing import Any

from core import random_fleet  # bench/ is the script's directory, so on sys.path

import drcore


def _peak(columns: dict[str, Any], fields: list[str] | None) -> tuple[int, int]:
    """(peak bytes, bytes of the answer's arrays and masks)."""
    tracemalloc.start()
    tracemalloc.reset_peak()
    answer = drcore.evaluate_columns(columns, "imperial", fields=fields)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    held = 0
    for group in answer.values():
        for col in group.values():
            held += col.nbytes
    del answer
    return peak, held


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--n", type=int, default=1_000_000)
    parser.add_argument("--fields", default="damping_ratio,natural_frequency_rad_s")
    args = parser.parse_args()
    fields = [f for f in args.fields.split(",") if f]
    columns = random_fleet(args.n)
    drcore.evaluate_columns({k: v[:10] for k, v in columns.items()}, "imperial")  # compiled
    few_peak, few_held = _peak(columns, fields)
    all_peak, all_held = _peak(columns, None)
    print(
        json.dumps(
            {
                "date": datetime.date.today().isoformat(),
                "n": args.n,
                "methods": list(drcore.DEFAULT_METHODS),
                "fields": fields,
                "peak_mb_fields": round(few_peak / 1e6, 1),
                "peak_mb_all": round(all_peak / 1e6, 1),
                "answer_mb_fields": round(few_held / 1e6, 1),
                "answer_mb_all": round(all_held / 1e6, 1),
                "peak_fields_vs_all": round(few_peak / all_peak, 4),
            }
        )
    )


if __name__ == "__main__":
    main()
