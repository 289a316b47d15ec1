"""The kernel's decisions do not turn on rounding: another machine's last bits (OpenBLAS's
CPU-specific kernels in the LAPACK pass, a fused multiply-add in numba's code) change no
boolean, mask or warning, and no float beyond 1e-12 relative. And its passes: the derived
pass reads what the first wrote, whichever outputs a call names, and a first start compiles
the first pass alone."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path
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


@pytest.mark.parametrize(("fleet", "ixz"), FLEETS)
def test_the_derived_pass_reads_what_the_first_wrote_whatever_is_named(
    fleet: Callable[..., dict[str, np.ndarray]], ixz: bool
) -> None:
    """The handling qualities asked for alone (the derived pass then reads zeta, omega_n and
    |phi/beta| that nobody named, which the plan has the first pass write) equal, bit for
    bit and mask for mask, those of the whole answer, LAPACK's rows among them."""
    cols = fleet(2000, seed=7, ixz=ixz)
    whole = _answer(cols)
    fields = ["hq_level", "handling_qualities"]
    alone = drcore.evaluate_columns(cols, "imperial", METHODS, handling_qualities=HQ,
                                    fields=fields)  # fmt: skip
    named = {g: c for g, c in alone.items() if g != "errors"}
    assert set(named) == {*METHODS, "handling_qualities"}
    assert all(set(named[m]) == {"hq_level"} for m in METHODS)
    assert set(named["handling_qualities"]) == {"roll_level", "spiral_level", "roll_spiral_level"}
    for group, columns in named.items():
        for key, got in columns.items():
            want = whole[group][key]
            where = f"{group}.{key}"
            np.testing.assert_array_equal(np.ma.getmaskarray(got), np.ma.getmaskarray(want),
                                          err_msg=where)  # fmt: skip
            np.testing.assert_array_equal(np.ma.getdata(got), np.ma.getdata(want), err_msg=where)
    levels = np.ma.compressed(named["exact"]["hq_level"])
    assert {1, 2, 3} <= set(levels.tolist())  # the fleet reaches every Level


_FIRST_START = """
import json
from drcore import kernel, lapack, writers
from drcore.evaluate import warmup_small
from drcore.physics import exact, handling
warmup_small()
compiled = {"kernel._derived": kernel._derived, "kernel._rows_parallel": kernel._rows_parallel,
            "writers._sensitivities": writers._sensitivities,
            "writers._handling": writers._handling,
            "writers._handling_other": writers._handling_other,
            "handling.dutch_roll_level": handling.dutch_roll_level,
            "exact.identify": exact.identify, "lapack._matrices": lapack._matrices,
            "kernel._row": kernel._row, "kernel._rows_serial": kernel._rows_serial}
print(json.dumps({name: len(f.signatures) for name, f in compiled.items()}))
"""


def test_a_first_start_compiles_the_first_pass_alone(tmp_path: Path) -> None:
    """What a service's readiness waits for (``warmup_small``, here with an empty cache)
    compiles the first pass once and none of what runs only when a call needs it: the derived
    pass and what it calls, LAPACK's second pass (exact's identification of its roots), the
    parallel loop. (With a warm cache nothing is compiled, which would prove nothing.)"""
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path)}
    done = subprocess.run([sys.executable, "-c", _FIRST_START], env=env, capture_output=True,
                          text=True, check=True, timeout=900)  # fmt: skip
    counts = json.loads(done.stdout.strip().splitlines()[-1])
    assert counts.pop("kernel._row") == 1
    assert counts.pop("kernel._rows_serial") == 1
    assert counts == dict.fromkeys(counts, 0)
