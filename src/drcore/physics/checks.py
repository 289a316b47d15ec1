"""The checks and defaults of one aircraft's inputs, and its flight condition resolved: mass
from weight, density from altitude, the units' gravity.

An input is the row of :data:`RAW` (NaN where the field was not given, with ``present`` False).
A failed check is a code, ``kind * 32 + field``: :mod:`drcore.inputs` turns it into the
:class:`~drcore.errors.InputError` that names the field, what was expected and what was got.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from drcore.input_table import INPUTS, RAW, TOP_FIELDS
from drcore.physics.atmosphere import ALTITUDE_RANGE_M, FT, SLUG_PER_FT3, density_si
from drcore.physics.ratios import Ratios, ratios

__all__ = ["GRAVITY", "RAW", "resolve", "resolve_condition"]

GRAVITY = {"imperial": 32.174, "si": 9.80665}

# Each field's place in an input row, in the table's order of the top-level fields and of the
# derivatives (tests/core/test_input_table.py holds each name to its place).
(AREA, SPAN, WEIGHT, MASS, IXX, IZZ, IXZ, SPEED, DENSITY, ALTITUDE, G) = map(RAW.index, TOP_FIELDS)
POSITIVE = tuple(k for k, i in enumerate(INPUTS) if i.domain == "positive" and i.required)
"""The positive inputs that must be given (the others are one of a pair, or have a default)."""
DERIVATIVE = tuple(k for k, i in enumerate(INPUTS) if i.kind == "derivative")
(D_YB, D_YP, D_YR, D_LB, D_LP, D_LR, D_NB, D_NP, D_NR) = DERIVATIVE
CY_PBAR = D_YP
CONTROL = tuple(k for k, i in enumerate(INPUTS) if i.control)
"""The control derivatives' places: optional (absent: no such control), finite where given."""
(CY_DA, CY_DR, CL_DA, CL_DR, CN_DA, CN_DR) = CONTROL

# Kinds of failure; the field is the code's low five bits.
MISSING = 1
NOT_FINITE = 2
NOT_POSITIVE = 3
BOTH_WEIGHT_MASS = 4
NEITHER_WEIGHT_MASS = 5
BOTH_DENSITY_ALTITUDE = 6
NEITHER_DENSITY_ALTITUDE = 7
ALTITUDE_RANGE = 8
IXZ_BOUND = 9
MASS_OVERFLOW = 10
RATIO_RANGE = 11
"""A dimensionless ratio or the time scale b/(2 V0) beyond :data:`RANGE` (or its inverse)."""
RANGE = 1e150

_G_IMPERIAL = GRAVITY["imperial"]
_G_SI = GRAVITY["si"]
_ALT_LO, _ALT_HI = ALTITUDE_RANGE_M


_NONE = Ratios(0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0)


@njit(cache=True, error_model="numpy")
def resolve(x: np.ndarray, given: np.ndarray, imperial: bool) -> tuple[int, Ratios]:
    """Check the input row ``x`` (``given[f]`` False where field f was not given), resolve mass,
    density, gravity and the defaults (C_Y,pbar and I_xz 0), and form the ratios of Eq. 4.
    Returns 0 and the ratios, or the code of the first failed check in the order of the
    contract's fields (and placeholder ratios)."""
    code, r, _ = resolve_condition(x, given, imperial)
    return code, r


@njit(cache=True, error_model="numpy")
def resolve_condition(
    x: np.ndarray, given: np.ndarray, imperial: bool
) -> tuple[int, Ratios, tuple[float, float, float]]:
    """:func:`resolve`, and the resolved (mass, density, gravity)."""
    code, mass, rho, g, ixz = _resolve(x, given, imperial)
    cond = (mass, rho, g)
    if code != 0:
        return code, _NONE, cond
    cy_pbar = x[CY_PBAR] if given[CY_PBAR] else 0.0
    r = ratios(
        x[AREA], x[SPAN], mass, x[IXX], x[IZZ], ixz, x[SPEED], rho, g,
        x[D_YB], cy_pbar, x[D_YR], x[D_LB], x[D_LP], x[D_LR], x[D_NB], x[D_NP], x[D_NR],
    )  # fmt: skip
    # Every derived quantity stays finite when the ratios and the time scale do, either way up.
    for v in (r.Yb, r.Yp, r.Yr, r.gy, r.lb, r.lp, r.lr, r.nb, r.np, r.nr, r.ts, r.ex, r.ez):
        if not abs(v) <= RANGE:
            return RATIO_RANGE * 32, _NONE, cond
    if not r.ts >= 1.0 / RANGE:
        return RATIO_RANGE * 32, _NONE, cond
    return 0, r, cond


@njit(cache=True, error_model="numpy")
def _resolve(
    x: np.ndarray, given: np.ndarray, imperial: bool
) -> tuple[int, float, float, float, float]:
    """The first failed check's code, or 0; and mass, density, gravity and I_xz."""
    mass = rho = g = ixz = 0.0
    for f in POSITIVE:
        if not given[f]:
            return MISSING * 32 + f, mass, rho, g, ixz
        if not math.isfinite(x[f]):
            return NOT_FINITE * 32 + f, mass, rho, g, ixz
        if not x[f] > 0.0:
            return NOT_POSITIVE * 32 + f, mass, rho, g, ixz
    for f in DERIVATIVE:
        if not given[f]:
            if f != CY_PBAR:
                return MISSING * 32 + f, mass, rho, g, ixz
        elif not math.isfinite(x[f]):
            return NOT_FINITE * 32 + f, mass, rho, g, ixz
    for f in CONTROL:
        if given[f] and not math.isfinite(x[f]):
            return NOT_FINITE * 32 + f, mass, rho, g, ixz
    ixz = x[IXZ] if given[IXZ] else 0.0
    if not math.isfinite(ixz):
        return NOT_FINITE * 32 + IXZ, mass, rho, g, ixz
    g = _G_IMPERIAL if imperial else _G_SI
    if given[G]:
        g = x[G]
        if not math.isfinite(g):
            return NOT_FINITE * 32 + G, mass, rho, g, ixz
        if not g > 0.0:
            return NOT_POSITIVE * 32 + G, mass, rho, g, ixz
    for f in (WEIGHT, MASS, DENSITY, ALTITUDE):
        if given[f] and not math.isfinite(x[f]):
            return NOT_FINITE * 32 + f, mass, rho, g, ixz
    if given[WEIGHT] == given[MASS]:
        return (
            (BOTH_WEIGHT_MASS if given[WEIGHT] else NEITHER_WEIGHT_MASS) * 32 + WEIGHT,
            mass,
            rho,
            g,
            ixz,
        )
    if given[WEIGHT]:
        if not x[WEIGHT] > 0.0:
            return NOT_POSITIVE * 32 + WEIGHT, mass, rho, g, ixz
        mass = x[WEIGHT] / g
        if not math.isfinite(mass):
            return MASS_OVERFLOW * 32 + WEIGHT, mass, rho, g, ixz
    else:
        mass = x[MASS]
        if not mass > 0.0:
            return NOT_POSITIVE * 32 + MASS, mass, rho, g, ixz
    if given[DENSITY] == given[ALTITUDE]:
        kind = BOTH_DENSITY_ALTITUDE if given[DENSITY] else NEITHER_DENSITY_ALTITUDE
        return kind * 32 + DENSITY, mass, rho, g, ixz
    if given[DENSITY]:
        rho = x[DENSITY]
        if not rho > 0.0:
            return NOT_POSITIVE * 32 + DENSITY, mass, rho, g, ixz
    else:
        z = x[ALTITUDE] * FT if imperial else x[ALTITUDE]
        if not (z >= _ALT_LO and z <= _ALT_HI):
            return ALTITUDE_RANGE * 32 + ALTITUDE, mass, rho, g, ixz
        rho = density_si(z)
        if imperial:
            rho = rho / SLUG_PER_FT3
    # The roll-yaw mass matrix must be invertible: I_xz^2 < I_xx I_zz.
    if not ixz * ixz < x[IXX] * x[IZZ]:
        return IXZ_BOUND * 32 + IXZ, mass, rho, g, ixz
    return 0, mass, rho, g, ixz
