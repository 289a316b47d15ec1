"""The eigenvector normalization the paper prints, against a direct numpy computation, at every
scale a column can have; and the moduli the closed form hands to it."""

from __future__ import annotations

import json

import numpy as np
import pytest
from numpy.testing import assert_allclose

import drcore
from drcore.physics import modes

from .reference import random_columns, row


def normalize_eigenvectors(v: np.ndarray, ok: np.ndarray) -> np.ndarray:
    """The kernel's normalization, column by column; NaN where it gives no vector."""
    out = np.full(v.shape, np.nan + 0j)
    for j in range(v.shape[1]):
        vec, good = modes.normalize(tuple(complex(x) for x in v[:, j]))
        if ok[j] and good:
            out[:, j] = vec
    return out


def phase_degrees(z: np.ndarray) -> np.ndarray:
    return np.array([modes.phase_degrees(complex(x)) for x in z])


def reference(v: np.ndarray) -> np.ndarray:
    """Unit 2-norm, the first largest-modulus component rotated onto the positive real axis,
    column by column with numpy's own norm and argmax, after an exact scaling by a power of two
    (``numpy.linalg.norm`` squares, and loses digits to underflow below 1e-154)."""
    out = np.empty_like(v)
    for j in range(v.shape[1]):
        e = int(np.frexp(np.max(np.abs(v[:, j])))[1])
        col = np.ldexp(v[:, j].real, -e) + 1j * np.ldexp(v[:, j].imag, -e)
        k = int(np.argmax(np.abs(col)))
        out[:, j] = col / np.linalg.norm(col) * (abs(col[k]) / col[k])
    return out


def columns(n: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    v = rng.normal(size=(6, n)) + 1j * rng.normal(size=(6, n))
    v[:, ::7] *= 1e-9  # some columns with a small overall scale
    return np.asarray(v, dtype=np.complex128)


@pytest.mark.parametrize(
    "scale", [1.0, 1e-300, 1e-200, 1e-151, 1e-149, 1e149, 1e151, 1e200, 1e300, 1e307]
)
def test_normalization_equals_numpy_at_any_scale(scale: float) -> None:
    """Scales beyond 1e+-150 take the path that squares nothing large or small."""
    v = columns(500, seed=1) * scale
    got = normalize_eigenvectors(v, np.ones(500, dtype=bool))
    assert np.isfinite(got).all()
    # Components are at most 1: agreement to a few units of double precision.
    assert_allclose(got, reference(v), rtol=0, atol=4e-15)
    assert_allclose(np.linalg.norm(got, axis=0), 1.0, rtol=1e-15)
    k = np.argmax(np.abs(got), axis=0)
    top = got[k, np.arange(500)]
    assert (top.imag == 0).all() and (top.real > 0).all()  # exactly real, as printed


def test_normalization_is_invariant_under_complex_scaling() -> None:
    v = columns(300, seed=2)
    ok = np.ones(300, dtype=bool)
    base = normalize_eigenvectors(v, ok)
    for factor in (2.5, -1.0, 1j, 3e-7 * np.exp(0.7j), 4e120 * np.exp(-2.1j)):
        assert_allclose(normalize_eigenvectors(v * factor, ok), base, rtol=0, atol=2e-15)


def test_tied_largest_components_take_the_first_as_argmax_would() -> None:
    v = np.zeros((6, 3), dtype=np.complex128)
    v[:, 0] = [0.5, 1j, 1.0, 0.2, -1.0, 0.0]  # |pbar| = |rbar| = |phi| = 1: pbar is the reference
    v[:, 1] = [0.0, 0.0, 0.0, 0.0, 0.0, 2.0]  # one non-zero component
    v[:, 2] = [3.0, 3.0, 3.0, 3.0, 3.0, 3.0]  # all tied: beta
    got = normalize_eigenvectors(v, np.ones(3, dtype=bool))
    assert got[1, 0] == pytest.approx(1 / np.linalg.norm(v[:, 0])) and got[1, 0].imag == 0
    assert_allclose(got[:, 1], [0, 0, 0, 0, 0, 1], atol=0)
    assert_allclose(got[:, 2], np.full(6, 1 / np.sqrt(6)), rtol=1e-15)
    assert_allclose(got, reference(v), atol=1e-15)


def test_columns_that_cannot_be_normalized_are_nan_whole() -> None:
    v = columns(6, seed=3)
    v[:, 1] = 0.0  # nothing to normalize
    v[2, 2] = np.nan
    v[4, 3] = np.inf
    ok = np.ones(6, dtype=bool)
    ok[5] = False  # the caller says there is no vector
    got = normalize_eigenvectors(v, ok)
    bad = [1, 2, 3, 5]
    assert np.isnan(got[:, bad]).all()
    assert_allclose(got[:, [0, 4]], reference(v[:, [0, 4]]), atol=1e-15)


def test_phases_lie_in_the_half_open_range_without_signed_zeros() -> None:
    z = np.array([-1 + 0j, complex(-1, -0.0), 0j, complex(-0.0, -0.0), complex(2, -0.0), 1j, -1j])
    got = phase_degrees(z)
    assert got.tolist() == [180.0, 180.0, 0.0, 0.0, 0.0, 90.0, -90.0]
    assert all(np.copysign(1.0, x) == 1.0 for x in got[:5])


def test_reported_phases_are_canonical_in_every_path() -> None:
    """Batch reports, their JSON text and the single-aircraft path: phases in (-180, 180],
    exactly +0 for a zero component (the traditional eigenvector's pbar and phi)."""
    cols = random_columns(300, seed=6)
    items = [row(cols, i) for i in range(300)]
    singles = [drcore.evaluate(ac) for ac in items[:60]]
    texts = [json.loads(json.dumps(r)) for r in drcore.evaluate_batch(items)]
    for rep in [*drcore.evaluate_batch(items), *texts, *singles]:
        for result in rep["methods"].values():
            for comp in (result.get("eigenvector") or {}).values():
                assert -180.0 < comp["phase_deg"] <= 180.0
                if comp["magnitude"] == 0.0:
                    assert comp["phase_deg"] == 0.0
                    assert np.copysign(1.0, comp["phase_deg"]) == 1.0
