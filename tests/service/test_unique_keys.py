"""Duplicate JSON keys (service.unique_keys), against an independent reading: Python's reader
with a hook that keeps every pair. Random documents written with escapes (of colons, of the
keys' letters), blanks around colons and repeated keys at any depth are flagged exactly when
the reference finds a repetition; a table pins the locations; every body-reading operation
answers a 422 naming the key."""

from __future__ import annotations

import json
import random
from typing import Any

import httpx
import pytest

from service.unique_keys import _surely_unique, duplicate_keys

from .helpers import assert_problem, locs

KEYS = ["a", "b", "a:b", ":", "span", "é", "a[1]", "a0"]


def _reference(body: bytes) -> list[list[str | int]]:
    """Each repeated key's location, every pair kept (those of dropped values included)."""
    found: list[list[str | int]] = []

    def walk(value: Any, loc: list[str | int]) -> None:
        if isinstance(value, tuple):  # an object, as its pairs
            keys = [k for k, _ in value]
            found.extend([*loc, k] for k in dict.fromkeys(keys) if keys.count(k) > 1)
            for k, v in value:
                walk(v, [*loc, k])
        elif isinstance(value, list):
            for i, v in enumerate(value):
                walk(v, [*loc, i])

    walk(json.loads(body, object_pairs_hook=tuple), [])
    return found


def _string(text: str, rng: random.Random) -> str:
    out = []
    for ch in text:
        r = rng.random() / ESCAPES["share"]
        if r < 0.2:
            out.append(f"\\u{ord(ch):04{'x' if r < 0.1 else 'X'}}")
        else:
            out.append("\\" + ch if ch in '\\"' else ch)
    return '"' + "".join(out) + '"'


def _blank(rng: random.Random) -> str:
    return rng.choice(["", "", " ", "\n  ", "\t"])


def _write(rng: random.Random, depth: int) -> str:
    kind = rng.random() if depth < 4 else 0.9
    if kind < 0.45:
        n = rng.randint(0, 4)
        keys = [rng.choice(KEYS) for _ in range(n)]
        pairs = [
            f"{_blank(rng)}{_string(k, rng)}{_blank(rng)}:{_blank(rng)}{_write(rng, depth + 1)}"
            for k in keys
        ]
        return "{" + ",".join(pairs) + "}"
    if kind < 0.65:
        return "[" + ",".join(_write(rng, depth + 1) for _ in range(rng.randint(0, 3))) + "]"
    return rng.choice(
        [
            "1.5",
            "-0",
            "18446744073709551616",  # past a 64-bit integer
            "1e400",  # past a double
            "null",
            "true",
            _string(rng.choice(["x:y", "::", "plain", "\\", '"']), rng),
            _string("\\u003a", rng),  # a backslash and "u003a", not a colon
            _string("[1, 2]", rng),
            "[1, 2.5e3, -0]",  # arrays of numbers, which the count leaves out
            "[]",
            "[[1],[2, 3]]",
        ]
    )


ESCAPES = {"share": 1.0}  # the share of characters written as \\u escapes, times 0.2


@pytest.mark.parametrize("escapes", [0.0, 0.05, 1.0])
@pytest.mark.parametrize("seed", range(20))
def test_random_documents_are_flagged_exactly_when_a_key_repeats(
    seed: int, escapes: float, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setitem(ESCAPES, "share", escapes or 1e-9)
    rng = random.Random(seed)
    for _ in range(50):
        body = _write(rng, 0).encode()
        expected = _reference(body)
        found = duplicate_keys(body)
        assert bool(found) == bool(expected), body
        assert all(loc in expected for loc in found), (body, found, expected)


@pytest.mark.parametrize(
    ("body", "expected"),
    [
        (b'{"a": 1, "a": 2}', [["a"]]),
        (b'{"a": 1, "\\u0061": 2}', [["a"]]),  # the same key, written another way
        (b'{"a" : 1 ,"b":{"c":[{"d":1},{"d":2,"d":3}]}}', [["b", "c", 1, "d"]]),
        (b'{"a": 1, "a": 2, "b": 1, "b": 2, "a": 3}', [["a"], ["b"]]),
        (b'{"a": 1, "a": 2, "b": "\\u003a"}', [["a"]]),  # an escaped colon offsets the count
        (b'{"a": "x:y", "b": "::"}', []),
        (b'{"a": "\\u003a", "b": "\\\\u003a"}', []),
        (b'[{"a": 1}, {"a": 1}]', []),  # two objects, each key once
        (b'{"n": 18446744073709551616, "n": 1}', [["n"]]),  # past 64 bits
        (b'{"x": 1e400, "y": 1}', []),  # past a double: msgspec cannot read it
        (b'{"a[1]": [1, 2], "a\\u005b1]": [3]}', [["a[1]"]]),  # "[" escaped in one of two
        (b'{"a[1]": [1, 2], "a[2]": [3], "a0": 0}', []),  # equal once the arrays are left out
        (b'{"c": {"x": [1.5, -2e-3], "x": [0]}}', [["c", "x"]]),
        (b'{"a": 1, "a": 2', []),  # not JSON: the schema says so
        (b"[]", []),
    ],
)
def test_the_locations_of_repeated_keys(body: bytes, expected: list[list[Any]]) -> None:
    assert duplicate_keys(body) == expected
    assert not expected or _reference(body) == expected  # the reference agrees


def test_an_ordinary_body_takes_the_counting_path(jet: dict[str, Any]) -> None:
    body = json.dumps({"aircraft": [jet] * 100, "methods": ["exact"]}).encode()
    assert _surely_unique(body)
    assert _surely_unique(b'{"name": "\\u003a"}')  # an escaped colon, counted
    # A backslash, then "u003a": counted as an escaped colon, so read again to be sure.
    assert not _surely_unique(b'{"name": "\\\\u003a"}')


DUPLICATED_METHODS = b', "methods": ["exact"], "methods": ["improved"]}'


def _jet_text(jet: dict[str, Any]) -> bytes:
    return json.dumps(jet).encode()


@pytest.mark.anyio
@pytest.mark.parametrize(
    ("path", "body", "loc"),
    [
        ("/v1/dutch-roll", lambda j: _jet_text(j)[:-1] + b', "span": 1' + b"}", ["span"]),
        (
            "/v1/dutch-roll/batch",
            lambda j: b'{"aircraft": [' + _jet_text(j) + b","
            + _jet_text(j).replace(b'"Cl_pbar": ', b'"Cl_pbar": -0.5, "Cl_pbar": ') + b"]}",
            ["aircraft", 1, "derivatives", "Cl_pbar"],
        ),
        (
            "/v1/dutch-roll/batch",  # a batch whose other aircraft fails the schema
            lambda j: b'{"aircraft": [{}, ' + _jet_text(j) + b"]" + DUPLICATED_METHODS,
            ["methods"],
        ),
        (
            "/v1/dutch-roll/batch",
            lambda j: b'{"columns": {"span": [1.0], "span": [2.0]}, "units": "imperial"}',
            ["columns", "span"],
        ),
        (
            "/v1/dutch-roll/sweep",
            lambda j: b'{"aircraft": ' + _jet_text(j)
            + b', "parameter": "ixx", "values": [1.0e5], "values": [2.0e5]}',
            ["values"],
        ),
        ("/v1/dutch-roll/sensitivity", lambda j: _jet_text(j)[:-1] + DUPLICATED_METHODS,
         ["methods"]),
        ("/v1/dutch-roll/mode-shape", lambda j: _jet_text(j)[:-1] + b', "span": 1}', ["span"]),
        ("/v1/dutch-roll/response", lambda j: _jet_text(j)[:-1] + b', "span": 1}', ["span"]),
    ],
    ids=["single", "batch-rows", "batch-envelope", "batch-columns", "sweep", "sensitivity",
         "mode-shape", "response"],
)  # fmt: skip
async def test_every_operation_refuses_a_repeated_key(
    client: httpx.AsyncClient, jet: dict[str, Any], path: str, body: Any, loc: list[Any]
) -> None:
    response = await client.post(path, content=body(jet))
    problem = assert_problem(response, 422)
    assert problem["type"] == "urn:drcore:problem:duplicate-key"
    assert locs(problem) == [["body", *loc]]
    assert repr(loc[-1]) in problem["errors"][0]["msg"]
