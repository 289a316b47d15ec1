"""Where the time goes: the parts behind the README's "What the one path costs" (absolute times,
each the best of several interleaved rounds, and each part's share of the whole it belongs
to). Prints one JSON line per group:

- ``kernel``: ``kernel.solve`` on 100,000 aircraft on one thread, with every default output,
  one column, the three methods' eigenvalues, and their eigenvalues and eigenvectors.
- ``evaluate``: ``evaluate(a)`` for one aircraft, and its parts: reading it
  (``drcore.inputs.normalize``), the kernel (``kernel.solve``), the report.
- ``in_process``: requests through the whole ASGI app with no socket (the jet; a batch of 10 as
  rows and as columns; ``/healthz``) against the bare echo app, and the single route's parts.
- ``rows_batch``: 10,000 aircraft as rows: the service's schema reading the body, ``drcore.inputs``
  reading what it yields, and the kernel.
- ``startup``: in a fresh process, importing ``service.main``, numba's first load of any
  compiled function (a small one), and the rest of ``drcore.warmup()``.

    python bench/parts.py
"""

from __future__ import annotations

import asyncio
import json
import subprocess
import sys
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
# This folder holds http.py, which must not shadow the standard library's for the service.
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != HERE]
sys.path.insert(0, str(HERE.parent))

import numba  # noqa: E402
import numpy as np  # noqa: E402

import drcore  # noqa: E402
import service.main  # noqa: E402
from bench import baseline_app  # noqa: E402
from drcore import kernel  # noqa: E402
from drcore.inputs import normalize  # noqa: E402
from drcore.report import columns as report_columns  # noqa: E402
from drcore.report.dicts import reports  # noqa: E402
from drcore.report.encoded import encode  # noqa: E402
from service import schemas  # noqa: E402
from service.routes import dutch_roll  # noqa: E402

sys.path.append(str(HERE))
from core import best, random_fleet  # noqa: E402


def per_call(calls: dict[str, Callable[[], Any]], repeat: int, number: int = 1) -> dict[str, float]:
    """Seconds per call of each, by :func:`core.best` (the best of ``repeat`` interleaved
    rounds) of ``number`` calls in a row."""

    def rounds(call: Callable[[], Any]) -> Callable[[], None]:
        def run() -> None:
            for _ in range(number):
                call()

        return run

    times = best([rounds(call) for call in calls.values()], repeat)
    return {name: t / number for name, t in zip(calls, times, strict=True)}


def kernel_parts(n: int = 100_000) -> dict[str, Any]:
    batch = normalize(random_fleet(n), "imperial")
    m = drcore.DEFAULT_METHODS
    states = ("beta", "pbar", "rbar", "xi", "phi", "psi")
    eig = [f"{x}.eigenvalue.{p}" for x in m for p in ("re", "im")]
    vec = eig + [f"{x}.eigenvector.{s}.{p}" for x in m for s in states for p in ("re", "im")]
    wanted: dict[str, list[str] | None] = {
        "all": None,
        "one_column": ["exact.eigenvalue.re"],
        "eigenvalues": eig,
        "eigenvalues_eigenvectors": vec,
    }
    args = (batch.raw, batch.given, batch.imperial, m)
    threads = numba.get_num_threads()
    numba.set_num_threads(1)
    try:
        calls = {k: (lambda w=w: kernel.solve(*args, w)) for k, w in wanted.items()}
        per_call(calls, 3)  # a first round of each is slower in a new process, for every call
        t = per_call(calls, 7)
    finally:
        numba.set_num_threads(threads)
    return {"part": "kernel", "n": n, **{f"{k}_ms": round(v * 1e3, 1) for k, v in t.items()},
            "all_us_per_aircraft": round(t["all"] / n * 1e6, 2)}  # fmt: skip


def evaluate_parts() -> dict[str, Any]:
    jet = drcore.examples()["jet-transport"]
    m = drcore.DEFAULT_METHODS
    batch = normalize([jet])
    sol = kernel.solve(batch.raw, batch.given, batch.imperial, m)
    t = per_call(
        {
            "evaluate": lambda: drcore.evaluate(jet),
            "normalize": lambda: normalize([jet]),
            "kernel": lambda: kernel.solve(batch.raw, batch.given, batch.imperial, m),
            "report": lambda: reports(sol, batch.names, batch.units),
        },
        7,
        2000,
    )
    return {"part": "evaluate", **{f"{k}_us": round(v * 1e6, 1) for k, v in t.items()}}


def _scope(path: str, method: str, body: bytes) -> dict[str, Any]:
    return {"type": "http", "asgi": {"version": "3.0"}, "http_version": "1.1", "method": method,
            "scheme": "http", "path": path, "raw_path": path.encode(), "query_string": b"",
            "root_path": "", "client": ("127.0.0.1", 5000), "server": ("127.0.0.1", 8000),
            "headers": [(b"host", b"127.0.0.1"), (b"content-type", b"application/json"),
                        (b"content-length", str(len(body)).encode())]}  # fmt: skip


async def _call(app: Any, path: str, method: str, body: bytes) -> int:
    sent = False

    async def receive() -> dict[str, Any]:
        nonlocal sent
        if not sent:
            sent = True
            return {"type": "http.request", "body": body, "more_body": False}
        await asyncio.sleep(60)  # the client stays; the app does not wait for it
        return {"type": "http.disconnect"}

    status = 0

    async def send(message: dict[str, Any]) -> None:
        nonlocal status
        if message["type"] == "http.response.start":
            status = message["status"]

    await app(_scope(path, method, body), receive, send)
    return status


def in_process() -> dict[str, Any]:
    import bench.http as http_bench  # only now: it puts this folder on the path itself

    jet = drcore.examples()["jet-transport"]
    single = json.dumps(jet).encode()
    rows = json.dumps({"aircraft": http_bench.fleet_rows(10, seed=5)}).encode()
    cols = json.dumps(http_bench.fleet_columns(10, seed=5)).encode()
    ours, echo = service.main.app, baseline_app.app
    cases = {
        "single": (ours, "/v1/dutch-roll", "POST", single),
        "rows_10": (ours, "/v1/dutch-roll/batch", "POST", rows),
        "columns_10": (ours, "/v1/dutch-roll/batch", "POST", cols),
        "healthz": (ours, "/healthz", "GET", b""),
        "echo": (echo, "/echo", "POST", single),
    }

    async def measure() -> dict[str, float]:
        for app, path, method, body in cases.values():
            for _ in range(100):
                if await _call(app, path, method, body) != 200:
                    raise RuntimeError(f"{path} did not answer 200")
        times = dict.fromkeys(cases, float("inf"))
        for _ in range(7):
            for name, (app, path, method, body) in cases.items():
                t0 = time.perf_counter()
                for _ in range(300):
                    await _call(app, path, method, body)
                times[name] = min(times[name], (time.perf_counter() - t0) / 300)
        return times

    t = asyncio.run(measure())
    data = dutch_roll._parse(dutch_roll._REQUEST, single)
    data.pop("methods", None)
    m = schemas.DEFAULT_METHODS
    (report,) = next(drcore.evaluate_batch_blocks([data], m, encodable=True))
    parts = per_call(
        {
            "read_body": lambda: dutch_roll._parse(dutch_roll._REQUEST, single),
            "evaluate": lambda: next(drcore.evaluate_batch_blocks([data], m, encodable=True)),
            "write": lambda: dutch_roll.JSONResponse(encode(report)),
        },
        7,
        2000,
    )
    return {"part": "in_process", **{f"{k}_us": round(v * 1e6) for k, v in t.items()},
            **{f"single_{k}_us": round(v * 1e6, 1) for k, v in parts.items()}}  # fmt: skip


def rows_batch(n: int = 10_000) -> dict[str, Any]:
    import bench.http as http_bench

    rows = http_bench.fleet_rows(n)
    body = json.dumps({"aircraft": rows}).encode()
    _, read = schemas.batch_readers(n)  # the envelope and every aircraft, read in one pass
    data = dutch_roll._parse(read, body)
    items = data["aircraft"]
    batch = normalize(items)
    m = drcore.DEFAULT_METHODS
    t = per_call(
        {
            "schema": lambda: dutch_roll._parse(read, body),
            "inputs": lambda: normalize(items),
            "kernel": lambda: kernel.solve(batch.raw, batch.given, batch.imperial, m),
        },
        5,
    )
    return {"part": "rows_batch", "n": n, **{f"{k}_ms": round(v * 1e3, 1) for k, v in t.items()}}


_STARTUP = """
import time
t0 = time.perf_counter()
import service.main
t1 = time.perf_counter()
from drcore.physics import modes
modes.modulus(1 + 1j)
t2 = time.perf_counter()
import drcore
drcore.warmup()
t3 = time.perf_counter()
print(t1 - t0, t2 - t1, t3 - t2)
"""


def startup(rounds: int = 3) -> dict[str, Any]:
    runs = []
    for _ in range(rounds):
        out = subprocess.run([sys.executable, "-c", _STARTUP], cwd=HERE.parent, check=True,
                             capture_output=True, text=True).stdout  # fmt: skip
        runs.append([float(x) for x in out.split()])
    imp, first, rest = np.min(np.array(runs), axis=0)
    return {"part": "startup", "import_service_s": round(imp, 3),
            "numba_first_load_s": round(first, 3), "rest_of_warmup_s": round(rest, 3)}  # fmt: skip


def main() -> None:
    drcore.warmup()
    report_columns.layout(drcore.DEFAULT_METHODS)
    for part in (kernel_parts(), evaluate_parts(), in_process(), rows_batch(), startup()):
        print(json.dumps(part))


if __name__ == "__main__":
    main()
