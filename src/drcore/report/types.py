"""The types of drcore's reports: plain JSON-ready dicts named as in the HTTP contract (API.md).

Every float in a report is finite; a quantity that does not exist is ``None``.
"""

from __future__ import annotations

from typing import NotRequired, TypedDict

__all__ = [
    "Complex",
    "Components",
    "DutchRollLevel",
    "DutchRollReport",
    "EigenComponent",
    "ErrorVsExact",
    "HQRequirement",
    "HandlingQualities",
    "InertiaAxes",
    "ModeResult",
    "OtherMode",
    "Ratios",
    "RollLevel",
    "RollSpiralLevel",
    "SpiralLevel",
    "Warning",
]


class Complex(TypedDict):
    re: float
    im: float


class EigenComponent(TypedDict):
    re: float
    im: float
    magnitude: float
    phase_deg: float


class ErrorVsExact(TypedDict):
    eigenvalue: float | None
    damping_rate: float | None
    damped_frequency: float | None


class Components(TypedDict):
    R_Ds: float
    R_Dc: float
    R_Dp: float
    yaw_damping_per_s: float
    coupling_damping_per_s: float
    phase_damping_per_s: float


class ModeResult(TypedDict, total=False):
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
    agrees_with_exact: bool | None
    error_vs_exact: ErrorVsExact | None
    components: Components | None


class OtherMode(TypedDict, total=False):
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


class Warning(TypedDict):
    code: str
    message: str
    methods: list[str]
    inputs: NotRequired[list[str]]  # plausibility warnings: the inputs concerned


class Ratios(TypedDict):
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
    """One MIL-F-8785C requirement: the value and its minimum at Levels 1, 2, 3."""

    quantity: str
    value: float | None
    minimum: list[float | None]


class DutchRollLevel(TypedDict):
    """A method's Dutch roll by MIL-F-8785C Table VI; level null when Level 3 is not met."""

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
"""MIL-F-8785C Levels of the Dutch roll (per method) and of the exact solver's other modes."""


class InertiaAxes(TypedDict):
    """The stability-axis inertias used, from body-axis ones and alpha (SPEC section 7)."""

    ixx: float
    izz: float
    ixz: float


class DutchRollReport(TypedDict):
    name: str | None
    units: str
    ratios: Ratios
    roll_damping_ratio: float
    time_scale_s: float
    methods: dict[str, ModeResult]
    other_modes: dict[str, OtherMode | None]
    warnings: list[Warning]
    handling_qualities: HandlingQualities | None
    inertia_stability_axes: NotRequired[InertiaAxes]
