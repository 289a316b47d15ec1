"""The types of drcore's reports: plain JSON-ready dicts named as in the HTTP contract (API.md).

Every float in a report is finite; a quantity that does not exist is ``None``.
"""

from __future__ import annotations

from typing import TypedDict

__all__ = [
    "Complex",
    "Components",
    "DutchRollReport",
    "EigenComponent",
    "ErrorVsExact",
    "ModeResult",
    "OtherMode",
    "Ratios",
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


class DutchRollReport(TypedDict):
    name: str | None
    units: str
    ratios: Ratios
    roll_damping_ratio: float
    time_scale_s: float
    methods: dict[str, ModeResult]
    other_modes: dict[str, OtherMode | None]
    warnings: list[Warning]
