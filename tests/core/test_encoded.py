"""drcore.report.encoded: reports made as Structs write the JSON of the dict reports, byte for
byte, over a wide fleet and every optional part of a report."""

from __future__ import annotations

from typing import Any

import msgspec
import orjson
import pytest

import drcore
from drcore.report.encoded import AXES_FIELD, encode

from .reference import random_columns, row


def _fleet(n: int, seed: int) -> list[dict[str, Any]]:
    """A wide fleet (LAPACK's rows, coupled roll-spiral, real roots, not evaluable) with
    handling qualities on some aircraft, body-axis inertias on others, names on a few."""
    cols = random_columns(n, seed=seed, ixz=True)
    items = [row(cols, i) for i in range(n)]
    for i, item in enumerate(items):
        if i % 3 == 0:
            item["handling_qualities"] = {"class": "II-C" if i % 2 else "IV", "category": "B"}
        if i % 5 == 0:
            item.update(inertia_axes="body", alpha_deg=4.0 + i % 7)
        if i % 7 == 0:
            item["name"] = f"variant {i} \u00e9"
    return items


@pytest.mark.parametrize(
    "methods",
    [drcore.METHODS, ("exact", "traditional", "improved"), ("improved",), ("full", "traditional")],
    ids=["all", "default", "improved", "full-traditional"],
)
def test_structs_write_the_dicts_json(methods: tuple[str, ...]) -> None:
    items = _fleet(120, seed=3)
    dicts = drcore.evaluate_batch(items, methods)
    structs = [
        rep
        for block in drcore.evaluate_batch_blocks(items, methods, block=17, encodable=True)
        for rep in block
    ]
    assert all(isinstance(rep, msgspec.Struct) for rep in structs)
    assert not any(isinstance(rep, msgspec.Struct) for rep in dicts)
    for d, s in zip(dicts, structs, strict=True):
        assert encode(s) == encode(d)  # the same keys in the same order, the same values
        assert orjson.loads(encode(s)) == d
    assert sum(AXES_FIELD in d for d in dicts) == len(range(0, 120, 5))


def test_errors_and_narrowed_fields_stay_dicts() -> None:
    items = _fleet(12, seed=5)
    items[4] = {**items[4], "span": -1.0}
    blocks = drcore.evaluate_batch_blocks(items, errors="collect", encodable=True)
    reps = [r for block in blocks for r in block]
    assert isinstance(reps[4], drcore.InputError)
    assert isinstance(reps[3], msgspec.Struct)
    narrowed = next(
        drcore.evaluate_batch_blocks(items[:3], fields=["damping_ratio"], encodable=True)
    )
    want = drcore.evaluate_batch(items[:3], fields=["damping_ratio"])
    assert narrowed == want
    assert orjson.loads(encode(narrowed)) == want


@pytest.mark.parametrize(
    "value", [1e16, 1.5e300, -2.5e-7, 5e-324, -0.0, 0.1, 123456789012345680.0, 1 / 3]
)
def test_every_float_reads_back_as_itself(value: float) -> None:
    """The writer's floats read back exactly (orjson, json); only the exponent's sign differs
    from orjson's text (``1e16`` for its ``1e+16``)."""
    text = encode({"x": value})
    assert orjson.loads(text)["x"] == value
    assert str(orjson.loads(text)["x"]) == str(value)  # -0.0 kept
    assert orjson.dumps({"x": value}).replace(b"e+", b"e") == text
