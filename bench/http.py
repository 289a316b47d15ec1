"""HTTP benchmarks of the performance issue, each a ratio against a baseline in the same run.

Starts every server it measures itself, on free 127.0.0.1 ports, bounded in requests and time,
and stops them. Timed on raw keep-alive sockets (an HTTP client library adds its own cost and
hides the server's). Prints one JSON line per target:

- batch:    10,000 aircraft in one POST /v1/dutch-roll/batch (default methods, full reports),
            aircraft/s against the afternoon baseline (bench/baseline_app.py) as it was measured:
            uvicorn's pure-Python stack (``--http h11 --loop asyncio``). Target >= 1.2. Also
            against the same baseline app on the server stack ``python -m service`` runs
            (httptools and uvloop), so that the stack's share of the ratio shows.
- columns:  the same 10,000 as columns, aircraft/s against the rows form. Target >= 3.
- single:   p50 latency of POST /v1/dutch-roll (the jet) against a bare FastAPI echo of the
            same body on the same server stack (``--http``/``--loop`` of ``python -m service``).
            Target <= 1.3.
- small:    p50 of a batch of 10 aircraft (rows, and columns) against the single request's p50,
            as an optimiser's finite differences send them. Target <= 1.5.
- startup:  ``python -m service`` from exec to ``/readyz`` 200 (the compiled kernel cached)
            against a bare FastAPI app's start to its first answer. Target <= 3.
- workers:  --workers 2 against --workers 1, batch aircraft/s under 4 concurrent clients.
            Target >= 1.7.
- memory:   peak resident memory of the server over the 10,000-aircraft batches. Target < 300 MB.

    python bench/http.py [--only batch,single,small,startup,workers] [--rounds 5]
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import platform
import signal
import socket
import statistics
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "bench"))

from core import random_fleet  # noqa: E402

import drcore  # noqa: E402

UVICORN_OPTIONS = ["--log-level", "warning", "--no-access-log"]
# The afternoon baseline's stack: uvicorn's defaults when it was measured (no uvicorn[standard]).
AFTERNOON_STACK = ["--http", "h11", "--loop", "asyncio"]


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


class Client:
    """One keep-alive HTTP/1.1 connection on a raw socket."""

    def __init__(self, port: int) -> None:
        self.sock = socket.create_connection(("127.0.0.1", port), timeout=120)
        self.sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        self.buf = b""

    def request(
        self, method: str, path: str, body: bytes = b"", ctype: str = "application/json"
    ) -> tuple[int, bytes | bytearray]:
        head = (
            f"{method} {path} HTTP/1.1\r\nHost: 127.0.0.1\r\nContent-Type: {ctype}\r\n"
            f"Content-Length: {len(body)}\r\n\r\n"
        ).encode()
        self.sock.sendall(head + body)
        while b"\r\n\r\n" not in self.buf:
            chunk = self.sock.recv(65536)
            if not chunk:
                raise ConnectionError("server closed the connection")
            self.buf += chunk
        header, _, rest = self.buf.partition(b"\r\n\r\n")
        lines = header.split(b"\r\n")
        status = int(lines[0].split()[1])
        length, chunked = 0, False
        for line in lines[1:]:
            k, _, v = line.partition(b":")
            name = k.strip().lower()
            if name == b"content-length":
                length = int(v)
            elif name == b"transfer-encoding" and b"chunked" in v.lower():
                chunked = True
        self.buf = rest
        if not chunked:
            return status, self._read(length)
        parts = []
        while True:
            size_line = self._line()
            size = int(size_line.split(b";")[0], 16)
            if size == 0:
                self._line()  # the empty line after the last chunk (no trailers sent)
                return status, b"".join(parts)
            parts.append(self._read(size))
            self._line()

    def _fill(self) -> None:
        chunk = self.sock.recv(1 << 20)
        if not chunk:
            raise ConnectionError("server closed the connection mid-body")
        self.buf += chunk

    def _line(self) -> bytes:
        while b"\r\n" not in self.buf:
            self._fill()
        line, _, self.buf = self.buf.partition(b"\r\n")
        return line

    def _read(self, n: int) -> bytes | bytearray:
        """The next ``n`` body bytes, received straight into their buffer (a 55 MB answer read
        through fresh ``recv`` objects costs the client more than the server)."""
        head = self.buf[:n]
        if len(head) == n:
            self.buf = self.buf[n:]
            return head
        out = bytearray(n)
        out[: len(head)] = head
        view = memoryview(out)
        have = len(head)
        while have < n:
            got = self.sock.recv_into(view[have:])
            if not got:
                raise ConnectionError("server closed the connection mid-body")
            have += got
        self.buf = b""
        return out

    def close(self) -> None:
        self.sock.close()


def _children(pid: int) -> list[int]:
    out = []
    with contextlib.suppress(OSError):
        for task in os.listdir(f"/proc/{pid}/task"):
            with open(f"/proc/{pid}/task/{task}/children") as fh:
                out += [int(x) for x in fh.read().split()]
    return out


def memory_mb(pid: int, key: str = "VmHWM") -> float:
    """``key`` (VmRSS or VmHWM, the peak) of a process and its descendants, MB."""
    total = 0
    stack = [pid]
    while stack:
        p = stack.pop()
        with contextlib.suppress(OSError), open(f"/proc/{p}/status") as fh:
            for line in fh:
                if line.startswith(key + ":"):
                    total += int(line.split()[1])
        stack += _children(p)
    return total / 1024


@contextlib.contextmanager
def server(cmd: list[str], port: int, ready: str = "/healthz") -> Iterator[subprocess.Popen[bytes]]:
    env = {**os.environ, "PYTHONPATH": os.pathsep.join((str(ROOT / "src"), str(ROOT)))}
    proc = subprocess.Popen(
        cmd, cwd=ROOT, env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE
    )
    try:
        deadline = time.monotonic() + 30
        while True:
            try:
                c = Client(port)
                status, _ = c.request("GET", ready)
                c.close()
                if status == 200:
                    break
            except OSError:
                pass
            if time.monotonic() > deadline or proc.poll() is not None:
                raise RuntimeError(
                    f"server {cmd} did not start: {proc.stderr.read() if proc.stderr else ''}"
                )
            time.sleep(0.1)
        yield proc
    finally:
        proc.send_signal(signal.SIGTERM)
        try:
            proc.wait(timeout=15)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


def ours(port: int, workers: int = 1) -> list[str]:
    return [sys.executable, "-m", "service", "--host", "127.0.0.1", "--port", str(port),
            "--workers", str(workers), "--log-level", "warning"]  # fmt: skip


def our_stack() -> list[str]:
    """uvicorn's options for the server stack ``python -m service`` runs."""
    from service.__main__ import HTTP, LOOP

    return ["--http", HTTP, "--loop", LOOP]


def baseline(port: int, same_as_ours: bool = False) -> list[str]:
    """The baseline app on the afternoon baseline's stack, or on the one ``python -m service``
    runs (the echo: so that the two servers differ only in their endpoint)."""
    cmd = [sys.executable, "-m", "uvicorn", "bench.baseline_app:app", "--host", "127.0.0.1",
           "--port", str(port), *UVICORN_OPTIONS]  # fmt: skip
    return cmd + (our_stack() if same_as_ours else AFTERNOON_STACK)


def fleet_rows(n: int, seed: int = 0) -> list[dict[str, Any]]:
    cols = random_fleet(n, seed)
    derivs = [k for k in cols if k.startswith("C")]
    top = [k for k in cols if not k.startswith("C")]
    return [
        {"units": "imperial", **{k: float(cols[k][i]) for k in top},
         "derivatives": {k: float(cols[k][i]) for k in derivs}}
        for i in range(n)
    ]  # fmt: skip


def fleet_columns(n: int, seed: int = 0) -> dict[str, Any]:
    cols = random_fleet(n, seed)
    return {"columns": {k: v.tolist() for k, v in cols.items()}, "units": "imperial"}


def _timed(client: Client, path: str, body: bytes) -> float:
    t0 = time.perf_counter()
    status, data = client.request("POST", path, body)
    dt = time.perf_counter() - t0
    if status != 200:
        raise RuntimeError(f"{path}: HTTP {status}: {data[:300]!r}")
    return dt


def bench_batch(rounds: int, n: int = 10_000) -> list[dict[str, Any]]:
    rows = json.dumps({"aircraft": fleet_rows(n)}).encode()
    cols = json.dumps(fleet_columns(n)).encode()
    p_ours, p_base, p_std = free_port(), free_port(), free_port()
    t_ours: list[float] = []
    t_base: list[float] = []
    t_std: list[float] = []
    t_cols: list[float] = []
    with (
        server(ours(p_ours), p_ours) as proc,
        server(baseline(p_base), p_base, "/docs"),
        server(baseline(p_std, same_as_ours=True), p_std, "/docs"),
    ):
        a, b, c = Client(p_ours), Client(p_base), Client(p_std)
        for client in (a, b, c):  # warm all three
            _timed(client, "/v1/dutch-roll/batch", rows)
        for _ in range(rounds):
            t_ours.append(_timed(a, "/v1/dutch-roll/batch", rows))
            t_base.append(_timed(b, "/v1/dutch-roll/batch", rows))
            t_std.append(_timed(c, "/v1/dutch-roll/batch", rows))
            t_cols.append(_timed(a, "/v1/dutch-roll/batch", cols))
        peak = memory_mb(proc.pid, "VmHWM")
        for client in (a, b, c):
            client.close()
    ours_rate = n / statistics.median(t_ours)
    base_rate = n / statistics.median(t_base)
    std_rate = n / statistics.median(t_std)
    cols_rate = n / statistics.median(t_cols)
    stack = " ".join(our_stack())
    return [
        {"benchmark": "http.batch rows vs afternoon baseline", "aircraft": n,
         "ours_aircraft_per_s": round(ours_rate), "baseline_aircraft_per_s": round(base_rate),
         "ratio": round(ours_rate / base_rate, 2), "target": ">= 1.2", "rounds": rounds,
         "baseline_stack": " ".join(AFTERNOON_STACK), "ours_stack": stack},
        {"benchmark": "http.batch rows vs the baseline app on our stack", "aircraft": n,
         "ours_aircraft_per_s": round(ours_rate), "baseline_aircraft_per_s": round(std_rate),
         "ratio": round(ours_rate / std_rate, 2), "rounds": rounds, "baseline_stack": stack},
        {"benchmark": "http.batch columns vs rows", "aircraft": n,
         "columns_aircraft_per_s": round(cols_rate), "rows_aircraft_per_s": round(ours_rate),
         "ratio": round(cols_rate / ours_rate, 2), "target": ">= 3"},
        {"benchmark": "http.memory peak RSS over 10,000-aircraft batches",
         "peak_rss_mb": round(peak, 1), "target": "< 300 MB"},
    ]  # fmt: skip


def bench_small(requests: int = 1000, n: int = 10) -> dict[str, Any]:
    single = json.dumps(drcore.examples()["jet-transport"]).encode()
    rows = json.dumps({"aircraft": fleet_rows(n, seed=5)}).encode()
    cols = json.dumps(fleet_columns(n, seed=5)).encode()
    port = free_port()
    lat: dict[str, list[float]] = {"single": [], "rows": [], "columns": []}
    with server(ours(port), port):
        c = Client(port)
        for _ in range(100):
            _timed(c, "/v1/dutch-roll", single)
            _timed(c, "/v1/dutch-roll/batch", rows)
            _timed(c, "/v1/dutch-roll/batch", cols)
        for _ in range(requests):
            lat["single"].append(_timed(c, "/v1/dutch-roll", single))
            lat["rows"].append(_timed(c, "/v1/dutch-roll/batch", rows))
            lat["columns"].append(_timed(c, "/v1/dutch-roll/batch", cols))
        c.close()
    p50 = {k: statistics.median(v) for k, v in lat.items()}
    return {"benchmark": f"http.batch of {n} p50 vs single p50", "requests": requests,
            "single_p50_ms": round(p50["single"] * 1e3, 3),
            "rows_p50_ms": round(p50["rows"] * 1e3, 3),
            "columns_p50_ms": round(p50["columns"] * 1e3, 3),
            "rows_ratio": round(p50["rows"] / p50["single"], 2),
            "columns_ratio": round(p50["columns"] / p50["single"], 2),
            "target": "<= 1.5"}  # fmt: skip


def _start_time(cmd: list[str], ready: str) -> float:
    """Seconds from exec to the first 200 on ``ready`` (polled every 5 ms), then stopped."""
    port = free_port()
    cmd = [part if part != "PORT" else str(port) for part in cmd]
    env = {**os.environ, "PYTHONPATH": os.pathsep.join((str(ROOT / "src"), str(ROOT)))}
    t0 = time.perf_counter()
    proc = subprocess.Popen(cmd, cwd=ROOT, env=env, stdout=subprocess.DEVNULL,
                            stderr=subprocess.DEVNULL)  # fmt: skip
    try:
        while True:
            try:
                c = Client(port)
                status, _ = c.request("GET", ready)
                c.close()
                if status == 200:
                    return time.perf_counter() - t0
            except OSError:
                pass
            if proc.poll() is not None or time.perf_counter() - t0 > 60:
                raise RuntimeError(f"{cmd} did not start")
            time.sleep(0.005)
    finally:
        proc.send_signal(signal.SIGTERM)
        try:
            proc.wait(timeout=15)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait()


def bench_startup(rounds: int = 5) -> dict[str, Any]:
    ours_cmd = ours(0)
    ours_cmd[ours_cmd.index("0")] = "PORT"
    base_cmd = baseline(0, same_as_ours=True)
    base_cmd[base_cmd.index("0")] = "PORT"
    _start_time(ours_cmd, "/readyz")  # the kernel compiled into numba's cache, if it was not
    t_ours, t_base = [], []
    for _ in range(rounds):
        t_ours.append(_start_time(ours_cmd, "/readyz"))
        t_base.append(_start_time(base_cmd, "/docs"))
    a, b = statistics.median(t_ours), statistics.median(t_base)
    return {"benchmark": "http.startup to /readyz vs a bare FastAPI app", "rounds": rounds,
            "ours_s": round(a, 3), "bare_s": round(b, 3), "ratio": round(a / b, 2),
            "target": "<= 3"}  # fmt: skip


def bench_single(requests: int = 2000) -> dict[str, Any]:
    body = json.dumps(drcore.examples()["jet-transport"]).encode()
    p_ours, p_echo = free_port(), free_port()
    lat_ours, lat_echo = [], []
    with server(ours(p_ours), p_ours), server(baseline(p_echo, True), p_echo, "/docs"):
        a, b = Client(p_ours), Client(p_echo)
        for _ in range(200):
            _timed(a, "/v1/dutch-roll", body)
            _timed(b, "/echo", body)
        for _ in range(requests):
            lat_ours.append(_timed(a, "/v1/dutch-roll", body))
            lat_echo.append(_timed(b, "/echo", body))
        a.close()
        b.close()
    p50_ours, p50_echo = statistics.median(lat_ours), statistics.median(lat_echo)
    return {"benchmark": "http.single p50 vs bare FastAPI echo", "requests": requests,
            "ours_p50_ms": round(p50_ours * 1e3, 3), "echo_p50_ms": round(p50_echo * 1e3, 3),
            "ratio": round(p50_ours / p50_echo, 2), "target": "<= 1.3",
            "stack": " ".join(our_stack())}  # fmt: skip


def _load(port: int, body: bytes, n: int, clients: int, seconds: float) -> float:
    done = [0] * clients
    stop = time.monotonic() + seconds

    def run(k: int) -> None:
        c = Client(port)
        while time.monotonic() < stop:
            _timed(c, "/v1/dutch-roll/batch", body)
            done[k] += n
        c.close()

    t0 = time.perf_counter()
    threads = [threading.Thread(target=run, args=(k,)) for k in range(clients)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return sum(done) / (time.perf_counter() - t0)


def bench_workers(seconds: float = 8.0, n: int = 1000, clients: int = 4) -> dict[str, Any]:
    body = json.dumps({"aircraft": fleet_rows(n, seed=3)}).encode()
    rates = {}
    for workers in (1, 2):
        port = free_port()
        with server(ours(port, workers), port):
            _load(port, body, n, clients, 1.0)  # warm every worker
            rates[workers] = _load(port, body, n, clients, seconds)
    return {"benchmark": "http.workers 2 vs 1 under 4 clients", "batch_aircraft": n,
            "one_worker_aircraft_per_s": round(rates[1]),
            "two_workers_aircraft_per_s": round(rates[2]),
            "ratio": round(rates[2] / rates[1], 2), "target": ">= 1.7"}  # fmt: skip


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--only", default="batch,single,small,startup,workers")
    parser.add_argument("--rounds", type=int, default=5)
    args = parser.parse_args()
    which = set(args.only.split(","))
    meta = {
        "machine": platform.machine(),
        "cpus": os.cpu_count(),
        "python": platform.python_version(),
    }
    results: list[dict[str, Any]] = []
    if which & {"batch", "columns", "memory"}:
        results += bench_batch(args.rounds)
    if "single" in which:
        results.append(bench_single())
    if "small" in which:
        results.append(bench_small())
    if "startup" in which:
        results.append(bench_startup())
    if "workers" in which:
        results.append(bench_workers())
    for r in results:
        print(json.dumps({**r, **meta}), flush=True)


if __name__ == "__main__":
    main()
