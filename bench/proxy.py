"""The bounds the service leaves to the proxy (docs/operations.md, "Slow clients"), measured:
each scenario against ``python -m service`` directly and through nginx running
``deploy/nginx.conf`` (its upstream and port pointed at loopback), side by side. Prints one JSON
line per scenario:

- half_close_batch, half_close_sweep: a 60-aircraft batch (over 16 KB) or a 200-point sweep,
  then ``shutdown(SHUT_WR)``: the status line that came back (None: nothing did);
- half_close_mid_body: the client half-closes with its body incomplete: whether the connection
  was closed within 5 s, and whether the request reached the service at all;
- silent: a connection that sends nothing: seconds until the server closes it (None: still
  open after 15 s);
- slowloris: a head sent a byte every 0.25 s: seconds until the server closes it;
- huge_head: a 70 KB header field: the status.

Needs an nginx binary (``--nginx PATH``, or on the PATH); nginx 1.22 or later reads the file
(its ``resolve`` upstream parameter, which needs 1.27.3, is replaced with a plain address).

    python bench/proxy.py [--nginx /usr/sbin/nginx]
"""

from __future__ import annotations

import argparse
import contextlib
import json
import platform
import re
import shutil
import socket
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

ROOT = Path(__file__).resolve().parent.parent
# This folder's http.py would shadow the standard library's http, which httpx imports.
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != ROOT / "bench"]
sys.path.insert(0, str(ROOT))

import drcore  # noqa: E402
from tests.service.live import LiveServer, free_port  # noqa: E402

JET = drcore.examples()["jet-transport"]
BATCH = json.dumps({"aircraft": [JET] * 60}).encode()
SWEEP = json.dumps(
    {"aircraft": JET, "parameter": "Cn_beta", "values": {"start": 0.05, "stop": 0.3, "num": 200}}
).encode()


def nginx_conf(upstream: int, listen: int, folder: Path) -> str:
    """``deploy/nginx.conf`` in a whole configuration, pointed at loopback."""
    site = (ROOT / "deploy" / "nginx.conf").read_text(encoding="utf-8")
    for old, new in (
        (r"(?m)^resolver .*$", ""),
        (r"server drcore:8000 resolve;", f"server 127.0.0.1:{upstream};"),
        (r"listen 8080;", f"listen 127.0.0.1:{listen};"),
    ):
        site, count = re.subn(old, new, site)
        if count != 1:  # the file changed: say so rather than measure something else
            raise RuntimeError(f"deploy/nginx.conf: {old!r} matched {count} times")
    paths = "\n".join(
        f"    {kind}_temp_path {folder / kind};" for kind in ("client_body", "proxy", "fastcgi")
    )
    return (
        f"daemon off;\nworker_processes 1;\npid {folder / 'nginx.pid'};\n"
        f"error_log {folder / 'error.log'} info;\nevents {{}}\nhttp {{\n"
        f"    access_log {folder / 'access.log'};\n{paths}\n"
        f"    uwsgi_temp_path {folder / 'uwsgi'};\n    scgi_temp_path {folder / 'scgi'};\n"
        f"{site}\n}}\n"
    )


@contextlib.contextmanager
def nginx(binary: str, upstream: int) -> Iterator[int]:
    """nginx in front of ``upstream``, on a free port; its port."""
    port = free_port()
    with tempfile.TemporaryDirectory(prefix="drcore-nginx-") as tmp:
        folder = Path(tmp)
        # Run as root, nginx's workers are another user: they must reach their temp folders.
        folder.chmod(0o755)
        conf = folder / "nginx.conf"
        conf.write_text(nginx_conf(upstream, port, folder), encoding="utf-8")
        proc = subprocess.Popen([binary, "-c", str(conf), "-p", tmp], stderr=subprocess.PIPE)
        try:
            deadline = time.monotonic() + 10
            while True:
                with contextlib.suppress(OSError), socket.create_connection(("127.0.0.1", port)):
                    break
                if proc.poll() is not None or time.monotonic() > deadline:
                    err = proc.stderr.read().decode() if proc.stderr else ""
                    raise RuntimeError(f"nginx did not start: {err}")
                time.sleep(0.05)
            yield port
        finally:
            proc.terminate()
            proc.wait(timeout=10)


def _head(path: str, length: int, rid: str) -> bytes:
    return (
        f"POST {path} HTTP/1.1\r\nHost: t\r\nContent-Type: application/json\r\n"
        f"X-Request-ID: {rid}\r\nContent-Length: {length}\r\n\r\n"
    ).encode()


def _until_closed(sock: socket.socket, seconds: float) -> tuple[float | None, bytes]:
    """Seconds until the peer closes ``sock`` (None: not within ``seconds``), and what came."""
    sock.settimeout(0.1)
    got = b""
    t0 = time.monotonic()
    while time.monotonic() - t0 < seconds:
        try:
            chunk = sock.recv(65536)
        except TimeoutError:
            continue
        except ConnectionResetError:
            return time.monotonic() - t0, got
        if not chunk:
            return time.monotonic() - t0, got
        got += chunk
    return None, got


def _status(data: bytes) -> int | None:
    return int(data.split(b" ", 2)[1]) if data.startswith(b"HTTP/1.1 ") else None


def half_close(port: int, path: str, body: bytes) -> int | None:
    with socket.create_connection(("127.0.0.1", port), timeout=10) as sock:
        sock.sendall(_head(path, len(body), "half") + body)
        sock.shutdown(socket.SHUT_WR)
        _, got = _until_closed(sock, 20)
    return _status(got)


def half_close_mid_body(port: int, server: LiveServer, rid: str) -> dict[str, Any]:
    with socket.create_connection(("127.0.0.1", port), timeout=10) as sock:
        sock.sendall(_head("/v1/dutch-roll/batch", 100_000, rid) + b'{"aircraft": [')
        time.sleep(0.2)
        sock.shutdown(socket.SHUT_WR)
        closed, got = _until_closed(sock, 5)
    time.sleep(0.5)
    return {
        "closed_s": None if closed is None else round(closed, 2),
        "status": _status(got),
        "reached_the_service": rid in server.log(),
    }


def silent(port: int) -> float | None:
    with socket.create_connection(("127.0.0.1", port), timeout=10) as sock:
        closed, _ = _until_closed(sock, 15)
    return None if closed is None else round(closed, 2)


def slowloris(port: int) -> float | None:
    head = b"GET /healthz HTTP/1.1\r\nHost: t\r\n" + b"X-Padding: slowly\r\n" * 100
    with socket.create_connection(("127.0.0.1", port), timeout=10) as sock:
        sock.settimeout(0.25)
        t0 = time.monotonic()
        for byte in head:  # the head would take 8 minutes
            if time.monotonic() - t0 > 15:
                return None
            try:
                sock.sendall(bytes([byte]))
                if sock.recv(65536) == b"":
                    break
            except TimeoutError:
                continue
            except OSError:
                break
        return round(time.monotonic() - t0, 2)


def huge_head(port: int) -> int | None:
    raw = b"GET /healthz HTTP/1.1\r\nHost: t\r\nX-Big: " + b"x" * 70_000 + b"\r\n\r\n"
    with socket.create_connection(("127.0.0.1", port), timeout=10) as sock:
        with contextlib.suppress(OSError):
            sock.sendall(raw)
        _, got = _until_closed(sock, 3)
    return _status(got)


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--nginx", default=shutil.which("nginx"))
    args = parser.parse_args()
    if not args.nginx:
        sys.exit("no nginx binary: pass --nginx PATH")
    meta = {"machine": platform.machine(), "python": platform.python_version()}
    with (
        LiveServer(env={"DRCORE_LOG_LEVEL": "info"}) as server,
        nginx(args.nginx, server.port) as proxied,
    ):
        ports = {"direct": server.port, "proxy": proxied}
        scenarios = {
            "half_close_batch": lambda p: half_close(p, "/v1/dutch-roll/batch", BATCH),
            "half_close_sweep": lambda p: half_close(p, "/v1/dutch-roll/sweep", SWEEP),
            "half_close_mid_body": lambda p: half_close_mid_body(p, server, f"mid-{p}"),
            "silent": silent,
            "slowloris": slowloris,
            "huge_head": huge_head,
        }
        for name, run in scenarios.items():
            line = {"scenario": name, **{k: run(p) for k, p in ports.items()}, **meta}
            print(json.dumps(line), flush=True)


if __name__ == "__main__":
    main()
