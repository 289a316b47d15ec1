"""``POST /v1/dutch-roll/uncertainty``: the request (one aircraft, its uncertain inputs'
distributions, their correlation, the samples) and the answer (``drcore.uncertainty``'s dict),
described for the OpenAPI document.

The distributions' own rules that JSON Schema cannot state (low below high, a relative spread of
an input that is not 0, the one of a pair the aircraft gives, a correlation matrix of the right
size that is symmetric, unit-diagonal and positive semi-definite) are drcore's, checked once
there: its InputError is the service's 422 naming the field.
"""

from typing import Annotated, Any, Literal, NotRequired, Required

from pydantic import (
    BeforeValidator,
    ConfigDict,
    Field,
    StringConstraints,
    WithJsonSchema,
    with_config,
)
from typing_extensions import TypedDict

import drcore
from drcore.uncertainty import MODES, QUANTILES
from service.schemas.requests import (
    _AIRCRAFT_CONFIG,
    Aircraft,
    FiniteNumber,
    HandlingQualitiesRequest,
    InputName,
    Methods,
    PositiveNumber,
    _whole,
)

__all__ = [
    "Distribution",
    "FirstOrder",
    "LevelIntervals",
    "LevelProbabilities",
    "ModeUncertainty",
    "QuantityStatistics",
    "UncertainInput",
    "UncertaintyMethod",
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
Mode = Literal[MODES]  # type: ignore[valid-type]


@with_config(_AIRCRAFT_CONFIG)
class UncertaintyRequest(Aircraft):
    """One aircraft with its MIL-F-8785C class and category, the distributions of its uncertain
    inputs and the samples to draw."""

    handling_qualities: Required[  # type: ignore[misc]
        Annotated[HandlingQualitiesRequest, Field(description="MIL-F-8785C class and category: "
                  "the Levels whose probabilities are sampled.")]
    ]  # fmt: skip
    uncertain: Annotated[
        dict[UncertainInput, Distribution],
        Field(min_length=1, description="Input name to its distribution: {'sd': x}, "
              "{'sd_rel': x}, {'low': a, 'high': b} or {'half_width_rel': h}."),
    ]  # fmt: skip
    correlation: NotRequired[
        Annotated[
            list[list[Correlation]] | Pairs,
            Field(description="Of the inputs' normal scores (a Gaussian copula): a k x k "
                  "matrix over the uncertain inputs in the order given, or pairs "
                  "{'a,b': rho}, the others 0. Symmetric, unit diagonal, positive "
                  "semi-definite."),
        ]
    ]  # fmt: skip
    samples: NotRequired[Samples]
    seed: NotRequired[Seed]
    methods: NotRequired[Annotated[Methods, Field(default=tuple(drcore.DEFAULT_METHODS))]]
    modes: NotRequired[
        Annotated[list[Mode], Field(min_length=1, description="Default all: " + ", ".join(MODES))]
    ]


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


class ResolvedDistribution(TypedDict):
    """A distribution as sampled, absolute, in the aircraft's units."""

    distribution: Literal["normal", "uniform"]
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
