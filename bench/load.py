"""A bounded load test of the real server: concurrent keep-alive clients mixing single
evaluations, batches, sweeps and bad requests, for a few rounds against ``--workers 2``.

Starts ``python -m service`` itself on a free 127.0.0.1 port (loopback only), runs ``--rounds``
rounds of ``--seconds`` each with ``--clients`` connections, stops the server with SIGTERM and
prints one JSON summary: per round the throughput, p50/p99 latency overall and per kind, the
statuses, the 5xx and dropped connections, and the resident memory of each server process at the
round's end (from /proc/<pid>/status of the server and its children); then whether memory stayed
flat across rounds. Exits 1 if any request got a 5xx or an unexpected status, a connection was
dropped, or the server did not stop cleanly.

    python bench/load.py [--rounds 3] [--seconds 30] [--clients 16] [--workers 2]

A client is a raw asyncio connection (an HTTP library would take the CPU the server needs on a
two-core machine). A request the server answers with ``Connection: close`` (the 413 of a declared
oversized body) is followed by a new connection; that is not a drop. A drop is a connection that
fails or closes while a request on it is unanswered.
"""

from __future__ import annotations

import argparse
import asyncio
import contextlib
import json
import os
import platform
import random
import signal
import socket
import subprocess
import sys
import tempfile
import time
from collections import Counter, defaultdict
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "src"))

import drcore  # noqa: E402


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def descendants(pid: int) -> list[int]:
    """Every process whose parent chain reaches ``pid``."""
    parents: dict[int, int] = {}
    for entry in os.listdir("/proc"):
        if entry.isdigit():
            with (
                contextlib.suppress(OSError, ValueError, IndexError),
                open(f"/proc/{entry}/stat") as fh,
            ):
                parents[int(entry)] = int(fh.read().rpartition(")")[2].split()[1])
    found, frontier = [], [pid]
    while frontier:
        parent = frontier.pop()
        children = [p for p, pp in parents.items() if pp == parent]
        found += children
        frontier += children
    return found


def status_kb(pid: int, key: str) -> int:
    with contextlib.suppress(OSError), open(f"/proc/{pid}/status") as fh:
        for line in fh:
            if line.startswith(key + ":"):
                return int(line.split()[1])
    return 0


def process_name(pid: int) -> str:
    with contextlib.suppress(OSError), open(f"/proc/{pid}/cmdline", "rb") as fh:
        args = fh.read().split(b"\0")
        if b"multiprocessing.resource_tracker" in b" ".join(args):
            return "resource_tracker"
        return "worker" if any(b"spawn_main" in a for a in args) else "main"
    return "gone"


# -- the requests ---------------------------------------------------------------------------


def _columns(rows: list[dict[str, Any]]) -> dict[str, list[Any]]:
    flat = [
        {k: v for k, v in r.items() if k not in ("name", "units", "derivatives")} | r["derivatives"]
        for r in rows
    ]
    return {k: [f[k] for f in flat] for k in flat[0]}


def _request(method: str, path: str, body: bytes = b"", extra: str = "") -> bytes:
    head = f"{method} {path} HTTP/1.1\r\nHost: 127.0.0.1\r\n"
    if method == "POST":
        head += f"Content-Type: application/json\r\nContent-Length: {len(body)}\r\n"
    return (head + extra + "\r\n").encode() + body


def request_mix() -> list[tuple[str, float, bytes, int]]:
    """``(kind, weight, raw request, expected status)``."""
    examples = drcore.examples()
    jet, light = examples["jet-transport"], examples["light-airplane"]
    rng = random.Random(7)
    fleet = []
    for i in range(200):
        base = jet if i % 2 else light
        row = {**base, "ixx": base["ixx"] * rng.uniform(0.7, 1.3), "name": f"a{i}"}
        fleet.append(row)
    sweep = {
        "aircraft": jet,
        "parameter": "Cl_pbar",
        "values": {"start": -0.9, "stop": -0.05, "num": 25},
    }
    rows = {"aircraft": fleet[:20]}
    columns = {"columns": _columns(fleet), "units": "imperial"}
    oversized = _request("POST", "/v1/dutch-roll").replace(
        b"Content-Length: 0", b"Content-Length: 100000000"
    )

    def post(path: str, body: Any) -> bytes:
        return _request("POST", path, json.dumps(body).encode())

    return [
        ("single", 50, post("/v1/dutch-roll", jet), 200),
        ("single_light", 10, post("/v1/dutch-roll", light), 200),
        ("batch_rows_20", 12, post("/v1/dutch-roll/batch", rows), 200),
        ("batch_columns_200", 4, post("/v1/dutch-roll/batch", columns), 200),
        ("sweep_25", 4, post("/v1/dutch-roll/sweep", sweep), 200),
        ("examples", 4, _request("GET", "/v1/examples"), 200),
        ("bad_json", 5, _request("POST", "/v1/dutch-roll", b'{"units": "si",'), 422),
        ("bad_field", 5, post("/v1/dutch-roll", {**jet, "span": -1.0}), 422),
        ("not_found", 3, _request("GET", "/v1/nowhere"), 404),
        ("too_large_declared", 3, oversized, 413),
    ]


# -- the client -----------------------------------------------------------------------------


class Dropped(Exception):
    pass


async def read_response(reader: asyncio.StreamReader) -> tuple[int, bool]:
    """Read one response; return its status and whether the server will close."""
    try:
        head = await reader.readuntil(b"\r\n\r\n")
    except (asyncio.IncompleteReadError, ConnectionError) as exc:
        raise Dropped(str(exc)) from None
    lines = head.split(b"\r\n")
    status = int(lines[0].split()[1])
    length, close = 0, False
    for line in lines[1:]:
        name, _, value = line.partition(b":")
        name = name.strip().lower()
        if name == b"content-length":
            length = int(value)
        elif name == b"connection" and b"close" in value.lower():
            close = True
        elif name == b"transfer-encoding" and b"chunked" in value.lower():
            length = -1
    try:
        if length == -1:
            while True:
                size = int((await reader.readuntil(b"\r\n")).strip(), 16)
                await reader.readexactly(size + 2)
                if size == 0:
                    break
        elif length:
            await reader.readexactly(length)
    except (asyncio.IncompleteReadError, ConnectionError) as exc:
        raise Dropped(str(exc)) from None
    return status, close


class Round:
    def __init__(self) -> None:
        self.latency: dict[str, list[float]] = defaultdict(list)
        self.statuses: Counter[int] = Counter()
        self.unexpected: Counter[str] = Counter()
        self.dropped = 0
        self.connections = 0


async def client(port: int, mix: list[Any], rng: random.Random, stop: float, out: Round) -> None:
    kinds = [m[0] for m in mix]
    weights = [m[1] for m in mix]
    by_kind = {m[0]: m for m in mix}
    # Each kind once first, in this client's order, then by weight: every round sends each
    # kind however few requests a busy machine lets it make.
    first = rng.sample(kinds, len(kinds))
    writer: asyncio.StreamWriter | None = None
    reader: asyncio.StreamReader | None = None
    try:
        while time.monotonic() < stop:
            if writer is None:
                reader, writer = await asyncio.open_connection("127.0.0.1", port)
                out.connections += 1
            assert reader is not None
            kind = first.pop() if first else rng.choices(kinds, weights)[0]
            _, _, raw, expected = by_kind[kind]
            t0 = time.perf_counter()
            try:
                writer.write(raw)
                await writer.drain()
                status, close = await read_response(reader)
            except (Dropped, ConnectionError):
                out.dropped += 1
                writer.close()
                writer = None
                continue
            out.latency[kind].append(time.perf_counter() - t0)
            out.statuses[status] += 1
            if status != expected:
                out.unexpected[f"{kind}:{status}"] += 1
            if close:
                writer.close()
                with contextlib.suppress(Exception):
                    await writer.wait_closed()
                writer = None
    finally:
        if writer is not None:
            writer.close()
            with contextlib.suppress(Exception):
                await writer.wait_closed()


def quantile(values: list[float], q: float) -> float:
    ordered = sorted(values)
    return ordered[min(len(ordered) - 1, int(q * len(ordered)))]


async def run_round(
    port: int, mix: list[Any], clients: int, seconds: float, seed: int
) -> tuple[Round, float]:
    out = Round()
    stop = time.monotonic() + seconds
    t0 = time.perf_counter()
    tasks = [client(port, mix, random.Random(seed * 1000 + k), stop, out) for k in range(clients)]
    await asyncio.gather(*tasks)
    return out, time.perf_counter() - t0


# -- the server -----------------------------------------------------------------------------


def start_server(port: int, workers: int, log: Any) -> subprocess.Popen[bytes]:
    env = {k: v for k, v in os.environ.items() if not k.startswith("DRCORE_")}
    env.pop("PROMETHEUS_MULTIPROC_DIR", None)
    env["PYTHONPATH"] = os.pathsep.join((str(ROOT / "src"), str(ROOT)))
    command = [sys.executable, "-m", "service", "--host", "127.0.0.1", "--port", str(port),
               "--workers", str(workers)]  # fmt: skip
    proc = subprocess.Popen(command, cwd=ROOT, env=env, stdout=log, stderr=log)
    deadline = time.monotonic() + 60
    while True:
        if proc.poll() is not None:
            raise RuntimeError(f"the server exited with {proc.returncode}")
        with (
            contextlib.suppress(OSError),
            socket.create_connection(("127.0.0.1", port), timeout=2) as s,
        ):
            s.sendall(_request("GET", "/readyz", extra="Connection: close\r\n"))
            if s.recv(64).startswith(b"HTTP/1.1 200"):
                workers_up = sum(process_name(p) == "worker" for p in descendants(proc.pid))
                if workers == 1 or workers_up >= workers:
                    break
        if time.monotonic() > deadline:
            proc.kill()
            raise RuntimeError("the server did not come up within 60 s")
        time.sleep(0.2)
    time.sleep(1.0 if workers > 1 else 0.2)  # every worker through its startup
    return proc


def memory(proc: subprocess.Popen[bytes]) -> dict[str, Any]:
    pids = [proc.pid, *descendants(proc.pid)]
    return {
        str(pid): {
            "role": process_name(pid),
            "rss_mb": round(status_kb(pid, "VmRSS") / 1024, 1),
            "peak_rss_mb": round(status_kb(pid, "VmHWM") / 1024, 1),
        }
        for pid in pids
    }


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--seconds", type=float, default=30.0)
    parser.add_argument("--clients", type=int, default=16)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument(
        "--rss-growth-mb",
        type=float,
        default=20.0,
        help="the most a process may grow from the end of round 1 to the last",
    )
    args = parser.parse_args(argv)
    if not (1 <= args.rounds <= 20 and 0 < args.seconds <= 120 and 1 <= args.clients <= 256):
        parser.error("bounded: 1..20 rounds of at most 120 s, 1..256 clients")

    mix = request_mix()
    port = free_port()
    rounds: list[dict[str, Any]] = []
    sent = 0
    with tempfile.TemporaryFile() as log:
        proc = start_server(port, args.workers, log)
        try:
            for r in range(args.rounds):
                result, elapsed = asyncio.run(run_round(port, mix, args.clients, args.seconds, r))
                every = [x for values in result.latency.values() for x in values]
                sent += len(every) + result.dropped
                rounds.append({
                    "round": r + 1,
                    "seconds": round(elapsed, 2),
                    "requests": len(every),
                    "throughput_rps": round(len(every) / elapsed, 1),
                    "p50_ms": round(quantile(every, 0.50) * 1e3, 2),
                    "p99_ms": round(quantile(every, 0.99) * 1e3, 2),
                    "by_kind": {
                        kind: {"n": len(v), "p50_ms": round(quantile(v, 0.5) * 1e3, 2),
                               "p99_ms": round(quantile(v, 0.99) * 1e3, 2)}
                        for kind, v in sorted(result.latency.items())
                    },
                    "statuses": {str(k): v for k, v in sorted(result.statuses.items())},
                    "server_errors_5xx": sum(v for k, v in result.statuses.items() if k >= 500),
                    "unexpected": dict(result.unexpected),
                    "dropped_connections": result.dropped,
                    "connections_opened": result.connections,
                    "memory": memory(proc),
                })  # fmt: skip
        finally:
            proc.send_signal(signal.SIGTERM)
            try:
                exit_code = proc.wait(timeout=30)
            except subprocess.TimeoutExpired:
                proc.kill()
                exit_code = proc.wait()
        log.seek(0)
        lines = log.read().decode(errors="replace").splitlines()
    access = 0  # the access-log lines of the load's requests (not of the readiness probes)
    for line in lines:
        with contextlib.suppress(ValueError, AttributeError):
            entry = json.loads(line)
            access += entry.get("logger") == "service.access" and entry["path"] != "/readyz"

    first, last = rounds[0]["memory"], rounds[-1]["memory"]
    growth = {
        pid: round(last[pid]["rss_mb"] - first[pid]["rss_mb"], 1)
        for pid in first
        if pid in last and first[pid]["role"] != "resource_tracker"
    }
    flat = all(g <= args.rss_growth_mb for g in growth.values())
    ok = (
        all(r["server_errors_5xx"] == 0 and not r["unexpected"] and r["dropped_connections"] == 0
            for r in rounds)
        and exit_code == 0 and flat
    )  # fmt: skip
    summary = {
        "benchmark": "load: mixed single, batch, sweep and bad requests",
        "workers": args.workers,
        "clients": args.clients,
        "rounds": rounds,
        "rss_growth_mb_round1_to_last": growth,
        "memory_flat": flat,
        "access_log_lines": access,
        "requests_sent": sent,
        "server_exit_code": exit_code,
        "ok": ok,
        "machine": {"cpus": os.cpu_count(), "python": platform.python_version()},
        "mix": {kind: {"weight": w, "expect": e} for kind, w, _, e in mix},
    }
    print(json.dumps(summary, indent=2))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())
