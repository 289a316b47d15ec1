"""What orjson (in the ``client`` extra) buys ``drcore.client``: one call of 50,000 aircraft
against a real server (``python -m service`` on loopback, one worker, started and stopped
here), the client reading and writing its JSON with orjson, then with the standard library's
json, in turn, best of ``--repeat``.

    python bench/client_orjson.py [--n 50000] [--form columns|rows] [--repeat 3]

Prints one JSON line: each time in seconds and the ratio json / orjson. The server's own JSON
is orjson's in both: only the client's side changes.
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

import drcore  # noqa: E402
import drcore.client  # noqa: E402
from bench.client import _fleet  # noqa: E402
from drcore.client import Client  # noqa: E402
from tests.service.live import LiveServer  # noqa: E402


def _rows(n: int) -> list[dict[str, Any]]:
    """The fleet's aircraft as request rows."""
    cols = _fleet(n)
    base = drcore.examples()["jet-transport"]
    tops = [k for k in cols if k not in base["derivatives"]]
    return [
        {"units": "imperial", **{k: float(cols[k][i]) for k in tops},
         "derivatives": {k: float(cols[k][i]) for k in base["derivatives"]}}
        for i in range(n)
    ]  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--n", type=int, default=50_000)
    parser.add_argument("--form", choices=("columns", "rows"), default="columns")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    orjson = drcore.client._orjson
    assert orjson is not None, "orjson is not installed: pip install 'drcore[client]'"
    columns = _fleet(args.n) if args.form == "columns" else None
    rows = _rows(args.n) if args.form == "rows" else None
    times: dict[str, list[float]] = {"orjson": [], "json": []}
    with LiveServer() as server, Client(server.base, timeout=300) as client:
        call: Callable[[], Any]
        if columns is not None:
            call = lambda: client.evaluate_columns(columns, "imperial")  # noqa: E731
        else:
            assert rows is not None
            call = lambda: client.evaluate_batch(rows)  # noqa: E731
        call()  # the server's first call (its pools, the kernel's pages) not timed
        for _ in range(args.repeat):
            for label, module in (("orjson", orjson), ("json", None)):
                drcore.client._orjson = module
                t0 = time.perf_counter()
                call()
                times[label].append(time.perf_counter() - t0)
        drcore.client._orjson = orjson
    best = {k: min(v) for k, v in times.items()}
    print(json.dumps({
        "benchmark": "client_orjson", "form": args.form, "n": args.n, "repeat": args.repeat,
        "orjson_s": round(best["orjson"], 3), "json_s": round(best["json"], 3),
        "json_over_orjson": round(best["json"] / best["orjson"], 2),
    }))  # fmt: skip


if __name__ == "__main__":
    main()
