"""The chunk-size check (service.framing) against h11 itself: on streams of pipelined requests
that h11 reads whole, at every split into packets, it finds nothing (whatever the bodies hold);
at a chunk announced over the limit it says where, and h11, given the bytes up to there and the
guard's line end, reads every request before it and refuses that one."""

from __future__ import annotations

import itertools
import random

import h11
import pytest

from service.framing import ChunkSizes
from service.protocol import _NOT_A_CHUNK_SIZE

LIMIT = 1000
# Bodies that look like chunk framing, so that a scan for chunk-size lines that does not follow
# the framing would find one.
TRICKY = [
    b"\r\nffffffffffffffffffff\r\n",
    b"0\r\n\r\nPOST / HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\nfffff\r\n",
    b'{"a": 1}',
    b"\n\n\r\n\r\n",
    b"",
]


def _chunked(body: bytes, sizes: list[int], ext: bytes = b"", trailer: bytes = b"") -> bytes:
    out, start = b"", 0
    for size in sizes:
        out += f"{size:x}".encode() + ext + b"\r\n" + body[start : start + size] + b"\r\n"
        start += size
    return out + b"0" + ext + b"\r\n" + trailer + b"\r\n"


def _request(body: bytes, chunked: bool, rng: random.Random) -> bytes:
    head = b"POST /v1/dutch-roll HTTP/1.1\r\nHost: t\r\nContent-Type: application/json\r\n"
    if not chunked:
        return head + f"Content-Length: {len(body)}\r\n\r\n".encode() + body
    cuts = sorted(rng.sample(range(1, len(body)), min(3, len(body) - 1))) if len(body) > 1 else []
    sizes = [b - a for a, b in zip([0, *cuts], [*cuts, len(body)], strict=True) if b > a]
    ext = rng.choice([b"", b";name=value", b"  "])
    trailer = rng.choice([b"", b"X-Trailer: ffffffffffffffffffff\r\n"])
    te = rng.choice([b"chunked", b"Chunked"])
    return head + b"Transfer-Encoding: " + te + b"\r\n\r\n" + _chunked(body, sizes, ext, trailer)


def _stream(seed: int) -> tuple[bytes, list[bytes]]:
    rng = random.Random(seed)
    bodies = [rng.choice(TRICKY) * rng.randint(1, 3) for _ in range(4)]
    raw = b"GET /healthz HTTP/1.1\r\nHost: t\r\n\r\n"
    for body in bodies:
        raw += _request(body, rng.random() < 0.7, rng)
    return raw, bodies


def _h11_bodies(raw: bytes) -> tuple[list[bytes], bool]:
    """The bodies of the POSTs h11 reads from ``raw``, and whether it refused what followed."""
    bodies: list[bytes] = []
    conn = h11.Connection(h11.SERVER)
    conn.receive_data(raw)
    current = b""
    while True:
        try:
            event = conn.next_event()
        except h11.RemoteProtocolError:
            return bodies, True
        if event is h11.NEED_DATA:
            return bodies, False
        if event is h11.PAUSED:
            # Answer the request, as the server does, and go on to the next.
            conn.send(h11.Response(status_code=204, headers=[]))
            conn.send(h11.EndOfMessage())
            conn.start_next_cycle()
        elif isinstance(event, h11.Request):
            current = b""
        elif isinstance(event, h11.Data):
            current += event.data
        elif isinstance(event, h11.EndOfMessage):
            bodies.append(current)


def _feed(raw: bytes, splits: list[int]) -> tuple[int, int] | None:
    """Feed ``raw`` to a tracker in the packets ``splits`` cut: (packet, offset) of its find."""
    sizes = ChunkSizes(LIMIT)
    bounds = [0, *splits, len(raw)]
    for a, b in itertools.pairwise(bounds):
        found = sizes.feed(raw[a:b])
        if found is not None:
            return a, found
    return None


@pytest.mark.parametrize("seed", range(12))
def test_valid_pipelined_requests_are_never_refused_at_any_split(seed: int) -> None:
    raw, bodies = _stream(seed)
    parsed, refused = _h11_bodies(raw)
    assert not refused and parsed == [b"", *bodies]  # h11 reads the stream whole
    rng = random.Random(seed)
    for _ in range(30):
        splits = sorted(rng.sample(range(1, len(raw)), rng.randint(1, 12)))
        assert _feed(raw, splits) is None
    assert _feed(raw, list(range(1, len(raw)))) is None  # a byte at a time


@pytest.mark.parametrize(
    ("size_line", "digits"),
    [
        (b"ffffffffffffffffffff\r\n", 3),  # 0xfff = 4095 is the first past 1000
        (b"3e9\r\n", 3),  # 1001
        (b"00000000000000003e9;x=y\r\n", 19),
        (b"FFFFFFFFFFFFFFFFFFFF", 3),  # no line end yet: refused as soon as the size is
    ],
)
@pytest.mark.parametrize("seed", range(4))
def test_a_chunk_over_the_limit_is_found_after_the_requests_before_it(
    seed: int, size_line: bytes, digits: int
) -> None:
    raw, bodies = _stream(seed)
    bad = (
        b"POST /v1/dutch-roll/batch HTTP/1.1\r\nHost: t\r\nTransfer-Encoding: chunked\r\n\r\n"
        b"2\r\n{}\r\n"
    )
    stream = raw + bad + size_line + b"x" * 50
    expected = len(raw) + len(bad) + digits
    rng = random.Random(seed)
    for _ in range(20):
        splits = sorted(rng.sample(range(1, len(stream)), rng.randint(1, 10)))
        found = _feed(stream, splits)
        assert found is not None
        start, offset = found
        assert start + offset == expected
    # What the guard hands on: h11 reads every request before, then refuses the chunk size.
    parsed, refused = _h11_bodies(stream[:expected] + _NOT_A_CHUNK_SIZE)
    assert refused and parsed == [b"", *bodies]


def test_a_chunk_at_the_limit_is_let_through() -> None:
    head = b"POST / HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\n"
    assert ChunkSizes(LIMIT).feed(head + f"{LIMIT:x}\r\n".encode() + b"x" * LIMIT) is None


@pytest.mark.parametrize(
    "head",
    [
        b"POST / HTTP/1.1\r\nContent-Length: 5\r\nTransfer-Encoding: chunked\r\n\r\n",
        b"POST / HTTP/1.0\r\nTransfer-Encoding: chunked\r\n\r\n",
        b"POST / HTTP/2.0\r\nTransfer-Encoding: chunked\r\n\r\n",
        b"POST / HTTP/1.1\r\nTransfer-Encoding: gzip, chunked\r\n\r\n",
        b"POST / HTTP/1.1\r\nX-A: 1\r\n folded\r\nTransfer-Encoding: chunked\r\n\r\n",
        b"GET / HTTP/1.1\r\nUpgrade: websocket\r\n\r\n",
        b"\r\nPOST / HTTP/1.1\r\nTransfer-Encoding: chunked\r\n\r\n",
    ],
)
def test_what_the_server_refuses_anyway_stops_the_check(head: bytes) -> None:
    # The application (or h11) refuses these and closes: the check leaves them to it.
    assert ChunkSizes(LIMIT).feed(head + b"ffffffffffffffffffff\r\n") is None
