"""The yaw damper's request and answer (API.md, "Controls"): the single aircraft request with
``gain`` or ``target``, ``washout_s``, ``gain_range``, ``model`` and ``locus_points``."""

from typing import Annotated, Any, Literal, NotRequired

from pydantic import BeforeValidator, ConfigDict, Field, with_config
from typing_extensions import TypedDict

import drcore.input_table
from drcore.physics.yaw_damper import K_MAX
from drcore.report.types import Complex
from drcore.yaw_damper import GAIN_MAX, WASHOUT_RANGE
from service.schemas.requests import (
    _FORBID,
    Aircraft,
    FiniteNumber,
    LinearModel,
    _exactly_one_of,
    _whole,
)

__all__ = [
    "YawDamperClosedMode",
    "YawDamperDutchRoll",
    "YawDamperLevels",
    "YawDamperLocus",
    "YawDamperModes",
    "YawDamperRequest",
    "YawDamperResult",
    "YawDamperTarget",
]


@with_config(ConfigDict(extra="forbid", json_schema_extra={"minProperties": 1, "maxProperties": 1}))
class YawDamperTarget(TypedDict):
    """Exactly one of: a damping ratio the closed-loop Dutch roll must reach, or a Level of
    MIL-F-8785C Table VI (with ``handling_qualities``) it must meet."""

    damping_ratio: NotRequired[Annotated[FiniteNumber, Field(ge=0, lt=1)]]
    level: NotRequired[Annotated[Literal[1, 2, 3], BeforeValidator(_whole)]]


def _schema_extra() -> dict[str, Any]:
    pairs = _exactly_one_of(*drcore.input_table.PAIRS)
    pairs["allOf"].append({"oneOf": [{"required": ["gain"]}, {"required": ["target"]}]})
    return pairs


_Gain = Annotated[FiniteNumber, Field(ge=0, le=GAIN_MAX)]


@with_config(ConfigDict(extra="forbid", use_enum_values=True, json_schema_extra=_schema_extra()))
class YawDamperRequest(Aircraft):
    """One aircraft (with the rudder's ``Cn_dr``, non-zero) and its yaw damper: dr = -sgn(C_n,dr)
    K (tau s / (tau s + 1)) r. Exactly one of ``gain`` and ``target``."""

    gain: NotRequired[
        Annotated[_Gain, Field(description="K: rad of rudder per rad/s of yaw rate (s).")]
    ]
    target: NotRequired[
        Annotated[YawDamperTarget, Field(description="The smallest K in gain_range that meets it.")]
    ]
    washout_s: NotRequired[
        Annotated[
            FiniteNumber | None,
            Field(
                ge=WASHOUT_RANGE[0],
                le=WASHOUT_RANGE[1],
                description="The washout's time constant (s); absent: none.",
            ),
        ]
    ]
    gain_range: NotRequired[
        Annotated[
            list[_Gain],
            Field(
                min_length=2,
                max_length=2,
                description=f"[low, high] (s), low < high; default [0, {K_MAX:g}] (full rudder "
                "at some 5 deg/s of yaw rate), widened to the gain.",
            ),
        ]
    ]
    model: NotRequired[
        Annotated[
            LinearModel,
            Field(description="Eq. 1 (exact, default) or the full model with I_xz, C_Y,pbar."),
        ]
    ]
    locus_points: NotRequired[
        Annotated[
            int,
            Field(strict=True, ge=2, le=1001, description="Gains of the scan and root locus; "
                  "default 51."),
            BeforeValidator(_whole),
        ]
    ]  # fmt: skip


@with_config(_FORBID)
class YawDamperDutchRoll(TypedDict):
    """The closed loop's Dutch roll: its pair, damping, frequency and |phi/beta|."""

    eigenvalue_per_s: Complex
    roots_per_s: list[Complex | None]
    oscillatory: bool
    damping_rate_per_s: float | None
    damped_frequency_rad_s: float | None
    natural_frequency_rad_s: float | None
    damping_ratio: float | None
    period_s: float | None
    time_to_half_s: float | None
    time_to_double_s: float | None
    phi_beta_ratio: float | None


class YawDamperClosedMode(TypedDict, total=False):
    """Roll, spiral (real roots) or the coupled roll-spiral pair, per s."""

    eigenvalue_per_s: Complex | None
    time_constant_s: float | None
    time_to_double_s: float | None
    time_to_half_s: float | None
    damping_ratio: float | None
    natural_frequency_rad_s: float | None


class YawDamperLevels(TypedDict):
    """MIL-F-8785C Levels (Tables VI-VIII), null where Level 3 is not met or no such mode."""

    dutch_roll: int | None
    roll: int | None
    spiral: int | None
    roll_spiral: int | None


class YawDamperModes(TypedDict):
    """The open loop's modes (K = 0)."""

    dutch_roll: YawDamperDutchRoll | None
    roll: YawDamperClosedMode | None
    spiral: YawDamperClosedMode | None
    roll_spiral: YawDamperClosedMode | None
    levels: NotRequired[YawDamperLevels | None]


class YawDamperLocus(TypedDict):
    """The root locus: each named root per s at each gain of the scan (null where none)."""

    gain: list[float]
    dutch_roll: list[Complex | None]
    dutch_roll_partner: list[Complex | None]
    roll: list[Complex | None]
    spiral: list[Complex | None]
    washout: list[Complex | None] | None
    damping_ratio: list[float | None]
    natural_frequency_rad_s: list[float | None]


class YawDamperWarning(TypedDict):
    code: str
    message: str


class YawDamperResult(TypedDict):
    """The loop closed at ``gain`` (given, or the smallest that meets ``target``; null with
    ``reason`` when none in the range does), the open loop, and the root locus."""

    name: str | None
    units: str
    model: str
    washout_s: float | None
    gain_range: list[float]
    target: dict[str, float] | None
    gain: float | None
    reason: str | None
    dutch_roll: YawDamperDutchRoll | None
    roll: YawDamperClosedMode | None
    spiral: YawDamperClosedMode | None
    roll_spiral: YawDamperClosedMode | None
    levels: NotRequired[YawDamperLevels | None]
    washout: YawDamperClosedMode | None
    handling_qualities: dict[str, Any] | None
    open_loop: YawDamperModes
    root_locus: YawDamperLocus
    warnings: list[YawDamperWarning]
