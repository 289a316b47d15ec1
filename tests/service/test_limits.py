"""Limits and client timeouts against the real server (``python -m service``, raw sockets):
a gigabyte body refused while it streams, without the server's memory growing; idle keep-alive
and slow-body clients disconnected by the server's own timeouts; a client that reads nothing
given up at the write timeout. (A request head's time and size are the proxy's:
``tests/deploy/test_manifests.py``.)"""

from __future__ import annotations

import contextlib
import json
import select
import socket
import time
from collections.abc import Iterator

import httpx
import pytest

import drcore

from .live import LiveServer, closed_within, read_response

GIGABYTE = 1 << 30
CHUNK = 1 << 20
LIMIT = 1_000_000
JET = json.dumps(drcore.examples()["jet-transport"]).encode()

ENV = {
    "DRCORE_MAX_BODY_BYTES": str(LIMIT),
    "DRCORE_BODY_TIMEOUT_S": "1",
    "DRCORE_WRITE_TIMEOUT_S": "1",
    "DRCORE_KEEP_ALIVE_TIMEOUT_S": "1",
    "DRCORE_LOG_LEVEL": "warning",
}


@pytest.fixture(scope="module")
def server() -> Iterator[LiveServer]:
    with LiveServer(env=ENV) as live:
        yield live


def stream_until_answered(sock: socket.socket, chunks: Iterator[bytes]) -> int:
    """Send ``chunks`` until the server answers (or stops reading); return the bytes sent."""
    sent = 0
    for chunk in chunks:
        readable, _, _ = select.select([sock], [], [], 0)
        if readable:
            break
        try:
            sock.sendall(chunk)
        except (BrokenPipeError, ConnectionResetError):
            break
        sent += len(chunk)
    return sent


def spaces(total: int, chunked: bool) -> Iterator[bytes]:
    """``total`` bytes of body a megabyte at a time (as chunked frames if ``chunked``)."""
    piece = b" " * CHUNK
    frame = f"{CHUNK:x}\r\n".encode() + piece + b"\r\n"
    for _ in range(total // CHUNK):
        yield frame if chunked else piece


@pytest.mark.parametrize("chunked", [False, True], ids=["content-length", "chunked"])
def test_a_gigabyte_body_is_refused_while_it_streams(server: LiveServer, chunked: bool) -> None:
    before = sum(server.rss_kb().values())
    framing = "Transfer-Encoding: chunked" if chunked else f"Content-Length: {GIGABYTE}"
    head = (
        "POST /v1/dutch-roll/batch HTTP/1.1\r\nHost: t\r\nContent-Type: application/json\r\n"
        f"{framing}\r\n\r\n"
    ).encode()
    with server.connect(timeout=30) as sock:
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_SNDBUF, 1 << 16)
        sock.sendall(head)
        sent = stream_until_answered(sock, spaces(GIGABYTE, chunked))
        status, headers, body = read_response(sock)
    after = sum(server.rss_kb().values())
    assert status == 413
    assert headers["content-type"] == "application/problem+json"
    assert headers["connection"] == "close"
    assert f"limit of {LIMIT} bytes" in json.loads(body)["detail"]
    assert sent < 64 * CHUNK, sent  # refused early, not after a gigabyte
    assert after - before < 32 * 1024, (before, after)  # KiB: nothing like the body was held


def test_a_slow_body_is_closed(server: LiveServer) -> None:
    head = (
        "POST /v1/dutch-roll HTTP/1.1\r\nHost: t\r\nContent-Type: application/json\r\n"
        f"Content-Length: {len(JET)}\r\n\r\n"
    )
    with server.connect() as sock:
        sock.sendall(head.encode() + JET[:20])
        t0 = time.monotonic()
        closed, received = closed_within(sock, 5)
    assert closed and 0.8 < time.monotonic() - t0 < 4
    assert received.startswith(b"HTTP/1.1 408 ")
    assert b"did not arrive within 1 s" in received
    assert '"event": "body_timeout"' in server.log() or '"event":"body_timeout"' in server.log()


def test_an_idle_keep_alive_connection_is_closed_and_a_lively_one_is_not(
    server: LiveServer,
) -> None:
    request = b"GET /healthz HTTP/1.1\r\nHost: t\r\n\r\n"
    with server.connect() as sock:
        for _ in range(4):  # pauses shorter than the keep-alive timeout: the connection lives
            sock.sendall(request)
            status, headers, _ = read_response(sock)
            assert status == 200
            assert "server" not in headers  # no server software advertised
            time.sleep(0.5)
        t0 = time.monotonic()
        closed, received = closed_within(sock, 5)
    assert closed and received == b""
    assert 0.3 < time.monotonic() - t0 < 3


def test_a_client_that_does_not_read_is_given_up_at_the_write_timeout(server: LiveServer) -> None:
    body = json.dumps({"aircraft": [json.loads(JET)] * 150}).encode()  # a 1.7 MB answer
    head = (
        "POST /v1/dutch-roll/batch HTTP/1.1\r\nHost: t\r\nContent-Type: application/json\r\n"
        "X-Request-ID: non-reader-{}\r\nContent-Length: {}\r\n\r\n"
    )
    with socket.socket() as sock:
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
        sock.connect(("127.0.0.1", server.port))
        # Ask for the same large answer many times over, pipelined (the socket buffers take
        # a few), and read none of it.
        for k in range(20):
            sock.sendall(head.format(k, len(body)).encode() + body)
        deadline = time.monotonic() + 8
        while "write_timeout" not in server.log():
            assert time.monotonic() < deadline, "no write timeout"
            time.sleep(0.1)
        waited = 8 - (deadline - time.monotonic())
        # Its answer's budget is given back: another client's batch is answered at once.
        t0 = time.monotonic()
        status = httpx.post(
            f"{server.base}/v1/dutch-roll/batch",
            content=body,
            headers={"content-type": "application/json"},
            timeout=10,
        ).status_code
        elapsed = time.monotonic() - t0
    assert 0.8 < waited < 5, waited
    assert status == 200 and elapsed < 3, (status, elapsed)
    assert "Traceback" not in server.log()


@pytest.mark.parametrize(
    "request_bytes",
    [
        b"NOT HTTP AT ALL\r\n\r\n",
        b"GET /healthz HTTP/1.1\r\nHost: t\r\nBad Header\r\n\r\n",
        b"GET /healthz HTTP/1.1\nHost: t\n\n",  # bare line feeds
        b"GET /healthz HTTP/1.1\r\nHost: t\r\nX-A: a\r\n folded\r\n\r\n",
    ],
    ids=["garbage", "bad-header", "bare-lf", "obs-fold"],
)
def test_a_malformed_request_gets_a_400_and_the_connection_closes(
    server: LiveServer, request_bytes: bytes
) -> None:
    # uvicorn's own answer to what llhttp refuses (text, not a problem document: the request
    # never reached the application; docs/operations.md).
    with server.connect() as sock:
        with contextlib.suppress(BrokenPipeError, ConnectionResetError):
            for start in range(0, len(request_bytes), 4096):
                sock.sendall(request_bytes[start : start + 4096])
                time.sleep(0.002)
        status, headers, body = read_response(sock)
        closed, rest = closed_within(sock, 3)
    assert status == 400
    assert headers["connection"].lower() == "close"
    assert closed and rest == b""
    assert "server" not in headers and "uvicorn" not in body.decode().lower()
