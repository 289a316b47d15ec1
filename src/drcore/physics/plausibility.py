"""Plausibility of one aircraft's inputs: values that are valid but unlike any real aircraft's,
which is what a wrong unit or sign looks like (the inputs issue: density in kg/m^3 under
imperial units, altitude in feet under SI, mass typed into weight, derivatives per degree).

Each check's range and its source are in :mod:`drcore.input_table`; :func:`check` returns a word
per warning code of :data:`CODES` (a bit per input or combination concerned, 0 where none) and
the combinations' values, which the report's messages quote.
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np
from numba import njit

from drcore.input_table import (
    COMBINATIONS,
    INPUTS,
    PER_DEGREE,
    PER_DEGREE_ALSO,
    RAW,
    UNUSUAL_SIGN,
)
from drcore.physics.atmosphere import (
    FT,
    SLUG_PER_FT3,
    speed_of_sound_si,
    temperature_of_density,
    temperature_si,
)
from drcore.physics.checks import ALTITUDE as _ALTITUDE
from drcore.physics.checks import AREA as _AREA
from drcore.physics.checks import CY_PBAR as _CY_PBAR
from drcore.physics.checks import IXX as _IXX
from drcore.physics.checks import IXZ as _IXZ
from drcore.physics.checks import IZZ as _IZZ
from drcore.physics.checks import SPAN as _SPAN
from drcore.physics.checks import SPEED as _SPEED

__all__ = ["CODES", "DEGREES", "NEGLECTING", "QUOTED", "SIGNED", "VALUES", "Plausibility", "check"]

CODES = (
    "implausible_input",
    "implausible_combination",
    "derivative_per_degree",
    "unusual_derivative_sign",
    "roll_divergent",
    "spiral_divergent",
    "ixz_ignored",
    "cy_pbar_ignored",
)
"""The plausibility warnings, in the order of :class:`Plausibility`'s words."""
VALUES = tuple(c.name for c in COMBINATIONS)
"""The combinations, in the order of their bits in ``implausible_combination``."""
SIGNED = tuple(UNUSUAL_SIGN)
"""The derivatives of ``unusual_derivative_sign``, in the order of its bits."""
DEGREES = (*PER_DEGREE, *PER_DEGREE_ALSO)
"""The derivatives ``derivative_per_degree`` can name, in the order of its bits."""
QUOTED = ("density_ratio", "roll_per_s", "roll_time_to_double_s", "spiral_time_to_double_s")
"""What the messages quote beside :data:`VALUES`: rho / rho_0 (sea level), the roll root (1/s),
and the roll's and spiral's times to double (s), NaN where they do not diverge."""
SEA_LEVEL = 1.225
"""rho_0, kg/m^3."""
NEGLECTING = 7
"""The bits of the methods (1 << index in METHODS) that neglect I_xz and C_Y,pbar."""
IGNORED = 1e-9
"""|I_xz| / sqrt(I_xx I_zz) or |C_Y,pbar| above this is not zero (a rotation into stability
axes leaves rounding where the body-axis I_xz was zero)."""

_INF = math.inf
_NRAW = len(RAW)
_LO_IMPERIAL = tuple(-_INF if i.plausible is None else i.plausible[0][0] for i in INPUTS)
_HI_IMPERIAL = tuple(_INF if i.plausible is None else i.plausible[0][1] for i in INPUTS)
_LO_SI = tuple(-_INF if i.plausible is None else i.plausible[1][0] for i in INPUTS)
_HI_SI = tuple(_INF if i.plausible is None else i.plausible[1][1] for i in INPUTS)
_C_LO_IMPERIAL = tuple(c.plausible[0][0] for c in COMBINATIONS)
_C_HI_IMPERIAL = tuple(c.plausible[0][1] for c in COMBINATIONS)
_C_LO_SI = tuple(c.plausible[1][0] for c in COMBINATIONS)
_C_HI_SI = tuple(c.plausible[1][1] for c in COMBINATIONS)
_DEGREES = tuple(RAW.index(n) for n in DEGREES)
_DEGREE_LIMIT = (*PER_DEGREE.values(), *PER_DEGREE_ALSO.values())
_N_PER_DEGREE = len(PER_DEGREE)
_LN2 = math.log(2.0)
_SIGNED = tuple(RAW.index(n) for n in SIGNED)
_SIGN = tuple(UNUSUAL_SIGN.values())


class Plausibility(NamedTuple):
    """A word per :data:`CODES` entry (bits: the inputs, combinations or derivatives concerned;
    1 for a single condition), the values of :data:`VALUES` and those of :data:`QUOTED` (NaN
    where they do not exist)."""

    words: tuple[float, float, float, float, float, float, float, float]
    values: tuple[float, float, float, float, float]
    quoted: tuple[float, float, float, float]


@njit(cache=True, error_model="numpy")
def _outside(v: float, lo: float, hi: float) -> bool:
    return not (v >= lo and v <= hi)


@njit(cache=True, error_model="numpy")
def check(
    x: np.ndarray, given: np.ndarray, imperial: bool, mass: float, rho: float, g: float,
    methods: int, roll_per_s: float, spiral_per_s: float,
) -> Plausibility:  # fmt: skip
    """The plausibility words of one checked aircraft (``x`` its input row, ``mass``, ``rho``,
    ``g`` as resolved (its inertias in stability axes); ``methods`` the bits of the methods
    reported; the roll and spiral roots in 1/s, NaN where not real).

    Examples
    --------
    >>> import numpy as np
    >>> from drcore import examples
    >>> from drcore.inputs import normalize
    >>> jet = examples()["jet-transport"]
    >>> b = normalize([jet, {**jet, "density": 1.225}])  # kg/m^3 typed as slug/ft^3
    >>> m = 126000.0 / 32.174
    >>> p = check(b.raw[0], b.given[0], True, m, 0.0007382, 32.174, 1, -1.0, -0.01)
    >>> p.words[0], round(p.values[0], 2)  # nothing implausible; Mach 0.8
    (0.0, 0.8)
    >>> p = check(b.raw[1], b.given[1], True, m, 1.225, 32.174, 1, -1.0, -0.01)
    >>> RAW[int(np.log2(p.words[0]))], round(p.quoted[0])  # density, 515 times sea level
    ('density', 515)
    """
    lo = _LO_IMPERIAL if imperial else _LO_SI
    hi = _HI_IMPERIAL if imperial else _HI_SI
    inputs = 0
    for k in range(_NRAW):
        if given[k] and _outside(x[k], lo[k], hi[k]):
            inputs |= 1 << k
    # The combinations: Mach number, radii of gyration over the span, wing loading, C_L.
    speed = x[_SPEED]
    if given[_ALTITUDE]:
        t = temperature_si(x[_ALTITUDE] * FT if imperial else x[_ALTITUDE])
    else:
        t = temperature_of_density(rho * SLUG_PER_FT3 if imperial else rho)
    sound = speed_of_sound_si(t) / FT if imperial else speed_of_sound_si(t)
    span = x[_SPAN]
    weight = mass * g
    mach = speed / sound
    kx = math.sqrt(x[_IXX] / mass) / span
    kz = math.sqrt(x[_IZZ] / mass) / span
    loading = weight / x[_AREA]
    cl = weight / (0.5 * rho * speed * speed * x[_AREA])
    values = (mach, kx, kz, loading, cl)
    clo = _C_LO_IMPERIAL if imperial else _C_LO_SI
    chi = _C_HI_IMPERIAL if imperial else _C_HI_SI
    combination = 0
    for j in range(5):
        if _outside(values[j], clo[j], chi[j]):
            combination |= 1 << j
    # A derivative of PER_DEGREE this small, and those of PER_DEGREE_ALSO that are too.
    small = 0
    for j in range(len(_DEGREES)):
        if abs(x[_DEGREES[j]]) < _DEGREE_LIMIT[j]:
            small |= 1 << j
    degree = small if small & ((1 << _N_PER_DEGREE) - 1) else 0
    sign = 0
    for j in range(len(_SIGNED)):
        if x[_SIGNED[j]] * _SIGN[j] > 0.0:
            sign |= 1 << j
    roll = 1 if roll_per_s > 0.0 else 0
    spiral = 1 if spiral_per_s > 0.0 else 0
    neglects = (methods & NEGLECTING) != 0
    inertia = math.sqrt(x[_IXX] * x[_IZZ])
    ixz = x[_IXZ] if given[_IXZ] else 0.0
    ixz_bit = 1 if neglects and abs(ixz) > IGNORED * inertia else 0
    cyp = x[_CY_PBAR] if given[_CY_PBAR] else 0.0
    cyp_bit = 1 if neglects and abs(cyp) > IGNORED else 0
    words = (
        float(inputs), float(combination), float(degree), float(sign), float(roll),
        float(spiral), float(ixz_bit), float(cyp_bit),
    )  # fmt: skip
    density_ratio = (rho * SLUG_PER_FT3 if imperial else rho) / SEA_LEVEL
    roll_double = _LN2 / roll_per_s if roll_per_s > 0.0 else math.nan
    spiral_double = _LN2 / spiral_per_s if spiral_per_s > 0.0 else math.nan
    return Plausibility(words, values, (density_ratio, roll_per_s, roll_double, spiral_double))
