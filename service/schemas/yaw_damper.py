"""The yaw damper's request and answer (API.md, "Controls"): the single aircraft request with
``gain`` or ``target``, ``washout_s``, ``gain_range``, ``model`` and ``locus_points``; and the
fleet's, the columnar batch's ``columns`` and ``units`` with a gain or washout per row."""

from typing import Annotated, Any, Literal, NotRequired

from pydantic import BeforeValidator, ConfigDict, Field, TypeAdapter, WrapValidator, with_config
from typing_extensions import TypedDict

import drcore.input_table
from drcore.physics.yaw_damper import F_NAMES, K_MAX, Z_NAMES
from drcore.report.types import Complex
from drcore.yaw_damper import GAIN_MAX, WASHOUT_RANGE
from service.schemas.requests import (
    _FORBID,
    Aircraft,
    Columns,
    FiniteNumber,
    HandlingQualitiesRequest,
    LinearModel,
    Units,
    _exactly_one_of,
    _whole,
)
from service.schemas.responses import ComplexColumn, RowError

__all__ = [
    "YawDamperClosedMode",
    "YawDamperColumns",
    "YawDamperColumnsRequest",
    "YawDamperColumnsResult",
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


# --- the fleet: columns in, columns out ---------------------------------------------------------

_Washout = Annotated[FiniteNumber, Field(ge=WASHOUT_RANGE[0], le=WASHOUT_RANGE[1])]
_GAIN_LIST = TypeAdapter(list[_Gain])
_GAIN_ONE = TypeAdapter(_Gain)
_WASHOUT_LIST = TypeAdapter(list[_Washout | None])
_WASHOUT_ONE = TypeAdapter(_Washout | None)


def _per_row(many: TypeAdapter[Any], one: TypeAdapter[Any]) -> Any:
    def validate(value: Any, handler: Any) -> Any:
        # On the JSON type, as the columns' values: an error names the entry, not a branch.
        return (many if isinstance(value, list) else one).validate_python(value)

    return WrapValidator(validate)


@with_config(
    ConfigDict(
        extra="forbid",
        use_enum_values=True,
        json_schema_extra={"oneOf": [{"required": ["gain"]}, {"required": ["target"]}]},
    )
)
class YawDamperColumnsRequest(TypedDict):
    """A fleet as the columnar batch's ``columns`` (with the rudder's ``Cn_dr`` column,
    non-zero in each row) and ``units``, and its yaw damper: each row's loop closed at ``gain``
    (one, or a column), or each row's smallest gain that meets ``target``. Exactly one of
    ``gain`` and ``target``."""

    columns: Columns
    units: Annotated[Units, Field(description="Units of the columns.")]
    gain: NotRequired[
        Annotated[
            list[_Gain] | _Gain,
            _per_row(_GAIN_LIST, _GAIN_ONE),
            Field(description="K (s): one for every row, or a list, one per row; each within "
                  "gain_range."),
        ]
    ]  # fmt: skip
    target: NotRequired[
        Annotated[
            YawDamperTarget,
            Field(description="Each row's smallest K in gain_range that meets it."),
        ]
    ]
    washout_s: NotRequired[
        Annotated[
            list[_Washout | None] | _Washout | None,
            _per_row(_WASHOUT_LIST, _WASHOUT_ONE),
            Field(description="The washout's time constant (s): one for every row, or a list "
                  "(null: no washout for that row); absent: none."),
        ]
    ]  # fmt: skip
    gain_range: NotRequired[
        Annotated[
            list[_Gain],
            Field(min_length=2, max_length=2, description=f"[low, high] (s), low < high, "
                  f"every row's; default [0, {K_MAX:g}], widened to the largest gain."),
        ]
    ]  # fmt: skip
    model: NotRequired[
        Annotated[
            LinearModel,
            Field(description="Eq. 1 (exact, default) or the full model with I_xz, C_Y,pbar."),
        ]
    ]
    handling_qualities: NotRequired[
        Annotated[
            HandlingQualitiesRequest,
            Field(description="Class and category of every row: the Level columns, and the "
                  "class and category of target.level."),
        ]
    ]  # fmt: skip
    locus_points: NotRequired[
        Annotated[
            int,
            Field(strict=True, ge=2, le=1001, description="Gains of each row's scan for the "
                  "target; default 26."),
            BeforeValidator(_whole),
        ]
    ]  # fmt: skip


_FLAGS = {"oscillatory", "coupled"}
_DESCRIPTIONS = {
    "gain": "K (s): the gain given, or the smallest that meets the target (null: none in the "
    "range does; see reason).",
    "oscillatory": "Whether the closed loop's Dutch roll is a complex pair.",
    "damping_rate_per_s": "The Dutch roll's -Re(lambda).",
    "damped_frequency_rad_s": "The Dutch roll's |Im(lambda)|.",
    "natural_frequency_rad_s": "The Dutch roll's |lambda| (of the two roots' product when real).",
    "damping_ratio": "The Dutch roll's damping ratio.",
    "period_s": "The Dutch roll's period.",
    "time_to_half_s": "The Dutch roll's time to half amplitude (convergent).",
    "time_to_double_s": "The Dutch roll's time to double amplitude (divergent).",
    "phi_beta_ratio": "The Dutch roll's |phi/beta|.",
    "roll_time_constant_s": "The roll mode's time constant (null when roll and spiral couple).",
    "spiral_time_to_double_s": "The spiral's time to double (divergent).",
    "spiral_time_to_half_s": "The spiral's time to half (convergent).",
    "coupled": "Whether roll and spiral are one oscillatory pair.",
    "roll_spiral_damping_ratio": "The coupled roll-spiral pair's damping ratio.",
    "roll_spiral_natural_frequency_rad_s": "The coupled roll-spiral pair's natural frequency.",
}


def _level_doc(name: str) -> str:
    mode = name.removesuffix("_level").replace("_", "-")
    return (f"With handling_qualities: the closed loop's {mode} Level (1, 2, 3; null where "
            "Level 3 is not met or no such mode).")  # fmt: skip


def _f_type(name: str) -> Any:
    if name in _FLAGS:
        tp: Any = list[bool | None]
    elif name.endswith("_level"):
        tp = list[int | None]
    else:
        tp = list[float | None]
    doc = _level_doc(name) if name.endswith("_level") else _DESCRIPTIONS[name]
    return Annotated[tp, Field(description=doc)]


YawDamperColumns = TypedDict(  # type: ignore[operator]
    "YawDamperColumns",
    {
        **{name: _f_type(name) for name in F_NAMES},
        **{
            f"{name}_per_s": Annotated[
                ComplexColumn,
                Field(description=f"The closed loop's {name.replace('_', ' ')} root (null "
                      "where none)."),
            ]
            for name in Z_NAMES
        },
        "reason": Annotated[
            list[str | None],
            Field(description="Why no gain meets the target (null where one does, or no "
                  "target)."),
        ],
    },
)  # fmt: skip
YawDamperColumns.__doc__ = (
    "drcore.yaw_damper_columns' columns, one entry per row (null where a quantity does not "
    "exist, and throughout a row that could not be evaluated)."
)


class YawDamperColumnsResult(TypedDict):
    """Each row's gain and closed loop, as columns; and the rows that could not be
    evaluated (null throughout), each with its error."""

    columns: YawDamperColumns
    row_errors: list[RowError]
