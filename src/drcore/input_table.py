"""Every input of an aircraft, declared once.

One :class:`Input` per field of the contract's aircraft: its name, AVL's name, its unit in each
system, what is refused (the hard domain), what is plausible (warned, with the source of the
range), its default, its meaning and the methods that use it. The compiled row layout
(:data:`RAW`), the AVL aliases, the service's request and columnar schemas, the sweep and
sensitivity parameter lists, the chart labels, the CLI's help, the docs' input table and the
plausibility warnings (:mod:`drcore.physics.plausibility`) are read from :data:`INPUTS`.

This module imports nothing of drcore: everything else may import it.
"""

from __future__ import annotations

from dataclasses import dataclass

__all__ = [
    "ALL_METHODS",
    "AVL_ALIASES",
    "COMBINATIONS",
    "CONTROLS",
    "CONTROL_OF",
    "DERIVATIVES",
    "INPUTS",
    "PAIRS",
    "PER_DEGREE",
    "PER_DEGREE_ALSO",
    "PLAUSIBLE",
    "RAW",
    "SENSITIVITY",
    "SENSITIVITY_DEFAULT",
    "STABILITY",
    "TOP_FIELDS",
    "UNUSUAL_SIGN",
    "Combination",
    "Input",
    "by_name",
    "document",
    "markdown_table",
]

ALL_METHODS = ("exact", "traditional", "improved", "full")
_FULL = ("full",)

SOURCES = {
    "geometry": (
        "from small UAVs (0.1 m^2, 0.3 m span) to the largest aircraft flown (An-225: 905 m^2, "
        "88 m; Stratolaunch: 117 m span), with a margin"
    ),
    "mass": "from small UAVs (0.5 kg) to the An-225 (640 t), with a margin",
    "inertia": (
        "small UAVs (about 1e-3 kg m^2) to the largest transports (the 747's I_zz is about "
        "5e7 slug ft^2, Nelson App. B), a decade beyond either"
    ),
    "airspeed": "from hand-launched UAVs (3 m/s) to the X-15 (about Mach 6.7 at altitude)",
    "density": (
        "the 1976 standard atmosphere from 30 km (0.018 kg/m^3, the U-2's and SR-71's ceiling "
        "region) to 2 km below sea level or a cold day (1.6 kg/m^3)"
    ),
    "altitude": "below the Dead Sea (-430 m) to 30 km, where aircraft fly",
    "gravity": "Earth's gravity, 9.78 m/s^2 at the equator to 9.83 at the poles, with a margin",
    "control": (
        "several times the control derivatives of published aircraft (Nelson, Flight Stability "
        "and Automatic Control, App. B; Heffley and Jewell, NASA CR-2144: |C_l,da| up to about "
        "0.2, |C_n,dr| up to about 0.15 per radian), per radian of deflection"
    ),
    "derivative": (
        "an order of magnitude beyond the stability derivatives of published aircraft (the "
        "paper's two; Heffley and Jewell, NASA CR-2144; Nelson, Flight Stability and Automatic "
        "Control, App. B), per radian and per unit of p b/2V0, r b/2V0"
    ),
}
"""Where each plausible range comes from (:attr:`Input.source` names one)."""


@dataclass(frozen=True, slots=True)
class Input:
    """One input of an aircraft.

    ``units`` is (imperial, SI). ``domain`` is what is refused: ``"positive"`` (finite, > 0),
    ``"finite"``, or ``"altitude"`` (within the standard atmosphere). ``plausible`` is the range
    of values real aircraft have, (low, high) in imperial and in SI units (None: no range of its
    own, a combination is checked instead); a value outside it is warned of, not refused.
    ``pair``: the other field of an exactly-one choice. ``default``: the value when absent
    (``"units"``: the unit system's standard value); None with no ``pair``: required.
    ``methods``: the methods whose answer depends on it.
    """

    name: str
    symbol: str
    meaning: str
    units: tuple[str, str]
    kind: str
    domain: str = "finite"
    plausible: tuple[tuple[float, float], tuple[float, float]] | None = None
    source: str = ""
    avl: str | None = None
    pair: str | None = None
    default: float | str | None = None
    methods: tuple[str, ...] = ALL_METHODS

    @property
    def required(self) -> bool:
        """Must be given (neither a default nor the other of a pair, nor a control's)."""
        return self.default is None and self.pair is None and not self.control

    @property
    def derivative(self) -> bool:
        """A stability or control derivative: given inside ``derivatives``."""
        return self.kind in ("derivative", "control")

    @property
    def control(self) -> bool:
        """A control derivative: absent means the aircraft has no such control (only the
        control responses, transfer functions and the yaw damper read it)."""
        return self.kind == "control"

    def unit(self, imperial: bool) -> str:
        return self.units[0 if imperial else 1]

    def label(self) -> str:
        """The chart label: symbol and meaning."""
        return f"{self.symbol}, {self.meaning}"


def _d(
    name: str,
    symbol: str,
    meaning: str,
    low: float,
    high: float,
    avl: str,
    default: float | None = None,
    methods: tuple[str, ...] = ALL_METHODS,
) -> Input:
    per = "1/rad" if name.endswith("_beta") else ""
    return Input(
        name, symbol, meaning, (per, per), "derivative", "finite",
        ((low, high), (low, high)), "derivative", avl, None, default, methods,
    )  # fmt: skip


def _c(name: str, symbol: str, meaning: str, low: float, high: float) -> Input:
    return Input(
        name, symbol, meaning, ("1/rad", "1/rad"), "control", "finite",
        ((low, high), (low, high)), "control", None, None, None, (),
    )  # fmt: skip


INPUTS: tuple[Input, ...] = (
    Input("wing_area", "A_w", "wing reference area", ("ft^2", "m^2"), "geometry", "positive",
          ((1.0, 12000.0), (0.1, 1100.0)), "geometry"),
    Input("span", "b", "wing span", ("ft", "m"), "geometry", "positive",
          ((1.0, 450.0), (0.3, 140.0)), "geometry"),
    Input("weight", "W", "weight", ("lbf", "N"), "mass", "positive",
          ((1.0, 2.0e6), (4.0, 9.0e6)), "mass", pair="mass"),
    Input("mass", "m", "mass", ("slug", "kg"), "mass", "positive",
          ((0.03, 6.0e4), (0.4, 9.0e5)), "mass", pair="weight"),
    Input("ixx", "I_xx", "rolling moment of inertia", ("slug ft^2", "kg m^2"), "inertia",
          "positive", ((1e-4, 1e9), (1e-4, 1e9)), "inertia"),
    Input("izz", "I_zz", "yawing moment of inertia", ("slug ft^2", "kg m^2"), "inertia",
          "positive", ((1e-4, 1e9), (1e-4, 1e9)), "inertia"),
    Input("ixz", "I_xz", "product of inertia (I_xx pdot - I_xz rdot = L)", ("slug ft^2", "kg m^2"),
          "inertia", "finite", None, "inertia", default=0.0, methods=_FULL),
    Input("airspeed", "V0", "true airspeed", ("ft/s", "m/s"), "condition", "positive",
          ((10.0, 7000.0), (3.0, 2100.0)), "airspeed"),
    Input("density", "rho", "air density", ("slug/ft^3", "kg/m^3"), "condition", "positive",
          ((3.4e-5, 3.1e-3), (0.018, 1.6)), "density", pair="altitude"),
    Input("altitude", "h", "geometric altitude in the 1976 standard atmosphere", ("ft", "m"),
          "condition", "altitude", ((-1500.0, 100000.0), (-450.0, 30000.0)), "altitude",
          pair="density"),
    Input("gravity", "g", "acceleration of gravity", ("ft/s^2", "m/s^2"), "condition", "positive",
          ((31.5, 32.6), (9.6, 9.95)), "gravity", default="units"),
    _d("CY_beta", "C_Y,beta", "side force due to sideslip", -3.0, 1.0, "CYb"),
    _d("CY_pbar", "C_Y,pbar", "side force due to roll rate", -2.0, 2.0, "CYp", default=0.0,
       methods=_FULL),
    _d("CY_rbar", "C_Y,rbar", "side force due to yaw rate", -2.0, 3.0, "CYr"),
    _d("Cl_beta", "C_l,beta", "rolling moment due to sideslip (dihedral effect)", -2.0, 1.0, "Clb"),
    _d("Cl_pbar", "C_l,pbar", "roll damping", -3.0, 0.5, "Clp"),
    _d("Cl_rbar", "C_l,rbar", "rolling moment due to yaw rate", -1.0, 2.0, "Clr"),
    _d("Cn_beta", "C_n,beta", "yawing moment due to sideslip (weathercock stability)", -1.0, 2.0,
       "Cnb"),
    _d("Cn_pbar", "C_n,pbar", "yawing moment due to roll rate", -1.0, 1.0, "Cnp"),
    _d("Cn_rbar", "C_n,rbar", "yaw damping", -3.0, 0.5, "Cnr"),
    _c("CY_da", "C_Y,da", "side force per radian of aileron", -1.0, 1.0),
    _c("CY_dr", "C_Y,dr", "side force per radian of rudder", -1.5, 1.5),
    _c("Cl_da", "C_l,da", "rolling moment per radian of aileron", -1.0, 1.0),
    _c("Cl_dr", "C_l,dr", "rolling moment per radian of rudder", -0.5, 0.5),
    _c("Cn_da", "C_n,da", "yawing moment per radian of aileron", -0.5, 0.5),
    _c("Cn_dr", "C_n,dr", "yawing moment per radian of rudder", -1.0, 1.0),
)  # fmt: skip
"""Every input, in the order of an input row (:data:`RAW`)."""


@dataclass(frozen=True, slots=True)
class Combination:
    """A quantity formed from several inputs whose plausible range is checked
    (``implausible_combination``): (low, high) in imperial and in SI units."""

    name: str
    meaning: str
    inputs: tuple[str, ...]
    units: tuple[str, str]
    plausible: tuple[tuple[float, float], tuple[float, float]]
    source: str


COMBINATIONS: tuple[Combination, ...] = (
    Combination(
        "mach", "Mach number V0 / a, a the standard atmosphere's speed of sound there",
        ("airspeed", "density", "altitude"), ("", ""), ((0.008, 3.0), (0.008, 3.0)),
        "slower than a hand-launched UAV (3 m/s, Mach 0.009 at sea level) or faster than any "
        "air-breathing aircraft in service (the SR-71's Mach 3.3 aside)",
    ),
    Combination(
        "radius_x", "k_x / b, the rolling radius of gyration sqrt(I_xx / m) over the span",
        ("ixx", "weight", "mass", "span"), ("", ""), ((0.03, 0.5), (0.03, 0.5)),
        "Roskam, Airplane Design Part V: 2 k_x / b is 0.2-0.4 for most classes (k_x 0.1-0.2 b); "
        "wide enough for the paper's jet transport (0.045 b)",
    ),
    Combination(
        "radius_z", "k_z / b, the yawing radius of gyration sqrt(I_zz / m) over the span",
        ("izz", "weight", "mass", "span"), ("", ""), ((0.05, 0.6), (0.05, 0.6)),
        "Roskam, Airplane Design Part V: 2 k_z / b is 0.35-0.55 for most classes",
    ),
    Combination(
        "wing_loading", "wing loading W / A_w", ("weight", "mass", "wing_area"),
        ("lbf/ft^2", "N/m^2"), ((0.3, 250.0), (15.0, 12000.0)),
        "from hang gliders and small UAVs (under 1 lbf/ft^2) to heavy transports (the 747 and "
        "A380 at about 150 lbf/ft^2)",
    ),
    Combination(
        "lift_coefficient", "the lift coefficient of level flight, W / (rho V0^2 A_w / 2)",
        ("weight", "mass", "density", "altitude", "airspeed", "wing_area"), ("", ""),
        ((0.03, 3.0), (0.03, 3.0)),
        "level flight needs C_L from about 0.05 (a fighter fast at low level) to 2.5-3 (flaps "
        "and slats down); outside it a unit of weight, density or airspeed is likely wrong",
    ),
)  # fmt: skip
"""The combinations checked for plausibility, in the order of their warning bits."""

PER_DEGREE = {"CY_beta": 0.03, "Cl_pbar": 0.03}
"""Derivatives no real aircraft has this small per radian (C_Y,beta is -0.1 to -1.5, C_l,pbar
-0.1 to -0.8 in the sources of the derivative ranges): one below it is likely per degree."""
PER_DEGREE_ALSO = {"Cl_beta": 0.006, "Cn_beta": 0.006}
"""Named beside a per-degree warning when also this small (0.3 per radian over 57.3)."""
UNUSUAL_SIGN = {"CY_beta": 1.0, "Cl_pbar": 1.0, "Cn_rbar": 1.0}
"""Derivatives whose sign is negative on every conventional aircraft: the sign (+1) that is
warned of (``unusual_derivative_sign``)."""

RAW = tuple(i.name for i in INPUTS)
"""The input fields, in the order of an input row of the compiled checks and kernel."""
TOP_FIELDS = tuple(i.name for i in INPUTS if not i.derivative)
DERIVATIVES = tuple(i.name for i in INPUTS if i.derivative)
"""The fields inside ``derivatives``: the stability derivatives, then the control ones."""
STABILITY = tuple(i.name for i in INPUTS if i.kind == "derivative")
"""The stability derivatives (the free modes' inputs)."""
CONTROLS = tuple(i.name for i in INPUTS if i.control)
"""The control derivatives, per radian of aileron (``_da``) and rudder (``_dr``) deflection."""
CONTROL_OF = {"aileron": ("CY_da", "Cl_da", "Cn_da"), "rudder": ("CY_dr", "Cl_dr", "Cn_dr")}
"""Each control's derivatives (side force, rolling, yawing moment)."""
AVL_ALIASES = {i.avl: i.name for i in INPUTS if i.avl is not None}
"""AVL's stability-axis names, accepted for the contract's."""
PAIRS = tuple(
    (i.name, i.pair) for k, i in enumerate(INPUTS) if i.pair is not None and RAW.index(i.pair) > k
)
"""The exactly-one choices: (weight, mass), (density, altitude)."""
SENSITIVITY = (*STABILITY, "ixx", "izz", "ixz", "airspeed", "density", "weight", "mass",
               "wing_area", "span")  # fmt: skip
"""The inputs a sensitivity can be taken with respect to, in the order of a Jacobian row (the
others, altitude and gravity, enter through density and the ratios' g only as given)."""
SENSITIVITY_DEFAULT = (*STABILITY, "ixx", "izz", "airspeed", "density")
"""The inputs a sensitivity is taken with respect to when none are named."""
PLAUSIBLE = tuple(i.plausible for i in INPUTS)
"""Each input's plausible range, in :data:`RAW` order (None: none of its own)."""

_BY_NAME = {i.name: i for i in INPUTS}


def by_name(name: str) -> Input:
    """The input called ``name`` (or by its AVL name).

    Examples
    --------
    >>> by_name("Cnr").unit(imperial=True), by_name("density").units
    ('', ('slug/ft^3', 'kg/m^3'))
    """
    return _BY_NAME[AVL_ALIASES.get(name, name)]


def _fmt(x: float) -> str:
    return format(x, "g")


def markdown_table() -> str:
    """The docs' table of inputs (one row each), from :data:`INPUTS`.

    Examples
    --------
    >>> markdown_table().splitlines()[2].startswith("| `wing_area` | A_w, wing reference area |")
    True
    """
    rows = [
        "| input | meaning | AVL | imperial | SI | refused | plausible (imperial; SI) | default "
        "| used by |",
        "|---|---|---|---|---|---|---|---|---|",
    ]
    for i in INPUTS:
        refused = {"positive": "<= 0, non-finite", "finite": "non-finite",
                   "altitude": "outside -5 .. 86 km"}[i.domain]  # fmt: skip
        plausible = (
            "; ".join(f"{_fmt(lo)} .. {_fmt(hi)}" for lo, hi in i.plausible) if i.plausible else "-"
        )
        default = (
            "units' standard"
            if i.default == "units"
            else (f"one of it or `{i.pair}`" if i.pair else ("required" if i.required else "0"))
        )
        methods = "all" if i.methods == ALL_METHODS else ", ".join(i.methods)
        avl = f"`{i.avl}`" if i.avl else ""
        if i.control:
            default, methods = "absent: no such control", "controls"
            avl = f"`{i.name.split('_')[0]}dNN`"
        rows.append(
            f"| `{i.name}` | {i.symbol}, {i.meaning} | {avl} | "
            f"{i.units[0] or '-'} | "
            f"{i.units[1] or '-'} | {refused} | {plausible} | {default} | {methods} |"
        )
    return "\n".join(rows)


def document() -> str:
    """``docs/inputs.md``: the inputs, the checked combinations and the sources of the
    plausible ranges, all from this table (a test holds the file to it;
    ``scripts/write_docs.py`` writes it)."""
    combos = [
        "| combination | of | plausible (imperial; SI) | source |",
        "|---|---|---|---|",
    ]
    for c in COMBINATIONS:
        units = [f" {u}" if u else "" for u in c.units]
        ranges = "; ".join(
            f"{lo:g} .. {hi:g}{u}" for (lo, hi), u in zip(c.plausible, units, strict=True)
        )
        combos.append(f"| {c.meaning} | {', '.join(c.inputs)} | {ranges} | {c.source} |")
    sources = [f"- **{kind}**: {text}." for kind, text in SOURCES.items()]
    per_degree = ", ".join(f"|{n}| < {v:g}" for n, v in PER_DEGREE.items())
    signs = ", ".join(f"{n} > 0" for n in UNUSUAL_SIGN)
    return "\n".join([
        "# The inputs",
        "",
        "Generated from `drcore.input_table` by `scripts/write_docs.py`;",
        "a test fails when this file and the table differ. A value outside its plausible range",
        "is answered, with a warning (`implausible_input`) that names it, the range and, where",
        "the value is plausible in the other unit system, that hint. Rate derivatives are per",
        "unit of p b/2V0 and r b/2V0; the others per radian.",
        "",
        markdown_table(),
        "",
        "## Combinations (`implausible_combination`)",
        "",
        *combos,
        "",
        "## Other checks",
        "",
        f"- `derivative_per_degree`: {per_degree} per radian (every real aircraft has more),"
        " naming also the beta derivatives as small.",
        f"- `unusual_derivative_sign`: {signs}.",
        "- `roll_divergent`, `spiral_divergent`: the exact solver's roll or spiral root is"
        " positive (its time to double quoted).",
        "- `ixz_ignored`, `cy_pbar_ignored`: non-zero, and a method that neglects it"
        " (exact, traditional, improved) reported; `full` keeps both.",
        "",
        "## Sources of the plausible ranges",
        "",
        *sources,
        "",
    ])  # fmt: skip
