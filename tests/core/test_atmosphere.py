"""The U.S. Standard Atmosphere 1976 against its published tables."""

from __future__ import annotations

import pytest
from numpy.testing import assert_allclose

from drcore.atmosphere import density
from drcore.errors import InputError

# (geometric altitude, density) from the 1976 standard's tables, SI and imperial.
SI = [(0.0, 1.2250), (11000.0, 0.36480), (20000.0, 0.088910), (50000.0, 1.0269e-3),
      (86000.0, 6.958e-6), (-5000.0, 1.9305)]  # fmt: skip
IMPERIAL = [(0.0, 2.3769e-3), (10000.0, 1.7556e-3), (20000.0, 1.2673e-3), (35000.0, 7.382e-4)]


@pytest.mark.parametrize(("z", "rho"), SI)
def test_si_table(z: float, rho: float) -> None:
    assert_allclose(density(z, "si"), rho, rtol=1e-3)


@pytest.mark.parametrize(("z", "rho"), IMPERIAL)
def test_imperial_table(z: float, rho: float) -> None:
    assert_allclose(density(z, "imperial"), rho, rtol=1e-3)


def test_vectorized() -> None:
    z = [x for x, _ in SI]
    assert_allclose(density(z, "si"), [r for _, r in SI], rtol=1e-3)


@pytest.mark.parametrize("z", [-5001.0, 86001.0, float("nan")])
def test_outside_the_model(z: float) -> None:
    with pytest.raises(InputError, match="altitude"):
        density(z, "si")
