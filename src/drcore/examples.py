"""The paper's two worked examples (Phillips 2000), in the HTTP contract's request shape."""

from __future__ import annotations

import copy
from typing import Any

__all__ = ["CONTROL_DERIVATIVES", "examples"]

_EXAMPLES: dict[str, dict[str, Any]] = {
    "light-airplane": {
        "name": "Light airplane (Phillips 2000)",
        "units": "imperial",
        "wing_area": 185.0,
        "span": 33.0,
        "weight": 2800.0,
        "ixx": 1000.0,
        "izz": 3500.0,
        "airspeed": 180.0,
        "density": 0.0023769,
        "derivatives": {
            "CY_beta": -0.560,
            "CY_pbar": 0.0,
            "CY_rbar": 0.240,
            "Cl_beta": -0.075,
            "Cl_pbar": -0.410,
            "Cl_rbar": 0.105,
            "Cn_beta": 0.070,
            "Cn_pbar": -0.0575,
            "Cn_rbar": -0.125,
        },
    },
    "jet-transport": {
        "name": "Jet transport at 35,000 ft, M 0.8 (Phillips 2000)",
        "units": "imperial",
        "wing_area": 2000.0,
        "span": 120.0,
        "weight": 126000.0,
        "ixx": 115000.0,
        "izz": 4070000.0,
        "airspeed": 778.5,
        "density": 0.0007382,
        "derivatives": {
            "CY_beta": -0.812,
            "CY_pbar": 0.0,
            "CY_rbar": 0.0,
            "Cl_beta": -0.177,
            "Cl_pbar": -0.312,
            "Cl_rbar": 0.153,
            "Cn_beta": 0.129,
            "Cn_pbar": -0.011,
            "Cn_rbar": -0.165,
        },
    },
}


CONTROL_DERIVATIVES: dict[str, dict[str, float]] = {
    "light-airplane": {
        "CY_da": 0.0, "CY_dr": 0.144, "Cl_da": -0.134, "Cl_dr": 0.0107,
        "Cn_da": -0.0035, "Cn_dr": -0.072,
    },
    "jet-transport": {
        "CY_da": 0.0, "CY_dr": 0.15, "Cl_da": -0.06, "Cl_dr": 0.005,
        "Cn_da": 0.005, "Cn_dr": -0.10,
    },
}  # fmt: skip
"""Control derivatives (per radian) for the paper's two aircraft, which the paper does not give:
stated here for the examples and tests of the control responses, transfer functions and yaw
damper. The light airplane's are Nelson's general-aviation airplane's (Flight Stability and
Automatic Control, 2nd ed., App. B, the Navion); the jet's are typical of a transport of its
size, not a published set. Add them to an example with ``{**ex["derivatives"], **CONTROL_...}``."""


def examples() -> dict[str, dict[str, Any]]:
    """The paper's light airplane and jet transport, keyed by id, each ready to evaluate or POST.

    Returns a fresh copy each call, so callers may edit it.

    Examples
    --------
    >>> sorted(examples())
    ['jet-transport', 'light-airplane']
    """
    return copy.deepcopy(_EXAMPLES)
