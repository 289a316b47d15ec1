"""The types of drcore's reports: plain JSON-ready dicts named as in the HTTP contract (API.md).

Every float in a report is finite; a quantity that does not exist is ``None``. The service's
response schemas are these same types (its OpenAPI components carry their docstrings), but for
the warning and the report, which it annotates for its document.
"""

from __future__ import annotations

import sys
from typing import NotRequired

if sys.version_info >= (3, 12):
    from typing import TypedDict
else:  # pydantic reads TypedDicts from typing_extensions only before 3.12
    from typing_extensions import TypedDict

__all__ = [
    "Complex",
    "Components",
    "CoupledMode",
    "DutchRollLevel",
    "DutchRollReport",
    "EigenComponent",
    "ErrorVsExact",
    "HQRequirement",
    "HandlingQualities",
    "InertiaAxes",
    "ModeResult",
    "NeutralModes",
    "OtherMode",
    "OtherModes",
    "Ratios",
    "RollLevel",
    "RollSpiralLevel",
    "SingleMode",
    "SpiralLevel",
    "Warning",
]


class Complex(TypedDict):
    """A complex number."""

    re: float
    im: float


class EigenComponent(TypedDict):
    """One eigenvector component, also as magnitude and phase."""

    re: float
    im: float
    magnitude: float
    phase_deg: float


class ErrorVsExact(TypedDict):
    """Relative errors of an approximation against the exact solver."""

    eigenvalue: float | None
    damping_rate: float | None
    damped_frequency: float | None


class Components(TypedDict):
    """The improved approximation's ratios and damping components (Eqs. 33, 35), 1/s."""

    R_Ds: float
    R_Dc: float
    R_Dp: float
    yaw_damping_per_s: float
    coupling_damping_per_s: float
    phase_damping_per_s: float


class ModeResult(TypedDict):
    """The Dutch-roll mode by one method. Every field is always sent (null where the quantity
    does not exist), but ``error_vs_exact`` (the approximations only) and ``components``
    (improved only)."""

    evaluable: bool
    eigenvalue: Complex | None
    eigenvalue_per_s: Complex | None
    roots: list[Complex] | None
    oscillatory: bool | None
    damping_rate_per_s: float | None
    damped_frequency_rad_s: float | None
    natural_frequency_rad_s: float | None
    damping_ratio: float | None
    period_s: float | None
    time_to_half_s: float | None
    time_to_double_s: float | None
    eigenvector: dict[str, EigenComponent] | None
    phi_beta_ratio: float | None
    within_validity: bool
    agrees_with_exact: NotRequired[bool | None]
    error_vs_exact: NotRequired[ErrorVsExact | None]
    components: NotRequired[Components | None]


class OtherMode(TypedDict, total=False):
    """The roll or spiral mode (or their coupled pair) from the exact solver: the union of
    :class:`SingleMode` and :class:`CoupledMode`, which the report refers to."""

    eigenvalue: Complex
    eigenvalue_per_s: Complex
    time_constant_s: float | None
    time_to_half_s: float | None
    time_to_double_s: float | None
    damping_rate_per_s: float | None
    damped_frequency_rad_s: float | None
    natural_frequency_rad_s: float | None
    damping_ratio: float | None
    period_s: float | None


class SingleMode(TypedDict):
    """The roll or the spiral mode: a real root (as complex, Im 0)."""

    eigenvalue: Complex
    eigenvalue_per_s: Complex
    time_constant_s: float | None
    time_to_half_s: float | None
    time_to_double_s: float | None


class CoupledMode(TypedDict):
    """The coupled roll-spiral oscillation, when roll and spiral merge."""

    eigenvalue: Complex
    eigenvalue_per_s: Complex
    damping_rate_per_s: float | None
    damped_frequency_rad_s: float | None
    natural_frequency_rad_s: float | None
    damping_ratio: float | None
    period_s: float | None
    time_to_half_s: float | None
    time_to_double_s: float | None


class NeutralModes(TypedDict):
    """The two zero roots of the exact solver, and the states they belong to."""

    eigenvalues: list[Complex]
    states: list[str]


class OtherModes(TypedDict, total=False):
    """The exact (or full) solver's other lateral modes; empty when neither method was run."""

    source: str | None
    roll: SingleMode | None
    spiral: SingleMode | None
    roll_spiral: CoupledMode | None
    neutral: NeutralModes


class Warning(TypedDict):
    """A condition the caller should know of, and the methods it concerns; a plausibility
    warning also names the inputs."""

    code: str
    message: str
    methods: list[str]
    inputs: NotRequired[list[str]]


class Ratios(TypedDict):
    """The dimensionless ratios of Eq. 4."""

    R_Y_beta: float
    R_Y_pbar: float
    R_Y_rbar: float
    R_gy: float
    R_l_beta: float
    R_l_pbar: float
    R_l_rbar: float
    R_n_beta: float
    R_n_pbar: float
    R_n_rbar: float


class HQRequirement(TypedDict):
    """One requirement of the set: the value and its minimum at Levels 1, 2, 3."""

    quantity: str
    value: float | None
    minimum: list[float | None]


class DutchRollLevel(TypedDict):
    """A method's Dutch roll by the set's Table VI; level null when Level 3 is not met."""

    level: int | None
    requirements: list[HQRequirement]
    phi_beta: float | None
    omega_n2_phi_beta: float | None


class RollLevel(TypedDict):
    """Table VII: the roll-mode time constant and its maximum at Levels 1, 2, 3."""

    level: int | None
    time_constant_s: float | None
    maximum_s: list[float | None]


class SpiralLevel(TypedDict):
    """Table VIII: the spiral's time to double (null when convergent) and its minimum."""

    level: int | None
    time_to_double_s: float | None
    minimum_s: list[float | None]


class RollSpiralLevel(TypedDict):
    """The coupled roll-spiral oscillation's zeta omega_n and its minimum."""

    level: int | None
    zeta_omega_n_rad_s: float | None
    minimum_rad_s: list[float | None]


HandlingQualities = TypedDict(
    "HandlingQualities",
    {
        "standard": str,
        "class": str,
        "category": str,
        "flight_phase": str | None,
        "dutch_roll": dict[str, DutchRollLevel],
        "roll": RollLevel | None,
        "spiral": SpiralLevel | None,
        "roll_spiral": RollSpiralLevel | None,
    },
)
"""Levels of the Dutch roll (per method) and of the exact solver's other modes by the
requirement set named ``standard`` (MIL-F-8785C by default)."""


class InertiaAxes(TypedDict):
    """The stability-axis inertias used, from body-axis ones and alpha (SPEC section 7)."""

    ixx: float
    izz: float
    ixz: float


class DutchRollReport(TypedDict):
    """The evaluation of one aircraft."""

    name: str | None
    units: str
    ratios: Ratios
    roll_damping_ratio: float
    time_scale_s: float
    methods: dict[str, ModeResult]
    other_modes: OtherModes
    warnings: list[Warning]
    handling_qualities: HandlingQualities | None
    inertia_stability_axes: NotRequired[InertiaAxes]
