"""``POST /v1/dutch-roll/uncertainty``: the request (one aircraft, its uncertain inputs'
distributions, their correlation, the samples) and the answer (``drcore.uncertainty``'s dict),
described for the OpenAPI document; and ``/uncertainty/columns``'s, a fleet of designs as the
columnar batch's ``columns`` and ``units`` with the same options, answered with every figure a
list of one entry per design.

The distributions' own rules that JSON Schema cannot state (low below high, a relative spread of
an input that is not 0, the one of a pair the aircraft gives, a correlation matrix of the right
size that is symmetric, unit-diagonal and positive semi-definite) are drcore's, checked once
there: its InputError is the service's 422 naming the field.
"""

from enum import StrEnum
from typing import Annotated, Any, Literal, NotRequired, Required

from pydantic import (
    AfterValidator,
    BeforeValidator,
    ConfigDict,
    Field,
    StringConstraints,
    WithJsonSchema,
    with_config,
)
from pydantic_core import PydanticCustomError
from typing_extensions import TypedDict

import drcore
from drcore.uncertainty import MODES, QUANTILES
from service.schemas.requests import (
    _AIRCRAFT_CONFIG,
    _FORBID,
    Aircraft,
    Columns,
    FiniteNumber,
    HandlingQualitiesRequest,
    InputName,
    Methods,
    PositiveNumber,
    Units,
    _whole,
)

__all__ = [
    "Distribution",
    "DistributionKind",
    "FirstOrder",
    "FirstOrderColumns",
    "LevelIntervals",
    "LevelIntervalsColumns",
    "LevelProbabilities",
    "LevelProbabilitiesColumns",
    "ModeUncertainty",
    "ModeUncertaintyColumns",
    "QuantityStatistics",
    "QuantityStatisticsColumns",
    "UncertainInput",
    "UncertaintyColumnsRequest",
    "UncertaintyColumnsResult",
    "UncertaintyMethod",
    "UncertaintyMethodColumns",
    "UncertaintyMode",
    "UncertaintyRequest",
    "UncertaintyResult",
    "UncertaintyWarning",
]

UncertainInput = InputName
"""The inputs that may be uncertain: every input but the control derivatives."""

Correlation = Annotated[float, Field(strict=True, allow_inf_nan=False, ge=-1.0, le=1.0)]
Pair = Annotated[str, StringConstraints(pattern=r"^[A-Za-z_]+, ?[A-Za-z_]+$", max_length=40)]
"""A correlation's key: two input names, ``"a,b"``."""
_PAIR_SCHEMA = {
    "type": "object",
    "propertyNames": {"pattern": r"^[A-Za-z_]+, ?[A-Za-z_]+$", "maxLength": 40},
    "additionalProperties": {"type": "number", "minimum": -1.0, "maximum": 1.0},
}
Pairs = Annotated[dict[Pair, Correlation], WithJsonSchema(_PAIR_SCHEMA)]


_FORMS = (("sd",), ("sd_rel",), ("low", "high"), ("half_width_rel",))


def _one_form(schema: dict[str, Any]) -> None:
    # Exactly one of the forms, whole: JSON Schema states it; drcore refuses any other
    # combination by name (the fields are each optional here, so that a bad value's error
    # names its field rather than every form's).
    schema["oneOf"] = [{"required": list(form), "maxProperties": len(form)} for form in _FORMS]


@with_config(ConfigDict(extra="forbid", json_schema_extra=_one_form))
class Distribution(TypedDict):
    """One of: ``{"sd": x}`` normal about the aircraft's value with standard deviation x (its
    units); ``{"sd_rel": x}`` normal with sd x |value|; ``{"low": a, "high": b}`` uniform on
    [a, b] (a < b); ``{"half_width_rel": h}`` uniform on value (1 - h) .. value (1 + h)."""

    sd: NotRequired[PositiveNumber]
    sd_rel: NotRequired[PositiveNumber]
    low: NotRequired[FiniteNumber]
    high: NotRequired[FiniteNumber]
    half_width_rel: NotRequired[PositiveNumber]


def _one_of_the_forms(value: dict[str, Any]) -> dict[str, Any]:
    # The oneOf JSON Schema states, held here too: a distribution of no form (or of two) is
    # the schema's 422, before any limit on the samples is looked at.
    if frozenset(value) not in _FORM_SETS:
        got = ", ".join(map(repr, value)) or "none"
        raise PydanticCustomError(
            "distribution_form",
            "exactly one of {'sd'}, {'sd_rel'}, {'low', 'high'} or {'half_width_rel'}, whole; "
            "got the fields {got}",
            {"got": got},
        )
    return value


_FORM_SETS = frozenset(frozenset(form) for form in _FORMS)
OneDistribution = Annotated[Distribution, AfterValidator(_one_of_the_forms)]

Samples = Annotated[
    int,
    Field(strict=True, ge=1, description="Samples N (default 100000; at most the server's "
          "DRCORE_MAX_SAMPLES, default 1000000: over it, a 413)."),
    BeforeValidator(_whole),
]  # fmt: skip
Seed = Annotated[
    int,
    Field(strict=True, ge=0, le=2**63 - 1, description="Seed of the samples; absent: one is "
          "drawn and echoed."),
    BeforeValidator(_whole),
]  # fmt: skip
UncertaintyMode = StrEnum("UncertaintyMode", {m: m for m in MODES})  # type: ignore[misc]
UncertaintyMode.__doc__ = "A mode whose Levels are sampled: " + ", ".join(MODES) + "."
Mode = UncertaintyMode


# The options every uncertainty request takes, one aircraft's or a fleet's: defined once.
_HandlingQualities = Required[
    Annotated[HandlingQualitiesRequest, Field(description="MIL-F-8785C class and category: "
              "the Levels whose probabilities are sampled.")]
]  # fmt: skip
_Uncertain = Annotated[
    dict[UncertainInput, OneDistribution],
    Field(min_length=1, description="Input name to its distribution: {'sd': x}, "
          "{'sd_rel': x}, {'low': a, 'high': b} or {'half_width_rel': h}."),
]  # fmt: skip
_Correlation = NotRequired[
    Annotated[
        list[list[Correlation]] | Pairs,
        Field(description="Of the inputs' normal scores (a Gaussian copula): a k x k "
              "matrix over the uncertain inputs in the order given, or pairs "
              "{'a,b': rho}, the others 0. Symmetric, unit diagonal, positive "
              "semi-definite."),
    ]
]  # fmt: skip
_Methods = NotRequired[Annotated[Methods, Field(default=tuple(drcore.DEFAULT_METHODS))]]
_Modes = NotRequired[
    Annotated[list[Mode], Field(min_length=1, description="Default all: " + ", ".join(MODES))]
]


@with_config(_AIRCRAFT_CONFIG)
class UncertaintyRequest(Aircraft):
    """One aircraft with its MIL-F-8785C class and category, the distributions of its uncertain
    inputs and the samples to draw."""

    handling_qualities: _HandlingQualities  # type: ignore[misc]
    uncertain: _Uncertain
    correlation: _Correlation
    samples: NotRequired[Samples]
    seed: NotRequired[Seed]
    methods: _Methods
    modes: _Modes


ColumnsSamples = Annotated[
    int,
    Field(strict=True, ge=1, description="Samples N per design (default 100000). The designs "
          "times N at most the server's DRCORE_MAX_SAMPLES (default 1000000): over it, a 413."),
    BeforeValidator(_whole),
]  # fmt: skip
ColumnsSeed = Annotated[
    int,
    Field(strict=True, ge=0, le=2**63 - 1, description="Seed of the samples, the same for "
          "every design (common random numbers: each design's figures are its own "
          "/uncertainty answer with this seed); absent: one is drawn and echoed."),
    BeforeValidator(_whole),
]  # fmt: skip


@with_config(_FORBID)
class UncertaintyColumnsRequest(TypedDict):
    """A fleet of designs as the columnar batch's ``columns`` and ``units``, every design with
    the same class and category and the same distributions (a relative spread relative to
    each design's own value), and the samples to draw per design."""

    columns: Columns
    units: Annotated[Units, Field(description="Units of the columns.")]
    handling_qualities: _HandlingQualities
    uncertain: _Uncertain
    correlation: _Correlation
    samples: NotRequired[ColumnsSamples]
    seed: NotRequired[ColumnsSeed]
    methods: _Methods
    modes: _Modes


# ---------------------------------------------------------------------------------------------
# The answer (documentation only: the route sends drcore's dict as it is)

_LEVEL_KEYS = {"1": "Level 1", "2": "Level 2", "3": "Level 3", "none": "no Level, or no mode"}

LevelProbabilities = TypedDict(  # type: ignore[operator]
    "LevelProbabilities",
    {k: Annotated[float | None, Field(description=f"P({v})")] for k, v in _LEVEL_KEYS.items()},
)
LevelProbabilities.__doc__ = "The fraction of the valid samples at each Level (null: none valid)."
LevelIntervals = TypedDict(  # type: ignore[operator]
    "LevelIntervals",
    {
        k: Annotated[list[float] | None, Field(min_length=2, max_length=2)]
        for k in _LEVEL_KEYS
    },
)  # fmt: skip
LevelIntervals.__doc__ = "The 95% Wilson score interval [lo, hi] of each probability."


class QuantityStatistics(TypedDict):
    """A quantity over the samples where it exists: quantiles ("0.05" ...), mean, sd, count."""

    quantiles: dict[str, float | None]
    mean: float | None
    sd: float | None
    samples: int


class FirstOrder(TypedDict):
    """From the exact gradients at the nominal aircraft: the shares of (dzeta/dx sd_x)^2 and
    sqrt(g^T Sigma g)."""

    drivers: dict[str, float | None]
    sd: float | None


class ModeUncertainty(TypedDict):
    """One mode's Levels under uncertainty; ``drivers``: each input's squared correlation with
    the mode's first quantity over the samples, normalised."""

    p_level: LevelProbabilities
    interval_95: LevelIntervals
    drivers: dict[str, float | None]
    first_order: FirstOrder | None
    damping_ratio: NotRequired[QuantityStatistics]
    natural_frequency_rad_s: NotRequired[QuantityStatistics]
    time_constant_s: NotRequired[QuantityStatistics]
    eigenvalue_per_s: NotRequired[QuantityStatistics]
    damping_rate_per_s: NotRequired[QuantityStatistics]


class UncertaintyMethod(TypedDict):
    """A method's Dutch roll under uncertainty."""

    dutch_roll: ModeUncertainty


class UncertaintyWarning(TypedDict):
    """A warning of the whole run (``invalid_samples``)."""

    code: str
    message: str


class DistributionKind(StrEnum):
    """A distribution's kind as sampled."""

    normal = "normal"
    uniform = "uniform"


class ResolvedDistribution(TypedDict):
    """A distribution as sampled, absolute, in the aircraft's units."""

    distribution: DistributionKind
    mean: NotRequired[float]
    sd: NotRequired[float]
    low: NotRequired[float]
    high: NotRequired[float]


@with_config(ConfigDict(title="UncertaintyResult"))
class UncertaintyResult(TypedDict):
    """P(Level) per mode and method by a seeded Monte Carlo on the kernel (drcore.uncertainty):
    the Dutch roll per method, the other modes from the exact solver."""

    name: str | None
    units: str
    samples: int
    seed: int
    invalid_samples: int
    uncertain: dict[str, ResolvedDistribution]
    standard: Annotated[str, Field(description="The requirement set's name.")]
    correlation: list[list[float]]
    interval: Literal["wilson"]
    quantiles: Annotated[list[float], Field(examples=[list(QUANTILES)])]
    methods: dict[str, UncertaintyMethod]
    roll: NotRequired[ModeUncertainty]
    spiral: NotRequired[ModeUncertainty]
    roll_spiral: NotRequired[ModeUncertainty]
    warnings: list[UncertaintyWarning]


# --- a fleet's answer: the same figures, each a list of one entry per design ----------------------

_PerDesign = list[float | None]
"""One figure per design, in the columns' row order (null where it does not exist)."""

LevelProbabilitiesColumns = TypedDict(  # type: ignore[operator]
    "LevelProbabilitiesColumns",
    {k: Annotated[_PerDesign, Field(description=f"P({v}) per design")]
     for k, v in _LEVEL_KEYS.items()},
)  # fmt: skip
LevelProbabilitiesColumns.__doc__ = "Per design, the fraction of its valid samples at each Level."
LevelIntervalsColumns = TypedDict(  # type: ignore[operator]
    "LevelIntervalsColumns",
    {
        k: Annotated[
            list[Annotated[list[float | None], Field(min_length=2, max_length=2)]],
            Field(description="Per design, [lo, hi] ([null, null]: no valid sample)."),
        ]
        for k in _LEVEL_KEYS
    },
)  # fmt: skip
LevelIntervalsColumns.__doc__ = "Per design, the 95% Wilson score interval of each probability."


class QuantityStatisticsColumns(TypedDict):
    """A quantity over each design's samples where it exists: per design the quantiles
    ("0.05" ...), mean, sd and count."""

    quantiles: dict[str, _PerDesign]
    mean: _PerDesign
    sd: _PerDesign
    samples: list[int]


class FirstOrderColumns(TypedDict):
    """Per design, from the exact gradients at its nominal values: the shares of
    (dzeta/dx sd_x)^2 and sqrt(g^T Sigma g)."""

    drivers: dict[str, _PerDesign]
    sd: _PerDesign


class ModeUncertaintyColumns(TypedDict):
    """One mode's Levels under uncertainty, per design (:class:`ModeUncertainty`'s figures,
    each a list)."""

    p_level: LevelProbabilitiesColumns
    interval_95: LevelIntervalsColumns
    drivers: dict[str, _PerDesign]
    first_order: FirstOrderColumns | None
    damping_ratio: NotRequired[QuantityStatisticsColumns]
    natural_frequency_rad_s: NotRequired[QuantityStatisticsColumns]
    time_constant_s: NotRequired[QuantityStatisticsColumns]
    eigenvalue_per_s: NotRequired[QuantityStatisticsColumns]
    damping_rate_per_s: NotRequired[QuantityStatisticsColumns]


class UncertaintyMethodColumns(TypedDict):
    """A method's Dutch roll under uncertainty, per design."""

    dutch_roll: ModeUncertaintyColumns


class ResolvedDistributionColumns(TypedDict):
    """A distribution as sampled, per design: absolute, in the design's units."""

    distribution: DistributionKind
    mean: NotRequired[_PerDesign]
    sd: NotRequired[_PerDesign]
    low: NotRequired[_PerDesign]
    high: NotRequired[_PerDesign]


@with_config(ConfigDict(title="UncertaintyColumnsResult"))
class UncertaintyColumnsResult(TypedDict):
    """P(Level) per mode and method of each design of a fleet (drcore.uncertainty with
    units): every design sampled on the same normal scores, its figures those of its own
    single-aircraft answer with the same seed."""

    samples: Annotated[int, Field(description="N, per design.")]
    seed: int
    invalid_samples: Annotated[list[int], Field(description="Per design.")]
    uncertain: dict[str, ResolvedDistributionColumns]
    correlation: list[list[float]]
    interval: Literal["wilson"]
    quantiles: Annotated[list[float], Field(examples=[list(QUANTILES)])]
    methods: dict[str, UncertaintyMethodColumns]
    standard: Annotated[list[str], Field(description="Each design's requirement set's name.")]
    roll: NotRequired[ModeUncertaintyColumns]
    spiral: NotRequired[ModeUncertaintyColumns]
    roll_spiral: NotRequired[ModeUncertaintyColumns]
    warnings: list[UncertaintyWarning]
