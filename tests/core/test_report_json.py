"""The JSON writer against the dict reports it must equal, key for key and value for value."""

from __future__ import annotations

import json
from typing import Any

import numpy as np
import orjson
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import drcore
from drcore import report_json, reporting
from drcore.aircraft import normalize_columns
from drcore.kernel import solve
from drcore.reporting import WARNING_CODES, warning_message

from .reference import random_columns, row


def _orjson(obj: Any) -> bytes:
    return orjson.dumps(obj, option=orjson.OPT_SERIALIZE_NUMPY)


@pytest.mark.parametrize(
    "methods",
    [("exact", "traditional", "improved"), ("exact", "traditional", "improved", "full"),
     ("improved",), ("traditional", "full"), ("full", "exact")],
)  # fmt: skip
@pytest.mark.parametrize("dumps", [_orjson, report_json.stdlib_dumps], ids=["orjson", "stdlib"])
def test_texts_equal_dict_reports(methods: tuple[str, ...], dumps: Any) -> None:
    cols = random_columns(2500, seed=61, ixz=True)
    sol = solve(normalize_columns(cols, "imperial"), methods)
    names = [None if i % 3 else f'wing "{i}", ½ span\n' for i in range(sol.n)]
    units = ["imperial"] * sol.n
    blocks = list(report_json.report_texts(sol, names, units, dumps))
    assert [len(b) for b in blocks[:-1]] == [report_json.BLOCK] * (len(blocks) - 1)
    texts = [t for b in blocks for t in b]
    dicts = reporting.reports(sol, names, units)
    assert len(texts) == len(dicts)
    for text, rep in zip(texts, dicts, strict=True):
        # Through JSON both ways, so that floats compare as the client will read them.
        assert json.loads(text) == json.loads(json.dumps(rep))
    if "exact" in methods:
        assert report_json._irregular(sol).sum() > 10  # the fleet exercises the fallback rows


def test_texts_are_what_orjson_writes_for_the_dicts() -> None:
    """Same keys in the same order: byte for byte what the dict path would send."""
    cols = random_columns(300, seed=62)
    sol = solve(normalize_columns(cols, "imperial"), ("exact", "traditional", "improved"))
    names, units = [None] * sol.n, ["imperial"] * sol.n
    texts = [t for b in report_json.report_texts(sol, names, units, _orjson) for t in b]
    for text, rep in zip(texts, reporting.reports(sol, names, units), strict=True):
        assert text == _orjson(rep)


def test_messages_need_no_json_escaping() -> None:
    for code in WARNING_CODES:
        for lp in (0.0, -0.123456, 12.5):
            msg = warning_message(code, lp)
            assert json.dumps(msg) == f'"{msg}"'


def test_evaluate_batch_json_places_errors() -> None:
    cols = random_columns(40, seed=63)
    items: list[Any] = [row(cols, i) for i in range(40)]
    items[3] = {**items[3], "span": -1.0}
    items[17] = "nonsense"
    out = drcore.evaluate_batch_json(items, dumps=_orjson)
    assert out.n == 40 and sorted(out.errors) == [3, 17]
    assert out.rows == [i for i in range(40) if i not in (3, 17)]
    texts = [t for b in out.blocks() for t in b]
    ref = drcore.evaluate_batch(items, errors="collect")
    for i, text in zip(out.rows, texts, strict=True):
        got, want = json.loads(text), json.loads(json.dumps(ref[i]))
        assert got.keys() == want.keys()
        np.testing.assert_allclose(
            got["methods"]["exact"]["eigenvalue"]["re"],
            want["methods"]["exact"]["eigenvalue"]["re"],
            rtol=1e-12,
        )
    assert str(out.errors[3]) == str(ref[3])


# The C row writer (drcore._splice) against the pure-Python one it replaces.


def test_c_writer_is_built() -> None:
    """The test environment must have the compiled writer, or the suite would only ever check
    the fallback (and the batch benchmark would measure it)."""
    from drcore import _splice

    assert report_json._SPLICE is _splice.splice


@pytest.mark.parametrize("methods", [("exact", "traditional", "improved"), ("full", "improved")])
@pytest.mark.parametrize("dumps", [_orjson, report_json.stdlib_dumps], ids=["orjson", "stdlib"])
def test_c_and_python_writers_write_the_same_bytes(
    methods: tuple[str, ...], dumps: Any, monkeypatch: pytest.MonkeyPatch
) -> None:
    cols = random_columns(2300, seed=64, ixz=True)
    sol = solve(normalize_columns(cols, "imperial"), methods)
    names = [None if i % 4 else f'50% "{i}" %s ½\n' for i in range(sol.n)]
    units = ["imperial" if i % 5 else "si" for i in range(sol.n)]
    fast = [t for b in report_json.report_texts(sol, names, units, dumps) for t in b]
    monkeypatch.setattr(report_json, "_SPLICE", None)
    slow = [t for b in report_json.report_texts(sol, names, units, dumps) for t in b]
    assert len(fast) == sol.n
    assert fast == slow


def _splice() -> Any:
    from drcore._splice import splice

    return splice


def test_splice_fills_rows() -> None:
    templates = [(b"<", b"|", b",", b",", b">"), (b"(", b"|", b";", b";", b")")]
    out = _splice()(
        b"[[1.5,null],[-2e-300,0.0]]", templates, [1, 0], ([b"a", b"bb"],), ([b"X", b""],)
    )
    assert out == [b"(a|1.5;null;X)", b"<bb|-2e-300,0.0,>"]
    assert _splice()(b"[]", templates, [], ([],), ([],)) == []


@pytest.mark.parametrize(
    ("numbers", "choice", "message"),
    [
        (b"[[1,2],[3]]", [0, 0], "row 1 has 1 numbers; expected 2"),
        (b"[[1,2,3]]", [0], "row 0 has 3 numbers; expected 2"),
        (b"[[1,2]]", [0, 0], "departs from that at byte 6"),
        (b"[[1,],[3,4]]", [0, 0], "departs from that at byte 4"),
        (b"[[,2]]", [0], "departs from that at byte 2"),
        (b"[[]]", [0], "row 0 has 1 numbers; expected 2"),
        (b"[[1,2],[3,4]]", [0], "departs from that at byte 6"),
        (b"[[1,2],[3,4]] ", [0, 0], "departs from that at byte 13"),
        (b"[[1,2", [0], "departs from that at byte 1"),
        (b"", [0], "departs from that at byte 0"),
        (b"[[1,2]]", [2], "choice[0] is 2; there are 1 templates"),
        (b"[[1,2]]", [-1], "choice[0] is -1"),
    ],
)
def test_splice_refuses_malformed_input(numbers: bytes, choice: list[int], message: str) -> None:
    with pytest.raises(ValueError, match=message.replace("[", r"\[")):
        _splice()(numbers, [(b"", b"", b"")], choice, (), ())


@pytest.mark.parametrize(
    ("args", "error"),
    [
        ((b"[[1]]", [(b"", "x")], [0], (), ()), TypeError),
        ((b"[[1]]", [[b"", b""]], [0], (), ()), TypeError),
        ((b"[[1]]", [(b"", b"")], [0.0], (), ()), TypeError),
        ((b"[[1]]", [(b"", b"")], [2**70], (), ()), OverflowError),
        ((b"[[1]]", [(b"", b"", b"")], [0], ([1],), ()), TypeError),
        ((b"[[1]]", [(b"", b"", b"")], [0], ([b"a", b"b"],), ()), ValueError),
        ((b"[[1]]", [(b"", b"", b"")], [0], iter([[b"a"]]), ()), TypeError),
        ((b"[[1]]", [(b"", b"")], [0], ([b"a"],), ()), ValueError),
        ((b"[[1]]", [(b"", b""), (b"",)], [0], (), ()), ValueError),
        ((b"[[1]]", [], [0], (), ()), ValueError),
        (("[[1]]", [(b"", b"")], [0], (), ()), TypeError),
    ],
)
def test_splice_refuses_wrong_types(args: tuple[Any, ...], error: type[Exception]) -> None:
    with pytest.raises(error):
        _splice()(*args)


@settings(max_examples=400, deadline=None)
@given(
    numbers=st.one_of(
        st.binary(max_size=40),
        st.lists(st.lists(st.sampled_from(["1", "-2.5e-7", "null", "", ",", "]", "["]),
                          max_size=4), max_size=4).map(
            lambda rows: ("[" + ",".join("[" + ",".join(r) + "]" for r in rows) + "]").encode()
        ),
    ),
    m=st.integers(0, 4),
    k=st.integers(1, 4),
)  # fmt: skip
def test_splice_never_crashes(numbers: bytes, m: int, k: int) -> None:
    """Whatever the text, a ValueError or the rows the pure-Python path writes, never a crash.
    (The numbers are trusted serializer output: only the structure around them is checked.)"""
    templates = [tuple(b"<%d>" % i for i in range(k + 2))]
    try:
        out = _splice()(numbers, templates, [0] * m, ([b"T"] * m,), ())
    except ValueError:
        return
    assert len(out) == m
    if m:
        fmt = b"%s".join(templates[0])
        rows = numbers[2:-2].split(b"],[")
        assert out == [fmt % (b"T", *r.split(b",")) for r in rows]
        assert all(x for r in rows for x in r.split(b","))  # no empty number got through


@pytest.mark.parametrize(
    "bad",
    [[], [0], [39], [3, 17], list(range(7)), [6, 7], [13, 14, 15, 16], list(range(40))],
    ids=["none", "first", "last", "two", "first-block", "boundary", "across", "all"],
)
@pytest.mark.parametrize("writer", ["c", "python"])
def test_items_json_places_errors_across_blocks(
    bad: list[int], writer: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(report_json, "BLOCK", 7)
    if writer == "python":
        monkeypatch.setattr(report_json, "_SPLICE", None)
    cols = random_columns(40, seed=65)
    items: list[Any] = [row(cols, i) for i in range(40)]
    for i in bad:
        items[i] = {**items[i], "span": -1.0}
    out = drcore.evaluate_batch_json(items, dumps=_orjson)
    assert sorted(out.errors) == bad
    errors = {i: b'{"error":%d}' % i for i in bad}
    chunks = list(out.items_json(errors))
    got = json.loads(b"[" + b"".join(chunks) + b"]")
    ref = drcore.evaluate_batch(items, errors="collect")
    want = [{"error": i} if i in errors else json.loads(_orjson(ref[i])) for i in range(40)]
    assert got == want
    if bad:
        with pytest.raises(drcore.InputError, match="a text for every invalid aircraft"):
            list(out.items_json({}))


def test_splice_is_safe_while_other_threads_change_its_inputs() -> None:
    """The copying runs without the GIL: tokens the caller's lists drop meanwhile must stay
    alive (splice holds them), and every row reads whole tokens, old or new."""
    import threading

    m, k = 400, 30
    numbers = orjson.dumps(
        np.arange(m * k, dtype=float).reshape(m, k), option=orjson.OPT_SERIALIZE_NUMPY
    )
    templates = [tuple(b"<%d>" % i for i in range(k + 2))]
    names = [b"n" * 2000 + b"%d" % i for i in range(m)]
    stop = threading.Event()

    def churn() -> None:
        while not stop.is_set():
            for i in range(m):
                names[i] = bytes(names[i][:-1]) + b"x"  # a new object; the old one is dropped
            for i in range(m):
                names[i] = b"n" * 2000 + b"%d" % i

    thread = threading.Thread(target=churn)
    thread.start()
    try:
        for _ in range(200):
            out = _splice()(numbers, templates, [0] * m, (names,), (), b"\n").split(b"\n")
            assert len(out) == m
            for i, text in enumerate(out):
                token = text[3 : text.index(b"<1>")]
                assert token in (b"n" * 2000 + b"%d" % i, (b"n" * 2000 + b"%d" % i)[:-1] + b"x")
    finally:
        stop.set()
        thread.join()


def test_splice_rows_are_never_seen_half_written() -> None:
    """No list of rows exists while the rows are written without the GIL: a thread walking
    the collector's objects (as a profiler does) must never find one half-written. (A build
    that made the list first showed torn lists here.)"""
    import gc
    import threading

    m, k = 3000, 40
    numbers = orjson.dumps(np.ones((m, k)), option=orjson.OPT_SERIALIZE_NUMPY)
    templates = [tuple(b"<%d>" % i for i in range(k + 2))]
    stop = threading.Event()
    torn: list[int] = []

    def spy() -> None:
        while not stop.is_set():
            for obj in gc.get_objects():
                rows = type(obj) is list and len(obj) == m and type(obj[0]) is bytes
                if rows and obj[0][:3] == b"<0>" and len({row[3:10] for row in obj}) != 1:
                    torn.append(1)

    thread = threading.Thread(target=spy)
    thread.start()
    try:
        for call in range(150):
            out = _splice()(numbers, templates, [0] * m, ([b"c%06d" % call] * m,), ())
            assert len(out) == m and out[-1].startswith(b"<0>c%06d" % call)
    finally:
        stop.set()
        thread.join()
    assert torn == []


def test_splice_takes_immutable_numbers_only() -> None:
    """The numbers are read without the GIL: a mutable buffer is refused."""
    with pytest.raises(TypeError):
        _splice()(bytearray(b"[[1]]"), [(b"", b"")], [0], (), ())
    with pytest.raises(TypeError):
        _splice()(memoryview(b"[[1]]"), [(b"", b"")], [0], (), ())
