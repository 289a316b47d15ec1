"""The paper's worked examples (SPEC section 4): every printed eigenvalue and eigenvector.

Tolerances are the SPEC's: eigenvalue parts within 1e-4, eigenvector components within 1e-3 (the
paper's own density and g are not stated, so agreement is to its printed digits' neighbourhood).
"""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from numpy.testing import assert_allclose

import drcore

from .reference import as_complex, eigenvector

EX = drcore.examples()
JET_IXX2 = {**EX["jet-transport"], "ixx": 2 * EX["jet-transport"]["ixx"]}
CASES = {"light": EX["light-airplane"], "jet": EX["jet-transport"], "jet_ixx2": JET_IXX2}

EIGENVALUES = [
    ("light", "exact", -0.04498 + 0.21791j),
    ("light", "traditional", -0.04690 + 0.19634j),
    ("jet", "exact", -0.00964 + 0.11129j),
    ("jet", "traditional", -0.01106 + 0.10053j),
    ("jet", "improved", -0.00957 + 0.11140j),
    ("jet_ixx2", "exact", -0.00839 + 0.11090j),
    ("jet_ixx2", "traditional", -0.01106 + 0.10053j),
    ("jet_ixx2", "improved", -0.00824 + 0.11140j),
]

EIGENVECTORS = [
    ("light", "exact", [0.58853, -0.11045 - 0.00147j, 0.01444 - 0.12146j, 0.16888 - 0.22197j,
                        0.09389 + 0.48749j, -0.54776 + 0.04678j]),
    ("light", "traditional", [0.65348, 0, 0.01558 - 0.12960j, 0.34429 - 0.13878j, 0,
                              -0.64238 + 0.07410j]),
    ("jet", "exact", [0.024277 - 0.180838j, -0.008964 + 0.103525j, -0.017147 - 0.002782j,
                      -0.239543 - 0.093425j, 0.930224, -0.011572 + 0.155079j]),
    ("jet", "improved", [0.02420 - 0.18095j, -0.00890 + 0.10357j, -0.01714 - 0.00278j,
                         -0.24199 - 0.09172j, 0.92977, -0.01167 + 0.15487j]),
    ("jet", "traditional", [0.59697, 0, 0.00112 - 0.06001j, 0.52363 - 0.11664j, 0,
                            -0.59104 + 0.05393j]),
]  # fmt: skip


def _report(case: str) -> dict[str, Any]:
    return dict(drcore.evaluate(CASES[case], methods=["exact", "traditional", "improved"]))


@pytest.mark.parametrize(("case", "method", "printed"), EIGENVALUES)
def test_printed_eigenvalues(case: str, method: str, printed: complex) -> None:
    got = as_complex(_report(case)["methods"][method]["eigenvalue"])
    assert_allclose([got.real, got.imag], [printed.real, printed.imag], rtol=0, atol=1e-4)


@pytest.mark.parametrize(("case", "method", "printed"), EIGENVECTORS)
def test_printed_eigenvectors(case: str, method: str, printed: list[complex]) -> None:
    got = eigenvector(_report(case)["methods"][method])
    want = np.array(printed, dtype=complex)
    assert_allclose(got.real, want.real, rtol=0, atol=1e-3)
    assert_allclose(got.imag, want.imag, rtol=0, atol=1e-3)


def test_printed_eigenvalues_are_not_trivially_close() -> None:
    """The tolerance separates the methods: swapping two printed values must fail."""
    got = as_complex(_report("jet")["methods"]["traditional"]["eigenvalue"])
    assert abs(got - (-0.00964 + 0.11129j)) > 1e-3


def test_doubling_ixx_moves_exact_and_improved_not_traditional() -> None:
    """The paper's point: roll inertia changes the Dutch roll, which Eq. 6 cannot see."""
    base, doubled = _report("jet")["methods"], _report("jet_ixx2")["methods"]
    for method in ("exact", "improved"):
        assert doubled[method]["damping_rate_per_s"] < 0.9 * base[method]["damping_rate_per_s"]
    assert base["traditional"]["eigenvalue"] == doubled["traditional"]["eigenvalue"]


def test_jet_improved_error_is_an_order_below_traditional() -> None:
    methods = _report("jet")["methods"]
    trad = methods["traditional"]["error_vs_exact"]["eigenvalue"]
    imp = methods["improved"]["error_vs_exact"]["eigenvalue"]
    assert trad > 0.05
    assert imp < 0.1 * trad
