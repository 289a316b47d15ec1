"""Properties over the input space (hypothesis): realistic aircraft for the invariants, and the
whole finite range, extremes included, for robustness."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

import drcore
from drcore import InputError

from .reference import RANGES, assert_finite_report

METHODS = ("exact", "traditional", "improved", "full")
STATES = ("beta", "pbar", "rbar", "xi", "phi", "psi")


def _scaled(base: float) -> st.SearchStrategy[float]:
    return st.floats(0.5, 2.0).map(lambda k: base * k)


@st.composite
def realistic(draw: st.DrawFn) -> dict[str, Any]:
    base = draw(st.sampled_from(list(drcore.examples().values())))
    ac = {k: draw(_scaled(base[k])) for k in ("wing_area", "span", "weight", "ixx", "izz",
                                               "airspeed", "density")}  # fmt: skip
    ac["ixz"] = draw(st.floats(-0.3, 0.3)) * np.sqrt(ac["ixx"] * ac["izz"])
    derivs = {k: draw(st.floats(lo, hi)) for k, (lo, hi) in RANGES.items()}
    return {"units": "imperial", **ac, "derivatives": derivs}


finite = st.floats(allow_nan=False, allow_infinity=False)
positive = st.floats(min_value=5e-324, allow_infinity=False)


@st.composite
def anything_finite(draw: st.DrawFn) -> dict[str, Any]:
    """Any finite numbers at all, sizes positive: tiny, huge, denormal."""
    ac: dict[str, Any] = {"units": draw(st.sampled_from(["imperial", "si"]))}
    for k in ("wing_area", "span", "ixx", "izz", "airspeed", "density"):
        ac[k] = draw(positive)
    ac[draw(st.sampled_from(["weight", "mass"]))] = draw(positive)
    if draw(st.booleans()):
        ac["ixz"] = draw(finite)
    if draw(st.booleans()):
        ac["gravity"] = draw(positive)
    ac["derivatives"] = {k: draw(finite) for k in RANGES}
    return ac


@settings(max_examples=150, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(ac=realistic())
def test_invariants_on_realistic_aircraft(ac: dict[str, Any]) -> None:
    rep = drcore.evaluate(ac, METHODS)
    assert_finite_report(rep)
    for mode in rep["methods"].values():
        if mode["eigenvector"] is None:
            continue
        v = np.array(
            [complex(mode["eigenvector"][s]["re"], mode["eigenvector"][s]["im"]) for s in STATES]
        )
        assert np.linalg.norm(v) == pytest.approx(1.0, abs=1e-12)
        # The largest component is real and positive; under a tie (to rounding), one of them.
        tops = np.abs(v) >= np.abs(v).max() * (1 - 1e-12)
        assert any(z.imag == 0.0 and z.real > 0.0 for z in v[tops])
        for s in STATES:
            c = mode["eigenvector"][s]
            assert c["magnitude"] == pytest.approx(abs(complex(c["re"], c["im"])), abs=1e-15)
        if mode["oscillatory"]:
            assert mode["eigenvalue"]["im"] > 0
    imp = rep["methods"]["improved"]
    if imp["evaluable"] and imp["oscillatory"]:
        c = imp["components"]
        total = c["yaw_damping_per_s"] + c["coupling_damping_per_s"] + c["phase_damping_per_s"]
        assert total == pytest.approx(imp["damping_rate_per_s"], rel=1e-10, abs=1e-14)


@settings(max_examples=40, deadline=None)
@given(fleet=st.lists(realistic(), min_size=1, max_size=12))
def test_columns_equal_evaluate(fleet: list[dict[str, Any]]) -> None:
    cols: dict[str, Any] = {}
    for key in ("wing_area", "span", "weight", "ixx", "izz", "airspeed", "density", "ixz"):
        cols[key] = np.array([a[key] for a in fleet])
    for key in RANGES:
        cols[key] = np.array([a["derivatives"][key] for a in fleet])
    res = drcore.evaluate_columns(cols, "imperial", METHODS)
    for i, ac in enumerate(fleet):
        rep = drcore.evaluate(ac, METHODS)
        for m in METHODS:
            ev = rep["methods"][m]["eigenvalue"]
            got = res[m]["eigenvalue"][i]
            if ev is None:
                assert np.ma.is_masked(got)
            else:
                assert complex(got) == pytest.approx(complex(ev["re"], ev["im"]), rel=1e-12)


@settings(max_examples=400, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(ac=anything_finite())
def test_any_finite_input_raises_input_error_or_answers_finite(ac: dict[str, Any]) -> None:
    try:
        rep = drcore.evaluate(ac, METHODS)
    except InputError as exc:
        assert str(exc).startswith("Parameter '")
        return
    assert_finite_report(rep)
    for mode in rep["methods"].values():
        assert isinstance(mode["evaluable"], bool)
