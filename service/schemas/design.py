"""The design operations' request and answer: the Level boundaries (``POST
/v1/dutch-roll/requirements``, drcore.requirements). The answer is described for the OpenAPI
document only: the route sends drcore's dict as it is."""

from __future__ import annotations

from typing import Annotated, Literal, NotRequired

from pydantic import Field, with_config
from typing_extensions import TypedDict

from drcore import design
from service.schemas.requests import _AIRCRAFT_CONFIG, Aircraft, HandlingQualitiesRequest, Methods

__all__ = [
    "Boundary",
    "BoundaryEntry",
    "MethodBoundaries",
    "RequirementsParameter",
    "RequirementsRequest",
    "RequirementsResult",
    "SmallestChange",
]

RequirementsParameter = Literal[design.PARAMETERS]  # type: ignore[valid-type]
_METHODS = (
    "Default exact, improved (the roll and spiral are the exact solver's whatever the methods)."
)


@with_config(_AIRCRAFT_CONFIG)
class RequirementsRequest(Aircraft):  # type: ignore[misc]
    """One aircraft, its handling-qualities class and category (required), the inputs to
    search and the methods whose Dutch roll to search."""

    handling_qualities: HandlingQualitiesRequest  # type: ignore[misc]
    parameters: NotRequired[
        Annotated[
            list[RequirementsParameter],
            Field(
                min_length=1,
                max_length=len(design.PARAMETERS),
                description="Inputs to search along, each holding the others; default "
                + ", ".join(design.DEFAULT_PARAMETERS)
                + ". An input must be one the aircraft gives (weight or mass, density).",
            ),
        ]
    ]
    methods: NotRequired[Annotated[Methods, Field(description=_METHODS)]]  # type: ignore[misc]


class Boundary(TypedDict):
    """The input's value nearest its current one at which the mode's Level changes, on the
    far side (the aircraft there has ``level``), and the requirement that binds there."""

    value: float
    level: Annotated[int | None, Field(description="The Level there; null: none met.")]
    governing: Annotated[
        Literal[design.GOVERNING],  # type: ignore[valid-type]
        Field(
            description="Table VI's zeta, zeta_omega_n or omega_n minimum, Table VII's roll "
            "time constant, Table VIII's spiral time to double (each on its limit there), or "
            "mode_change: the Level jumps as the mode changes its kind or the identification "
            "exchanges roots."
        ),
    ]


class BoundaryEntry(TypedDict):
    """One input's current value and the mode's Level, and its boundaries: ``better`` the
    next better Level, ``worse`` a worse one (null where no value in the input's plausible
    range gives one)."""

    value: float
    level: int | None
    better: Boundary | None
    worse: Boundary | None


SmallestChange = TypedDict(
    "SmallestChange",
    {
        "input": str,
        "from": float,
        "to": float,
        "relative_change": Annotated[float, Field(description="|to - from| / |from|.")],
        "level": int | None,
    },
)
SmallestChange.__doc__ = (
    "The input whose Level-1 value of the Dutch roll is the smallest relative change of its "
    "current one, of those searched."
)


class MethodBoundaries(TypedDict):
    """One method's Dutch roll along each input, and the smallest change to Level 1 (null:
    already Level 1, or none in range)."""

    dutch_roll: dict[str, BoundaryEntry]
    smallest_change: SmallestChange | None


class RequirementsResult(TypedDict):
    """The Level boundaries of one aircraft along each input: per method its Dutch roll's,
    and the exact solver's roll and spiral."""

    name: str | None
    units: str
    standard: Annotated[str, Field(description="The requirement set's name.")]
    parameters: list[str]
    methods: dict[str, MethodBoundaries]
    roll: dict[str, BoundaryEntry]
    spiral: dict[str, BoundaryEntry]
    kernel_calls: Annotated[int, Field(description="Kernel calls the search took.")]
