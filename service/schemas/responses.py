"""The responses of the HTTP contract, described for the OpenAPI document only: the routes
send drcore's reports as they are, unvalidated (a test holds these to drcore's report types)."""

from collections.abc import Iterable
from typing import Annotated, Any, Literal, NotRequired

from pydantic import (
    Field,
)
from typing_extensions import TypedDict

import drcore
import drcore.input_table
from drcore.physics.plausibility import CODES as PLAUSIBILITY_CODES
from drcore.physics.sensitivity import PARAMETERS as SENSITIVITY_PARAMETERS
from drcore.physics.sensitivity import QUANTITIES as SENSITIVITY_QUANTITIES
from drcore.report.table import (
    HQ_COLUMNS,
    JACOBIAN_COLUMNS,
    METHOD_COLUMNS,
    OTHER_MODE_COLUMNS,
    PLAUSIBILITY_COLUMNS,
    RATIO_COLUMNS,
    Column,
    hq_level_column,
)
from drcore.report.types import (
    Complex,
    Components,
    DutchRollLevel,
    EigenComponent,
    ErrorVsExact,
    InertiaAxes,
    ModeResult,
    OtherModes,
    Ratios,
)
from drcore.report.types import HandlingQualities as _DrcoreHandlingQualities
from service.schemas.requests import Aircraft, Control, InputShape, LinearModel, TransferOutput

# ---------------------------------------------------------------------------------------------
# Responses (documentation only; a test checks them against drcore's report TypedDicts)


_WARNING_CODES = (
    "The warning's code: a method's ("
    + ", ".join(f"`{c}`" for c in drcore.WARNING_CODES)
    + ") or the aircraft's plausibility ("
    + ", ".join(f"`{c}`" for c in PLAUSIBILITY_CODES)
    + ")."
)


class ReportWarning(TypedDict):
    """A condition the caller should know of, and the methods it concerns; a plausibility
    warning (codes `implausible_input` ... `cy_pbar_ignored`) also names the inputs."""

    code: Annotated[str, Field(description=_WARNING_CODES)]
    message: str
    methods: list[str]
    inputs: NotRequired[
        Annotated[list[str], Field(description="The inputs a plausibility warning concerns.")]
    ]


def _per_method(name: str, value: Any, doc: str, methods: Iterable[str] = drcore.METHODS) -> Any:
    """An object with a property per method, each optional (the methods asked for are sent):
    a generator makes a typed field of each, where a map of any key gives it an untyped one."""
    shape = TypedDict(name, {m: NotRequired[value] for m in methods})  # type: ignore[misc]
    shape.__doc__ = doc
    return shape


MethodResults = _per_method(
    "MethodResults", ModeResult, "Each requested method's Dutch-roll mode result."
)
DutchRollLevels = _per_method(
    "DutchRollLevels", DutchRollLevel, "Each requested method's Dutch-roll Level."
)
# drcore's HandlingQualities, with the Dutch roll's Levels by named method.
HandlingQualities = TypedDict(  # type: ignore[misc]
    "HandlingQualities",
    {**_DrcoreHandlingQualities.__annotations__, "dutch_roll": DutchRollLevels},
)
HandlingQualities.__doc__ = _DrcoreHandlingQualities.__doc__


class DutchRollReport(TypedDict):
    """The evaluation of one aircraft."""

    name: str | None
    units: str
    ratios: Ratios
    roll_damping_ratio: float
    time_scale_s: float
    methods: MethodResults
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
    errors_not_listed: NotRequired[
        Annotated[int, Field(description="How many more errors were found than `errors` lists "
                             "(it lists the first 50).")]
    ]  # fmt: skip


class BatchItemError(TypedDict):
    """The place of an aircraft that failed validation."""

    error: Problem


class PartialModeResult(TypedDict, total=False):
    """A mode result narrowed by the request's ``fields``: the fields of :class:`ModeResult`
    that were asked for."""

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


PartialMethodResults = _per_method(
    "PartialMethodResults",
    PartialModeResult,
    "Each requested method's mode result, narrowed to the fields asked for.",
)


class PartialReport(TypedDict):
    """A report narrowed by the request's ``fields``: ``name``, ``units`` and ``methods``
    always, the other fields of :class:`DutchRollReport` when asked for."""

    name: str | None
    units: str
    ratios: NotRequired[Ratios]
    roll_damping_ratio: NotRequired[float]
    time_scale_s: NotRequired[float]
    methods: PartialMethodResults
    other_modes: NotRequired[OtherModes]
    warnings: NotRequired[list[ReportWarning]]


class BatchResponse(TypedDict):
    """One result per aircraft, in request order: a report (narrowed to ``fields`` when they
    were given), or the problem of an aircraft that failed validation."""

    results: list[DutchRollReport | PartialReport | BatchItemError]


class ComplexColumn(TypedDict):
    """A column of complex numbers as two real columns."""

    re: list[float | None]
    im: list[float | None]


LEVEL_COLUMNS = frozenset(
    (*(c.name for c in HQ_COLUMNS), *(hq_level_column(m).name for m in drcore.METHODS))
)
"""The columns of MIL-F-8785C Levels: integers (1, 2, 3) or null, as in the reports."""


def _column_type(c: Column, series: bool = False) -> Any:
    if c.kind == "complex":
        tp: Any = list[Complex | None] if series else ComplexColumn
    elif c.kind in ("bool", "warning", "flag"):
        tp = list[bool | None]
    elif c.name in LEVEL_COLUMNS:
        tp = list[int | None]
    else:
        tp = list[float | None]
    return NotRequired[Annotated[tp, Field(description=c.description)]]


def _group_type(name: str, cols: Iterable[Column], doc: str, series: bool = False) -> Any:
    unique = {c.name: c for c in cols}
    tp = TypedDict(name, {k: _column_type(c, series) for k, c in unique.items()})  # type: ignore[operator]
    tp.__doc__ = doc
    return tp


_METHOD_DOC = (
    "{method}'s columns, one entry per row; without `fields`, every one of them, whatever the "
    "data (a `warn_<code>` column per warning code). Null where the quantity does not exist, "
    "and in every column of a row listed in `row_errors`."
)
_JACOBIAN_DOC = (
    " With `jacobian`, also d_<quantity>_d_<input> for the damping rate, the damped and "
    "natural frequencies and the damping ratio by each input it lists (SPEC section 9), "
    "those `fields` names when it names any."
)
ExactColumns = _group_type(
    "ExactColumns",
    (*METHOD_COLUMNS["exact"], hq_level_column("exact"), *JACOBIAN_COLUMNS["exact"]),
    _METHOD_DOC.format(method="exact") + _JACOBIAN_DOC,
)
TraditionalColumns = _group_type(
    "TraditionalColumns",
    (*METHOD_COLUMNS["traditional"], hq_level_column("traditional")),
    _METHOD_DOC.format(method="traditional"),
)
ImprovedColumns = _group_type(
    "ImprovedColumns",
    (*METHOD_COLUMNS["improved"], hq_level_column("improved"), *JACOBIAN_COLUMNS["improved"]),
    _METHOD_DOC.format(method="improved") + _JACOBIAN_DOC,
)
FullColumns = _group_type(
    "FullColumns",
    (*METHOD_COLUMNS["full"], hq_level_column("full")),
    _METHOD_DOC.format(method="full"),
)
OtherModeColumns = _group_type(
    "OtherModeColumns",
    OTHER_MODE_COLUMNS,
    "The other lateral modes (from exact, else full), a column per quantity: roll_*, spiral_* "
    "(null where they have merged) and roll_spiral_* (null where they have not).",
)
RatioColumns = _group_type(
    "RatioColumns", RATIO_COLUMNS, "The dimensionless ratios of Eq. 4 and the time scale."
)
PlausibilityColumns = _group_type(
    "PlausibilityColumns",
    PLAUSIBILITY_COLUMNS,
    "The aircraft's plausibility: the checked combinations (Mach number, radii of gyration "
    "over the span, wing loading, lift coefficient) and a `warn_<code>` column per "
    "plausibility warning.",
)


class MethodColumns(TypedDict, total=False):
    """Per requested method, its columns."""

    exact: ExactColumns
    traditional: TraditionalColumns
    improved: ImprovedColumns
    full: FullColumns


class RowError(TypedDict):
    """A row of the columns that could not be evaluated: its index, the bad field's place in
    the request and the message. The row's entries in every column are null."""

    row: int
    loc: list[str | int]
    msg: str


HandlingQualityColumns = _group_type(
    "HandlingQualityColumns",
    HQ_COLUMNS,
    "With `handling_qualities`: the exact solver's other modes' MIL-F-8785C Levels.",
)


class ColumnsResponse(TypedDict):
    """The columnar answer: per method, per mode-result field, one column (null where a
    quantity does not exist); the other modes and the ratios as columns too (each group
    present when a requested field is in it: without `fields`, always, `other_modes` with exact
    or full); and the rows that could not be evaluated."""

    columns: MethodColumns
    other_modes: NotRequired[OtherModeColumns]
    ratios: NotRequired[RatioColumns]
    plausibility: NotRequired[PlausibilityColumns]
    handling_qualities: NotRequired[HandlingQualityColumns]
    row_errors: list[RowError]


_SERIES_COLUMNS = [
    *(c for m in drcore.METHODS for c in METHOD_COLUMNS[m]
      if c.field not in ("eigenvector", "warnings")),
    Column("handling_level", "float", "", "With `handling_qualities`: the MIL-F-8785C Level of "
           "the Dutch roll (1, 2, 3; null where Level 3 is not met).", "", "handling_qualities"),
]  # fmt: skip
SweepSeries = _group_type(
    "SweepSeries",
    _SERIES_COLUMNS,
    "One method's series, one entry per swept value, null where a point has no such "
    "quantity; without `fields`, every scalar of the mode result the method has.",
    series=True,
)
SweepOtherModes = _group_type(
    "SweepOtherModes", OTHER_MODE_COLUMNS, "The other modes' series.", series=True
)
SweepRatios = _group_type("SweepRatios", RATIO_COLUMNS, "The ratios' series.", series=True)
SweepPlausibility = _group_type(
    "SweepPlausibility",
    [c for c in PLAUSIBILITY_COLUMNS if c.kind != "flag"],
    "The checked combinations' series.",
    series=True,
)


class SweepWarning(ReportWarning):
    """A warning of a sweep, with the number of points it applies to."""

    points: int


SweepMethodSeries = _per_method(
    "SweepMethodSeries", SweepSeries, "Each requested method's series over the swept input."
)


SweepLevels = TypedDict(  # type: ignore[misc]
    "SweepLevels", {c.name: NotRequired[list[int | None]] for c in HQ_COLUMNS}
)
SweepLevels.__doc__ = (
    "With `handling_qualities`: the exact solver's other modes' MIL-F-8785C Levels at each "
    "point (1, 2, 3; null where Level 3 is not met or the mode does not exist), those that "
    "`fields` asks for."
)


class SweepResult(TypedDict):
    """Each method's series over the swept input."""

    name: str | None
    parameter: str
    values: list[float]
    methods: SweepMethodSeries
    other_modes: NotRequired[SweepOtherModes]
    ratios: NotRequired[SweepRatios]
    plausibility: NotRequired[SweepPlausibility]
    warnings: list[SweepWarning]
    handling_qualities: NotRequired[SweepLevels]


SensitivityByInput = TypedDict(  # type: ignore[misc]
    "SensitivityByInput",
    {p: NotRequired[float | None] for p in SENSITIVITY_PARAMETERS},
)
SensitivityByInput.__doc__ = "A quantity's partial derivative by each input asked for."
SensitivityQuantities = TypedDict(  # type: ignore[misc]
    "SensitivityQuantities",
    {q: SensitivityByInput for q in SENSITIVITY_QUANTITIES},
)
SensitivityQuantities.__doc__ = "Each Dutch-roll quantity's partial derivatives."
SensitivityMethodResults = _per_method(
    "SensitivityMethodResults",
    SensitivityQuantities,
    "Each requested method's partial derivatives.",
    ("exact", "improved"),
)


class SensitivityResult(TypedDict):
    """Partial derivatives of each method's Dutch roll: {method: {quantity: {input: d}}}, d in
    the quantity's unit per the input's unit; ``ranking``: the inputs by |d sigma/d x| |x|."""

    name: str | None
    units: str
    parameters: list[str]
    methods: SensitivityMethodResults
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


class ResponseInputEcho(TypedDict):
    """The control input as computed (defaults filled in; width_s null for a step)."""

    control: Control
    shape: InputShape
    amplitude_deg: float
    width_s: float | None
    start_s: float


class FreeResponse(TypedDict):
    """The response after the initial disturbance, forced by the control input if one was
    given: series against t_s (the input's, aileron_deg or rudder_deg, right-continuous)."""

    model: str
    initial: dict[str, float]
    t_s: list[float]
    beta_deg: list[float]
    p_deg_s: list[float]
    r_deg_s: list[float]
    phi_deg: list[float]
    psi_deg: list[float]
    input: NotRequired[ResponseInputEcho]
    aileron_deg: NotRequired[list[float]]
    rudder_deg: NotRequired[list[float]]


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


class TransferFunction(TypedDict):
    """One output over one input: G(s), s in 1/s, in rad or rad/s per rad of deflection."""

    output: TransferOutput
    input: Control
    numerator: list[float | None]
    denominator: list[float | None]
    poles: list[Complex | None]
    zeros: list[Complex | None]
    gain: float | None
    magnitude_db: list[float | None]
    phase_deg: list[float | None]


class TransferFunctions(TypedDict):
    """The transfer functions (coefficients highest power of s first; the numerator without
    leading zeros), with the frequency response at ``frequencies_rad_s``."""

    model: LinearModel
    frequencies_rad_s: list[float]
    functions: list[TransferFunction]


class ComplexRows(TypedDict):
    """Rows of complex numbers as two real arrays, one row per aircraft."""

    re: list[list[float | None]]
    im: list[list[float | None]]


class TransferFunctionColumns(TypedDict):
    """One output over one input for every row: G(s), s in 1/s, in rad or rad/s per rad of
    deflection; null where a row has no such control or could not be evaluated."""

    output: TransferOutput
    input: Control
    numerator: Annotated[
        list[list[float | None]],
        Field(description="Per row the coefficients of s^3 .. s^0 (leading zeros kept where "
              "the degree is lower)."),
    ]  # fmt: skip
    denominator: Annotated[
        list[list[float | None]], Field(description="Per row the coefficients of s^4 .. s^0.")
    ]
    poles: Annotated[ComplexRows, Field(description="Per row the 4 poles (1/s), by modulus.")]
    zeros: Annotated[
        ComplexRows,
        Field(description="Per row 3 entries (1/s): the zeros by modulus, null past the "
              "numerator's degree."),
    ]  # fmt: skip
    gain: Annotated[
        list[float | None],
        Field(description="Per row the numerator's leading coefficient (tf2zpk's k)."),
    ]


class TransferFunctionsColumnsResult(TypedDict):
    """A fleet's transfer functions, each as arrays with one entry per row; and the rows that
    could not be evaluated (null throughout), each with its error."""

    model: LinearModel
    functions: list[TransferFunctionColumns]
    row_errors: list[RowError]
