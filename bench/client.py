"""``drcore.client`` on a columnar batch of 100,000 aircraft: in process, against one server,
and spread over two replicas, in aircraft/s. The servers are real (``python -m service`` on
loopback, one worker each), started and stopped here.

    python bench/client.py [--n 100000] [--repeat 3]

Prints one JSON line. The client splits the batch at the server's limit (10,000) and sends
``concurrency`` requests at a time, over the base URLs in turn.
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parents[1]
if Path(sys.path[0]).resolve() == ROOT / "bench":
    sys.path[0] = str(ROOT)  # bench/http.py would stand in for the standard library's http

import numpy as np  # noqa: E402

import drcore  # noqa: E402
from drcore.client import Client  # noqa: E402
from tests.service.live import LiveServer  # noqa: E402


def _fleet(n: int) -> dict[str, Any]:
    rng = np.random.default_rng(0)
    base = drcore.examples()["jet-transport"]
    cols: dict[str, Any] = {}
    for key in ("wing_area", "span", "weight", "ixx", "izz", "airspeed", "density"):
        cols[key] = base[key] * np.exp(rng.uniform(-0.4, 0.4, n))
    for key, value in base["derivatives"].items():
        cols[key] = value * rng.uniform(0.6, 1.4, n) if value else np.zeros(n)
    return cols


def _best(call: Callable[[], Any], repeat: int) -> float:
    call()
    times = []
    for _ in range(repeat):
        t0 = time.perf_counter()
        call()
        times.append(time.perf_counter() - t0)
    return min(times)


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--n", type=int, default=100_000)
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--concurrency", type=int, default=4)
    args = parser.parse_args()
    cols = _fleet(args.n)
    out: dict[str, Any] = {"benchmark": "client", "n": args.n, "concurrency": args.concurrency}
    out["inprocess_aircraft_per_s"] = round(
        args.n / _best(lambda: drcore.evaluate_columns(cols, "imperial"), args.repeat)
    )
    with LiveServer() as a, LiveServer() as b:
        for label, urls in (("one_server", [a.base]), ("two_replicas", [a.base, b.base])):
            with Client(urls, concurrency=args.concurrency, timeout=120) as client:
                seconds = _best(lambda c=client: c.evaluate_columns(cols, "imperial"), args.repeat)
            out[f"{label}_aircraft_per_s"] = round(args.n / seconds)
    out["two_replicas_vs_one"] = round(
        out["two_replicas_aircraft_per_s"] / out["one_server_aircraft_per_s"], 3
    )
    print(json.dumps(out))


if __name__ == "__main__":
    main()
