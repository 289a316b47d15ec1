"""The standard atmosphere's density by altitude, for arrays (the formula itself, compiled, is
:func:`drcore.physics.atmosphere.density_si`)."""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from drcore.errors import InputError
from drcore.physics.atmosphere import (
    ALTITUDE_RANGE_M,
    FT,
    SLUG_PER_FT3,
    density_gradient_many,
    density_many,
)

__all__ = ["ALTITUDE_RANGE_M", "FT", "SLUG_PER_FT3", "density", "density_gradient"]


def density(altitude: ArrayLike, units: str = "si") -> NDArray[np.float64]:
    """Air density of the 1976 standard atmosphere at a geometric altitude.

    Parameters
    ----------
    altitude : array_like
        Geometric altitude, m (``units="si"``) or ft (``units="imperial"``), within -5 km .. 86 km.
    units : {"si", "imperial"}
        Units of ``altitude`` and of the result (kg/m^3 or slug/ft^3).

    Returns
    -------
    ndarray
        Density, same shape as ``altitude``.

    Examples
    --------
    >>> from drcore.atmosphere import density
    >>> round(float(density(35000.0, "imperial")), 7)
    0.0007382
    """
    return _each(altitude, units, density_many, 1.0)


def density_gradient(altitude: ArrayLike, units: str = "si") -> NDArray[np.float64]:
    """d rho / d h of the 1976 standard atmosphere at a geometric altitude h.

    Parameters
    ----------
    altitude : array_like
        Geometric altitude, m (``units="si"``) or ft (``units="imperial"``), within -5 km .. 86 km.
    units : {"si", "imperial"}
        Units of ``altitude``; the result is in kg/m^3 per m or slug/ft^3 per ft.

    Returns
    -------
    ndarray
        The gradient, same shape as ``altitude`` (negative: density falls with height).

    Examples
    --------
    >>> from drcore.atmosphere import density_gradient
    >>> round(float(density_gradient(0.0)), 8)
    -0.0001176
    """
    return _each(altitude, units, density_gradient_many, FT)


def _each(altitude: ArrayLike, units: str, many: Any, scale: float) -> NDArray[np.float64]:
    """``many`` (a compiled loop over SI altitudes) of each altitude; in imperial units its SI
    answer times ``scale`` over slug/ft^3's kg/m^3 (``scale``: m per ft of a gradient, else 1)."""
    given = np.asarray(altitude, dtype=np.float64)
    z = given * (FT if units == "imperial" else 1.0)
    lo, hi = ALTITUDE_RANGE_M
    bad = ~((z >= lo) & (z <= hi))
    if np.any(bad):
        i = int(np.flatnonzero(bad.ravel())[0])
        span = (
            f"{lo / FT:.0f} .. {hi / FT:.0f} ft"
            if units == "imperial"
            else f"{lo:.0f} .. {hi:.0f} m"
        )
        got = repr(float(given.ravel()[i]))
        raise InputError("altitude", f"within the standard atmosphere's range {span}", got)
    flat = np.ascontiguousarray(z.ravel())
    rho = np.empty_like(flat)
    many(flat, rho)
    if units == "imperial":
        rho *= scale / SLUG_PER_FT3
    return rho.reshape(given.shape)
