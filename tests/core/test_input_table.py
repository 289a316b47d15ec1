"""The one input table: what is generated from it agrees with it, and the docs are its own."""

from __future__ import annotations

from pathlib import Path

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
    assert [RAW[k] for k in checks.DERIVATIVE] == list(input_table.STABILITY)
    assert [RAW[k] for k in checks.CONTROL] == list(input_table.CONTROLS)
    assert input_table.DERIVATIVES == input_table.STABILITY + input_table.CONTROLS
    assert sorted(sum(input_table.CONTROL_OF.values(), ())) == sorted(input_table.CONTROLS)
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
    assert {p.value for p in schemas.SweepParameter} == set(RAW) - set(input_table.CONTROLS)
    for name in input_table.TOP_FIELDS:
        text = schemas.Aircraft.__annotations__[name]
        assert input_table.by_name(name).meaning in str(text), name


def test_each_compiled_index_is_its_fields_place() -> None:
    """The compiled checks and the sensitivities name fields by their place in an input row (or
    a Jacobian row), unpacked from the table's order: each is held to its name here."""
    from drcore.physics import sensitivity

    fields = {
        "AREA": "wing_area", "SPAN": "span", "WEIGHT": "weight", "MASS": "mass", "IXX": "ixx",
        "IZZ": "izz", "IXZ": "ixz", "SPEED": "airspeed", "DENSITY": "density",
        "ALTITUDE": "altitude", "G": "gravity", "D_YB": "CY_beta", "D_YP": "CY_pbar",
        "D_YR": "CY_rbar", "D_LB": "Cl_beta", "D_LP": "Cl_pbar", "D_LR": "Cl_rbar",
        "D_NB": "Cn_beta", "D_NP": "Cn_pbar", "D_NR": "Cn_rbar", "CY_PBAR": "CY_pbar",
    }  # fmt: skip
    columns = {
        "C_YB": "CY_beta", "C_YR": "CY_rbar", "C_LB": "Cl_beta", "C_LP": "Cl_pbar",
        "C_LR": "Cl_rbar", "C_NB": "Cn_beta", "C_NP": "Cn_pbar", "C_NR": "Cn_rbar",
        "C_IXX": "ixx", "C_IZZ": "izz", "C_SPEED": "airspeed", "C_RHO": "density",
        "C_WEIGHT": "weight", "C_MASS": "mass", "C_AREA": "wing_area", "C_SPAN": "span",
    }  # fmt: skip
    for module, row, named in ((checks, RAW, fields), (sensitivity, sensitivity.PARAMETERS,
                                                        columns)):  # fmt: skip
        for constant, name in named.items():
            assert row[getattr(module, constant)] == name, constant
