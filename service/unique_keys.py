"""Duplicate keys in a JSON body are refused (a 422 naming each), as strict parsers do.

Python's, pydantic's, orjson's and msgspec's readers keep the last of two equal keys, and
another reader (a proxy, a log pipeline) may keep the first: the same body would mean two
requests. None of the fast readers can say that a key repeated, so the check counts: a key is a
string followed by a colon, and a colon elsewhere is inside a string, so a body has at least as
many colons as keys. The body read by msgspec (each object's keys once) and written back holds
each distinct key once and every string the body holds, less those of the pairs a repetition
dropped; with ``e`` colons in the body written as ``\\u003a`` (``:``, escaped), a body without
a repeated key has exactly ``e`` colons fewer than that rewriting, and a body with one at least
``e + 1`` fewer. (The arrays of numbers, which hold no key, are left out of what msgspec
reads.) Only a body that does not pass this (one with an escaped colon that may not be one, or
one msgspec cannot read and pydantic can: a number past a double) is read again, by Python's
reader with a hook that sees every pair, to say where.

It runs on a body the schema has accepted (the request envelope at least), so the size of what
it reads is the schema's bound, not the body limit's.
"""

from __future__ import annotations

import json
import re
from collections.abc import Iterator
from typing import Any

import msgspec

from service.errors import LISTED_ERRORS, ProblemException, problem

__all__ = ["duplicate_keys", "refuse_duplicate_keys"]

_ESCAPED_COLONS = (b"\\u003a", b"\\u003A")
_NUMBERS = re.compile(rb"\[[-+.0-9eE, \t\n\r]*\]")
# msgspec rather than orjson: orjson's reading of a 10,000-aircraft batch passed through 72 MB
# (for a result of 11.5 MB), which raised the server's peak memory over such batches by 20 MB;
# msgspec's goes no higher than its result (10 MB), in about the same time.
_DECODER = msgspec.json.Decoder()
_ENCODER = msgspec.json.Encoder()


class _Repeated(dict[str, Any]):
    """An object in which some key appears more than once: ``repeated`` lists those, in
    order."""

    __slots__ = ("repeated",)

    def __init__(self, pairs: list[tuple[str, Any]], repeated: list[str]) -> None:
        super().__init__(pairs)
        self.repeated = repeated


def _object(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    obj = dict(pairs)
    if len(obj) == len(pairs):
        return obj
    seen: set[str] = set()
    repeated: list[str] = []
    for key, _ in pairs:
        if key in seen and key not in repeated:
            repeated.append(key)
        seen.add(key)
    return _Repeated(pairs, repeated)


def _found(value: Any, loc: list[str | int]) -> Iterator[list[str | int]]:
    """The location of each repeated key in ``value`` (read with :func:`_object`), in order."""
    if isinstance(value, dict):
        if isinstance(value, _Repeated):
            for key in value.repeated:
                yield [*loc, key]
        for key, item in value.items():
            if isinstance(item, dict | list):
                yield from _found(item, [*loc, key])
    elif isinstance(value, list):
        for i, item in enumerate(value):
            if isinstance(item, dict | list):
                yield from _found(item, [*loc, i])


def _surely_unique(body: bytes) -> bool:
    """No key repeats in ``body``, by the count (False: read it again to know)."""
    colons = body.count(b":")
    if colons == 0:
        return True
    # Arrays of numbers (the columns of a batch: most of its bytes) hold no key: each is
    # replaced by one number before msgspec reads the body. Whatever the pattern takes inside a
    # string leaves a valid string with the same colons and escapes, and keys equal as written
    # stay equal; only two keys equal once their escapes are read could become different (a
    # "[" of one written as \u005b in the other), hence not where the body has an escape.
    text = _NUMBERS.sub(b"0", body)
    if len(text) != len(body) and b"\\u" in body:
        text = body
    try:
        rewritten = _ENCODER.encode(_DECODER.decode(text))
    except (msgspec.MsgspecError, RecursionError):
        return False
    escaped = sum(text.count(form) for form in _ESCAPED_COLONS)
    return rewritten.count(b":") - colons >= escaped


def duplicate_keys(body: bytes) -> list[list[str | int]]:
    """Where a key repeats in the JSON ``body``: each location ends with the key, in the
    order of the body.

    Parameters
    ----------
    body : bytes
        A JSON document (one that cannot be read has no repeated key to find).

    Returns
    -------
    list of list
        Each repeated key's location (object keys and array indices from the top), once per
        object it repeats in; empty if every object's keys are distinct.

    Examples
    --------
    >>> duplicate_keys(b'{"span": 1, "span": 2}')
    [['span']]
    >>> duplicate_keys(b'{"aircraft": [{"a": 1}, {"a": 1, "b": {"c": 0, "c": 1}}]}')
    [['aircraft', 1, 'b', 'c']]
    >>> duplicate_keys(b'{"name": "a:b", "x": "\\\\u003a"}')
    []
    """
    if _surely_unique(body):
        return []
    try:
        value = json.loads(body, object_pairs_hook=_object, strict=False)
    except (ValueError, RecursionError):
        return []  # not JSON this reader takes: the schema's reader has said what it thinks
    return list(_found(value, []))


def refuse_duplicate_keys(body: bytes, prefix: tuple[str, ...] = ("body",)) -> None:
    """Raise the 422 problem of a body in which a key repeats (see :func:`duplicate_keys`).

    Examples
    --------
    >>> refuse_duplicate_keys(b'{"span": 1}')
    >>> try:
    ...     refuse_duplicate_keys(b'{"span": 1, "span": 2}')
    ... except ProblemException as exc:
    ...     print(exc.problem["errors"][0]["loc"])
    ['body', 'span']
    """
    found = duplicate_keys(body)
    if not found:
        return
    errors = [
        {
            "loc": [*prefix, *loc],
            "msg": f"The key {loc[-1]!r} appears more than once in this object; "
            "each key may appear once.",
        }
        for loc in found[:LISTED_ERRORS]
    ]
    where = ".".join(str(part) for part in errors[0]["loc"])
    detail = f"{where}: a key may appear once in an object; this one repeats"
    if len(found) > 1:
        detail += f" (and {len(found) - 1} more repeated key{'s' if len(found) > 2 else ''})"
    doc = problem(422, "duplicate-key", "Duplicate key", detail + ".", errors)
    if len(found) > len(errors):
        doc["errors_not_listed"] = len(found) - len(errors)
    raise ProblemException(doc)
