"""The adversarial probe's scenarios against the real server (loopback, counts and times capped):
clients that post large batches and never read, a shutdown that cuts requests short, and the
strict HTTP edge over raw sockets. Each scenario prints its figures (``pytest -s``).

The server is uvicorn's httptools protocol (llhttp): a request it cannot parse is refused by
uvicorn with a plain-text 400 and a close before the application sees it; the refusals the
application makes (what llhttp takes but RFC 9112 does not) are problem documents. What uvicorn
has no setting for (a head's time limit and size, an answer to a half-closed client) is the
proxy's, tested on ``deploy/nginx.conf`` in ``tests/deploy/test_manifests.py``."""

from __future__ import annotations

import contextlib
import json
import signal
import socket
import threading
import time
from collections.abc import Iterator
from typing import Any

import httpx
import pytest

import drcore

from .live import LiveServer, closed_within, read_response

JET: dict[str, Any] = drcore.examples()["jet-transport"]
BATCH = json.dumps({"aircraft": [JET] * 10_000}).encode()
NON_READERS = 24
MB = 1024


def _post(path: str, body: bytes, extra: str = "") -> bytes:
    head = (
        f"POST {path} HTTP/1.1\r\nHost: t\r\nContent-Type: application/json\r\n"
        f"Content-Length: {len(body)}\r\n{extra}\r\n"
    )
    return head.encode() + body


def _non_reader(server: LiveServer) -> socket.socket:
    sock = socket.socket()
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
    sock.connect(("127.0.0.1", server.port))
    return sock


def _send_batch(sock: socket.socket) -> None:
    """Send the batch (as its own client would: a refused one waits in sendall) and read
    nothing."""
    with contextlib.suppress(OSError):
        sock.sendall(_post("/v1/dutch-roll/batch", BATCH))


def _access(server: LiveServer) -> list[dict[str, Any]]:
    lines = [json.loads(line) for line in server.log().splitlines() if line.startswith("{")]
    return [line for line in lines if line.get("logger") == "service.access"]


def test_clients_that_do_not_read_hold_bounded_memory_given_back_after() -> None:
    env = {"DRCORE_LOG_LEVEL": "warning", "DRCORE_WRITE_TIMEOUT_S": "30"}
    with LiveServer(env=env) as server:
        assert server.proc is not None
        pid = server.proc.pid
        idle = server.rss_kb()[pid]
        socks = [_non_reader(server) for _ in range(NON_READERS)]
        senders = [threading.Thread(target=_send_batch, args=(sock,)) for sock in socks]
        try:
            for sender in senders:
                sender.start()
            peak = idle
            deadline = time.monotonic() + 8  # past the 5 s wait: the refusals have been sent
            while time.monotonic() < deadline:
                peak = max(peak, server.rss_kb()[pid])
                time.sleep(0.05)
        finally:
            for sock in socks:
                with contextlib.suppress(OSError):
                    sock.shutdown(socket.SHUT_RDWR)
                sock.close()
            for sender in senders:
                sender.join()
        settled = server.rss_kb()[pid]
        deadline = time.monotonic() + 10
        while settled > idle + 100 * MB and time.monotonic() < deadline:
            time.sleep(0.25)
            settled = server.rss_kb()[pid]
        # Still serving, and a client that reads gets its whole answer.
        with httpx.Client(base_url=server.base, timeout=30) as client:
            answer = client.post(
                "/v1/dutch-roll/batch",
                content=BATCH,
                headers={"content-type": "application/json"},
            )
        print(
            f"\n{NON_READERS} non-reading 10k-batch clients: idle {idle / MB:.0f} MB, "
            f"peak {peak / MB:.0f} MB, settled {settled / MB:.0f} MB"
        )
    assert answer.status_code == 200 and len(answer.json()["results"]) == 10_000
    assert peak < 600 * MB, (idle, peak)
    assert settled < idle + 100 * MB, (idle, settled)


def _stopping_server() -> LiveServer:
    return LiveServer(env={"DRCORE_SHUTDOWN_TIMEOUT_S": "1", "DRCORE_LOG_LEVEL": "info"})


def test_a_request_unanswered_at_the_shutdown_timeout_gets_a_503_problem() -> None:
    body = json.dumps(JET).encode()
    server = _stopping_server()
    with server:
        assert server.proc is not None
        with server.connect(timeout=20) as sock:
            request = _post("/v1/dutch-roll", body, "X-Request-ID: shutdown-1\r\n")
            sock.sendall(request[:-20])  # the body never completes
            time.sleep(0.3)
            t0 = time.monotonic()
            server.proc.send_signal(signal.SIGTERM)
            status, headers, raw = read_response(sock)
            waited = time.monotonic() - t0
            closed, _ = closed_within(sock, 3)
        assert server.proc.wait(timeout=15) == 0
    assert status == 503 and 0.8 < waited < 5, (status, waited)
    assert headers["content-type"] == "application/problem+json"
    assert headers["connection"] == "close"
    assert headers["x-request-id"] == "shutdown-1"
    assert "retry-after" in headers and "date" in headers
    assert json.loads(raw)["status"] == 503
    assert closed
    (line,) = [a for a in _access(server) if a["request_id"] == "shutdown-1"]
    assert line["status"] == 503 and line.get("complete", True)
    assert "Internal Server Error" not in server.log()


def test_an_answer_cut_off_at_the_shutdown_timeout_is_logged_incomplete() -> None:
    server = _stopping_server()
    with server:
        assert server.proc is not None
        with socket.socket() as sock:
            sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
            sock.connect(("127.0.0.1", server.port))
            sock.sendall(_post("/v1/dutch-roll/batch", BATCH, "X-Request-ID: cut-1\r\n"))
            sock.settimeout(20)
            first = sock.recv(4096)  # the head has come; the rest is never read
            time.sleep(1.0)
            server.proc.send_signal(signal.SIGTERM)
            assert server.proc.wait(timeout=15) == 0
            received = first
            with contextlib.suppress(OSError):
                while chunk := sock.recv(1 << 20):
                    received += chunk
    assert first.startswith(b"HTTP/1.1 200 ")
    assert not received.endswith(b"0\r\n\r\n")  # the chunked answer never ended: a clean cut
    (line,) = [a for a in _access(server) if a["request_id"] == "cut-1"]
    assert line["status"] == 200 and line["complete"] is False


@pytest.fixture(scope="module")
def edge() -> Iterator[LiveServer]:
    with LiveServer(env={"DRCORE_LOG_LEVEL": "info"}) as live:
        yield live


def _exchange(server: LiveServer, raw: bytes) -> tuple[int, dict[str, str], bytes, bytes]:
    """Send ``raw``; the first response and whatever followed it before the close."""
    with server.connect() as sock:
        with contextlib.suppress(BrokenPipeError, ConnectionResetError):
            sock.sendall(raw)
        status, headers, body = read_response(sock)
        closed, rest = closed_within(sock, 3)
    assert closed, "the connection stayed open"
    return status, headers, body, rest


def _assert_protocol_problem(headers: dict[str, str], body: bytes, status: int) -> None:
    assert headers["content-type"] == "application/problem+json"
    assert headers["connection"] == "close"
    assert headers["x-request-id"] and headers["date"].endswith(" GMT")
    assert json.loads(body)["status"] == status


def test_content_length_with_transfer_encoding_is_refused_and_nothing_after_is_read(
    edge: LiveServer,
) -> None:
    smuggled = b"GET /v1/examples HTTP/1.1\r\nHost: t\r\n\r\n"
    raw = (
        b"POST /v1/dutch-roll HTTP/1.1\r\nHost: t\r\nContent-Type: application/json\r\n"
        b"Content-Length: 5\r\nTransfer-Encoding: chunked\r\n\r\n0\r\n\r\n" + smuggled
    )
    status, headers, _, rest = _exchange(edge, raw)
    assert status == 400  # llhttp's refusal, answered by uvicorn (text/plain) and closed
    assert headers["connection"].lower() == "close"
    assert rest == b""  # the smuggled request got no answer


# llhttp takes 0.9, 1.0, 1.1 and 2.0 (the application's 505 then) and refuses the others (400).
@pytest.mark.parametrize(
    ("version", "status"),
    [(b"HTTP/2.0", 505), (b"HTTP/0.9", 505), (b"HTTP/1.2", 400), (b"HTTP/3.0", 400)],
)
def test_other_http_versions_are_refused(edge: LiveServer, version: bytes, status: int) -> None:
    raw = b"GET /healthz " + version + b"\r\nHost: t\r\n\r\n"
    got, headers, body, _ = _exchange(edge, raw)
    assert got == status
    if status == 505:
        _assert_protocol_problem(headers, body, 505)
    else:
        assert headers["connection"].lower() == "close"


def test_a_transfer_coding_other_than_chunked_is_refused(edge: LiveServer) -> None:
    # llhttp frames "gzip, chunked" as chunked and would hand on a body still gzip-coded.
    raw = (
        b"POST /v1/dutch-roll HTTP/1.1\r\nHost: t\r\nContent-Type: application/json\r\n"
        b"Transfer-Encoding: gzip, chunked\r\n\r\n2\r\n{}\r\n0\r\n\r\n"
    )
    status, headers, body, _ = _exchange(edge, raw)
    assert status == 400
    _assert_protocol_problem(headers, body, 400)
    assert b"Transfer-Encoding must be chunked alone; got gzip, chunked" in body


def test_a_negative_chunk_size_gets_400(edge: LiveServer) -> None:
    raw = (
        b"POST /v1/dutch-roll HTTP/1.1\r\nHost: t\r\nContent-Type: application/json\r\n"
        b"Transfer-Encoding: chunked\r\n\r\n-5\r\n{}\r\n0\r\n\r\n"
    )
    status, headers, _, _ = _exchange(edge, raw)
    assert status == 400  # llhttp's refusal, answered by uvicorn (text/plain) and closed
    assert headers["connection"].lower() == "close"


def _read_raw(sock: socket.socket) -> bytes:
    """What the server sends until it closes the connection."""
    closed, received = closed_within(sock, 5)
    assert closed, received
    return received


@pytest.mark.parametrize("size", [b"ffffffffffffffffffff", b"10000000000000000"])  # 2**80-1, 2**64
@pytest.mark.parametrize("keep_alive", [False, True], ids=["first", "after-an-answer"])
def test_a_chunk_size_past_64_bits_gets_400_at_once(
    edge: LiveServer, size: bytes, keep_alive: bool
) -> None:
    # llhttp refuses a size that overflows its 64-bit count (h11 took 20 hex digits and waited
    # for the chunk to the body timeout, 60 s).
    raw = (
        b"POST /v1/dutch-roll/batch HTTP/1.1\r\nHost: t\r\nContent-Type: application/json\r\n"
        b"Transfer-Encoding: chunked\r\n\r\n2\r\n{}\r\n" + size + b"\r\nabc"
    )
    with edge.connect() as sock:
        if keep_alive:  # a request answered first on the same connection
            sock.sendall(b"GET /healthz HTTP/1.1\r\nHost: t\r\n\r\n")
            assert read_response(sock)[0] == 200
        t0 = time.monotonic()
        sock.sendall(raw)
        received = _read_raw(sock)
        elapsed = time.monotonic() - t0
    print(f"chunk size {size.decode()}: answered in {elapsed * 1000:.1f} ms")
    answers = received.split(b"HTTP/1.1 ")[1:]
    assert len(answers) == 1
    assert answers[0].startswith(b"400 ") and b"connection: close" in answers[0].lower()
    assert elapsed < 2.0  # not the body timeout
    assert "Traceback" not in edge.log()


def test_a_chunk_size_of_64_bits_is_read(edge: LiveServer) -> None:
    # 2**64 - 1 announced, a byte sent: a slow body, held to the body timeout as any (its bytes,
    # as they arrive, are the application's 413 once past the body limit).
    raw = (
        b"POST /v1/dutch-roll/batch HTTP/1.1\r\nHost: t\r\nContent-Type: application/json\r\n"
        b"Transfer-Encoding: chunked\r\n\r\nffffffffffffffff\r\n{"
    )
    with edge.connect() as sock:
        sock.sendall(raw)
        closed, received = closed_within(sock, 1.5)
    assert not closed and received == b""


def test_http_1_0_with_transfer_encoding_is_refused(edge: LiveServer) -> None:
    raw = (
        b"POST /v1/dutch-roll HTTP/1.0\r\nHost: t\r\nContent-Type: application/json\r\n"
        b"Transfer-Encoding: chunked\r\n\r\n2\r\n{}\r\n0\r\n\r\n"
    )
    status, headers, body, _ = _exchange(edge, raw)
    assert status == 400
    _assert_protocol_problem(headers, body, 400)
    assert b"HTTP/1.0 request may not have a Transfer-Encoding" in body


def test_head_over_tcp_has_the_get_length_and_no_body(edge: LiveServer) -> None:
    with edge.connect() as sock:
        sock.sendall(
            b"HEAD /v1/examples HTTP/1.1\r\nHost: t\r\n\r\nGET /healthz HTTP/1.1\r\nHost: t\r\n\r\n"
        )
        data = b""
        while data.count(b"\r\n\r\n") < 2:
            chunk = sock.recv(65536)
            assert chunk, data
            data += chunk
    head, _, after = data.partition(b"\r\n\r\n")
    assert head.startswith(b"HTTP/1.1 200 ")
    length = next(
        int(line.split(b":")[1])
        for line in head.split(b"\r\n")
        if line.lower().startswith(b"content-length:")
    )
    assert length > 100
    assert after.startswith(b"HTTP/1.1 200 ")  # no body between the two answers


@pytest.mark.parametrize("chunked", [False, True], ids=["content-length", "chunked"])
def test_an_announced_body_that_never_comes_holds_no_budget(
    edge: LiveServer, chunked: bool
) -> None:
    # 60 MB announced and one byte sent: the batch beside it is answered at its usual speed.
    framing = "Transfer-Encoding: chunked" if chunked else "Content-Length: 60000000"
    first = b"1\r\n{\r\n" if chunked else b"{"
    head = (
        "POST /v1/dutch-roll/batch HTTP/1.1\r\nHost: t\r\nContent-Type: application/json\r\n"
        f"{framing}\r\n\r\n"
    ).encode()
    batch = json.dumps({"aircraft": [JET] * 20}).encode()
    with httpx.Client(base_url=edge.base, timeout=30) as client:
        usual = client.post("/v1/dutch-roll/batch", content=batch, headers=JSON_HEADERS)
        with edge.connect(timeout=30) as hog:
            hog.sendall(head + first)
            time.sleep(0.2)
            t0 = time.monotonic()
            answer = client.post("/v1/dutch-roll/batch", content=batch, headers=JSON_HEADERS)
            elapsed = time.monotonic() - t0
    assert usual.status_code == 200
    assert answer.status_code == 200 and len(answer.json()["results"]) == 20
    assert elapsed < 1.0, elapsed  # a busy 503 came after the 5 s wait


JSON_HEADERS = {"content-type": "application/json"}


def test_a_client_that_half_closes_in_the_middle_of_its_body_is_dropped(edge: LiveServer) -> None:
    # The body can never be complete: dropped at once, not held to the body timeout (60 s).
    head = (
        b"POST /v1/dutch-roll/batch HTTP/1.1\r\nHost: t\r\nContent-Type: application/json\r\n"
        b"X-Request-ID: half-body\r\nContent-Length: 100000\r\n\r\n"
    )
    with edge.connect() as sock:
        sock.sendall(head + b'{"aircraft": [')
        time.sleep(0.2)
        sock.shutdown(socket.SHUT_WR)
        t0 = time.monotonic()
        closed, _ = closed_within(sock, 5)
    assert closed and time.monotonic() - t0 < 2
    deadline = time.monotonic() + 5
    while not (lines := [a for a in _access(edge) if a["request_id"] == "half-body"]):
        assert time.monotonic() < deadline, "no access line"
        time.sleep(0.05)
    assert lines[0]["status"] == 499


@pytest.mark.parametrize(
    ("size", "refused"),
    [(b"ffffffffffffffff", False), (b"10000000000000000", True), (b"f" * 20, True)],
    ids=["2**64-1", "2**64", "2**80-1"],
)
def test_the_servers_parser_refuses_a_chunk_size_past_64_bits(size: bytes, refused: bool) -> None:
    # What the 400 above rests on, in httptools' own API: a parser that took such a size would
    # wait for its chunk.
    import httptools

    class Sink:
        def on_body(self, body: bytes) -> None:
            pass

    parser = httptools.HttpRequestParser(Sink())
    raw = b"POST / HTTP/1.1\r\nHost: t\r\nTransfer-Encoding: chunked\r\n\r\n" + size + b"\r\nabc"
    if refused:
        with pytest.raises(httptools.HttpParserError):
            parser.feed_data(raw)
    else:
        parser.feed_data(raw)
