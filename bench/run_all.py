"""Run every benchmark, one after the other, and print their JSON lines.

    python bench/run_all.py        (or: make bench)

Each benchmark measures a ratio against a baseline in the same run (the machine is shared and
absolute times drift); each starts and stops any server it needs, on loopback.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent
SCRIPTS = [
    "core.py",
    "plausibility.py",
    "uncertainty.py",
    "http.py",
    "load.py",
    "client.py",
    "dask_scale.py",
    "duplicate_keys.py",
]


def main() -> int:
    status = 0
    for script in SCRIPTS:
        if not (HERE / script).exists():
            continue
        print(f"# bench/{script}", flush=True)
        status |= subprocess.call([sys.executable, str(HERE / script)], cwd=HERE.parent)
    return status


if __name__ == "__main__":
    sys.exit(main())
