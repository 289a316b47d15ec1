"""Request and response shapes of the HTTP contract (API.md), as pydantic-validated types.

Requests are ``TypedDict``s rather than models: validation then yields the plain dict that
``drcore`` takes, with no model instances to build and dump again, several times faster per
aircraft in a batch. Every number is strict (a boolean or a string is not one; an integer is) and
finite, and every object forbids unknown fields. Responses are only described here, for the
OpenAPI document: the routes send drcore's dicts as they are, unvalidated.
"""

from typing import Annotated, Any, Literal, NotRequired

from pydantic import ConfigDict, Field, TypeAdapter, ValidationError, WrapValidator, with_config
from pydantic_core import InitErrorDetails, PydanticCustomError
from typing_extensions import TypedDict

import drcore
from service.config import NAME_MAX_LENGTH

__all__ = [
    "DEFAULT_METHODS",
    "Aircraft",
    "BatchItemError",
    "BatchRequest",
    "BatchResponse",
    "Columns",
    "ColumnsResponse",
    "Complex",
    "ComplexColumn",
    "Components",
    "Derivatives",
    "DutchRollLevel",
    "DutchRollReport",
    "DutchRollRequest",
    "EigenComponent",
    "ErrorVsExact",
    "Example",
    "ExampleList",
    "FreeResponse",
    "HQRequirement",
    "HandlingQualities",
    "HandlingQualitiesRequest",
    "Health",
    "InertiaAxes",
    "ModeResult",
    "ModeShape",
    "ModeShapeRequest",
    "NeutralModes",
    "OtherMode",
    "OtherModes",
    "Phasor",
    "Problem",
    "ProblemError",
    "Ratios",
    "Readiness",
    "ReportWarning",
    "ResponseInitial",
    "ResponseRequest",
    "RollLevel",
    "RollSpiralLevel",
    "SensitivityRequest",
    "SensitivityResult",
    "SpiralLevel",
    "SweepRange",
    "SweepRequest",
    "SweepResult",
    "SweepSeries",
    "SweepWarning",
    "ValidAircraft",
    "ValidBatchEnvelope",
    "ValidDutchRollRequest",
]

DEFAULT_METHODS = drcore.DEFAULT_METHODS
# Spelled out for the JSON schema's enum; a test checks it equals drcore.METHODS.
Method = Literal["exact", "traditional", "improved", "full"]
Units = Literal["imperial", "si"]

_FORBID = ConfigDict(extra="forbid")

FiniteNumber = Annotated[float, Field(strict=True, allow_inf_nan=False)]
PositiveNumber = Annotated[float, Field(strict=True, allow_inf_nan=False, gt=0)]


def _positive(description: str) -> Any:
    return Annotated[PositiveNumber, Field(description=description)]


def _number(description: str) -> Any:
    return Annotated[FiniteNumber, Field(description=description)]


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


_DERIVATIVE_HELP = {
    "CY_beta": "C_Y,beta: side force due to sideslip, 1/rad.",
    "CY_pbar": "C_Y,pbar: side force due to roll rate (full only); default 0.",
    "CY_rbar": "C_Y,rbar: side force due to yaw rate.",
    "Cl_beta": "C_l,beta: rolling moment due to sideslip (dihedral effect), 1/rad.",
    "Cl_pbar": "C_l,pbar: roll damping.",
    "Cl_rbar": "C_l,rbar: rolling moment due to yaw rate.",
    "Cn_beta": "C_n,beta: yawing moment due to sideslip (weathercock stability), 1/rad.",
    "Cn_pbar": "C_n,pbar: yawing moment due to roll rate.",
    "Cn_rbar": "C_n,rbar: yaw damping.",
}


def _derivative(name: str) -> Any:
    return NotRequired[Annotated[FiniteNumber | None, Field(description=_DERIVATIVE_HELP[name])]]


def _alias(name: str) -> Any:
    return NotRequired[Annotated[FiniteNumber, Field(description=f"AVL's name for {name}.")]]


@with_config(_FORBID)
class Derivatives(TypedDict):
    """Lateral stability derivatives: rate derivatives per p b/2V0 and r b/2V0, angles in rad.
    Each by its name or by AVL's (``CYb`` ... ``Cnr``), not both; all but ``CY_pbar`` required."""

    CY_beta: _derivative("CY_beta")
    CY_pbar: _derivative("CY_pbar")
    CY_rbar: _derivative("CY_rbar")
    Cl_beta: _derivative("Cl_beta")
    Cl_pbar: _derivative("Cl_pbar")
    Cl_rbar: _derivative("Cl_rbar")
    Cn_beta: _derivative("Cn_beta")
    Cn_pbar: _derivative("Cn_pbar")
    Cn_rbar: _derivative("Cn_rbar")
    CYb: _alias("CY_beta")
    CYp: _alias("CY_pbar")
    CYr: _alias("CY_rbar")
    Clb: _alias("Cl_beta")
    Clp: _alias("Cl_pbar")
    Clr: _alias("Cl_rbar")
    Cnb: _alias("Cn_beta")
    Cnp: _alias("Cn_pbar")
    Cnr: _alias("Cn_rbar")


DERIVATIVE_NAMES = tuple(_DERIVATIVE_HELP)
AVL_ALIASES = {"CYb": "CY_beta", "CYp": "CY_pbar", "CYr": "CY_rbar", "Clb": "Cl_beta",
               "Clp": "Cl_pbar", "Clr": "Cl_rbar", "Cnb": "Cn_beta", "Cnp": "Cn_pbar",
               "Cnr": "Cn_rbar"}  # fmt: skip
"""AVL's names (a test checks them against drcore's)."""

HQClass = Literal["I", "II-C", "II-L", "III", "IV"]
HQCategory = Literal["A", "B", "C"]
HandlingQualitiesRequest = with_config(_FORBID)(
    TypedDict(
        "HandlingQualitiesRequest",
        {
            "class": Annotated[HQClass, Field(description="MIL-F-8785C airplane class.")],
            "category": Annotated[HQCategory, Field(description="Flight-phase category.")],
            "flight_phase": NotRequired[
                Annotated[
                    Literal["CO", "GA"],
                    Field(description="Category A phase CO or GA (Class IV's zeta 0.4 row)."),
                ]
            ],
        },
    )
)
"""MIL-F-8785C class, category and optional flight phase."""

SensitivityParameter = Literal[
    "CY_beta", "CY_pbar", "CY_rbar", "Cl_beta", "Cl_pbar", "Cl_rbar", "Cn_beta", "Cn_pbar",
    "Cn_rbar", "ixx", "izz", "ixz", "airspeed", "density", "weight", "mass", "wing_area", "span",
]  # fmt: skip
SensitivityParameters = Annotated[
    list[SensitivityParameter],
    Field(min_length=1, description="Inputs to differentiate with respect to; default the nine "
          "derivatives, ixx, izz, airspeed, density."),
]  # fmt: skip
SensitivityMethods = Annotated[
    list[Literal["exact", "improved"]],
    Field(min_length=1, description="exact (left and right eigenvectors) and/or improved "
          "(Eqs. 28-31 differentiated analytically)."),
]  # fmt: skip


_OptionalPositive = PositiveNumber | None


@with_config(_FORBID)
class Aircraft(TypedDict):
    """One aircraft at one flight condition.

    Imperial units: ft, ft^2, lbf, slug, slug ft^2, ft/s, slug/ft^3; SI: m, m^2, N, kg, kg m^2,
    m/s, kg/m^3. Give exactly one of weight and mass, and exactly one of density and altitude.
    """

    name: NotRequired[
        Annotated[
            str | None,
            Field(description="Echoed back in the report.", max_length=NAME_MAX_LENGTH),
        ]
    ]
    units: Annotated[Units, Field(description="Unit system of every dimensional field.")]
    wing_area: _positive("A_w, wing reference area (ft^2 or m^2).")
    span: _positive("b, wing span (ft or m).")
    weight: NotRequired[
        Annotated[_OptionalPositive, Field(description="W (lbf or N); or give mass.")]
    ]
    mass: NotRequired[
        Annotated[_OptionalPositive, Field(description="m (slug or kg); or give weight.")]
    ]
    ixx: _positive("I_xx, rolling moment of inertia (slug ft^2 or kg m^2).")
    izz: _positive("I_zz, yawing moment of inertia (slug ft^2 or kg m^2).")
    ixz: NotRequired[
        Annotated[
            FiniteNumber | None,
            Field(default=0.0, description="I_xz, product of inertia; used by 'full' only."),
        ]
    ]
    airspeed: _positive("V0, true airspeed (ft/s or m/s).")
    density: NotRequired[
        Annotated[_OptionalPositive, Field(description="rho (slug/ft^3 or kg/m^3); or altitude.")]
    ]
    altitude: NotRequired[
        Annotated[
            FiniteNumber | None,
            Field(
                description="Geometric altitude in the 1976 standard atmosphere (ft or m), "
                "-5 km .. 86 km; or give density.",
            ),
        ]
    ]
    gravity: NotRequired[
        Annotated[
            _OptionalPositive,
            Field(description="g; default 32.174 ft/s^2 or 9.80665 m/s^2."),
        ]
    ]
    derivatives: Derivatives
    handling_qualities: NotRequired[
        Annotated[
            HandlingQualitiesRequest | None,
            Field(description="MIL-F-8785C class and category: the report gives the Levels."),
        ]
    ]
    inertia_axes: NotRequired[
        Annotated[
            Literal["stability", "body"] | None,
            Field(description="Axes of ixx, izz, ixz; 'body' with alpha_deg rotates them into "
                  "the stability axes of the derivatives."),
        ]
    ]  # fmt: skip
    alpha_deg: NotRequired[
        Annotated[
            FiniteNumber | None,
            Field(ge=-90, le=90, description="Trim angle of attack (deg), with body axes."),
        ]
    ]


@with_config(_FORBID)
class DutchRollRequest(Aircraft):
    """One aircraft, and the solvers to run on it."""

    methods: NotRequired[Annotated[Methods, Field(default=list(DEFAULT_METHODS))]]


def _custom(loc: tuple[str | int, ...], code: str, message: str, value: Any) -> InitErrorDetails:
    return InitErrorDetails(type=PydanticCustomError(code, message), loc=loc, input=value)


def _exactly_one(
    data: dict[str, Any], a: str, b: str, prefix: tuple[str, ...] = ()
) -> list[InitErrorDetails]:
    has_a, has_b = data.get(a) is not None, data.get(b) is not None
    if has_a != has_b:
        return []
    if has_a:
        message = f"Give exactly one of '{a}' or '{b}', not both."
    else:
        message = f"Give exactly one of '{a}' or '{b}'; neither was given."
    return [_custom((*prefix, key), "exactly_one", message, data.get(key)) for key in (a, b)]


def _check_aircraft(value: Any, handler: Any) -> Any:
    # A wrap validator leaves the JSON schema the TypedDict's own. Raising a ValidationError
    # here lets pydantic place each error at its field, below wherever the aircraft is.
    data = handler(value)
    problems = _exactly_one(data, "weight", "mass") + _exactly_one(data, "density", "altitude")
    derivs = data.get("derivatives", {})
    for alias, name in AVL_ALIASES.items():
        if alias in derivs and derivs.get(name) is not None:
            message = f"Give '{name}' or its AVL alias '{alias}', not both."
            problems.append(_custom(("derivatives", alias), "name_and_alias", message, None))
        elif name != "CY_pbar" and alias not in derivs and derivs.get(name) is None:
            problems.append(InitErrorDetails(type="missing", loc=("derivatives", name),
                                             input=derivs))  # fmt: skip
    if data.get("inertia_axes") == "body" and data.get("alpha_deg") is None:
        message = "Give alpha_deg, the trim angle of attack, with inertia_axes 'body'."
        problems.append(_custom(("alpha_deg",), "missing", message, None))
    elif data.get("alpha_deg") is not None and data.get("inertia_axes") != "body":
        message = "alpha_deg is given only with inertia_axes 'body'."
        problems.append(_custom(("alpha_deg",), "alpha_without_body", message, None))
    hq = data.get("handling_qualities")
    if hq and hq.get("flight_phase") is not None and hq["category"] != "A":
        message = "flight_phase CO and GA are Category A phases."
        problems.append(_custom(("handling_qualities", "flight_phase"), "phase_category",
                                message, None))  # fmt: skip
    if problems:
        raise ValidationError.from_exception_data("Aircraft", problems)
    return data


ValidAircraft = Annotated[Aircraft, WrapValidator(_check_aircraft)]
"""An :class:`Aircraft` with its exactly-one rules checked."""
ValidDutchRollRequest = Annotated[DutchRollRequest, WrapValidator(_check_aircraft)]


def _column(description: str, positive: bool = True) -> Any:
    item = PositiveNumber if positive else FiniteNumber
    return NotRequired[Annotated[list[item], Field(description=description)]]


@with_config(_FORBID)
class Columns(TypedDict):
    """Many aircraft as equal-length columns, one per field, derivatives at top level."""

    wing_area: _column("A_w of each aircraft.")
    span: _column("b.")
    weight: _column("W; or give mass.")
    mass: _column("m; or give weight.")
    ixx: _column("I_xx.")
    izz: _column("I_zz.")
    ixz: _column("I_xz; default 0.", positive=False)
    airspeed: _column("V0.")
    density: _column("rho; or give altitude.")
    altitude: _column("Geometric altitude; or give density.", positive=False)
    gravity: _column("g; default the units' standard gravity.")
    CY_beta: _column("C_Y,beta.", positive=False)
    CY_pbar: _column("C_Y,pbar; default 0.", positive=False)
    CY_rbar: _column("C_Y,rbar.", positive=False)
    Cl_beta: _column("C_l,beta.", positive=False)
    Cl_pbar: _column("C_l,pbar.", positive=False)
    Cl_rbar: _column("C_l,rbar.", positive=False)
    Cn_beta: _column("C_n,beta.", positive=False)
    Cn_pbar: _column("C_n,pbar.", positive=False)
    Cn_rbar: _column("C_n,rbar.", positive=False)
    CYb: _column("AVL's name for CY_beta.", positive=False)
    CYp: _column("AVL's name for CY_pbar.", positive=False)
    CYr: _column("AVL's name for CY_rbar.", positive=False)
    Clb: _column("AVL's name for Cl_beta.", positive=False)
    Clp: _column("AVL's name for Cl_pbar.", positive=False)
    Clr: _column("AVL's name for Cl_rbar.", positive=False)
    Cnb: _column("AVL's name for Cn_beta.", positive=False)
    Cnp: _column("AVL's name for Cn_pbar.", positive=False)
    Cnr: _column("AVL's name for Cn_rbar.", positive=False)


_REQUIRED_COLUMNS = (
    "wing_area",
    "span",
    "ixx",
    "izz",
    "airspeed",
    *(d for d in DERIVATIVE_NAMES if d != "CY_pbar"),
)
_ALIAS_OF = {name: alias for alias, name in AVL_ALIASES.items()}


def _columns_rules(columns: dict[str, list[float]]) -> list[InitErrorDetails]:
    problems = [
        InitErrorDetails(type="missing", loc=("columns", name), input=columns)
        for name in _REQUIRED_COLUMNS
        if name not in columns and _ALIAS_OF.get(name) not in columns
    ]
    for alias, name in AVL_ALIASES.items():
        if alias in columns and name in columns:
            message = f"Give '{name}' or its AVL alias '{alias}', not both."
            problems.append(_custom(("columns", alias), "name_and_alias", message, None))
    problems += _exactly_one(columns, "weight", "mass", ("columns",))
    problems += _exactly_one(columns, "density", "altitude", ("columns",))
    lengths = {len(v) for v in columns.values()}
    if len(lengths) > 1:
        found = ", ".join(str(n) for n in sorted(lengths))
        message = f"Every column must have the same length; got lengths {found}."
        problems.append(_custom(("columns",), "column_lengths", message, None))
    elif lengths == {0}:
        problems.append(_custom(("columns",), "columns_empty", "Give at least one aircraft.", None))
    return problems


@with_config(_FORBID)
class BatchRequest(TypedDict):
    """Many aircraft: either ``aircraft``, a list of aircraft objects answered with one result
    each, in order; or ``columns`` with ``units``, answered in columns. Exactly one of the two.
    """

    aircraft: NotRequired[list[Aircraft]]
    columns: NotRequired[Columns]
    units: NotRequired[
        Annotated[Units, Field(description="Units of the columnar form; required with columns.")]
    ]
    methods: NotRequired[Annotated[Methods, Field(default=list(DEFAULT_METHODS))]]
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


def _batch_rules(value: Any, handler: Any) -> Any:
    data = handler(value)
    problems: list[InitErrorDetails] = []
    if ("aircraft" in data) == ("columns" in data):
        got = "both" if "aircraft" in data else "neither"
        message = f"Give exactly one of 'aircraft' or 'columns'; got {got}."
        problems.append(_custom((), "exactly_one", message, None))
    elif "columns" in data:
        if "units" not in data:
            problems.append(InitErrorDetails(type="missing", loc=("units",), input=data))
        problems += _columns_rules(data["columns"])
    elif "jacobian" in data:
        message = "'jacobian' belongs to the columnar form; use /v1/dutch-roll/sensitivity."
        problems.append(_custom(("jacobian",), "jacobian_columns_only", message, None))
    elif "units" in data:
        message = "'units' belongs to the columnar form; each aircraft gives its own units."
        problems.append(_custom(("units",), "units_per_aircraft", message, data["units"]))
    if problems:
        raise ValidationError.from_exception_data("BatchRequest", problems)
    return data


ValidBatchEnvelope = Annotated[_BatchEnvelope, WrapValidator(_batch_rules)]


@with_config(_FORBID)
class SweepRange(TypedDict):
    """``num`` evenly spaced values from ``start`` to ``stop``, both included."""

    start: FiniteNumber
    stop: FiniteNumber
    num: Annotated[int, Field(strict=True, ge=1)]


SweepParameter = Literal[
    "CY_beta",
    "CY_pbar",
    "CY_rbar",
    "Cl_beta",
    "Cl_pbar",
    "Cl_rbar",
    "Cn_beta",
    "Cn_pbar",
    "Cn_rbar",
    "ixx",
    "izz",
    "ixz",
    "airspeed",
    "density",
    "altitude",
    "wing_area",
    "span",
    "weight",
    "mass",
    "gravity",
]

_SWEEP_LIST = TypeAdapter(Annotated[list[FiniteNumber], Field(min_length=1)])
_SWEEP_RANGE = TypeAdapter(SweepRange)


def _sweep_values(value: Any, handler: Any) -> Any:
    # Dispatch on the JSON type instead of trying both branches of the union, so an error names
    # the field of the form that was sent, not a union branch.
    if isinstance(value, dict):
        return _SWEEP_RANGE.validate_python(value)
    return _SWEEP_LIST.validate_python(value)


SweepValues = Annotated[
    list[FiniteNumber] | SweepRange,
    WrapValidator(_sweep_values),
    Field(description="The values of the swept input: a list, or {start, stop, num}."),
]


@with_config(_FORBID)
class SweepRequest(TypedDict):
    """One aircraft with one input swept over a list or range of values."""

    aircraft: ValidAircraft
    parameter: Annotated[
        SweepParameter, Field(description="The swept input: a derivative name or a field.")
    ]
    values: SweepValues
    methods: NotRequired[Annotated[Methods, Field(default=list(DEFAULT_METHODS))]]
    handling_qualities: NotRequired[
        Annotated[HandlingQualitiesRequest, Field(description="MIL-F-8785C class, category.")]
    ]


@with_config(_FORBID)
class SensitivityRequest(Aircraft):
    """One aircraft, the inputs to differentiate with respect to, and the methods."""

    parameters: NotRequired[SensitivityParameters]
    methods: NotRequired[SensitivityMethods]  # type: ignore[misc]


ValidSensitivityRequest = Annotated[SensitivityRequest, WrapValidator(_check_aircraft)]


@with_config(_FORBID)
class ModeShapeRequest(Aircraft):
    """One aircraft and the method whose Dutch-roll eigenvector to draw."""

    method: NotRequired[Annotated[Method, Field(description="Default exact.")]]


ValidModeShapeRequest = Annotated[ModeShapeRequest, WrapValidator(_check_aircraft)]


@with_config(_FORBID)
class ResponseInitial(TypedDict):
    """The initial disturbance; states not given start at 0."""

    beta_deg: NotRequired[_number("Sideslip (deg).")]
    p_deg_s: NotRequired[_number("Roll rate (deg/s).")]
    r_deg_s: NotRequired[_number("Yaw rate (deg/s).")]
    phi_deg: NotRequired[_number("Bank angle (deg).")]


@with_config(_FORBID)
class ResponseRequest(Aircraft):
    """One aircraft, its initial disturbance and the record to compute."""

    initial: NotRequired[
        Annotated[ResponseInitial, Field(description="Default {'beta_deg': 1.0}.")]
    ]
    duration_s: NotRequired[
        Annotated[PositiveNumber, Field(le=1e6, description="Record length (s); default 30.")]
    ]
    num: NotRequired[
        Annotated[int, Field(strict=True, ge=2, le=100001, description="Samples; default 301.")]
    ]
    model: NotRequired[
        Annotated[
            Literal["exact", "full"],
            Field(description="Eq. 1 (exact, default) or the full model with I_xz, C_Y,pbar."),
        ]
    ]


ValidResponseRequest = Annotated[ResponseRequest, WrapValidator(_check_aircraft)]


# ---------------------------------------------------------------------------------------------
# Responses (documentation only; a test checks them against drcore's report TypedDicts)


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


class ModeResult(TypedDict, total=False):
    """The Dutch-roll mode by one method; quantities that do not exist are null."""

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
    """The roll or spiral mode (or their coupled pair) from the exact solver."""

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


class NeutralModes(TypedDict):
    """The two zero roots of the exact solver, and the states they belong to."""

    eigenvalues: list[Complex]
    states: list[str]


class OtherModes(TypedDict, total=False):
    """The exact (or full) solver's other lateral modes; empty when neither method was run."""

    source: str | None
    roll: OtherMode | None
    spiral: OtherMode | None
    roll_spiral: OtherMode | None
    neutral: NeutralModes


class ReportWarning(TypedDict):
    """A condition the caller should know of, and the methods it concerns."""

    code: str
    message: str
    methods: list[str]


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
    """The evaluation of one aircraft."""

    name: str | None
    units: str
    ratios: Ratios
    roll_damping_ratio: float
    time_scale_s: float
    methods: dict[str, ModeResult]
    other_modes: OtherModes
    warnings: list[ReportWarning]
    handling_qualities: HandlingQualities | None
    inertia_stability_axes: NotRequired[InertiaAxes]


class ProblemError(TypedDict):
    """One bad field: where it is in the request, and what is wrong with it."""

    loc: list[str | int]
    msg: str


class Problem(TypedDict):
    """An RFC 9457 problem, sent as application/problem+json."""

    type: str
    title: str
    status: int
    detail: str
    errors: list[ProblemError]


class BatchItemError(TypedDict):
    """The place of an aircraft that failed validation."""

    error: Problem


class BatchResponse(TypedDict):
    """One result per aircraft, in request order."""

    results: list[DutchRollReport | BatchItemError]


class ComplexColumn(TypedDict):
    """A column of complex numbers as two real columns."""

    re: list[float | None]
    im: list[float | None]


class ColumnsResponse(TypedDict):
    """Per method, per mode-result field, one column; null where a quantity does not exist."""

    columns: dict[str, dict[str, list[float | bool | None] | ComplexColumn]]


class SweepSeries(TypedDict):
    """One method's series, one entry per swept value."""

    eigenvalue: list[Complex | None]
    damping_rate_per_s: list[float | None]
    damped_frequency_rad_s: list[float | None]
    damping_ratio: list[float | None]
    within_validity: list[bool]
    handling_level: NotRequired[list[int | None]]


class SweepWarning(ReportWarning):
    """A warning of a sweep, with the number of points it applies to."""

    points: int


class SweepResult(TypedDict):
    """Each method's eigenvalue series over the swept input."""

    name: str | None
    parameter: str
    values: list[float]
    methods: dict[str, SweepSeries]
    warnings: list[SweepWarning]
    handling_qualities: NotRequired[dict[str, list[int | None]]]


class SensitivityResult(TypedDict):
    """Partial derivatives of each method's Dutch roll: {method: {quantity: {input: d}}}, d in
    the quantity's unit per the input's unit; ``ranking``: the inputs by |d sigma/d x| |x|."""

    name: str | None
    units: str
    parameters: list[str]
    methods: dict[str, dict[str, dict[str, float | None]]]
    ranking: list[str]
    warnings: list[ReportWarning]


class Phasor(TypedDict):
    """One eigenvector component: magnitude and phase (deg), null where none exists."""

    magnitude: float | None
    phase_deg: float | None


class ModeShape(TypedDict):
    """A method's Dutch-roll eigenvector as phasors (the paper's Fig. 1)."""

    method: str
    eigenvalue: Complex | None
    components: dict[str, Phasor]
    warnings: list[ReportWarning]


class FreeResponse(TypedDict):
    """The free response after the initial disturbance: series against t_s."""

    model: str
    initial: dict[str, float]
    t_s: list[float]
    beta_deg: list[float]
    p_deg_s: list[float]
    r_deg_s: list[float]
    phi_deg: list[float]
    psi_deg: list[float]


class Example(TypedDict):
    """A worked example of the paper, ``request`` ready to POST."""

    id: str
    request: Aircraft


class ExampleList(TypedDict):
    """The paper's worked examples."""

    examples: list[Example]


class Health(TypedDict):
    """Liveness."""

    status: Literal["ok"]


class Readiness(TypedDict):
    """Readiness."""

    status: Literal["ready"]
