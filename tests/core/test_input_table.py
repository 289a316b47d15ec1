"""The one input table: what is generated from it agrees with it, and the docs are its own."""

from __future__ import annotations

from pathlib import Path
from typing import get_args

import pytest

import drcore
from drcore import input_table
from drcore.input_table import INPUTS, RAW
from drcore.physics import checks

ROOT = Path(__file__).resolve().parents[2]


def test_the_committed_inputs_doc_is_the_tables() -> None:
    """docs/inputs.md is written by scripts/write_docs.py; edit the table, then run it."""
    assert (ROOT / "docs" / "inputs.md").read_text(encoding="utf-8") == input_table.document()


def test_the_row_layout_and_checks_are_the_tables() -> None:
    assert tuple(i.name for i in INPUTS) == RAW
    assert [RAW[k] for k in checks.POSITIVE] == [
        i.name for i in INPUTS if i.domain == "positive" and i.required
    ]
    assert [RAW[k] for k in checks.DERIVATIVE] == list(input_table.DERIVATIVES)
    assert input_table.PAIRS == (("weight", "mass"), ("density", "altitude"))
    assert {i.avl: i.name for i in INPUTS if i.avl} == drcore.inputs.AVL_ALIASES


def test_every_input_is_described_and_ranged_in_both_systems() -> None:
    for i in INPUTS:
        assert i.meaning and i.symbol, i.name
        if i.plausible is not None:
            for lo, hi in i.plausible:
                assert lo < hi, i.name
            assert i.source in input_table.SOURCES, i.name
        assert i.domain in ("positive", "finite", "altitude"), i.name


def test_the_service_schema_is_the_tables() -> None:
    schemas = pytest.importorskip("service.schemas")
    top = [k for k in schemas.Aircraft.__annotations__ if k in RAW]
    assert top == list(input_table.TOP_FIELDS)
    assert set(get_args(schemas.SweepParameter)) == set(RAW)
    for name in input_table.TOP_FIELDS:
        text = schemas.Aircraft.__annotations__[name]
        assert input_table.by_name(name).meaning in str(text), name
