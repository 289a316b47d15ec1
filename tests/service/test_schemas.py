"""The service's types agree with drcore: names, fields, and the reports it really sends."""

from __future__ import annotations

import dataclasses
from typing import Any

import pytest
from pydantic import TypeAdapter

import drcore
import drcore.report.types
from drcore.inputs import AVL_ALIASES, DERIVATIVES
from drcore.report import table
from service import schemas


def test_method_names() -> None:
    assert tuple(m.value for m in schemas.Method) == drcore.METHODS
    assert tuple(u.value for u in schemas.Units) == ("imperial", "si")
    assert tuple(f.value for f in schemas.FieldName) == table.field_names()
    assert schemas.DEFAULT_METHODS == drcore.DEFAULT_METHODS


def test_sweep_parameters() -> None:
    assert tuple(p.value for p in schemas.SweepParameter) == drcore.SWEEP_PARAMETERS


def test_aircraft_fields() -> None:
    assert tuple(schemas.Derivatives.__annotations__) == (*DERIVATIVES, *AVL_ALIASES)
    assert schemas.AVL_ALIASES == AVL_ALIASES
    fields = set(schemas.Aircraft.__annotations__) - {"derivatives"}
    drcore_fields = {f.name for f in dataclasses.fields(drcore.Aircraft)} - set(DERIVATIVES)
    assert fields == drcore_fields
    options = {"name", "units", "handling_qualities", "inertia_axes", "alpha_deg"}
    assert set(schemas.Columns.__annotations__) == drcore_fields - options | set(DERIVATIVES) | set(
        AVL_ALIASES
    )


@pytest.mark.parametrize(
    "name",
    [
        "Complex",
        "EigenComponent",
        "ErrorVsExact",
        "Components",
        "ModeResult",
        "OtherMode",
        "Ratios",
    ],
)
def test_report_parts_match_drcore(name: str) -> None:
    ours = getattr(schemas, name).__annotations__
    theirs = getattr(drcore.report.types, name).__annotations__
    assert list(ours) == list(theirs)


def _cases() -> list[tuple[dict[str, Any], tuple[str, ...]]]:
    ex = drcore.examples()
    jet = ex["jet-transport"]
    no_roll_damping = {**jet, "derivatives": {**jet["derivatives"], "Cl_pbar": 0.0}}
    low_roll_damping = {**jet, "derivatives": {**jet["derivatives"], "Cl_pbar": -0.01}}
    return [
        (jet, drcore.METHODS),
        (ex["light-airplane"], drcore.DEFAULT_METHODS),
        (no_roll_damping, drcore.METHODS),
        (low_roll_damping, drcore.METHODS),
        (jet, ("traditional",)),
    ]


@pytest.mark.parametrize(("aircraft", "methods"), _cases())
def test_reports_are_documented_exactly(aircraft: dict[str, Any], methods: tuple[str, ...]) -> None:
    # Validating drops keys the schema does not know: a round trip that loses nothing means
    # every field drcore sends is documented, with its type.
    report = drcore.evaluate(aircraft, methods)
    adapter = TypeAdapter(schemas.DutchRollReport)
    assert adapter.dump_python(adapter.validate_python(report, strict=True)) == report


def test_sweeps_are_documented_exactly() -> None:
    jet = drcore.examples()["jet-transport"]
    result = drcore.sweep(jet, "Cl_pbar", [-0.3, -0.1, 0.0], drcore.METHODS)
    adapter = TypeAdapter(schemas.SweepResult)
    assert adapter.dump_python(adapter.validate_python(result, strict=True)) == result


def test_examples_are_valid_requests() -> None:
    adapter = TypeAdapter(schemas.Aircraft)
    for example in drcore.examples().values():
        adapter.validate_python(example)


@pytest.mark.parametrize("types", [drcore.report.types, schemas], ids=["drcore", "service"])
def test_the_layout_table_defines_the_mode_result(types: Any) -> None:
    """The report's field table, drcore's TypedDicts and the service's response schemas name
    the same fields: adding one to the table and not to the types fails here."""
    assert tuple(types.ModeResult.__annotations__) == tuple(f.key for f in table.MODE_FIELDS)
    for group in (f for f in table.MODE_FIELDS if f.kind == "group"):
        cls = {"error_vs_exact": types.ErrorVsExact, "components": types.Components}[group.key]
        assert tuple(cls.__annotations__) == tuple(c.key for c in group.children)
    single = [f.key for f in table.SINGLE_MODE_FIELDS]
    coupled = [f.key for f in table.OTHER_MODE_FIELDS]
    assert set(types.OtherMode.__annotations__) == set(single) | set(coupled)
    if types is schemas:
        assert list(schemas.SingleMode.__annotations__) == single
        assert list(schemas.CoupledMode.__annotations__) == coupled
