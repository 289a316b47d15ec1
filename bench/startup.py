"""A first start: the service and ``drcore.warmup()`` with an empty numba cache, then a warm one.

Prints one JSON line per measurement:

- service: ``python -m service`` from exec to the first ``/healthz`` 200, the first ``/readyz``
  503 (the server listening while the kernel compiles) and the first ``/readyz`` 200, each
  polled every 20 ms; with a fresh ``NUMBA_CACHE_DIR`` (a first start), then again with the
  cache it filled. Targets: ``/healthz`` within 5 s, ``/readyz`` within 15 s of starting, on a
  quiet build machine with an empty cache.
- warmup: ``drcore.warmup()`` in a fresh process (its import apart), with an empty cache and
  with a warm one, of which ``drcore.evaluate.warmup_small()`` (what the service's readiness
  waits for: the kernel's first pass; the rest is the derived pass, LAPACK's second pass, the
  parallel loops and the yaw damper), and the number of compiled specializations (numba's
  ``signatures`` of every compiled function of drcore) after it. ``duplicated`` lists the
  functions compiled more than once beyond :data:`TWICE`, those compiled twice by design.

The machine is shared and its load moves compile times by tens of percent: the load average
is printed beside each line, and ``--root`` measures another checkout (an older commit, say)
in the same run, for a before-and-after that the load shifts alike::

    python bench/startup.py [--rounds 1] [--root /path/to/other/checkout]
"""

from __future__ import annotations

import argparse
import json
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
POLL_S = 0.02
LIMIT_S = 300.0
TWICE = {
    f"drcore.kernel.{f}": 2 for f in ("_exact_roots", "_row", "_rows_serial", "_rows_parallel")
}
"""Compiled once for the first pass and once for LAPACK's second (``w`` None or the roots)."""

# Run in a fresh process: drcore's warmup timed apart from its import, and its compiled
# functions' specializations counted (numba's public ``signatures`` of each dispatcher).
_WARMUP = """
import importlib, json, pkgutil, time
t0 = time.perf_counter()
import drcore, drcore.physics
t1 = time.perf_counter()
# What a service waits for, where it is apart (drcore.evaluate is also the function's name).
small = getattr(importlib.import_module("drcore.evaluate"), "warmup_small", None)
if small is not None:
    small()
ts = time.perf_counter()
drcore.warmup()
t2 = time.perf_counter()
from numba.extending import is_jitted
names = ["drcore.kernel", "drcore.writers", "drcore.lapack"]
names += ["drcore.physics." + m.name for m in pkgutil.iter_modules(drcore.physics.__path__)]
counts = {}
for name in names:
    try:
        module = importlib.import_module(name)
    except ImportError:
        continue
    for attr, obj in vars(module).items():
        if is_jitted(obj) and obj.py_func.__module__ == name:
            counts[name + "." + attr] = len(obj.signatures)
small_s = ts - t1 if small is not None else None
print(json.dumps({"import_s": t1 - t0, "small_s": small_s, "warmup_s": t2 - t1, "counts": counts}))
"""


def _env(root: Path, cache: str) -> dict[str, str]:
    env = {k: v for k, v in os.environ.items() if not k.startswith("DRCORE_")}
    env.pop("PROMETHEUS_MULTIPROC_DIR", None)
    env["PYTHONPATH"] = os.pathsep.join((str(root / "src"), str(root)))
    env["NUMBA_CACHE_DIR"] = cache
    env["PYTHONDONTWRITEBYTECODE"] = "1"  # leave the other checkout as it is
    return env


def _free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _status(port: int, path: str) -> int | None:
    """The status of ``GET path`` on a fresh connection (raw socket: bench/http.py shadows the
    standard library's http for the scripts here), None while nothing listens."""
    try:
        with socket.create_connection(("127.0.0.1", port), timeout=5) as s:
            s.sendall(f"GET {path} HTTP/1.1\r\nHost: b\r\nConnection: close\r\n\r\n".encode())
            head = s.recv(64)
    except OSError:
        return None
    parts = head.split(b" ", 2)
    return int(parts[1]) if len(parts) > 1 and parts[1].isdigit() else None


def _load() -> float:
    return round(os.getloadavg()[0], 2)


def service_start(root: Path, cache: str) -> dict[str, Any]:
    """Seconds from exec to the first /healthz 200, /readyz 503 and /readyz 200."""
    port = _free_port()
    cmd = [sys.executable, "-m", "service", "--host", "127.0.0.1", "--port", str(port),
           "--log-level", "warning"]  # fmt: skip
    load = _load()
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, cwd=root, env=_env(root, cache), stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)  # fmt: skip
    found: dict[str, float | None] = {"healthz_s": None, "readyz_503_s": None, "readyz_s": None}
    try:
        while found["readyz_s"] is None:
            now = time.perf_counter() - t0
            if proc.poll() is not None or now > LIMIT_S:
                raise RuntimeError(f"the service did not become ready ({now:.0f} s)")
            if found["healthz_s"] is None and _status(port, "/healthz") == 200:
                found["healthz_s"] = time.perf_counter() - t0
            if found["healthz_s"] is not None:
                status = _status(port, "/readyz")
                if status == 503 and found["readyz_503_s"] is None:
                    found["readyz_503_s"] = time.perf_counter() - t0
                elif status == 200:
                    found["readyz_s"] = time.perf_counter() - t0
            time.sleep(POLL_S)
    finally:
        proc.send_signal(signal.SIGTERM)
        try:
            proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()
    out = {k: None if v is None else round(v, 2) for k, v in found.items()}
    return {**out, "load_before": load, "load_after": _load()}


def warmup(root: Path, cache: str) -> dict[str, Any]:
    load = _load()
    done = subprocess.run([sys.executable, "-c", _WARMUP], cwd=root, env=_env(root, cache),
                          capture_output=True, text=True, check=True)  # fmt: skip
    got = json.loads(done.stdout.strip().splitlines()[-1])
    counts: dict[str, int] = got["counts"]
    small = got["small_s"]
    return {"import_s": round(got["import_s"], 2), "warmup_s": round(got["warmup_s"], 2),
            "warmup_small_s": None if small is None else round(small, 2),
            "specializations": sum(counts.values()),
            "functions_compiled": sum(1 for n in counts.values() if n),
            "duplicated": {k: n for k, n in sorted(counts.items()) if n > TWICE.get(k, 1)},
            "load_before": load, "load_after": _load()}  # fmt: skip


def measure(root: Path, rounds: int) -> None:
    label = str(root)
    for r in range(rounds):
        with tempfile.TemporaryDirectory(prefix="drcore-numba-") as cache:
            for state in ("empty", "warm"):
                line = {"benchmark": "startup.service", "root": label, "round": r,
                        "cache": state, **service_start(root, cache)}  # fmt: skip
                print(json.dumps(line), flush=True)
        with tempfile.TemporaryDirectory(prefix="drcore-numba-") as cache:
            for state in ("empty", "warm"):
                line = {"benchmark": "startup.warmup", "root": label, "round": r,
                        "cache": state, **warmup(root, cache)}  # fmt: skip
                if state == "warm":  # loaded, not compiled: its counts say nothing
                    for key in ("specializations", "functions_compiled", "duplicated"):
                        line.pop(key)
                print(json.dumps(line), flush=True)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=1)
    parser.add_argument("--root", type=Path, action="append", default=[],
                        help="another checkout to measure too (repeatable)")  # fmt: skip
    args = parser.parse_args()
    for root in [*args.root, ROOT]:
        measure(root.resolve(), args.rounds)


if __name__ == "__main__":
    main()
