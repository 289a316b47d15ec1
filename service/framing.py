"""The chunk sizes of the requests on one connection, checked as their bytes arrive.

h11 takes a chunk size of up to 20 hex digits (``ffffffffffffffffffff`` is 2**80 - 1 bytes)
and then waits for that chunk, so a client that announces an absurd chunk was held until the
body timeout. :class:`ChunkSizes` follows the framing of the requests a connection carries
(each head, then a ``Content-Length`` body or a chunked one) just far enough to read every chunk
size, and says where in the bytes one over a limit ends (the server's: 64 bits,
:data:`service.protocol.LARGEST_CHUNK`). It never refuses what h11 would take within the
limit: whatever it does not follow exactly as h11 does (a head it cannot read,
obsolete line folding, an upgrade, framing the application refuses anyway) stops it for the
rest of the connection, and h11 alone decides from there.
"""

from __future__ import annotations

import re

__all__ = ["ChunkSizes"]

# h11 ends a head (or a trailer section) at the first blank line, a line end being "\n" with an
# optional "\r" before it; one that starts with a line end is empty.
_BLANK_LINE = re.compile(rb"\n\r?\n")
_HEX = frozenset(b"0123456789abcdefABCDEF")
# h11 refuses a head or a line longer than this (uvicorn's h11_max_incomplete_event_size,
# 16 KiB, by default): past it there is nothing left to follow.
_MAX_LINE = 64 * 1024
_VERSIONS = (b"HTTP/1.1", b"HTTP/1.0")
# The header fields that frame a body (or end HTTP/1.1 on the connection), each at a line start.
_FRAMING_FIELDS = re.compile(
    rb"\n(content-length|transfer-encoding|upgrade)[ \t]*:([^\r\n]*)", re.IGNORECASE
)

_HEAD, _LENGTH, _SIZE, _EXT, _DATA, _FOOTER, _TRAILER, _STOPPED = range(8)


class ChunkSizes:
    """Follows one connection's request framing and finds a chunk size over ``limit`` bytes.

    Parameters
    ----------
    limit : int
        The largest chunk size a request may announce.

    Examples
    --------
    >>> sizes = ChunkSizes(limit=1000)
    >>> head = b"POST /v1/dutch-roll HTTP/1.1\\r\\nTransfer-Encoding: chunked\\r\\n\\r\\n"
    >>> sizes.feed(head + b"2\\r\\n{}\\r\\n")  # within the limit: nothing to say
    >>> sizes.feed(b"ffffffffffffffffffff\\r\\n")  # over it: just after the digit that passes it
    3
    """

    __slots__ = ("buffer", "last", "limit", "remaining", "size", "state")

    def __init__(self, limit: int) -> None:
        self.limit = limit
        self.state = _HEAD
        self.buffer = b""  # the part of a head or a trailer section seen so far
        self.remaining = 0  # bytes left of a body, a chunk or a chunk's line end
        self.size = 0  # the chunk size read so far
        self.last = 0  # the byte before the current one, in a chunk's extension

    def feed(self, data: bytes) -> int | None:
        """Follow ``data``, the next bytes the client sent.

        Returns
        -------
        int or None
            None, or the offset in ``data`` just after the digit that took a chunk size over
            the limit (the request cannot be served; nothing more is followed).
        """
        i, n = 0, len(data)
        while i < n:
            state = self.state
            if state in (_DATA, _LENGTH, _FOOTER):
                take = min(self.remaining, n - i)
                i += take
                self.remaining -= take
                if self.remaining == 0:
                    if state == _DATA:
                        self.state, self.remaining = _FOOTER, 2
                    else:
                        self.state = _SIZE if state == _FOOTER else _HEAD
                        self.size = 0
            elif state == _SIZE:
                byte = data[i]
                if byte in _HEX:
                    self.size = self.size * 16 + int(chr(byte), 16)
                    i += 1
                    if self.size > self.limit:
                        self.state = _STOPPED
                        return i
                    self.remaining += 1  # the digits read
                elif self.remaining == 0:  # no digit: h11 refuses the line itself
                    self.state = _STOPPED
                else:
                    self.state, self.last = _EXT, 0
            elif state == _EXT:
                end = data.find(b"\n", i)
                if end < 0:
                    self.remaining += n - i
                    self.last = data[-1]
                    if self.remaining > _MAX_LINE:
                        self.state = _STOPPED
                    return None
                before = data[end - 1] if end > i else self.last
                i = end + 1
                if before != 0x0D:  # h11 ends a chunk's line at "\r\n" only
                    self.state = _STOPPED
                elif self.size == 0:  # the last chunk
                    self.state, self.buffer = _TRAILER, b""
                else:
                    self.state, self.remaining = _DATA, self.size
            elif state in (_HEAD, _TRAILER):
                i = self._section(data, i)
            else:
                return None
        return None

    def _section(self, data: bytes, i: int) -> int:
        """Read a head or a trailer section up to its blank line; the offset after it."""
        before = len(self.buffer)
        if before:
            buffer, base = self.buffer + data[i:], 0
        else:  # the usual case, a whole head in one read: no copy
            buffer, base = data, i
        first = buffer[base : base + 2]
        if first[:1] == b"\n" or first == b"\r\n":
            end = base + (1 if first[:1] == b"\n" else 2)
            # An empty trailer section ends the body; an empty head is one h11 refuses.
            self.state = _HEAD if self.state == _TRAILER else _STOPPED
        elif first == b"\r" and len(buffer) == base + 1:
            self.buffer = buffer[base:]
            return len(data)
        else:
            match = _BLANK_LINE.search(buffer, max(base, before - 2))
            if match is None:
                self.buffer = buffer[base:]
                if len(self.buffer) > _MAX_LINE:
                    self.state = _STOPPED
                return len(data)
            end = match.end()
            if self.state == _HEAD:
                self._frame(buffer[base:end])
            else:
                self.state = _HEAD
        self.buffer = b""
        return i + end - base - before

    def _frame(self, head: bytes) -> None:
        """The state after a request head: its body's framing, as h11 reads it."""
        self.state, self.remaining, self.size = _STOPPED, 0, 0
        line_end = head.find(b"\n")
        request = head[:line_end].removesuffix(b"\r").split(b" ")
        if len(request) != 3 or request[2] not in _VERSIONS or request[0] == b"CONNECT":
            return  # h11 refuses it, or the application answers 505 and closes
        if b"\n " in head or b"\n\t" in head:
            return  # a folded header field
        lengths: set[bytes] = set()
        encodings: list[bytes] = []
        for name, value in _FRAMING_FIELDS.findall(head, line_end):
            name = name.lower()
            if name == b"upgrade":
                return  # the connection may stop being HTTP/1.1
            if name == b"content-length":
                lengths.update(v.strip(b" \t") for v in value.split(b","))
            else:
                encodings.append(value.strip(b" \t").lower())
        if encodings:
            # Anything but chunked alone is refused, by h11 or by the application, and closed.
            if encodings == [b"chunked"] and not lengths and request[2] == b"HTTP/1.1":
                self.state = _SIZE
        elif len(lengths) == 1:
            length = lengths.pop()
            if length.isdigit():
                self.state, self.remaining = _LENGTH, int(length)
                if self.remaining == 0:
                    self.state = _HEAD
        elif not lengths:
            self.state = _HEAD
