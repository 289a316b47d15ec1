"""drcore.transfer_functions_columns: a fleet's transfer functions in one call of the compiled
coefficient loop, row for row the single aircraft's, and against scipy.signal.ss2tf on the
matrices built here from the SPEC's equations (tests/core/test_controls.py's reference)."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
import scipy.signal
from numpy.testing import assert_allclose

import drcore
from drcore.examples import CONTROL_DERIVATIVES

from .reference import random_columns, row
from .test_controls import CONTROLS, reference_system
from .test_transfer import INPUTS, OUTPUTS, as_complex, assert_same_roots, padded

PAIRS = [(o, i) for o in OUTPUTS for i in INPUTS]


def fleet_columns(n: int, seed: int) -> dict[str, Any]:
    cols: dict[str, Any] = random_columns(n, seed=seed, ixz=True)
    rng = np.random.default_rng(seed + 1)
    for k in CONTROLS:
        cols[k] = rng.uniform(-0.3, 0.3, n)
    return cols


def jet_columns(n: int) -> dict[str, Any]:
    jet = drcore.examples()["jet-transport"]
    cols = {k: v for k, v in jet.items() if k not in ("name", "units", "derivatives")}
    cols |= jet["derivatives"] | CONTROL_DERIVATIVES["jet-transport"]
    return {k: np.full(n, float(v)) for k, v in cols.items()}


@pytest.mark.parametrize("model", ["exact", "full"])
def test_each_row_is_the_single_aircraft_s_answer(model: str) -> None:
    cols = fleet_columns(40, seed=5)
    got = drcore.transfer_functions_columns(cols, model=model)
    assert got["model"] == model and "errors" not in got
    assert [(f["output"], f["input"]) for f in got["functions"]] == PAIRS
    for t in range(40):
        one = drcore.transfer_functions(row(cols, t), model=model, frequencies_rad_s=[1.0])
        for f, g in zip(got["functions"], one["functions"], strict=True):
            # The same compiled loop on the same input row: the same numbers, to 1e-15.
            assert_allclose(f["numerator"][t], padded(g["numerator"])[1:], rtol=1e-15, atol=0)
            assert_allclose(f["denominator"][t], g["denominator"], rtol=1e-15, atol=0)
            assert_allclose(f["gain"][t], g["gain"], rtol=1e-15, atol=0)
            assert_allclose(f["poles"][t], as_complex(g["poles"]), rtol=1e-15, atol=0)
            zeros = f["zeros"][t]
            past = zeros[len(g["zeros"]) :]
            assert np.isnan(past.real).all() and np.isnan(past.imag).all()
            assert_allclose(zeros[: len(g["zeros"])], as_complex(g["zeros"]), rtol=1e-15, atol=0)


@pytest.mark.parametrize("full", [False, True], ids=["exact", "full"])
def test_a_random_fleet_against_scipy(full: bool) -> None:
    n = 200
    cols = fleet_columns(n, seed=11)
    got = drcore.transfer_functions_columns(cols, "imperial", model="full" if full else "exact")
    by_pair = {(f["output"], f["input"]): f for f in got["functions"]}
    for t in range(n):
        a, b = reference_system(row(cols, t), full)
        for j, c in enumerate(INPUTS):
            rnum, rden = scipy.signal.ss2tf(a, b, np.eye(4), np.zeros((4, 2)), input=j)
            for i, o in enumerate(OUTPUTS):
                f = by_pair[(o, c)]
                # 1e-10 relative; scipy's terms that should be zero are rounding noise of
                # 1e-12 of the largest (poly(A - b c) - poly(A)).
                assert_allclose(f["denominator"][t], rden, rtol=1e-10, atol=0)
                assert_allclose(np.concatenate([[0.0], f["numerator"][t]]), rnum[i],
                                rtol=1e-10, atol=1e-12 * np.abs(rnum[i]).max())  # fmt: skip
        assert_same_roots(by_pair[("r", "rudder")]["poles"][t], np.linalg.eigvals(a), 1e-8)


def test_a_bad_row_is_nan_throughout_and_its_error_collected() -> None:
    cols = jet_columns(3)
    cols["ixx"] = np.array([cols["ixx"][0], -1.0, cols["ixx"][0]])
    with pytest.raises(drcore.InputError) as exc:
        drcore.transfer_functions_columns(cols)
    assert exc.value.param == "ixx" and exc.value.index == 1
    got = drcore.transfer_functions_columns(cols, errors="collect")
    assert list(got["errors"]) == [1] and got["errors"][1].param == "ixx"
    one = drcore.transfer_functions(row(cols, 0))
    for f, g in zip(got["functions"], one["functions"], strict=True):
        for key in ("numerator", "denominator", "poles", "zeros", "gain"):
            assert np.isnan(f[key][1]).all(), key
        assert np.isnan(f["poles"][1].imag).all() and np.isnan(f["zeros"][1].imag).all()
        assert_allclose(f["denominator"][[0, 2]], [g["denominator"]] * 2, rtol=1e-15)
        assert_allclose(f["gain"][[0, 2]], [g["gain"]] * 2, rtol=1e-15)


def test_rows_without_the_rudder_are_nan_in_its_functions() -> None:
    cols: dict[str, Any] = jet_columns(3)
    for k in ("CY_dr", "Cl_dr", "Cn_dr"):
        cols[k] = [cols[k][0], None, None]  # None: that row has no rudder
    got = drcore.transfer_functions_columns(cols, outputs=["beta", "r"])
    assert "errors" not in got
    assert [(f["output"], f["input"]) for f in got["functions"]] == [
        ("beta", "aileron"), ("beta", "rudder"), ("r", "aileron"), ("r", "rudder"),
    ]  # fmt: skip
    one = drcore.transfer_functions(row(jet_columns(1), 0), outputs=["beta", "r"])
    for f, g in zip(got["functions"], one["functions"], strict=True):
        rows = [0, 1, 2] if f["input"] == "aileron" else [0]
        assert_allclose(f["gain"][rows], g["gain"], rtol=1e-15)
        assert_allclose(f["denominator"], np.tile(g["denominator"], (3, 1)), rtol=1e-15)
        if f["input"] == "rudder":
            assert np.isnan(f["numerator"][1:]).all() and np.isnan(f["gain"][1:]).all()
            assert np.isnan(f["zeros"][1:]).all()


def test_a_control_no_row_has_is_named() -> None:
    cols: dict[str, Any] = jet_columns(2)
    for k in ("CY_dr", "Cl_dr", "Cn_dr"):
        cols[k] = [None, None]
    with pytest.raises(drcore.InputError) as exc:
        drcore.transfer_functions_columns(cols, inputs=["rudder"])
    assert exc.value.param == "Cn_dr"
    got = drcore.transfer_functions_columns(cols)  # the default: the controls some row has
    assert {f["input"] for f in got["functions"]} == {"aileron"}
    for k in ("CY_da", "Cl_da", "Cn_da"):
        cols[k] = [None, None]
    with pytest.raises(drcore.InputError, match="Cl_da"):
        drcore.transfer_functions_columns(cols)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [({"errors": "skip"}, "errors"), ({"model": "x"}, "model"), ({"outputs": ["q"]}, "outputs.0"),
     ({"inputs": []}, "inputs"), ({"units": "cgs"}, "units")],
)  # fmt: skip
def test_bad_options_are_refused_by_name(kwargs: dict[str, Any], field: str) -> None:
    with pytest.raises(drcore.InputError) as exc:
        drcore.transfer_functions_columns(jet_columns(2), **kwargs)
    assert exc.value.param == field
