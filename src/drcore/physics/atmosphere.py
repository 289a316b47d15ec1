"""U.S. Standard Atmosphere 1976 (identical to the ICAO standard below 32 km): density by
geometric altitude, by the published layer formulas (NOAA-S/T 76-1562, Table 4) up to 86 km,
where the 1976 model changes its molecular-weight treatment; below -5 km it is not defined."""

from __future__ import annotations

import math

import numpy as np
from numba import njit

__all__ = [
    "ALTITUDE_RANGE_M",
    "FT",
    "SLUG_PER_FT3",
    "density_gradient_many",
    "density_gradient_si",
    "density_many",
    "density_si",
    "speed_of_sound_si",
    "temperature_of_density",
    "temperature_si",
]

FT = 0.3048
"""Metres per foot (exact)."""
SLUG_PER_FT3 = 515.378818
"""kg/m^3 per slug/ft^3."""
ALTITUDE_RANGE_M = (-5000.0, 86000.0)

G0 = 9.80665
R_AIR = 8.31432 / 0.0289644  # R* / M0 of the 1976 standard, J/(kg K)
R_EARTH = 6356766.0  # effective Earth radius for geopotential altitude, m
# Layer bases: geopotential altitude (m), lapse rate (K/m).
H_BASE = (0.0, 11000.0, 20000.0, 32000.0, 47000.0, 51000.0, 71000.0)
LAPSE = (-0.0065, 0.0, 0.001, 0.0028, 0.0, -0.0028, -0.002)


def _layer_bases() -> tuple[tuple[float, ...], tuple[float, ...]]:
    t = [288.15]
    p = [101325.0]
    for i in range(len(H_BASE) - 1):
        dh = H_BASE[i + 1] - H_BASE[i]
        t1 = t[i] + LAPSE[i] * dh
        if LAPSE[i] == 0.0:
            p1 = p[i] * math.exp(-G0 * dh / (R_AIR * t[i]))
        else:
            p1 = p[i] * (t1 / t[i]) ** (-G0 / (R_AIR * LAPSE[i]))
        t.append(t1)
        p.append(p1)
    return tuple(t), tuple(p)


T_BASE, P_BASE = _layer_bases()
RHO_BASE = tuple(p / (R_AIR * t) for p, t in zip(P_BASE, T_BASE, strict=True))
"""Density at each layer's base, kg/m^3."""
GAMMA = 1.4


@njit(cache=True, error_model="numpy")
def _layer(z: float) -> tuple[int, float]:
    """The layer of geometric altitude ``z`` (m) and its geopotential altitude (m)."""
    h = R_EARTH * z / (R_EARTH + z)
    k = 0
    for j in range(len(H_BASE)):
        if h >= H_BASE[j]:
            k = j
    return k, h


@njit(cache=True, error_model="numpy")
def density_si(z: float) -> float:
    """Density (kg/m^3) at geometric altitude ``z`` (m), inside :data:`ALTITUDE_RANGE_M`."""
    k, h = _layer(z)
    lapse = LAPSE[k]
    dh = h - H_BASE[k]
    t = T_BASE[k] + lapse * dh
    if lapse == 0.0:
        p = P_BASE[k] * math.exp(-G0 * dh / (R_AIR * T_BASE[k]))
    else:
        p = P_BASE[k] * (t / T_BASE[k]) ** (-G0 / (R_AIR * lapse))
    return p / (R_AIR * t)


@njit(cache=True, error_model="numpy")
def density_gradient_si(z: float) -> float:
    """d rho / d z (kg/m^3 per m) of :func:`density_si` at geometric altitude ``z`` (m): in each
    layer d ln rho / dH = -(g0 / R + L) / T, and dH / dz = (r0 / (r0 + z))^2. At a layer's base
    it is the upper layer's (the lapse rate jumps there; density does not)."""
    k, h = _layer(z)
    t = T_BASE[k] + LAPSE[k] * (h - H_BASE[k])
    s = R_EARTH / (R_EARTH + z)
    grad: float = -density_si(z) * (G0 / R_AIR + LAPSE[k]) / t * s * s
    return grad


@njit(cache=True, error_model="numpy")
def density_many(z: np.ndarray, out: np.ndarray) -> None:
    """:func:`density_si` of each altitude of ``z`` into ``out``."""
    for i in range(z.shape[0]):
        out[i] = density_si(z[i])


@njit(cache=True, error_model="numpy")
def density_gradient_many(z: np.ndarray, out: np.ndarray) -> None:
    """:func:`density_gradient_si` of each altitude of ``z`` into ``out``."""
    for i in range(z.shape[0]):
        out[i] = density_gradient_si(z[i])


@njit(cache=True, error_model="numpy")
def temperature_si(z: float) -> float:
    """Temperature (K) at geometric altitude ``z`` (m)."""
    k, h = _layer(z)
    t: float = T_BASE[k] + LAPSE[k] * (h - H_BASE[k])
    return t


@njit(cache=True, error_model="numpy")
def temperature_of_density(rho: float) -> float:
    """Temperature (K) where the standard atmosphere has density ``rho`` (kg/m^3): each layer's
    density formula solved for its temperature (below sea level the first layer's continues,
    above 86 km the last one's)."""
    k = 0
    for j in range(len(H_BASE)):
        if rho <= RHO_BASE[j]:
            k = j
    lapse = LAPSE[k]
    if lapse == 0.0:
        return T_BASE[k]
    # rho = rho_b (T / T_b)^(-g / (R L) - 1)
    t: float = T_BASE[k] * (rho / RHO_BASE[k]) ** (1.0 / (-G0 / (R_AIR * lapse) - 1.0))
    return t


@njit(cache=True, error_model="numpy")
def speed_of_sound_si(t: float) -> float:
    """sqrt(gamma R T), m/s.

    Examples
    --------
    >>> round(speed_of_sound_si(288.15), 2), round(speed_of_sound_si(temperature_si(15000.0)), 2)
    (340.29, 295.07)
    """
    return math.sqrt(GAMMA * R_AIR * t)
