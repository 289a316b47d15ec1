"""Handling qualities by MIL-F-8785C (SPEC section 6): the Dutch-roll Level (Table VI), the
roll-mode time constant (Table VII), the spiral time to double (Table VIII) and the coupled
roll-spiral oscillation, each for one aircraft.

Classes and categories are small integer codes (:data:`CLASSES`, :data:`CATEGORIES`,
:data:`PHASES`); a Level is 1, 2 or 3, and NaN where Level 3 is not met or the mode does not
exist.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from numba import njit

__all__ = [
    "CATEGORIES",
    "CLASSES",
    "PHASES",
    "ROLL_SPIRAL_MIN",
    "DutchRollMinima",
    "dutch_roll_level",
    "dutch_roll_minima",
    "level_at_least",
    "level_at_most",
    "roll_maxima",
    "spiral_level",
    "spiral_minima",
]

CLASSES = ("I", "II-C", "II-L", "III", "IV")
CATEGORIES = ("A", "B", "C")
PHASES = ("", "CO", "GA")
"""Flight-phase codes: 0 none given; CO and GA are Category A phases."""
(C_I, C_IIC, C_IIL, C_III, C_IV) = range(5)
(CAT_A, CAT_B, CAT_C) = range(3)
(PH_NONE, PH_CO, PH_GA) = range(3)

ZETA_CAP_III = 0.7
"""Class III never needs a damping ratio above this."""
INCREMENT = (0.014, 0.009, 0.005)
"""The rise of the minimum zeta omega_n per (rad/s)^2 of omega_n^2 |phi/beta| above 20."""
INCREMENT_FROM = 20.0
ROLL_SPIRAL_MIN = (0.5, 0.3, 0.15)
"""Minimum zeta omega_n (rad/s) of a coupled roll-spiral oscillation, Levels 1-3."""
NAN = math.nan


class DutchRollMinima(NamedTuple):
    """Table VI's minima for Levels 1, 2, 3 at one aircraft's omega_n and |phi/beta|.

    ``zeta_omega_n`` includes the increment; ``zeta`` is the damping ratio the Level needs:
    max(min zeta, min zeta omega_n / omega_n), capped at 0.7 for Class III.
    """

    zeta: tuple[float, float, float]
    zeta_omega_n: tuple[float, float, float]
    omega_n: tuple[float, float, float]


@njit(cache=True, error_model="numpy")
def _level1_row(cls: int, cat: int, phase: int) -> tuple[float, float, float]:
    """Table VI's Level 1 row: (min zeta, min zeta omega_n, min omega_n)."""
    if cat == CAT_A:
        if cls == C_IV and (phase in (PH_CO, PH_GA)):
            return 0.4, 0.0, 1.0
        if cls in (C_I, C_IV):
            return 0.19, 0.35, 1.0
        return 0.19, 0.35, 0.4
    if cat == CAT_B:
        return 0.08, 0.15, 0.4
    if cls in (C_I, C_IIC, C_IV):
        return 0.08, 0.15, 1.0
    return 0.08, 0.10, 0.4


@njit(cache=True, error_model="numpy")
def dutch_roll_minima(
    cls: int, cat: int, phase: int, omega_n: float, phi_beta: float
) -> DutchRollMinima:
    """Table VI for Levels 1-3 (SPEC section 6), the increment for omega_n^2 |phi/beta| > 20
    (rad/s)^2 included."""
    z1, zw1, w1 = _level1_row(cls, cat, phase)
    zmin = (z1, 0.02, 0.0)
    zw = [zw1, 0.05, 0.0]
    wmin = (w1, 0.4, 0.4)
    x = omega_n * omega_n * phi_beta
    if x > INCREMENT_FROM:
        for k in range(3):
            zw[k] += INCREMENT[k] * (x - INCREMENT_FROM)
    req = [0.0, 0.0, 0.0]
    for k in range(3):
        r = max(zmin[k], zw[k] / omega_n) if omega_n > 0.0 else NAN
        if cls == C_III:
            r = min(r, ZETA_CAP_III)
        req[k] = r
    return DutchRollMinima((req[0], req[1], req[2]), (zw[0], zw[1], zw[2]), wmin)


@njit(cache=True, error_model="numpy")
def dutch_roll_level(zeta: float, omega_n: float, m: DutchRollMinima) -> float:
    """The best Level (1, 2, 3) whose required zeta and minimum omega_n the Dutch roll meets;
    NaN for none or when zeta or omega_n does not exist."""
    if not (math.isfinite(zeta) and math.isfinite(omega_n)):
        return NAN
    for k in range(3):
        if zeta >= m.zeta[k] and omega_n >= m.omega_n[k]:
            return float(k + 1)
    return NAN


@njit(cache=True, error_model="numpy")
def roll_maxima(cls: int, cat: int) -> tuple[float, float, float]:
    """Table VII: the maximum roll-mode time constant (s) for Levels 1-3."""
    fast = cls in (C_I, C_IV) or (cat == CAT_C and cls == C_IIC)
    if cat != CAT_B and fast:
        return 1.0, 1.4, 10.0
    return 1.4, 3.0, 10.0


@njit(cache=True, error_model="numpy")
def spiral_minima(cat: int) -> tuple[float, float, float]:
    """Table VIII: the minimum spiral time to double amplitude (s) for Levels 1-3."""
    if cat == CAT_B:
        return 20.0, 8.0, 4.0
    return 12.0, 8.0, 4.0


@njit(cache=True, error_model="numpy")
def level_at_most(value: float, limits: tuple[float, float, float]) -> float:
    """The best Level whose maximum ``value`` does not exceed; NaN for none or no value."""
    if not math.isfinite(value):
        return NAN
    for k in range(3):
        if value <= limits[k]:
            return float(k + 1)
    return NAN


@njit(cache=True, error_model="numpy")
def level_at_least(value: float, limits: tuple[float, float, float]) -> float:
    """The best Level whose minimum ``value`` reaches; NaN for none or no value."""
    if not math.isfinite(value):
        return NAN
    for k in range(3):
        if value >= limits[k]:
            return float(k + 1)
    return NAN


@njit(cache=True, error_model="numpy")
def spiral_level(root_per_s: float, limits: tuple[float, float, float]) -> tuple[float, float]:
    """The spiral's Level and time to double (NaN when it does not diverge: then Level 1)."""
    if not math.isfinite(root_per_s):
        return NAN, NAN
    if root_per_s <= 0.0:
        return 1.0, NAN
    t2 = math.log(2.0) / root_per_s
    return level_at_least(t2, limits), t2
