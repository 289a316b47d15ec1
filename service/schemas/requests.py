"""The requests of the HTTP contract (API.md), as pydantic-validated types, generated from
drcore's input table.

Requests are ``TypedDict``s rather than models: validation then yields the plain dict that
``drcore`` takes, with no model instances to build and dump again, several times faster per
aircraft in a batch. Every number is strict (a boolean or a string is not one; an integer is) and
finite, and every object forbids unknown fields.
"""

import functools
from enum import StrEnum
from typing import Annotated, Any, Literal, NotRequired

from pydantic import (
    AfterValidator,
    BeforeValidator,
    ConfigDict,
    Field,
    TypeAdapter,
    WrapValidator,
    with_config,
)
from typing_extensions import TypedDict

import drcore
import drcore.input_table
import drcore.standards
from drcore.controls import MAX_FREQUENCIES
from drcore.input_table import ALL_METHODS, INPUTS, Input
from drcore.physics import handling
from drcore.physics.atmosphere import ALTITUDE_RANGE_M
from drcore.physics.checks import GRAVITY
from drcore.physics.sensitivity import PARAMETERS as SENSITIVITY_PARAMETERS
from drcore.report.table import (
    field_names,
    jacobian_names,
)
from service.config import NAME_MAX_LENGTH
from service.schemas.rules import batch_rules

DEFAULT_METHODS = drcore.DEFAULT_METHODS
# Spelled out for the JSON schema's enum; a test checks it equals drcore.METHODS. Each is an
# enum so that the OpenAPI document has it once, as a component every schema refers to; the
# configs' use_enum_values makes validation yield the plain strings drcore takes.


class Method(StrEnum):
    """A solver: exact (the quartic), traditional (sideslip-yaw), improved (Phillips 2000),
    full (the lateral model with I_xz and C_Y,pbar)."""

    exact = "exact"
    traditional = "traditional"
    improved = "improved"
    full = "full"


class Units(StrEnum):
    """imperial: ft, ft^2, lbf, slug, slug ft^2, ft/s, slug/ft^3; si: m, m^2, N, kg, kg m^2,
    m/s, kg/m^3."""

    imperial = "imperial"
    si = "si"


# The component InertiaAxes of the document (service.openapi names it: drcore's report type of
# the same name, the inertias echoed, is StabilityAxisInertias there).
class InertiaAxesChoice(StrEnum):
    """The axes of ixx, izz and ixz: stability (the derivatives' axes, the default) or body
    (rotated into the stability axes by alpha_deg)."""

    stability = "stability"
    body = "body"


class PictureFormat(StrEnum):
    """What a picture operation answers: svg, the picture; json, its numbers."""

    json = "json"
    svg = "svg"


FieldName = StrEnum("FieldName", {n: n for n in field_names()})  # type: ignore[misc]
FieldName.__doc__ = (
    "A field of the answer: a mode-result field, a column's name, or a group (warnings, "
    "other_modes, ratios, roll, spiral, roll_spiral)."
)

_FORBID = ConfigDict(extra="forbid", use_enum_values=True)


def _exactly_one_of(*pairs: tuple[str, str], nullable: bool = True) -> dict[str, Any]:
    """The JSON schema of "exactly one of a or b" for each pair: ``allOf`` of a ``oneOf``
    each (a branch: the field is present and, when it may be sent as null, not null)."""

    def given(key: str) -> dict[str, Any]:
        branch: dict[str, Any] = {"required": [key]}
        if nullable:
            branch["properties"] = {key: {"type": "number"}}
        return branch

    return {"allOf": [{"oneOf": [given(a), given(b)]} for a, b in pairs]}


_PAIRS = drcore.input_table.PAIRS
_AIRCRAFT_CONFIG = ConfigDict(
    extra="forbid", use_enum_values=True, json_schema_extra=_exactly_one_of(*_PAIRS)
)

FiniteNumber = Annotated[float, Field(strict=True, allow_inf_nan=False)]
PositiveNumber = Annotated[float, Field(strict=True, allow_inf_nan=False, gt=0)]


def _number(description: str) -> Any:
    return Annotated[FiniteNumber, Field(description=description)]


FIELDS_MAX = 2 * len(field_names())
"""The most names ``fields`` takes: every field name, twice over (a longer list names nothing
new, and 60,000 unknown names would be 60,000 errors to make)."""

Fields = Annotated[
    list[FieldName],
    Field(
        min_length=1,
        max_length=FIELDS_MAX,
        description="Only these fields of the answer: report fields (damping_ratio, eigenvalue, "
        "eigenvector, warnings...), column names (eigenvector_beta, warn_divergent...) or "
        "groups (other_modes, ratios; roll, spiral, roll_spiral). Default all.",
        examples=[["damping_ratio", "natural_frequency_rad_s", "eigenvalue"]],
    ),
]

JacobianColumn = StrEnum("JacobianColumn", {n: n for n in jacobian_names()})  # type: ignore[misc]
JacobianColumn.__doc__ = (
    "A column the columnar batch's jacobian adds to the exact and improved answers: "
    "d_<quantity>_d_<input> (SPEC section 9), given when 'jacobian' lists the input."
)
_BATCH_NAMES = TypeAdapter(Literal[(*field_names(), *jacobian_names())])
BATCH_FIELDS_MAX = 2 * (len(field_names()) + len(jacobian_names()))
"""The most names the batch's ``fields`` takes: every field and jacobian column name, twice."""


def _batch_field(value: Any, handler: Any) -> Any:
    # One list of names for the error (the nearest name of either kind), not a union's two.
    return _BATCH_NAMES.validate_python(value)


BatchFields = Annotated[
    list[Annotated[FieldName | JacobianColumn, WrapValidator(_batch_field)]],
    Field(
        min_length=1,
        max_length=BATCH_FIELDS_MAX,
        description="Only these fields of the answer: report fields (damping_ratio, eigenvalue, "
        "eigenvector, warnings...), column names (eigenvector_beta, warn_divergent...) or "
        "groups (other_modes, ratios; roll, spiral, roll_spiral); in the columnar form with "
        "'jacobian', its d_<quantity>_d_<input> columns too (naming none of them keeps them "
        "all). Default all.",
        examples=[["damping_ratio", "natural_frequency_rad_s", "eigenvalue"]],
    ),
]

Methods = Annotated[
    list[Method],
    Field(
        min_length=1,
        description="Solvers to run, any of exact, traditional, improved, full.",
        examples=[list(DEFAULT_METHODS)],
    ),
]


# ---------------------------------------------------------------------------------------------
# Requests


def _describe(spec: Input, columns: bool = False) -> str:
    """An input's description in the schema, from drcore's input table."""
    unit = f" ({spec.units[0]} or {spec.units[1]})" if spec.units[0] != spec.units[1] else (
        f" ({spec.units[0]})" if spec.units[0] else "")  # fmt: skip
    text = f"{spec.symbol}, {spec.meaning}{unit}."
    if spec.domain == "altitude":
        lo, hi = ALTITUDE_RANGE_M
        text += f" Within {lo / 1000:g} km .. {hi / 1000:g} km."
    if spec.pair:
        text += f" Or give {spec.pair}."
    if spec.default == "units":
        text += f" Default {GRAVITY['imperial']} ft/s^2 or {GRAVITY['si']} m/s^2."
    elif spec.default is not None:
        text += f" Default {spec.default:g}."
    if spec.control:
        text += (" Optional: absent, the aircraft has no such control (the control responses, "
                 "transfer functions and yaw damper need it; the free modes do not).")  # fmt: skip
    elif spec.methods != ALL_METHODS:
        text += f" Used by {', '.join(spec.methods)} only."
    if spec.plausible and not columns:
        (il, ih), (sl, sh) = spec.plausible
        text += (f" Plausible {il:g} .. {ih:g} imperial, {sl:g} .. {sh:g} SI (outside: a "
                 "warning, implausible_input).")  # fmt: skip
    return text


def _derivative(spec: Input) -> Any:
    return NotRequired[Annotated[FiniteNumber | None, Field(description=_describe(spec))]]


def _alias(name: str) -> Any:
    return NotRequired[Annotated[FiniteNumber, Field(description=f"AVL's name for {name}.")]]


AVL_ALIASES = dict(drcore.input_table.AVL_ALIASES)
DERIVATIVE_NAMES = drcore.input_table.DERIVATIVES
_DERIVATIVE_SPECS = [i for i in INPUTS if i.derivative]
_REQUIRED_DERIVATIVES = tuple(i.name for i in _DERIVATIVE_SPECS if i.required)


def _by_name_or_alias() -> dict[str, Any]:
    """The JSON Schema of the rule drcore applies: every required derivative given, by the name
    (with a number) or the AVL alias. (That not both may be given is left to drcore's message:
    fuzzers cannot generate from a ``not`` of ``required``.)"""
    rules: list[dict[str, Any]] = []
    for alias, name in AVL_ALIASES.items():
        if name in _REQUIRED_DERIVATIVES:
            number = {"required": [name], "properties": {name: {"type": "number"}}}
            rules.append({"anyOf": [number, {"required": [alias]}]})
    return {"allOf": rules}


Derivatives = with_config(ConfigDict(extra="forbid", json_schema_extra=_by_name_or_alias()))(
    TypedDict(  # type: ignore[operator]
        "Derivatives",
        {
            **{i.name: _derivative(i) for i in _DERIVATIVE_SPECS},
            **{alias: _alias(name) for alias, name in AVL_ALIASES.items()},
        },
    )
)
Derivatives.__doc__ = (
    "Lateral stability derivatives: rate derivatives per p b/2V0 and r b/2V0, angles in rad. "
    "Each by its name or by AVL's (``CYb`` ... ``Cnr``), not both; all but "
    + ", ".join(f"``{i.name}``" for i in _DERIVATIVE_SPECS if not i.required and not i.control)
    + " required. The control derivatives "
    + ", ".join(f"``{i.name}``" for i in _DERIVATIVE_SPECS if i.control)
    + " (per radian of deflection) are optional: absent, no such control."
)


class Control(StrEnum):
    """A control surface: aileron (da) or rudder (dr)."""

    aileron = "aileron"
    rudder = "rudder"


class InputShape(StrEnum):
    """A control input's shape: a step, a pulse of width_s, or a doublet of two halves."""

    step = "step"
    pulse = "pulse"
    doublet = "doublet"


class TransferOutput(StrEnum):
    """A transfer function's output: beta (rad), p, r (rad/s) or phi (rad)."""

    beta = "beta"
    p = "p"
    r = "r"
    phi = "phi"


class LinearModel(StrEnum):
    """The linear lateral model: Eq. 1 (exact) or the full model with I_xz and C_Y,pbar."""

    exact = "exact"
    full = "full"


# One component each (a generator makes a type of each enum it meets), from drcore's codes.
HQClass = StrEnum("HQClass", {c.replace("-", "_"): c for c in handling.CLASSES})  # type: ignore[misc]
HQClass.__doc__ = "Airplane class (MIL-F-8785C): I, II-C, II-L, III, IV."
HQCategory = StrEnum("HQCategory", {c: c for c in handling.CATEGORIES})  # type: ignore[misc]
HQCategory.__doc__ = "Flight-phase category: A, B, C."
FlightPhase = StrEnum("FlightPhase", {p: p for p in handling.PHASES[1:]})  # type: ignore[misc]
FlightPhase.__doc__ = "Category A flight phase: CO or GA."
Levels3 = Annotated[
    list[Annotated[float, Field(ge=0, allow_inf_nan=False)]],
    Field(min_length=3, max_length=3, description="Levels 1, 2, 3."),
]
_CLASS_LIST = Annotated[list[HQClass], Field(min_length=1, max_length=5)]
_CATEGORY_LIST = Annotated[list[HQCategory], Field(min_length=1, max_length=3)]


def _rule(name: str, doc: str, quantities: dict[str, str], phases: bool = False) -> Any:
    fields: dict[str, Any] = {"categories": _CATEGORY_LIST, "classes": _CLASS_LIST}
    if phases:
        fields["flight_phases"] = NotRequired[Annotated[
            list[FlightPhase],
            Field(min_length=1, description="Only these Category A phases (a rule of Category "
                  "A alone); absent: any."),
        ]]  # fmt: skip
    for key, text in quantities.items():
        fields[key] = Annotated[Levels3, Field(description=text)]
    model = with_config(_FORBID)(TypedDict(name, fields))  # type: ignore[operator]
    model.__doc__ = doc
    return model


DutchRollRule = _rule(
    "DutchRollRule", "Table VI's minima for the categories, classes (and phases) listed.",
    {"zeta": "Minimum damping ratio.", "zeta_omega_n": "Minimum zeta omega_n (rad/s).",
     "omega_n": "Minimum natural frequency (rad/s)."}, phases=True,
)  # fmt: skip
RollRule = _rule("RollRule", "Table VII's maxima for the categories and classes listed.",
                 {"max_time_constant_s": "Maximum roll-mode time constant (s)."})  # fmt: skip
SpiralRule = _rule(
    "SpiralRule",
    "Table VIII's minima for the categories and classes listed.",
    {"min_time_to_double_s": "Minimum spiral time to double amplitude (s)."},
)
DutchRollIncrement = with_config(_FORBID)(TypedDict("DutchRollIncrement", {
    "above": Annotated[float, Field(ge=0, allow_inf_nan=False, description="omega_n^2 "
                       "|phi/beta| ((rad/s)^2) above which the minimum zeta omega_n rises.")],
    "per_level": Annotated[
        list[Annotated[float, Field(ge=0, allow_inf_nan=False)]],
        Field(min_length=3, max_length=3, description="The rise per (rad/s)^2, Levels 1-3."),
    ],
}))  # fmt: skip
ZetaCap = with_config(_FORBID)(TypedDict("ZetaCap", {
    "classes": _CLASS_LIST,
    "value": Annotated[float, Field(ge=0, allow_inf_nan=False,
                                    description="The largest damping ratio required.")],
}))  # fmt: skip
DutchRollRequirements = with_config(_FORBID)(TypedDict("DutchRollRequirements", {
    "rules": Annotated[list[DutchRollRule], Field(min_length=1, max_length=100, description=(
        "The first rule listing an aircraft's category, class (and phase) is its rule."))],
    "increment": NotRequired[DutchRollIncrement],
    "zeta_cap": NotRequired[Annotated[list[ZetaCap], Field(max_length=5)]],
    "omega_n_excused": NotRequired[Annotated[_CLASS_LIST, Field(description=(
        "Classes excused the minimum omega_n at every Level (MIL-F-8785C: Class III may be "
        "excused; the named sets do not take the excuse)."))]],
}))  # fmt: skip
RollSpiralRequirement = with_config(_FORBID)(TypedDict("RollSpiralRequirement", {
    "min_zeta_omega_n": Annotated[Levels3, Field(
        description="Minimum zeta omega_n (rad/s) of a coupled roll-spiral oscillation.")],
}))  # fmt: skip
RequirementSet = with_config(_FORBID)(TypedDict("RequirementSet", {
    "name": Annotated[str, Field(min_length=1, max_length=200,
                                 description="Echoed as handling_qualities.standard.")],
    "dutch_roll": DutchRollRequirements,
    "roll": Annotated[list[RollRule], Field(min_length=1, max_length=100)],
    "spiral": Annotated[list[SpiralRule], Field(min_length=1, max_length=100)],
    "roll_spiral": RollSpiralRequirement,
}))  # fmt: skip
RequirementSet.__doc__ = (
    "A requirement set as data (Tables VI-VIII as values), in the shape of drcore.standards. "
    "Every class and category (and Category A phase) must be covered by a rule of each table, "
    "and no Level's minimum damping ratio, frequency, roll maximum or spiral minimum may be "
    "stricter than the better Level's."
)
StandardName = Literal[tuple(drcore.standards.NAMED)]  # type: ignore[valid-type]

HandlingQualitiesRequest = with_config(_FORBID)(
    TypedDict(
        "HandlingQualitiesRequest",
        {
            "class": Annotated[HQClass, Field(description="MIL-F-8785C airplane class.")],
            "category": Annotated[HQCategory, Field(description="Flight-phase category.")],
            "flight_phase": NotRequired[
                Annotated[
                    FlightPhase,
                    Field(description="Category A phase CO or GA (Class IV's zeta 0.4 row)."),
                ]
            ],
            "requirements": NotRequired[
                Annotated[
                    StandardName | RequirementSet,
                    Field(
                        description="The requirement set: a name (default 'MIL-F-8785C', "
                        "as SPEC section 6 reads it; 'MIL-F-8785C (textbook)' the other "
                        "reading of the cells public copies disagree on) or a set of your "
                        "own."
                    ),
                ]
            ],
        },
    )
)
"""Class, category, optional flight phase and the requirement set (MIL-F-8785C by default)."""

SensitivityParameter = StrEnum(  # type: ignore[misc]
    "SensitivityParameter", {p: p for p in SENSITIVITY_PARAMETERS}
)
SensitivityParameter.__doc__ = (
    "An input to differentiate with respect to: a derivative, an inertia, the flight condition "
    "or the size (sensitivity's parameters, the columns' jacobian)."
)
SensitivityParameters = Annotated[
    list[SensitivityParameter],
    Field(min_length=1, description="Inputs to differentiate with respect to; default "
          + ", ".join(drcore.input_table.SENSITIVITY_DEFAULT) + "."),
]  # fmt: skip
SensitivityMethods = Annotated[
    list[Literal["exact", "improved"]],
    Field(min_length=1, description="exact (left and right eigenvectors) and/or improved "
          "(Eqs. 28-31 differentiated analytically)."),
]  # fmt: skip


def _input(spec: Input) -> Any:
    """An aircraft's top-level input, typed and described from drcore's input table."""
    number: Any = PositiveNumber if spec.domain == "positive" else FiniteNumber
    if spec.required:
        return Annotated[number, Field(description=_describe(spec))]
    extra: dict[str, Any] = {}
    if isinstance(spec.default, float):
        extra["default"] = spec.default
    return NotRequired[Annotated[number | None, Field(description=_describe(spec), **extra)]]


_AIRCRAFT_DOC = """One aircraft at one flight condition.

Imperial units: ft, ft^2, lbf, slug, slug ft^2, ft/s, slug/ft^3; SI: m, m^2, N, kg, kg m^2,
m/s, kg/m^3. Give exactly one of weight and mass, and exactly one of density and altitude.
"""
_AIRCRAFT_INPUTS: dict[str, Any] = {
    "name": NotRequired[
        Annotated[
            str | None,
            Field(description="Echoed back in the report.", max_length=NAME_MAX_LENGTH),
        ]
    ],
    "units": Annotated[Units, Field(description="Unit system of every dimensional field.")],
    **{i.name: _input(i) for i in INPUTS if not i.derivative},
    "derivatives": Derivatives,
    "inertia_axes": NotRequired[
        Annotated[
            InertiaAxesChoice | None,
            Field(
                description="Axes of ixx, izz, ixz; 'body' with alpha_deg rotates them "
                "into the stability axes of the derivatives."
            ),
        ]
    ],
    "alpha_deg": NotRequired[
        Annotated[
            FiniteNumber | None,
            Field(ge=-90, le=90, description="Trim angle of attack (deg), with body axes."),
        ]
    ],
}
Aircraft = with_config(_AIRCRAFT_CONFIG)(
    TypedDict(  # type: ignore[operator]
        "Aircraft",
        {
            **_AIRCRAFT_INPUTS,
            "handling_qualities": NotRequired[
                Annotated[
                    HandlingQualitiesRequest | None,
                    Field(
                        description="MIL-F-8785C class and category: the report gives the Levels."
                    ),
                ]
            ],
        },
    )
)
Aircraft.__doc__ = _AIRCRAFT_DOC
_LevelFree = with_config(_AIRCRAFT_CONFIG)(
    TypedDict("AircraftWithoutLevels", _AIRCRAFT_INPUTS)  # type: ignore[operator]
)
"""The aircraft of the operations that give no Levels (sensitivity, mode shape, response):
``handling_qualities`` there would change nothing, so it is refused (an unknown field) rather
than ignored."""


@with_config(_AIRCRAFT_CONFIG)
class DutchRollRequest(Aircraft):
    """One aircraft, and the solvers to run on it."""

    methods: NotRequired[Annotated[Methods, Field(default=tuple(DEFAULT_METHODS))]]


# The aircraft's cross-field rules (one of each pair, a derivative by its name or its alias,
# alpha_deg with body axes, a flight phase of Category A) are drcore's, checked once there: its
# InputError is this service's 422 at the field (service.errors). The schema states the pairs
# and the derivatives' names or aliases for clients (oneOf, anyOf), from drcore's input table.


_COLUMN_LIST = TypeAdapter(list[FiniteNumber])
_COLUMN_SCALAR = TypeAdapter(FiniteNumber)


def _column_value(value: Any, handler: Any) -> Any:
    # On the JSON type, as the sweep's values: an error names the entry, not a union branch.
    if isinstance(value, list):
        return _COLUMN_LIST.validate_python(value)
    return _COLUMN_SCALAR.validate_python(value)


_NULLABLE_LIST = TypeAdapter(list[FiniteNumber | None])


def _control_value(value: Any, handler: Any) -> Any:
    if isinstance(value, list):
        return _NULLABLE_LIST.validate_python(value)
    return _COLUMN_SCALAR.validate_python(value)


def _control_column(description: str) -> Any:
    return NotRequired[
        Annotated[
            list[FiniteNumber | None] | FiniteNumber,
            WrapValidator(_control_value),
            Field(description=description + " A list (null: that aircraft has no such control), "
                  "or one number for every row."),
        ]
    ]  # fmt: skip


def _column(description: str, positive: bool = True) -> Any:
    # The values of a row are checked by drcore (a bad row gets nulls and a row error, the
    # others are answered), so the schema asks only for finite numbers here.
    suffix = " > 0 in every row." if positive else ""
    return NotRequired[
        Annotated[
            list[FiniteNumber] | FiniteNumber,
            WrapValidator(_column_value),
            Field(description=description + suffix + " A list, or one number for every row."),
        ]
    ]


_REQUIRED_COLUMNS = tuple(i.name for i in INPUTS if i.required)


Columns = with_config(
    ConfigDict(
        extra="forbid",
        json_schema_extra={
            "required": list(_REQUIRED_COLUMNS),
            **_exactly_one_of(*_PAIRS, nullable=False),
        },
    )
)(
    TypedDict(  # type: ignore[operator]
        "Columns",
        {
            **{
                i.name: _control_column(_describe(i, columns=True))
                if i.control
                else _column(_describe(i, columns=True), i.domain == "positive")
                for i in INPUTS
            },
            **{
                alias: _column(f"AVL's name for {name}.", positive=False)
                for alias, name in AVL_ALIASES.items()
            },
        },
    )
)
Columns.__doc__ = "Many aircraft as equal-length columns, one per field, derivatives at top level."


_ONE_FORM = {
    "oneOf": [
        {
            "required": ["aircraft"],
            "not": {"anyOf": [{"required": ["columns"]}, {"required": ["units"]}]},
        },
        {"required": ["columns", "units"], "not": {"required": ["aircraft"]}},
    ]
}


@with_config(
    ConfigDict(extra="forbid", use_enum_values=True, json_schema_extra={"allOf": [_ONE_FORM]})
)
class BatchRequest(TypedDict):
    """Many aircraft: either ``aircraft``, a list of aircraft objects answered with one result
    each, in order; or ``columns`` with ``units``, answered in columns. Exactly one of the two.
    """

    aircraft: NotRequired[list[Aircraft]]
    columns: NotRequired[Columns]
    units: NotRequired[
        Annotated[Units, Field(description="Units of the columnar form; required with columns.")]
    ]
    methods: NotRequired[Annotated[Methods, Field(default=tuple(DEFAULT_METHODS))]]
    handling_qualities: NotRequired[
        Annotated[
            HandlingQualitiesRequest,
            Field(description="MIL-F-8785C class and category of every aircraft that does not "
                  "give its own (the columns' Levels: hq_level per method)."),
        ]
    ]  # fmt: skip
    jacobian: NotRequired[
        Annotated[
            SensitivityParameters,
            Field(description="Columnar form only: add d_<quantity>_d_<input> columns to the "
                  "exact and improved answers (SPEC section 9)."),
        ]
    ]  # fmt: skip
    fields: NotRequired[BatchFields]


@with_config(_FORBID)
class _BatchEnvelope(TypedDict):
    # The aircraft stay raw JSON values here, so one bad aircraft cannot fail the others: the
    # route validates each on its own.
    aircraft: NotRequired[list[Any]]
    columns: NotRequired[Columns]
    units: NotRequired[Units]
    methods: NotRequired[Methods]
    handling_qualities: NotRequired[HandlingQualitiesRequest]
    jacobian: NotRequired[SensitivityParameters]
    fields: NotRequired[BatchFields]


@functools.cache
def batch_readers(limit: int) -> tuple[TypeAdapter[Any], TypeAdapter[Any]]:
    """The batch request read two ways, each refusing more than ``limit`` aircraft before
    reading any of them (pydantic checks a list's length before its items, so 500,000 empty
    objects are one ``too_long`` error rather than 3.5 million): with its aircraft left as
    JSON values, each to be read on its own; and with every aircraft read too, in the same
    pass (a batch that passes needs no other reading)."""
    bounded = Field(max_length=limit)

    def limited(name: str, item: Any) -> TypeAdapter[Any]:
        shape = with_config(_FORBID)(
            TypedDict(  # type: ignore[operator]
                name,
                {
                    **_BatchEnvelope.__annotations__,
                    "aircraft": NotRequired[Annotated[list[item], bounded]],
                },
            )
        )
        return TypeAdapter(Annotated[shape, AfterValidator(batch_rules)])

    return limited("BatchEnvelope", Any), limited("BatchRead", Aircraft)


def _whole(value: Any) -> Any:
    # JSON Schema's integer includes 3.0; a boolean stays refused.
    if type(value) is float and value.is_integer():
        return int(value)
    return value


@with_config(_FORBID)
class SweepRange(TypedDict):
    """``num`` evenly spaced values from ``start`` to ``stop``, both included."""

    start: FiniteNumber
    stop: FiniteNumber
    num: Annotated[int, Field(strict=True, ge=1), BeforeValidator(_whole)]


InputName = StrEnum("InputName", {n: n for n in drcore.SWEEP_PARAMETERS})  # type: ignore[misc]
InputName.__doc__ = "An input of the aircraft that can be varied (every one but the controls')."
SweepParameter = InputName

_SWEEP_LIST = TypeAdapter(Annotated[list[FiniteNumber], Field(min_length=1)])
_SWEEP_RANGE = TypeAdapter(SweepRange)


def _sweep_values(value: Any, handler: Any) -> Any:
    # Dispatch on the JSON type instead of trying both branches of the union, so an error names
    # the field of the form that was sent, not a union branch.
    if isinstance(value, dict):
        return _SWEEP_RANGE.validate_python(value)
    return _SWEEP_LIST.validate_python(value)


SweepValues = Annotated[
    Annotated[list[FiniteNumber], Field(min_length=1)] | SweepRange,
    WrapValidator(_sweep_values),
    Field(description="The values of the swept input: a list, or {start, stop, num}."),
]


@with_config(_FORBID)
class SweepRequest(TypedDict):
    """One aircraft with one input swept over a list or range of values."""

    aircraft: Aircraft
    parameter: Annotated[
        SweepParameter, Field(description="The swept input: a derivative name or a field.")
    ]
    values: SweepValues
    methods: NotRequired[Annotated[Methods, Field(default=tuple(DEFAULT_METHODS))]]
    handling_qualities: NotRequired[
        Annotated[HandlingQualitiesRequest, Field(description="MIL-F-8785C class, category.")]
    ]
    fields: NotRequired[Fields]


@with_config(_AIRCRAFT_CONFIG)
class SensitivityRequest(_LevelFree):
    """One aircraft, the inputs to differentiate with respect to, and the methods."""

    parameters: NotRequired[SensitivityParameters]
    methods: NotRequired[SensitivityMethods]  # type: ignore[misc]


@with_config(_AIRCRAFT_CONFIG)
class ModeShapeRequest(_LevelFree):
    """One aircraft and the method whose Dutch-roll eigenvector to draw."""

    method: NotRequired[Annotated[Method, Field(description="Default exact.")]]


@with_config(_FORBID)
class ResponseInitial(TypedDict):
    """The initial disturbance; states not given start at 0."""

    beta_deg: NotRequired[_number("Sideslip (deg).")]
    p_deg_s: NotRequired[_number("Roll rate (deg/s).")]
    r_deg_s: NotRequired[_number("Yaw rate (deg/s).")]
    phi_deg: NotRequired[_number("Bank angle (deg).")]


@with_config(_FORBID)
class ResponseInput(TypedDict):
    """An aileron or rudder input, piecewise constant (deg, s)."""

    control: Annotated[
        Control,
        Field(description="The control deflected: one the aircraft has derivatives of."),
    ]
    shape: Annotated[
        InputShape,
        Field(description="step: amplitude_deg from start_s on; pulse: amplitude_deg for "
              "width_s; doublet: amplitude_deg for width_s, then -amplitude_deg for width_s."),
    ]  # fmt: skip
    amplitude_deg: NotRequired[_number("Deflection (deg), in the sign of the derivatives; "
                                       "default 1.")]  # fmt: skip
    width_s: NotRequired[
        Annotated[
            PositiveNumber,
            Field(le=1e6, description="A pulse's width or a doublet's half (s), default 1; "
                  "not for a step."),
        ]
    ]  # fmt: skip
    start_s: NotRequired[
        Annotated[
            FiniteNumber, Field(ge=0, le=1e6, description="When the input starts (s); default 0.")
        ]
    ]


@with_config(_AIRCRAFT_CONFIG)
class ResponseRequest(_LevelFree):
    """One aircraft, its initial disturbance, an optional control input and the record to
    compute."""

    initial: NotRequired[
        Annotated[ResponseInitial, Field(description="Default {'beta_deg': 1.0}.")]
    ]
    duration_s: NotRequired[
        Annotated[PositiveNumber, Field(le=1e6, description="Record length (s); default 30.")]
    ]
    num: NotRequired[
        Annotated[
            int,
            Field(strict=True, ge=2, le=100001, description="Samples; default 301."),
            BeforeValidator(_whole),
        ]
    ]
    model: NotRequired[
        Annotated[
            LinearModel,
            Field(description="Eq. 1 (exact, default) or the full model with I_xz, C_Y,pbar."),
        ]
    ]
    input: NotRequired[
        Annotated[ResponseInput, Field(description="A control input; default none (free).")]
    ]


TRANSFER_FREQUENCIES_MAX = MAX_FREQUENCIES


TransferOutputs = Annotated[
    list[TransferOutput],
    Field(min_length=1, max_length=4, json_schema_extra={"uniqueItems": True},
          description="Outputs, each once, any of beta (rad), p, r (rad/s), phi (rad); "
          "default all four."),
]  # fmt: skip
"""The transfer functions' outputs, as one aircraft's request and a fleet's ask them."""
TransferModel = Annotated[
    LinearModel,
    Field(description="Eq. 1 (exact, default) or the full model with I_xz, C_Y,pbar."),
]


TransferInputs = Annotated[
    list[Control], Field(min_length=1, max_length=2, json_schema_extra={"uniqueItems": True})
]
"""The transfer functions' inputs; each request states what they default to."""
_INPUTS = "Inputs (rad), each once, any of aileron, rudder; default the controls "


@with_config(_AIRCRAFT_CONFIG)
class TransferFunctionsRequest(Aircraft):
    """One aircraft with the derivatives of a control, and the transfer functions to give."""

    outputs: NotRequired[TransferOutputs]
    inputs: NotRequired[
        Annotated[TransferInputs, Field(description=_INPUTS + "the aircraft has derivatives of.")]
    ]
    model: NotRequired[TransferModel]
    frequencies_rad_s: NotRequired[
        Annotated[
            list[Annotated[PositiveNumber, Field(le=1e12)]],
            Field(min_length=1, max_length=TRANSFER_FREQUENCIES_MAX,
                  description="Where to give the frequency response (rad/s); default 200 "
                  "points log-evenly from the smallest pole's modulus / 100 to the largest's "
                  "* 100."),
        ]
    ]  # fmt: skip


@with_config(_FORBID)
class TransferFunctionsColumnsRequest(TypedDict):
    """A fleet as the columnar batch's ``columns`` (with the control derivatives' columns;
    null where a row has no such control) and ``units``, and the transfer functions to give
    for every row."""

    columns: Columns
    units: Annotated[Units, Field(description="Units of the columns.")]
    outputs: NotRequired[TransferOutputs]
    inputs: NotRequired[
        Annotated[
            TransferInputs,
            Field(description=_INPUTS + "some row has derivatives of. A control no row has is a "
                  "422; a row without it is null in its functions."),
        ]
    ]  # fmt: skip
    model: NotRequired[TransferModel]
