"""U.S. Standard Atmosphere 1976 (identical to the ICAO standard below 32 km), density by altitude.

The published layer formulas (NOAA-S/T 76-1562, Table 4) up to 86 km geometric altitude, where
the 1976 model changes its molecular-weight treatment; below -5 km it is not defined.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from drcore.errors import InputError

__all__ = ["ALTITUDE_RANGE_M", "FT", "SLUG_PER_FT3", "density"]

FT = 0.3048
"""Metres per foot (exact)."""
SLUG_PER_FT3 = 515.378818
"""kg/m^3 per slug/ft^3."""
ALTITUDE_RANGE_M = (-5000.0, 86000.0)

_G0 = 9.80665
_R = 8.31432 / 0.0289644  # R* / M0 of the 1976 standard, J/(kg K)
_R0 = 6356766.0  # effective Earth radius for geopotential altitude, m
# Layer bases: geopotential altitude (m), lapse rate (K/m).
_H_BASE = np.array([0.0, 11000.0, 20000.0, 32000.0, 47000.0, 51000.0, 71000.0])
_LAPSE = np.array([-0.0065, 0.0, 0.001, 0.0028, 0.0, -0.0028, -0.002])


def _layer_bases() -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    t = [288.15]
    p = [101325.0]
    for i in range(len(_H_BASE) - 1):
        dh = _H_BASE[i + 1] - _H_BASE[i]
        t1 = t[i] + _LAPSE[i] * dh
        if _LAPSE[i] == 0.0:
            p1 = p[i] * np.exp(-_G0 * dh / (_R * t[i]))
        else:
            p1 = p[i] * (t1 / t[i]) ** (-_G0 / (_R * _LAPSE[i]))
        t.append(t1)
        p.append(p1)
    return np.array(t), np.array(p)


_T_BASE, _P_BASE = _layer_bases()


def density(altitude: ArrayLike, units: str = "si") -> NDArray[np.float64]:
    """Air density of the standard atmosphere at a geometric altitude.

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
    z = np.asarray(altitude, dtype=np.float64) * (FT if units == "imperial" else 1.0)
    lo, hi = ALTITUDE_RANGE_M
    bad = ~((z >= lo) & (z <= hi))
    if np.any(bad):
        i = int(np.flatnonzero(bad.ravel())[0])
        span = (
            f"{lo / FT:.0f} .. {hi / FT:.0f} ft"
            if units == "imperial"
            else f"{lo:.0f} .. {hi:.0f} m"
        )
        got = repr(float(np.asarray(altitude, dtype=np.float64).ravel()[i]))
        raise InputError("altitude", f"within the standard atmosphere's range {span}", got)
    h = _R0 * z / (_R0 + z)
    k = np.clip(np.searchsorted(_H_BASE, h, side="right") - 1, 0, len(_H_BASE) - 1)
    lapse = _LAPSE[k]
    dh = h - _H_BASE[k]
    t = _T_BASE[k] + lapse * dh
    iso = lapse == 0.0
    safe_lapse = np.where(iso, 1.0, lapse)
    p = np.where(
        iso,
        _P_BASE[k] * np.exp(-_G0 * dh / (_R * _T_BASE[k])),
        _P_BASE[k] * (t / _T_BASE[k]) ** (-_G0 / (_R * safe_lapse)),
    )
    rho = p / (_R * t)
    if units == "imperial":
        rho = rho / SLUG_PER_FT3
    return np.asarray(rho, dtype=np.float64)
