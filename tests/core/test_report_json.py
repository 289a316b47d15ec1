"""The JSON writer against the dict reports it must equal, key for key and value for value."""

from __future__ import annotations

import json
from typing import Any

import numpy as np
import orjson
import pytest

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
