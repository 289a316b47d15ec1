"""Robustness over the whole finite input space, extremes included, for the many-aircraft entry
points: ``evaluate_batch(errors="collect")``, ``evaluate_columns`` and ``sweep``.

Whatever finite numbers go in (denormal, tiny, huge, sizes whose ratios overflow), each raises
nothing but drcore's :class:`~drcore.InputError` and answers only finite numbers; in a batch a bad
aircraft fails alone, and its neighbours get the answer they get on their own.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

import drcore
from drcore import InputError

from .reference import RANGES, assert_finite_report

METHODS = ("exact", "traditional", "improved", "full")
SIZES = ("wing_area", "span", "ixx", "izz", "airspeed")
MAX = 1.7976931348623157e308
# The edges of the double range and the overflow thresholds of squares and cubes.
EDGES = (5e-324, 2.2250738585072014e-308, 1e-200, 1e-103, 1e-52, 1e-8, 1.0, 1e8, 1e52, 1e103,
         1e154, 1e200, 1e300, MAX)  # fmt: skip


def _slow(max_examples: int) -> settings:
    return settings(
        max_examples=max_examples, deadline=None, suppress_health_check=[HealthCheck.too_slow]
    )


def _extreme_positive() -> st.SearchStrategy[float]:
    return st.one_of(
        st.sampled_from(EDGES),
        st.floats(min_value=5e-324, max_value=MAX),
        st.floats(min_value=1e-3, max_value=1e4),
    )


def _extreme_finite() -> st.SearchStrategy[float]:
    return st.one_of(
        _extreme_positive(),
        _extreme_positive().map(lambda x: -x),
        st.just(0.0),
        st.just(-0.0),
        st.floats(allow_nan=False, allow_infinity=False),
    )


@st.composite
def realistic(draw: st.DrawFn) -> dict[str, Any]:
    """One of the paper's aircraft with every size scaled by 1/2..2 and derivatives in range."""
    base = draw(st.sampled_from(list(drcore.examples().values())))
    ac = {k: v for k, v in base.items() if k not in ("name", "derivatives")}
    for key in (*SIZES, "weight", "density"):
        ac[key] = base[key] * draw(st.floats(0.5, 2.0))
    ac["derivatives"] = {k: draw(st.floats(lo, hi)) for k, (lo, hi) in RANGES.items()}
    return ac


@st.composite
def extreme(draw: st.DrawFn) -> dict[str, Any]:
    """An aircraft of any finite numbers: sizes positive, the rest of either sign, either of
    weight or mass and of density or altitude, optional fields present or not."""
    ac: dict[str, Any] = {"units": draw(st.sampled_from(["imperial", "si"]))}
    for key in SIZES:
        ac[key] = draw(_extreme_positive())
    ac[draw(st.sampled_from(["weight", "mass"]))] = draw(_extreme_positive())
    if draw(st.booleans()):
        ac["density"] = draw(_extreme_positive())
    else:
        ac["altitude"] = draw(st.one_of(st.floats(-16000.0, 280000.0), _extreme_finite()))
    if draw(st.booleans()):
        ac["ixz"] = draw(_extreme_finite())
    if draw(st.booleans()):
        ac["gravity"] = draw(_extreme_positive())
    ac["derivatives"] = {k: draw(_extreme_finite()) for k in RANGES}
    return ac


def perturbed(base: st.SearchStrategy[dict[str, Any]]) -> st.SearchStrategy[dict[str, Any]]:
    """A realistic aircraft with one to three fields replaced by extremes: the near-valid inputs
    that reach deepest into the solvers."""

    @st.composite
    def build(draw: st.DrawFn) -> dict[str, Any]:
        ac = draw(base)
        ac = {**ac, "derivatives": dict(ac["derivatives"])}
        fields = [*SIZES, "weight", "density", "ixz", "gravity", *RANGES]
        for key in draw(st.lists(st.sampled_from(fields), min_size=1, max_size=3, unique=True)):
            positive = key in (*SIZES, "weight", "density", "gravity")
            value = draw(_extreme_positive() if positive else _extreme_finite())
            if key in RANGES:
                ac["derivatives"][key] = value
            else:
                ac[key] = value
        return ac

    return build()


any_aircraft = st.one_of(realistic(), extreme(), perturbed(realistic()))


def _time_scale_underflows(ac: dict[str, Any]) -> bool:
    """b / (2 V0) rounds to zero."""
    return ac["span"] / (2.0 * ac["airspeed"]) == 0.0


def assert_well_formed(report: Any) -> None:
    """Finite, and shaped as the contract says: every complex number has both parts (a complex
    that does not exist is null as a whole), and the time scale is positive."""
    assert_finite_report(report)
    if isinstance(report, dict) and "time_scale_s" in report:
        assert report["time_scale_s"] > 0.0, report["time_scale_s"]

    def walk(node: Any, where: str) -> None:
        if isinstance(node, dict):
            if set(node) >= {"re", "im"}:
                assert isinstance(node["re"], float) and isinstance(node["im"], float), where
            for key, value in node.items():
                walk(value, f"{where}.{key}")
        elif isinstance(node, list):
            for i, value in enumerate(node):
                walk(value, f"{where}[{i}]")

    walk(report, "report")


def _columns(fleet: list[dict[str, Any]]) -> tuple[dict[str, Any], list[str]]:
    """A fleet as columns (the fields every aircraft has; one of each pair)."""
    cols: dict[str, Any] = {}
    keys = set.intersection(*(set(a) - {"units", "derivatives", "name"} for a in fleet))
    for key in sorted(keys):
        cols[key] = np.array([a[key] for a in fleet], dtype=np.float64)
    for key in RANGES:
        cols[key] = np.array([a["derivatives"][key] for a in fleet], dtype=np.float64)
    return cols, [a["units"] for a in fleet]


def _assert_finite_columns(result: dict[str, dict[str, Any]], n: int) -> None:
    for method, fields in result.items():
        for name, column in fields.items():
            assert len(column) == n, (method, name)
            data = np.ma.getdata(column)
            mask = np.ma.getmaskarray(column)
            if data.dtype == np.bool_:
                continue
            bad = ~np.isfinite(data) & ~mask
            assert not bad.any(), (method, name, data[bad])


@_slow(150)
@given(fleet=st.lists(any_aircraft, min_size=1, max_size=8))
def test_a_batch_collects_input_errors_and_answers_the_rest_finite(
    fleet: list[dict[str, Any]],
) -> None:
    out = drcore.evaluate_batch(fleet, METHODS, errors="collect")
    assert len(out) == len(fleet)
    for i, (ac, result) in enumerate(zip(fleet, out, strict=True)):
        if isinstance(result, InputError):
            assert str(result).startswith("Parameter '")
            assert result.index == (None if len(fleet) == 1 else i)
            with pytest.raises(InputError):
                drcore.evaluate(ac, METHODS)
            continue
        assert_well_formed(result)
        # Vectorized with extreme neighbours or alone: the same answer.
        alone = drcore.evaluate(ac, METHODS)
        for m in METHODS:
            got, want = result["methods"][m]["eigenvalue"], alone["methods"][m]["eigenvalue"]
            if want is None:
                assert got is None, m
            else:
                assert got is not None, m
                assert complex(got["re"], got["im"]) == pytest.approx(
                    complex(want["re"], want["im"]), rel=1e-9, abs=1e-300
                ), m


@_slow(150)
@given(fleet=st.lists(any_aircraft, min_size=1, max_size=8))
def test_columns_raise_input_error_or_answer_finite(fleet: list[dict[str, Any]]) -> None:
    cols, units = _columns(fleet)
    try:
        result = drcore.evaluate_columns(cols, units, METHODS)
    except InputError as exc:
        assert str(exc).startswith("Parameter '")
        return
    _assert_finite_columns(result, len(fleet))


@_slow(150)
@given(
    ac=any_aircraft,
    parameter=st.sampled_from(drcore.SWEEP_PARAMETERS),
    values=st.lists(_extreme_finite(), min_size=1, max_size=6),
)
@example(  # the overflow of the ratios reached through the swept input alone
    ac=drcore.examples()["jet-transport"], parameter="span", values=[MAX, 1e103, 118.0]
)
def test_a_sweep_raises_input_error_or_answers_finite(
    ac: dict[str, Any], parameter: str, values: list[float]
) -> None:
    try:
        result = drcore.sweep(ac, parameter, values, METHODS)
    except InputError as exc:
        assert str(exc).startswith("Parameter '")
        return
    assert result["values"] == values
    for series in result["methods"].values():
        for key, points in series.items():
            assert len(points) == len(values), key
            for point in points:
                if isinstance(point, dict):
                    assert isinstance(point["re"], float) and isinstance(point["im"], float)
                    assert math.isfinite(point["re"]) and math.isfinite(point["im"])
                elif isinstance(point, float):
                    assert math.isfinite(point)
    assert_finite_report(result["warnings"])


# Finite aircraft whose time scale b / (2 V0) rounds to zero: drcore answered time_scale_s 0.0 and
# the roll and spiral eigenvalue_per_s as {"re": None, "im": 0.0} (found by the contract fuzzing
# of POST /v1/dutch-roll, fixed in f256493); now it refuses them.
UNDERFLOW = {
    "units": "si",
    "wing_area": 5e-324,
    "span": 5e-324,
    "mass": 1.294045802585767e-236,
    "ixx": 5.264641462124786e262,
    "izz": 2.5379789841511857e306,
    "airspeed": 4.5906613247075e307,
    "density": 1.632017433142992e16,
    "gravity": 3.707204789517097e16,
    "derivatives": {
        "CY_beta": -786942359915029.0,
        "CY_pbar": 0.0,
        "CY_rbar": -1.8316001366012644e-67,
        "Cl_beta": -1.9530698458625543e-56,
        "Cl_pbar": 6.428588505763012e16,
        "Cl_rbar": -4.282875578844241e240,
        "Cn_beta": 2.5,
        "Cn_pbar": -786942359915029.0,
        "Cn_rbar": 1.6042625347470414e301,
    },
}


@pytest.mark.parametrize(
    "ac",
    [
        UNDERFLOW,
        {**drcore.examples()["jet-transport"], "span": 8.4e-323, "weight": 5.147381429661072e-254},
        {**drcore.examples()["jet-transport"], "span": 6.9e-92, "airspeed": 4.3e291},
    ],
)
def test_a_time_scale_that_underflows_is_refused_or_answered_whole(ac: dict[str, Any]) -> None:
    assert _time_scale_underflows(ac)
    try:
        report = drcore.evaluate(ac, METHODS)
    except InputError:
        return
    assert_well_formed(report)
