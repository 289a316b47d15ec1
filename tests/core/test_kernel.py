"""The kernel's decisions do not turn on rounding: another machine's last bits (OpenBLAS's
CPU-specific kernels in the LAPACK pass, a fused multiply-add in numba's code) change no
boolean, mask or warning, and no float beyond 1e-12 relative."""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np
import pytest

import drcore
from drcore import kernel

from .reference import degenerate_columns, random_columns

METHODS = ("exact", "traditional", "improved", "full")
HQ = {"class": "IV", "category": "A"}
EPS = np.finfo(float).eps
FLEETS = [
    pytest.param(random_columns, False, id="random"),
    pytest.param(random_columns, True, id="random-ixz"),
    pytest.param(degenerate_columns, False, id="degenerate"),
    pytest.param(degenerate_columns, True, id="degenerate-ixz"),
]


def _answer(cols: dict[str, np.ndarray]) -> dict[str, dict[str, Any]]:
    out = drcore.evaluate_columns(cols, "imperial", METHODS, handling_qualities=HQ)
    return {g: c for g, c in out.items() if g != "errors"}


def _same_decisions(a: dict[str, dict[str, Any]], b: dict[str, dict[str, Any]]) -> None:
    """Every mask and every non-float column equal; the floats to 1e-12 relative, or 1e-12
    absolute: a quantity whose exact value is zero (an eigenvector's component on a decoupled
    row, |phi/beta| there) comes out on each side as its own rounding noise, some ulps of the
    unit-norm vector or of the matrix's O(1) entries it was formed from."""
    assert a.keys() == b.keys()
    for group, columns in a.items():
        for key, want in columns.items():
            got = b[group][key]
            where = f"{group}.{key}"
            mask = np.ma.getmaskarray(want)
            np.testing.assert_array_equal(np.ma.getmaskarray(got), mask, err_msg=where)
            x, y = np.ma.getdata(want), np.ma.getdata(got)
            if x.dtype.kind in "fc":
                np.testing.assert_allclose(
                    y[~mask], x[~mask], rtol=1e-12, atol=1e-12, err_msg=where
                )
            else:
                np.testing.assert_array_equal(y, x, err_msg=where)


@pytest.mark.parametrize(("fleet", "ixz"), FLEETS)
def test_lapack_rounding_changes_nothing(
    fleet: Callable[..., dict[str, np.ndarray]], ixz: bool, monkeypatch: pytest.MonkeyPatch
) -> None:
    """LAPACK's roots moved by up to 4 ulps of the matrix's size, independently in each part,
    as another CPU's OpenBLAS kernels leave them."""
    cols = fleet(2000, seed=5, ixz=ixz)
    want = _answer(cols)
    original = kernel._lapack_roots
    rng = np.random.default_rng(1)
    rows: list[int] = []

    def moved(*args: Any) -> np.ndarray:
        w = original(*args)
        rows.append(len(w))
        size = 1.0 + np.abs(w).max(axis=-1, keepdims=True)
        ulps = rng.integers(-4, 5, w.shape) + 1j * rng.integers(-4, 5, w.shape)
        return np.asarray(w + ulps * EPS * size)

    monkeypatch.setattr(kernel, "_lapack_roots", moved)
    _same_decisions(want, _answer(cols))
    assert sum(rows) > 20  # the fleet reaches the LAPACK pass


@pytest.mark.parametrize(("fleet", "ixz"), FLEETS)
def test_input_rounding_changes_no_decision(
    fleet: Callable[..., dict[str, np.ndarray]], ixz: bool
) -> None:
    """Every input moved by up to 4 ulps changes every rounding inside the compiled code, as
    another instruction set would (exact zeros stay zero): no boolean, mask or warning moves.
    (The floats move by the problem's own conditioning, which is not a machine's doing.)"""
    cols = fleet(2000, seed=6, ixz=ixz)
    rng = np.random.default_rng(2)
    moved = {k: v * (1.0 + rng.integers(-4, 5, v.shape) * EPS) for k, v in cols.items()}
    want, got = _answer(cols), _answer(moved)
    for group, columns in want.items():
        for key, col in columns.items():
            other = got[group][key]
            where = f"{group}.{key}"
            np.testing.assert_array_equal(
                np.ma.getmaskarray(other), np.ma.getmaskarray(col), err_msg=where
            )
            if np.ma.getdata(col).dtype.kind not in "fc":
                np.testing.assert_array_equal(np.ma.getdata(other), np.ma.getdata(col), where)


def test_the_degenerate_fleet_takes_every_path() -> None:
    """What the two tests above rely on: both fleets reach LAPACK, real roots, coupled
    roll-spiral, and for every method an eigenvector that cannot be formed."""
    cols = degenerate_columns(2000, seed=5, ixz=True)
    answer = _answer(cols)
    for m in METHODS:
        assert answer[m]["warn_eigenvector_unavailable"].any(), m
        assert answer[m]["warn_non_oscillatory"].any(), m
    assert answer["exact"]["warn_roll_spiral_coupled"].any()
    assert answer["full"]["warn_roll_spiral_coupled"].any()
