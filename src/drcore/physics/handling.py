"""Handling-quality Levels (SPEC section 6): the Dutch-roll Level (Table VI), the roll-mode time
constant (Table VII), the spiral time to double (Table VIII) and the coupled roll-spiral
oscillation, each for one aircraft, by the values of a requirement set.

A requirement set is data (:mod:`drcore.standards`, MIL-F-8785C the default): a table with a row
of :data:`RQ_WIDTH` values per (class, category, phase) code (:func:`combination`), which these
functions read, never literals. Classes and categories are small integer codes
(:data:`CLASSES`, :data:`CATEGORIES`, :data:`PHASES`); a Level is 1, 2 or 3, and NaN where
Level 3 is not met or the mode does not exist.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

__all__ = [
    "CATEGORIES",
    "CLASSES",
    "COMBINATIONS",
    "PHASES",
    "RQ_CAP",
    "RQ_INC",
    "RQ_INC_FROM",
    "RQ_OMEGA_N",
    "RQ_ROLL",
    "RQ_ROLL_SPIRAL",
    "RQ_SPIRAL",
    "RQ_WIDTH",
    "RQ_ZETA",
    "RQ_ZETA_OMEGA_N",
    "DutchRollMinima",
    "combination",
    "dutch_roll_level",
    "dutch_roll_minima",
    "level_at_least",
    "level_at_most",
    "roll_maxima",
    "roll_spiral_minima",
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
COMBINATIONS = len(CLASSES) * len(CATEGORIES) * len(PHASES)
"""Rows of a requirement set's table, one per (class, category, phase) code
(:func:`combination`; a flight phase only with Category A)."""

# A row of a requirement set's table (:mod:`drcore.standards` fills it from the set's data):
# Levels 1-3 of each quantity, in this order.
RQ_ZETA = 0
"""Table VI's minimum damping ratio."""
RQ_ZETA_OMEGA_N = 3
"""Table VI's minimum zeta omega_n (rad/s), before the increment."""
RQ_OMEGA_N = 6
"""Table VI's minimum natural frequency (rad/s)."""
RQ_INC_FROM = 9
"""omega_n^2 |phi/beta| ((rad/s)^2) above which the minimum zeta omega_n rises."""
RQ_INC = 10
"""The rise of the minimum zeta omega_n per (rad/s)^2 of omega_n^2 |phi/beta| above it."""
RQ_CAP = 13
"""The largest damping ratio a Level may require (inf: no cap; MIL-F-8785C: 0.7, Class III)."""
RQ_ROLL = 14
"""Table VII: the maximum roll-mode time constant (s)."""
RQ_SPIRAL = 17
"""Table VIII: the minimum spiral time to double amplitude (s)."""
RQ_ROLL_SPIRAL = 20
"""The minimum zeta omega_n (rad/s) of a coupled roll-spiral oscillation."""
RQ_WIDTH = 23
NAN = math.nan


_NCAT = len(CATEGORIES)
_NPHASE = len(PHASES)


@njit(cache=True, error_model="numpy")
def combination(cls: int, cat: int, phase: int) -> int:
    """The table row of a (class, category, phase) code."""
    return (cls * _NCAT + cat) * _NPHASE + phase


class DutchRollMinima(NamedTuple):
    """Table VI's minima for Levels 1, 2, 3 at one aircraft's omega_n and |phi/beta|.

    ``zeta_omega_n`` includes the increment; ``zeta`` is the damping ratio the Level needs:
    max(min zeta, min zeta omega_n / omega_n), capped (MIL-F-8785C: at 0.7 for Class III).
    """

    zeta: tuple[float, float, float]
    zeta_omega_n: tuple[float, float, float]
    omega_n: tuple[float, float, float]


@njit(cache=True, error_model="numpy")
def _three(req: np.ndarray, at: int) -> tuple[float, float, float]:
    return req[at], req[at + 1], req[at + 2]


# Where _three is called: each column as an int64, not the module constant, whose literal type
# would compile _three once per caller.
_AT_OMEGA_N: int = np.int64(RQ_OMEGA_N)  # type: ignore[assignment]
_AT_ROLL: int = np.int64(RQ_ROLL)  # type: ignore[assignment]
_AT_SPIRAL: int = np.int64(RQ_SPIRAL)  # type: ignore[assignment]
_AT_ROLL_SPIRAL: int = np.int64(RQ_ROLL_SPIRAL)  # type: ignore[assignment]


@njit(cache=True, error_model="numpy")
def dutch_roll_minima(req: np.ndarray, omega_n: float, phi_beta: float) -> DutchRollMinima:
    """Table VI for Levels 1-3 (SPEC section 6) from a requirement set's row ``req`` (the
    aircraft's class, category and phase): the increment for omega_n^2 |phi/beta| above its
    threshold included, the required zeta capped."""
    zw = [req[RQ_ZETA_OMEGA_N], req[RQ_ZETA_OMEGA_N + 1], req[RQ_ZETA_OMEGA_N + 2]]
    x = omega_n * omega_n * phi_beta
    if x > req[RQ_INC_FROM]:
        for k in range(3):
            zw[k] += req[RQ_INC + k] * (x - req[RQ_INC_FROM])
    out = [0.0, 0.0, 0.0]
    for k in range(3):
        r = max(req[RQ_ZETA + k], zw[k] / omega_n) if omega_n > 0.0 else NAN
        out[k] = min(r, req[RQ_CAP])
    return DutchRollMinima((out[0], out[1], out[2]), (zw[0], zw[1], zw[2]),
                           _three(req, _AT_OMEGA_N))  # fmt: skip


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
def roll_maxima(req: np.ndarray) -> tuple[float, float, float]:
    """Table VII: the maximum roll-mode time constant (s) for Levels 1-3."""
    return _three(req, _AT_ROLL)


@njit(cache=True, error_model="numpy")
def spiral_minima(req: np.ndarray) -> tuple[float, float, float]:
    """Table VIII: the minimum spiral time to double amplitude (s) for Levels 1-3."""
    return _three(req, _AT_SPIRAL)


@njit(cache=True, error_model="numpy")
def roll_spiral_minima(req: np.ndarray) -> tuple[float, float, float]:
    """The minimum zeta omega_n (rad/s) of a coupled roll-spiral oscillation, Levels 1-3."""
    return _three(req, _AT_ROLL_SPIRAL)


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
