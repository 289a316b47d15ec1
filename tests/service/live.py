"""A real server for the tests that need one: ``python -m service`` in a subprocess on a free
loopback port, its processes' memory, raw sockets to talk to it, and a clean stop."""

from __future__ import annotations

import contextlib
import os
import signal
import socket
import subprocess
import sys
import tempfile
import time
from pathlib import Path
from typing import IO, Any

import httpx

ROOT = Path(__file__).resolve().parents[2]


def free_port() -> int:
    """A TCP port on 127.0.0.1 that nothing listens on (now)."""
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def descendants(pid: int) -> list[int]:
    """``pid``'s children, grandchildren...: every process whose parent chain reaches it."""
    parents: dict[int, int] = {}
    for entry in os.listdir("/proc"):
        if not entry.isdigit():
            continue
        with contextlib.suppress(OSError), open(f"/proc/{entry}/stat") as fh:
            stat = fh.read()
        # The command may hold spaces and parentheses: the fields after the last ')' are safe.
        with contextlib.suppress(ValueError, IndexError, NameError):
            parents[int(entry)] = int(stat.rpartition(")")[2].split()[1])
    found: list[int] = []
    frontier = [pid]
    while frontier:
        parent = frontier.pop()
        children = [p for p, pp in parents.items() if pp == parent]
        found += children
        frontier += children
    return found


def rss_kb(pid: int) -> int:
    """Resident memory of one process (VmRSS), KiB; 0 if it is gone."""
    with contextlib.suppress(OSError), open(f"/proc/{pid}/status") as fh:
        for line in fh:
            if line.startswith("VmRSS:"):
                return int(line.split()[1])
    return 0


class LiveServer:
    """``python -m service`` with ``env`` (DRCORE_* and others) over a clean environment."""

    def __init__(self, workers: int = 1, env: dict[str, str] | None = None) -> None:
        self.port = free_port()
        self.base = f"http://127.0.0.1:{self.port}"
        self.workers = workers
        base_env = {k: v for k, v in os.environ.items() if not k.startswith("DRCORE_")}
        base_env.pop("PROMETHEUS_MULTIPROC_DIR", None)
        base_env["PYTHONPATH"] = os.pathsep.join((str(ROOT / "src"), str(ROOT)))
        self.env = {**base_env, **(env or {})}
        self.out: IO[bytes] = tempfile.TemporaryFile()  # noqa: SIM115 (closed in __exit__)
        self._final_log = ""
        self.proc: subprocess.Popen[bytes] | None = None

    def start(self, timeout: float = 30.0) -> LiveServer:
        """Start it and wait until every worker is ready (``/readyz``: the server listens, and
        answers ``/healthz``, before its kernel is loaded)."""
        # Everything the server compiles, compiled here first (a load, with a warm cache) into
        # the on-disk cache the server shares: the timeout then bounds the server's start, not
        # a first compile, which a test run alone on a fresh clone would otherwise meet; and a
        # test's first request for handling qualities, sensitivities or a large batch does not
        # wait for what the server compiles after it is ready.
        import drcore

        drcore.warmup()
        command = [sys.executable, "-m", "service", "--host", "127.0.0.1", "--port"]
        command += [str(self.port), "--workers", str(self.workers)]
        self.proc = subprocess.Popen(
            command, cwd=ROOT, env=self.env, stdout=self.out, stderr=subprocess.STDOUT
        )
        deadline = time.monotonic() + timeout
        while True:
            if self.proc.poll() is not None:
                raise RuntimeError(f"the server exited with {self.proc.returncode}:\n{self.log()}")
            with contextlib.suppress(httpx.TransportError):
                if self._ready() and (self.workers == 1 or len(self.pids()) > self.workers):
                    break
            if time.monotonic() > deadline:
                raise RuntimeError(f"the server did not come up within {timeout} s:\n{self.log()}")
            time.sleep(0.1)
        if self.workers > 1:
            # Whichever worker took the connection was ready: ask until fresh connections,
            # which the workers share, find every one of them so.
            ready = 0
            while ready < 4 * self.workers:
                ready = ready + 1 if self._ready() else 0
                if time.monotonic() > deadline:
                    raise RuntimeError(f"a worker was not ready within {timeout} s")
                time.sleep(0.05)
        return self

    def _ready(self) -> bool:
        with contextlib.suppress(httpx.TransportError):
            return httpx.get(f"{self.base}/readyz", timeout=2).status_code == 200
        return False

    def pids(self) -> list[int]:
        """The server's processes: the main one and its workers (and their helpers)."""
        assert self.proc is not None
        return [self.proc.pid, *descendants(self.proc.pid)]

    def rss_kb(self) -> dict[int, int]:
        """Resident memory of each of the server's processes, KiB."""
        return {pid: rss_kb(pid) for pid in self.pids()}

    def log(self) -> str:
        """Everything the server wrote so far (stdout and stderr)."""
        if self.out.closed:
            return self._final_log
        self.out.flush()
        self.out.seek(0)
        return self.out.read().decode(errors="replace")

    def stop(self, sig: int = signal.SIGTERM, timeout: float = 20.0) -> int:
        """Send ``sig`` and wait for the exit; return the exit status."""
        assert self.proc is not None
        if self.proc.poll() is None:
            self.proc.send_signal(sig)
        try:
            return self.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()
            raise

    def connect(self, timeout: float = 10.0) -> socket.socket:
        """A raw TCP connection to the server."""
        sock = socket.create_connection(("127.0.0.1", self.port), timeout=timeout)
        sock.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
        return sock

    def __enter__(self) -> LiveServer:
        return self.start()

    def __exit__(self, *exc: Any) -> None:
        """Stop it (if it runs) and keep its log."""
        if self.proc is not None:
            with contextlib.suppress(Exception):
                self.stop()
        if not self.out.closed:
            self._final_log = self.log()
            self.out.close()


def read_response(sock: socket.socket) -> tuple[int, dict[str, str], bytes]:
    """One HTTP/1.1 response with a Content-Length: status, headers (lower-case), body."""
    data = b""
    while b"\r\n\r\n" not in data:
        chunk = sock.recv(65536)
        if not chunk:
            raise ConnectionError(f"closed before a response head; got {data!r}")
        data += chunk
    head, _, body = data.partition(b"\r\n\r\n")
    lines = head.decode("latin-1").split("\r\n")
    status = int(lines[0].split()[1])
    headers = {}
    for line in lines[1:]:
        name, _, value = line.partition(":")
        headers[name.strip().lower()] = value.strip()
    length = int(headers.get("content-length", "0"))
    while len(body) < length:
        chunk = sock.recv(65536)
        if not chunk:
            raise ConnectionError("closed in the middle of a response body")
        body += chunk
    return status, headers, body[:length]


def closed_within(sock: socket.socket, seconds: float) -> tuple[bool, bytes]:
    """Whether the server closes ``sock`` within ``seconds``, and what it sent before that."""
    sock.settimeout(0.2)
    received = b""
    deadline = time.monotonic() + seconds
    while time.monotonic() < deadline:
        try:
            chunk = sock.recv(65536)
        except TimeoutError:
            continue
        except ConnectionResetError:
            return True, received
        if not chunk:
            return True, received
        received += chunk
    return False, received
