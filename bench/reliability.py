"""The adversarial probe's scenarios against ``python -m service`` (one worker, defaults but for
the write timeout), on loopback, bounded in clients and time. Prints one JSON line per scenario:

- non_readers_24, non_readers_48: that many clients each post a 10,000-aircraft batch and read
  nothing for 8 s, then leave; the worker's idle, peak and settled (5 s after) resident memory.
- readers: 8 clients each post 10,000-aircraft batches back to back for 20 s and read every
  answer; requests sent and their statuses (a 503 is the budget's refusal, with Retry-After).
- edge: the strict-edge requests (CL+TE, 505, negative chunk, non-JSON POST, HEAD, trailing
  slash, a 60 KB path); requests sent, statuses, 5xx seen.

    python bench/reliability.py
"""

from __future__ import annotations

import collections
import contextlib
import json
import platform
import socket
import sys
import threading
import time
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
# This folder's http.py would shadow the standard library's http, which httpx imports.
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != ROOT / "bench"]
sys.path.insert(0, str(ROOT))

import drcore  # noqa: E402
from tests.service.live import LiveServer, read_response  # noqa: E402

JET = drcore.examples()["jet-transport"]
BATCH = json.dumps({"aircraft": [JET] * 10_000}).encode()


def post(path: str, body: bytes, ctype: str = "application/json") -> bytes:
    head = (
        f"POST {path} HTTP/1.1\r\nHost: t\r\nContent-Type: {ctype}\r\n"
        f"Content-Length: {len(body)}\r\n\r\n"
    )
    return head.encode() + body


def non_readers(server: LiveServer, n: int) -> dict[str, Any]:
    assert server.proc is not None
    pid = server.proc.pid
    idle = server.rss_kb()[pid]
    socks = []
    for _ in range(n):
        sock = socket.socket()
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
        sock.connect(("127.0.0.1", server.port))
        socks.append(sock)

    def send(sock: socket.socket) -> None:  # each its own client: a refused one waits in sendall
        with contextlib.suppress(OSError):
            sock.sendall(post("/v1/dutch-roll/batch", BATCH))

    senders = [threading.Thread(target=send, args=(sock,)) for sock in socks]
    for sender in senders:
        sender.start()
    peak = idle
    deadline = time.monotonic() + 8
    while time.monotonic() < deadline:
        peak = max(peak, server.rss_kb()[pid])
        time.sleep(0.05)
    for sock in socks:
        with contextlib.suppress(OSError):
            sock.shutdown(socket.SHUT_RDWR)
        sock.close()
    for sender in senders:
        sender.join()
    time.sleep(5)
    settled = server.rss_kb()[pid]
    mb = 1024
    return {
        "clients": n,
        "idle_mb": round(idle / mb),
        "peak_mb": round(peak / mb),
        "settled_mb": round(settled / mb),
        "logged": _logged(server),
    }


def _logged(server: LiveServer) -> dict[str, int]:
    """The access log's statuses of the batches ("cut off" for an answer not finished)."""
    statuses: collections.Counter[str] = collections.Counter()
    for line in server.log().splitlines():
        if line.startswith("{") and '"service.access"' in line:
            entry = json.loads(line)
            if entry["path"] == "/v1/dutch-roll/batch":
                cut = "" if entry.get("complete", True) else " cut off"
                statuses[f"{entry['status']}{cut}"] += 1
    return dict(sorted(statuses.items()))


def readers(server: LiveServer, n: int = 8, seconds: float = 20.0) -> dict[str, Any]:
    statuses: collections.Counter[int] = collections.Counter()
    lock = threading.Lock()
    stop = time.monotonic() + seconds

    def client() -> None:
        while time.monotonic() < stop:
            with server.connect(timeout=60) as sock:
                sock.sendall(post("/v1/dutch-roll/batch", BATCH))
                try:
                    status, headers, _ = read_response(sock)
                except ConnectionError:
                    status = 0
                with lock:
                    statuses[status] += 1
                if status == 503:
                    time.sleep(float(headers.get("retry-after", "1")))

    threads = [threading.Thread(target=client) for _ in range(n)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    return {
        "clients": n,
        "seconds": seconds,
        "requests": sum(statuses.values()),
        "statuses": dict(sorted(statuses.items())),
        "5xx": sum(v for k, v in statuses.items() if k >= 500),
    }


CLOSE = b"Connection: close\r\n"
EDGE = [
    b"POST /v1/dutch-roll HTTP/1.1\r\nHost: t\r\nContent-Type: application/json\r\n"
    b"Content-Length: 5\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n\r\n"
    b"GET /healthz HTTP/1.1\r\nHost: t\r\n\r\n",
    b"GET /healthz HTTP/2.0\r\nHost: t\r\n\r\n",
    b"GET /healthz HTTP/1.2\r\nHost: t\r\n\r\n",
    b"POST /v1/dutch-roll HTTP/1.1\r\nHost: t\r\nContent-Type: application/json\r\n"
    b"Transfer-Encoding: chunked\r\n\r\n-5\r\n{}\r\n0\r\n\r\n",
    post("/v1/dutch-roll", json.dumps(JET).encode(), "text/plain"),
    post("/v1/dutch-roll", json.dumps(JET).encode(), "application/x-www-form-urlencoded"),
    b"HEAD /v1/examples HTTP/1.1\r\nHost: t\r\n" + CLOSE + b"\r\n",
    b"GET /v1/examples/ HTTP/1.1\r\nHost: evil.example\r\n" + CLOSE + b"\r\n",
    b"GET /" + b"a" * 60_000 + b" HTTP/1.1\r\nHost: t\r\n" + CLOSE + b"\r\n",
]


def edge(server: LiveServer, rounds: int = 20) -> dict[str, Any]:
    """Each request on its own connection, read until the server closes it: every one of
    these answers closes (or asked to)."""
    statuses: collections.Counter[int] = collections.Counter()
    largest = 0
    for _ in range(rounds):
        for raw in EDGE:
            data = b""
            with server.connect() as sock, contextlib.suppress(OSError):
                sock.sendall(raw)
                while chunk := sock.recv(65536):
                    data += chunk
            answers = [
                int(line.split(b" ")[1])
                for line in data.split(b"\r\n")
                if line.startswith(b"HTTP/1.1 ")
            ]
            statuses.update(answers or [0])
            largest = max(largest, len(data))
    return {
        "requests": rounds * len(EDGE),
        "answers": sum(statuses.values()),
        "statuses": dict(sorted(statuses.items())),
        "5xx_other_than_505": sum(v for k, v in statuses.items() if k >= 500 and k != 505),
        "largest_answer_bytes": largest,
    }


def main() -> None:
    meta = {
        "date": time.strftime("%Y-%m-%d", time.gmtime()),
        "machine": platform.machine(),
        "python": platform.python_version(),
    }
    print(json.dumps({"meta": meta}))
    env = {"DRCORE_LOG_LEVEL": "warning", "DRCORE_WRITE_TIMEOUT_S": "30"}
    for n in (24, 48):
        with LiveServer(env={**env, "DRCORE_LOG_LEVEL": "info"}) as server:
            print(json.dumps({"non_readers": non_readers(server, n)}), flush=True)
    with LiveServer(env=env) as server:
        print(json.dumps({"readers": readers(server)}), flush=True)
    with LiveServer(env=env) as server:
        print(json.dumps({"edge": edge(server)}), flush=True)
        assert server.stop() == 0


if __name__ == "__main__":
    main()
