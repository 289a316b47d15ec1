"""The report's layout, declared once: every field of a mode result and of the other modes, its
kind, unit, meaning and the methods that carry it.

The dict reports (:mod:`drcore.report.dicts`), the columnar answer
(:mod:`drcore.report.columns`), the TypedDicts of :mod:`drcore.report.types` and the service's
response schemas follow this table (tests hold the last two to it). A leaf's value is the kernel
output of the same dotted path (:data:`drcore.outputs.MODE_OUTPUTS`); a complex leaf is the pair
``path.re``, ``path.im``.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from drcore.input_table import COMBINATIONS, INPUTS, PER_DEGREE, RAW, by_name
from drcore.outputs import APPROXIMATIONS, METHODS, SENSITIVE, WARNING_CODES, jacobian_columns
from drcore.physics import improved, plausibility, traditional
from drcore.physics.modes import STATES
from drcore.physics.sensitivity import PARAMETERS as SENSITIVITY_PARAMETERS
from drcore.physics.sensitivity import QUANTITIES as SENSITIVITY_QUANTITIES

__all__ = [
    "COLUMN_GROUPS",
    "EIGEN_PARTS",
    "HQ_OTHER_MODES",
    "HQ_REQUIREMENTS",
    "JACOBIAN_COLUMNS",
    "METHOD_COLUMNS",
    "MODE_FIELDS",
    "OTHER_MODE_COLUMNS",
    "OTHER_MODE_FIELDS",
    "PLAUSIBILITY_COLUMNS",
    "PLAUSIBILITY_GROUP",
    "PLAUSIBILITY_QUOTED",
    "RATIO_COLUMNS",
    "SINGLE_MODE_FIELDS",
    "WARNING_COLUMNS",
    "Column",
    "Field",
    "field_names",
    "group_columns",
    "jacobian_names",
    "mode_fields",
    "plausibility_warnings",
    "warning_message",
]

EIGEN_PARTS = ("re", "im", "magnitude", "phase_deg")


@dataclass(frozen=True, slots=True)
class Field:
    """One field of a report.

    ``kind`` is ``bool``, ``float``, ``complex``, ``roots`` (the pair as a list),
    ``eigenvector`` (a component per state, each re, im, magnitude and phase) or ``group`` (an
    object of ``children``). ``nullable``: the field can be null (for a group: null where its
    ``null_unless`` output is null or false). ``column``: its name in the columnar answer (None:
    not a column).
    """

    key: str
    kind: str
    unit: str
    meaning: str
    methods: tuple[str, ...] = METHODS
    nullable: bool = True
    children: tuple[Field, ...] = ()
    null_unless: str | None = None
    column: str | None = ""

    @property
    def column_key(self) -> str | None:
        return self.key if self.column == "" else self.column


def _float(key: str, unit: str, meaning: str, **kw: object) -> Field:
    return Field(key, "float", unit, meaning, **kw)  # type: ignore[arg-type]


MODE_FIELDS: tuple[Field, ...] = (
    Field("evaluable", "bool", "", "The method could be evaluated for this aircraft.",
          nullable=False),
    Field("eigenvalue", "complex", "", "Dimensionless upper root (Im >= 0), per unit of "
          "tau = 2 V0 t / b; of two real roots, the one with the larger real part."),
    Field("eigenvalue_per_s", "complex", "1/s", "The root in 1/s: (2 V0 / b) times eigenvalue."),
    Field("roots", "roots", "", "Both roots of the pair, eigenvalue first.", column=None),
    Field("oscillatory", "bool", "", "False when the pair is two real roots."),
    _float("damping_rate_per_s", "1/s", "sigma = -Re(eigenvalue_per_s); positive is damped."),
    _float("damped_frequency_rad_s", "rad/s", "omega_d = Im(eigenvalue_per_s)."),
    _float("natural_frequency_rad_s", "rad/s", "omega_n = |eigenvalue_per_s|."),
    _float("damping_ratio", "", "zeta = sigma / omega_n."),
    _float("period_s", "s", "2 pi / omega_d."),
    _float("time_to_half_s", "s", "ln 2 / sigma, for a damped mode."),
    _float("time_to_double_s", "s", "ln 2 / -sigma, for a divergent mode."),
    Field("eigenvector", "eigenvector", "", "(beta, pbar, rbar, xi, phi, psi), unit 2-norm, "
          "the largest component real and positive, as the paper prints them."),
    _float("phi_beta_ratio", "", "|phi / beta| of the eigenvector."),
    Field("within_validity", "bool", "", "The method's range of validity holds (always for "
          "exact and full).", nullable=False),
    Field("agrees_with_exact", "bool", "", "The approximation's root is within 10% (relative) "
          "of the exact one and its damping has the same sign; the exact root is solved for "
          "this even when exact is not requested. Null when either cannot be evaluated.",
          methods=APPROXIMATIONS),
    Field(
        "error_vs_exact", "group", "", "Relative errors against the exact solver, when it ran.",
        methods=APPROXIMATIONS, null_unless="error_vs_exact.eigenvalue",
        children=(
            _float("eigenvalue", "", "|lambda - lambda_exact| / |lambda_exact|.",
                   column="error_eigenvalue"),
            _float("damping_rate", "", "(sigma - sigma_exact) / |sigma_exact|.",
                   column="error_damping_rate"),
            _float("damped_frequency", "", "(omega_d - omega_d,exact) / |omega_d,exact|.",
                   column="error_damped_frequency"),
        ),
    ),
    Field(
        "components", "group", "", "Phillips' ratios and damping components (Eqs. 29-35).",
        methods=("improved",), null_unless="evaluable",
        children=(
            _float("R_Ds", "", "Dutch-roll stability ratio (Eq. 29).", column="R_Ds"),
            _float("R_Dc", "", "Dutch-roll coupling ratio (Eq. 30).", column="R_Dc"),
            _float("R_Dp", "", "Dutch-roll phase-divergence ratio (Eq. 31).", column="R_Dp"),
            _float("yaw_damping_per_s", "1/s", "-(V0/b)(R_Yb + R_nr) (Eq. 33).",
                   column="yaw_damping_per_s"),
            _float("coupling_damping_per_s", "1/s", "(V0/b) R_Dc (Eq. 35).",
                   column="coupling_damping_per_s"),
            _float("phase_damping_per_s", "1/s", "-(V0/b) R_Dp (Eq. 35).",
                   column="phase_damping_per_s"),
        ),
    ),
)  # fmt: skip
"""The fields of a mode result, in report order."""

SINGLE_MODE_FIELDS: tuple[Field, ...] = (
    _float("eigenvalue", "", "Dimensionless real root."),
    _float("eigenvalue_per_s", "1/s", "The root in 1/s."),
    _float("time_constant_s", "s", "-1 / root, for a convergent mode."),
    _float("time_to_half_s", "s", "ln 2 times the time constant, for a convergent mode."),
    _float("time_to_double_s", "s", "ln 2 / root, for a divergent mode."),
)
"""The fields of the roll or the spiral mode (real roots, reported as complex with Im 0)."""

OTHER_MODE_FIELDS: tuple[Field, ...] = (
    Field("eigenvalue", "complex", "", "Dimensionless upper root of the coupled pair."),
    Field("eigenvalue_per_s", "complex", "1/s", "The root in 1/s."),
    *(f for f in MODE_FIELDS if f.key in (
        "damping_rate_per_s", "damped_frequency_rad_s", "natural_frequency_rad_s",
        "damping_ratio", "period_s", "time_to_half_s", "time_to_double_s",
    )),
)  # fmt: skip
"""The fields of the coupled roll-spiral oscillation, when roll and spiral merge."""


HQ_REQUIREMENTS: tuple[tuple[str, str, str], ...] = (
    (
        "damping_ratio",
        "damping_ratio",
        "The damping ratio; its minimum is the one the Level needs: "
        "max(min zeta, min zeta omega_n / omega_n), at most 0.7 for Class III.",
    ),
    (
        "zeta_omega_n_rad_s",
        "zeta_omega_n",
        "zeta omega_n (rad/s); its minimum includes the "
        "increment for omega_n^2 |phi/beta| > 20 and is folded into the damping-ratio one.",
    ),
    ("natural_frequency_rad_s", "natural_frequency", "omega_n (rad/s)."),
)
"""MIL-F-8785C Table VI's Dutch-roll requirements: (report quantity, kernel output, meaning)."""
HQ_OTHER_MODES: tuple[tuple[str, str, str, str], ...] = (
    ("roll", "time_constant_s", "maximum_s", "Table VII: roll-mode time constant -1/lambda_roll."),
    (
        "spiral",
        "time_to_double_s",
        "minimum_s",
        "Table VIII: spiral time to double amplitude (null, Level 1, when it converges).",
    ),
    (
        "roll_spiral",
        "zeta_omega_n_rad_s",
        "minimum_rad_s",
        "The coupled roll-spiral oscillation's zeta omega_n, when roll and spiral merge.",
    ),
)
"""The exact solver's other modes by MIL-F-8785C: (mode, value key, limit key, meaning)."""


@functools.cache
def mode_fields(method: str) -> tuple[Field, ...]:
    """The fields of ``method``'s mode result."""
    return tuple(f for f in MODE_FIELDS if method in f.methods)


WARNING_COLUMNS = tuple(f"warn_{code}" for code in WARNING_CODES)
"""A boolean column per warning code, in every method's columns."""


def warning_message(code: str, lp: float) -> str:
    """The human sentence for a warning code; ``lp`` is the aircraft's R_l,pbar."""
    a = format(lp, ".4g").lstrip("-")  # |R_l,pbar|, as printed
    if code == "traditional_outside_validity":
        return (
            f"|R_l,pbar| = {a} < {traditional.VALIDITY_LIMIT}: roll is not damped enough "
            "for the sideslip-yaw approximation to hold"
        )
    if code == "improved_outside_validity":
        return (
            f"|R_l,pbar| = {a} < {improved.VALIDITY_LIMIT}: the expansion in 1/R_l,pbar "
            "fails here; the improved damping may even have the wrong sign"
        )
    return _MESSAGES[code]


_MESSAGES = {
    "non_oscillatory": "the Dutch-roll roots are two real roots: the mode does not oscillate",
    "divergent": "the Dutch-roll root has a positive real part: the motion grows",
    "not_evaluable": (
        "the method cannot be evaluated for this aircraft (the improved formulas divide by "
        "R_l,pbar and by R_n,beta + R_Y,beta R_n,rbar); its quantities are null"
    ),
    "roll_spiral_coupled": (
        "the roll and spiral roots have merged into a coupled roll-spiral oscillation"
    ),
    "eigenvector_unavailable": "no eigenvector could be formed for this root",
    "improved_unreliable": (
        "one Newton step on the full lateral quartic would move the improved root by more than "
        "7% of its size: the closed form's assumptions fail here (a check from its own root, "
        "which catches most failures even within |R_l,pbar| >= 0.3)"
    ),
    "approximation_disagrees": (
        "the approximation's root is more than 10% from the exact one, or its damping has the "
        "other sign: do not trust it here"
    ),
}


PLAUSIBILITY_QUOTED = (*plausibility.VALUES, *plausibility.QUOTED)
"""The kernel's ``aircraft.*`` values that the plausibility messages quote, in order."""
_NEGLECTING = ("exact", "traditional", "improved")


def _g(x: float | None) -> str:
    return "not finite" if x is None else format(x, ".4g")


def _other_units(i: int, value: float, imperial: bool) -> str:
    """A hint where ``value`` of input ``i`` is plausible in the other unit system."""
    spec = INPUTS[i]
    if spec.plausible is None or not spec.units[0]:
        return ""
    lo, hi = spec.plausible[1 if imperial else 0]
    if not lo <= value <= hi:
        return ""
    other, units = spec.unit(not imperial), "imperial" if imperial else "si"
    return f": is it in {other}? units is '{units}'"


def plausibility_warnings(
    words: Sequence[float], quoted: Sequence[Any], x: Any, unit: str, methods: Sequence[str]
) -> list[dict[str, Any]]:
    """The plausibility warnings of one aircraft from its words (the kernel's ``aircraft.*``
    outputs in the order of :data:`drcore.physics.plausibility.CODES`), the values it quotes
    (:data:`PLAUSIBILITY_QUOTED`), its input row ``x`` and its unit system ``unit``.

    Each is ``{"code", "message", "methods", "inputs"}``: the message names the value, the
    plausible range and a hint.
    """
    imperial = unit == "imperial"
    system = 0 if imperial else 1
    out: list[dict[str, Any]] = []

    def add(code: str, message: str, inputs: list[str], which: Sequence[str] = ()) -> None:
        out.append({"code": code, "message": message, "methods": list(which), "inputs": inputs})

    w = dict(zip(plausibility.CODES, (int(v or 0) for v in words), strict=True))
    q = dict(zip(PLAUSIBILITY_QUOTED, quoted, strict=True))
    for k in range(len(RAW)):
        if w["implausible_input"] >> k & 1:
            spec, v = INPUTS[k], float(x[k])
            lo, hi = spec.plausible[system] if spec.plausible else (-math.inf, math.inf)
            u = f" {spec.unit(imperial)}" if spec.unit(imperial) else ""
            extra = ""
            if spec.name == "density":
                extra = f" ({_g(q['density_ratio'])} times sea level)"
            add("implausible_input", f"{spec.name} {v:.6g}{u}{extra} is outside the plausible "
                f"{lo:g} .. {hi:g}{u} of real aircraft{_other_units(k, v, imperial)}",
                [spec.name])  # fmt: skip
    for j, c in enumerate(COMBINATIONS):
        if w["implausible_combination"] >> j & 1:
            lo, hi = c.plausible[system]
            u = f" {c.units[system]}" if c.units[system] else ""
            names = [n for n in c.inputs if not math.isnan(float(x[RAW.index(n)]))]
            add("implausible_combination", f"{c.meaning} is {_g(q[c.name])}{u}, outside "
                f"the plausible {lo:g} .. {hi:g}{u}: check the units of "
                f"{', '.join(names)} (units is '{unit}')", names)  # fmt: skip
    if w["derivative_per_degree"]:
        names = [
            n for j, n in enumerate(plausibility.DEGREES) if w["derivative_per_degree"] >> j & 1
        ]
        said = ", ".join(f"{n} = {_g(float(x[RAW.index(n)]))}" for n in names)
        limits = " and ".join(f"|{n}| >= {lim:g}" for n, lim in PER_DEGREE.items())
        add("derivative_per_degree", f"{said}: smaller than on any real aircraft, which have "
            f"{limits} per radian: are they per degree? Derivatives are per radian (57.3 times "
            "the per-degree value)", names)  # fmt: skip
    for j, n in enumerate(plausibility.SIGNED):
        if w["unusual_derivative_sign"] >> j & 1:
            add("unusual_derivative_sign", f"{n} = {_g(float(x[RAW.index(n)]))} > 0: "
                f"{by_name(n).meaning} is negative on conventional aircraft; check its sign",
                [n])  # fmt: skip
    source = ["full"] if "exact" not in methods and "full" in methods else ["exact"]
    if w["roll_divergent"]:
        add("roll_divergent", f"the roll mode diverges: its root is +{_g(q['roll_per_s'])} 1/s "
            f"(time to double {_g(q['roll_time_to_double_s'])} s), an instability beside the "
            "Dutch roll; a roll-damping sign error (Cl_pbar > 0) looks like this", ["Cl_pbar"],
            source)  # fmt: skip
    if w["spiral_divergent"]:
        add("spiral_divergent", f"the spiral mode diverges: time to double "
            f"{_g(q['spiral_time_to_double_s'])} s (common, and acceptable when slow: MIL-F-8785C "
            "Table VIII)", [], source)  # fmt: skip
    neglect = [m for m in methods if m in _NEGLECTING]
    for code, name in (("ixz_ignored", "ixz"), ("cy_pbar_ignored", "CY_pbar")):
        if w[code]:
            spec, v = by_name(name), float(x[RAW.index(name)])
            u = f" {spec.unit(imperial)}" if spec.unit(imperial) else ""
            axes = " (in stability axes)" if name == "ixz" else ""
            add(code, f"{name}{axes} = {v:.6g}{u} is not zero, but {', '.join(neglect)} neglect "
                "it: add 'full' to methods for the full lateral model (SPEC section 5)", [name],
                neglect)  # fmt: skip
    return out


# ---------------------------------------------------------------------------------------------
# The columnar answer: the same fields, one column each, in groups (a method, other_modes,
# ratios). The set of a group's columns depends on the request (methods, fields), never on data.


@dataclass(frozen=True, slots=True)
class Column:
    """One column of the columnar answer.

    ``kind``: ``float``, ``complex`` (the HTTP form splits it into ``re`` and ``im``), ``bool``
    (never null but in a row that could not be evaluated), ``warning`` (a boolean: bit ``bit``
    of ``output``) or ``flag`` (a boolean: ``output``, a word of bits, is not zero).
    ``output``: the kernel output it is read from (:data:`drcore.outputs.OUTPUTS`;
    a complex one is ``output.re``, ``output.im``). ``field``: the report field it belongs to,
    which ``fields=`` selects it by (as do its own name and its group's).
    """

    name: str
    kind: str
    unit: str
    meaning: str
    output: str
    field: str
    bit: int = -1

    @property
    def description(self) -> str:
        """The column's description in the OpenAPI document."""
        unit = f" [{self.unit}]" if self.unit else ""
        kind = {"complex": "Complex (re, im columns). ", "warning": "Boolean. ",
                "flag": "Boolean. "}.get(self.kind, "")  # fmt: skip
        return f"{kind}{self.meaning}{unit}"


def _method_columns(method: str) -> tuple[Column, ...]:
    out: list[Column] = []

    def walk(f: Field, prefix: str, top: str) -> None:
        path = prefix + f.key
        if f.kind == "group":
            for c in f.children:
                walk(c, path + ".", top)
        elif f.kind == "eigenvector":
            for s in STATES:
                meaning = f"Component {s} of the eigenvector (normalized as the report's)."
                out.append(Column(f"eigenvector_{s}", "complex", "", meaning, f"{path}.{s}", top))
        elif f.kind == "roots":
            meaning = "The pair's other root (dimensionless); the eigenvalue is the first."
            out.append(Column("other_root", "complex", "", meaning, f"{prefix}other_root", top))
        elif f.column_key is not None:
            meaning = f.meaning
            if prefix.endswith("error_vs_exact."):
                meaning = f"Relative error against exact: {f.meaning} Null without exact."
            kind = "bool" if f.kind == "bool" else f.kind
            out.append(Column(f.column_key, kind, f.unit, meaning, path, top))

    for f in mode_fields(method):
        walk(f, f"{method}.", f.key)
    for j, code in enumerate(WARNING_CODES):
        meaning = f"Warning {code!r} applies to this method at this row."
        out.append(Column(f"warn_{code}", "warning", "", meaning, f"{method}.warnings", "warnings",
                          j))  # fmt: skip
    return tuple(out)


METHOD_COLUMNS: dict[str, tuple[Column, ...]] = {m: _method_columns(m) for m in METHODS}
"""Each method's columns, in order: its mode-result fields, then a ``warn_<code>`` per code."""


def _other_columns() -> tuple[Column, ...]:
    out = [
        Column("coupled", "bool", "", "Roll and spiral have merged into a coupled oscillation "
               "(roll_spiral_*); roll_* and spiral_* are then null.", "other.coupled", "coupled"),
    ]  # fmt: skip
    for mode in ("roll", "spiral"):
        for f in SINGLE_MODE_FIELDS:
            out.append(Column(f"{mode}_{f.key}", "float", f.unit, f"The {mode} mode: {f.meaning}",
                              f"other.{mode}.{f.key}", mode))  # fmt: skip
    for f in OTHER_MODE_FIELDS:
        out.append(Column(f"roll_spiral_{f.key}", f.kind, f.unit, f"The coupled roll-spiral "
                          f"oscillation: {f.meaning}", f"other.roll_spiral.{f.key}",
                          "roll_spiral"))  # fmt: skip
    return tuple(out)


OTHER_MODE_COLUMNS = _other_columns()
"""The other modes' columns (with exact or full among the methods), group ``other_modes``."""

_RATIO_MEANINGS = {
    "R_Y_beta": "R_Y,beta (Eq. 4): side force due to sideslip.",
    "R_Y_pbar": "R_Y,pbar: side force due to roll rate.",
    "R_Y_rbar": "R_Y,rbar: side force due to yaw rate.",
    "R_gy": "R_gy: the gravity ratio.",
    "R_l_beta": "R_l,beta: rolling moment due to sideslip.",
    "R_l_pbar": "R_l,pbar: the roll damping ratio (the report's roll_damping_ratio).",
    "R_l_rbar": "R_l,rbar: rolling moment due to yaw rate.",
    "R_n_beta": "R_n,beta: yawing moment due to sideslip.",
    "R_n_pbar": "R_n,pbar: yawing moment due to roll rate.",
    "R_n_rbar": "R_n,rbar: yawing moment due to yaw rate.",
}
RATIO_COLUMNS: tuple[Column, ...] = (
    *(Column(k, "float", "", m, f"ratios.{k}", k) for k, m in _RATIO_MEANINGS.items()),
    Column("time_scale_s", "float", "s", "b / (2 V0): seconds per unit of dimensionless time.",
           "ratios.time_scale_s", "time_scale_s"),
)  # fmt: skip
"""The dimensionless ratios of Eq. 4 and the time scale, group ``ratios``."""

PLAUSIBILITY_GROUP = "plausibility"
PLAUSIBILITY_COLUMNS: tuple[Column, ...] = (
    *(Column("mach_number" if c.name == "mach" else c.name, "float",
             "lbf/ft^2 or N/m^2" if c.name == "wing_loading" else "", c.meaning[0].upper() +
             c.meaning[1:] + ".", f"aircraft.{c.name}", "mach_number" if c.name == "mach"
             else c.name) for c in COMBINATIONS),
    *(Column(f"warn_{code}", "flag", "", f"Warning {code!r} applies to this aircraft.",
             f"aircraft.{code}", "warnings") for code in plausibility.CODES),
)  # fmt: skip
"""The aircraft's plausibility (:mod:`drcore.physics.plausibility`), group ``plausibility``:
the checked combinations' values and a boolean per plausibility warning."""

COLUMN_GROUPS = ("other_modes", "ratios", PLAUSIBILITY_GROUP)
"""The groups of the columnar answer beside the methods."""

HQ_LEVEL_COLUMN = "hq_level"
"""A method's Dutch-roll Level column (by the requirement set), with ``handling_qualities``."""
HQ_GROUP = "handling_qualities"
HQ_COLUMNS: tuple[Column, ...] = tuple(
    Column(f"{mode}_level", "float", "", f"Level of the {text} by the requirement set (1, "
           "2, 3; null where Level 3 is not met or the mode does not exist).",
           f"other.hq.{mode}.level", HQ_GROUP)
    for mode, text in (("roll", "roll-mode time constant (Table VII)"),
                       ("spiral", "spiral time to double (Table VIII)"),
                       ("roll_spiral", "coupled roll-spiral oscillation"))
)  # fmt: skip
"""The group of the exact solver's other-mode Levels, with ``handling_qualities``."""


def hq_level_column(method: str) -> Column:
    """``method``'s Dutch-roll Level column."""
    return Column(HQ_LEVEL_COLUMN, "float", "", "Level of the Dutch roll by the requirement set "
                  "(Table VI: 1, 2, 3; null where Level 3 is not met).", f"{method}.hq.level",
                  HQ_GROUP)  # fmt: skip


def group_columns(group: str) -> tuple[Column, ...]:
    """The columns of a group: a method's name, ``other_modes`` or ``ratios``."""
    if group == "other_modes":
        return OTHER_MODE_COLUMNS
    if group == "ratios":
        return RATIO_COLUMNS
    if group == PLAUSIBILITY_GROUP:
        return PLAUSIBILITY_COLUMNS
    return METHOD_COLUMNS[group]


def field_names() -> tuple[str, ...]:
    """Every name ``fields`` accepts: a report field, a column's name or a group's."""
    names: dict[str, None] = {}
    for group in (*METHODS, *COLUMN_GROUPS):
        if group not in METHODS:
            names[group] = None
        for c in group_columns(group):
            names[c.field] = None
            names[c.name] = None
    for c in (*HQ_COLUMNS, hq_level_column(METHODS[0])):
        names[c.field] = names[c.name] = None
    return tuple(names)


def _jacobian_column(method: str, quantity: str, parameter: str) -> Column:
    field = next(f for f in MODE_FIELDS if f.key == quantity)
    spec = by_name(parameter)
    per = spec.units[0] if spec.units[0] == spec.units[1] else " or ".join(spec.units)
    per = f"({per})" if " or " in per else per
    unit = f"{field.unit or '1'} per {per}" if per else field.unit
    name = jacobian_columns(quantity, parameter)
    symbol = field.meaning.split(" = ")[0]  # sigma, omega_d, omega_n, zeta
    meaning = (f"With `jacobian` listing {parameter}: d {symbol} / d {spec.symbol}, the "
               "method's partial derivative (SPEC section 9).")  # fmt: skip
    return Column(name, "float", unit, meaning, f"{method}.d.{quantity}.{parameter}", name)


JACOBIAN_COLUMNS: dict[str, tuple[Column, ...]] = {
    m: tuple(
        _jacobian_column(m, q, p) for q in SENSITIVITY_QUANTITIES for p in SENSITIVITY_PARAMETERS
    )
    for m in SENSITIVE
}
"""The columns the columnar answer's ``jacobian`` adds to each method that has sensitivities
(exact, improved): ``d_<quantity>_d_<input>`` for each quantity and each input it lists, in
this order; ``fields`` selects one by its name (its field is its name)."""


def jacobian_names() -> tuple[str, ...]:
    """Every ``d_<quantity>_d_<input>`` column name, which ``fields`` also accepts in the
    columnar form when ``jacobian`` lists the input.

    Examples
    --------
    >>> names = jacobian_names()
    >>> len(names), names[0], "d_damping_ratio_d_Cn_rbar" in names
    (72, 'd_damping_rate_per_s_d_CY_beta', True)
    """
    return tuple(c.name for c in JACOBIAN_COLUMNS[SENSITIVE[0]])
