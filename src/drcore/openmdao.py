"""The Dutch roll as an OpenMDAO component (the extra ``pip install 'drcore[openmdao]'``).

:class:`DutchRollComp` is an :class:`openmdao.api.ExplicitComponent` over ``num_nodes`` design
points: its inputs are the aircraft's, named and in units as :data:`drcore.input_table.INPUTS`
gives them, its outputs each method's damping ratio, natural frequency, damping rate and damped
frequency and, with ``handling_qualities``, the margins to a Level of MIL-F-8785C Table VI. Its
partials are drcore's exact sensitivities (SPEC section 9), each node depending only on its own
inputs (a diagonal block per input and output). One kernel call per point of the model gives
the values and the partials together.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import openmdao.api as om
from numpy.typing import NDArray

from drcore.atmosphere import density_gradient
from drcore.errors import InputError
from drcore.input_table import INPUTS, by_name
from drcore.inputs import add_failed_checks, normalize, requirement_row
from drcore.kernel import solve
from drcore.outputs import SENSITIVE, check_methods
from drcore.physics.handling import RQ_INC, RQ_INC_FROM
from drcore.physics.sensitivity import QUANTITIES

__all__ = ["QUANTITY_UNITS", "DutchRollComp", "openmdao_unit"]

QUANTITY_UNITS: dict[str, str | None] = {
    "damping_rate_per_s": "1/s",
    "damped_frequency_rad_s": "rad/s",
    "natural_frequency_rad_s": "rad/s",
    "damping_ratio": None,
}
"""Each output quantity of a method (the report's names) and its OpenMDAO unit."""
MARGINS = ("damping_ratio_margin", "natural_frequency_margin_rad_s")
"""The margins to the chosen Level: zeta minus the damping ratio the Level needs (Table VI's
minimum zeta, or its minimum zeta omega_n over omega_n, whichever is larger; at most 0.7 for
Class III), and omega_n minus the Level's minimum omega_n (rad/s). The Level is met where
both are >= 0."""
_MARGIN_UNITS: dict[str, str | None] = dict(zip(MARGINS, (None, "rad/s"), strict=True))
_PAIR_DEFAULT = {"mass": "mass", "air": "density"}
_SAME = 1e-9
"""Relative closeness at which the required zeta is taken as min zeta omega_n / omega_n (the
branch of the max() that depends on the inputs); at a tie either one-sided slope is right."""


def openmdao_unit(unit: str) -> str | None:
    """An input table unit (``"slug ft^2"``) in OpenMDAO's spelling (``"slug*ft**2"``).

    Examples
    --------
    >>> openmdao_unit("slug ft^2"), openmdao_unit("kg/m^3"), openmdao_unit("")
    ('slug*ft**2', 'kg/m**3', None)
    """
    return unit.replace("^", "**").replace(" ", "*") or None


class DutchRollComp(om.ExplicitComponent):
    """The Dutch roll of ``num_nodes`` aircraft, with analytic partials.

    Options
    -------
    num_nodes : int
        Design points (default 1); every input and output is a vector of this length.
    methods : sequence of str
        ``"exact"`` and/or ``"improved"`` (the methods with sensitivities; default exact).
    handling_qualities : mapping, optional
        MIL-F-8785C ``{"class", "category", "flight_phase"}`` (default an ``aircraft``'s own):
        the outputs then include each method's margins to ``level`` (:data:`MARGINS`).
    level : int
        1, 2 or 3 (default 1): the Level the margins are measured to.
    units : {"si", "imperial"}, optional
        The inputs' unit system (default an ``aircraft``'s, else SI).
    mass_input : {"mass", "weight"}, optional
        Which of the pair is an input (default the one ``aircraft`` gives, else mass).
    air_input : {"density", "altitude"}, optional
        Which of the pair is an input (default the one ``aircraft`` gives, else density).
    gravity : float, optional
        g in the unit system's units (default the aircraft's, else the standard value).
    aircraft : mapping, optional
        An aircraft in the contract's request shape (``drcore.examples()["jet-transport"]``):
        every input's default value, at each node.

    The inputs are the input table's that the methods read: ``wing_area``, ``span``, ``mass`` or
    ``weight``, ``ixx``, ``izz``, ``airspeed``, ``density`` or ``altitude`` and the stability
    derivatives ``CY_beta``, ``CY_rbar``, ``Cl_beta``, ``Cl_pbar``, ``Cl_rbar``, ``Cn_beta``,
    ``Cn_pbar``, ``Cn_rbar`` (``ixz`` and ``CY_pbar`` enter the full model only). The outputs are
    ``<method>:damping_ratio``, ``<method>:natural_frequency_rad_s`` (rad/s),
    ``<method>:damping_rate_per_s`` (1/s) and ``<method>:damped_frequency_rad_s`` (rad/s), and,
    with ``handling_qualities``, ``<method>:damping_ratio_margin`` and
    ``<method>:natural_frequency_margin_rad_s``. A node whose aircraft is invalid, or whose
    Dutch roll is not an oscillation, raises :class:`openmdao.api.AnalysisError` (a driver then
    steps back) naming the node.

    The required zeta's dependence on |phi/beta| (Table VI's increment above omega_n^2
    |phi/beta| = 20 (rad/s)^2) is held at its value in the margin's partial: drcore has no
    sensitivity of the eigenvector.

    Examples
    --------
    >>> import openmdao.api as om
    >>> import drcore
    >>> from drcore.openmdao import DutchRollComp
    >>> prob = om.Problem(reports=False)
    >>> comp = DutchRollComp(aircraft=drcore.examples()["jet-transport"],
    ...                      handling_qualities={"class": "III", "category": "B"})
    >>> _ = prob.model.add_subsystem("dr", comp, promotes=["*"])
    >>> prob.setup()  # doctest: +ELLIPSIS
    <openmdao.core.problem.Problem object at ...>
    >>> prob.run_model()
    >>> round(float(prob.get_val("exact:damping_ratio")[0]), 4)
    0.0863
    """

    def initialize(self) -> None:
        self.options.declare("num_nodes", default=1, types=int, lower=1)
        self.options.declare("methods", default=("exact",), types=(tuple, list, str))
        self.options.declare("handling_qualities", default=None, types=(Mapping, type(None)))
        self.options.declare("level", default=1, values=(1, 2, 3))
        self.options.declare("units", default=None, values=("si", "imperial", None))
        self.options.declare("mass_input", default=None, values=("mass", "weight", None))
        self.options.declare("air_input", default=None, values=("density", "altitude", None))
        self.options.declare("gravity", default=None, types=(float, int, type(None)))
        self.options.declare("aircraft", default=None, types=(Mapping, type(None)))
        self.solves = 0
        """Kernel calls made (each gives a point's values and partials)."""

    def setup(self) -> None:
        opts = self.options
        n = int(opts["num_nodes"])
        methods = check_methods(opts["methods"])
        for m in methods:
            if m not in SENSITIVE:
                raise InputError("methods", "a list of 'exact', 'improved'", repr(m)[:60])
        ac: Mapping[str, Any] = opts["aircraft"] or {}
        derivs: Mapping[str, Any] = ac.get("derivatives", {})
        units = opts["units"] or ac.get("units", "si")
        if units not in ("si", "imperial"):
            raise InputError("aircraft.units", "'si' or 'imperial'", repr(units)[:60])
        mass = opts["mass_input"] or ("weight" if "weight" in ac else _PAIR_DEFAULT["mass"])
        air = opts["air_input"] or ("altitude" if "altitude" in ac else _PAIR_DEFAULT["air"])
        unused = {"mass": "weight", "weight": "mass", "density": "altitude", "altitude": "density"}
        skip = {unused[mass], unused[air], "gravity"}
        self._methods = methods
        self._units = units
        self._gravity = opts["gravity"] if opts["gravity"] is not None else ac.get("gravity")
        self._hq = opts["handling_qualities"] or ac.get("handling_qualities")
        found = requirement_row(self._hq)  # checked here, at setup
        self._row = None if found is None else found[2]
        self._level = int(opts["level"])
        self._names = tuple(
            i.name for i in INPUTS
            if i.name not in skip and set(i.methods) & set(methods)
        )  # fmt: skip
        self._key: bytes | None = None
        self._columns: dict[str, NDArray[np.float64]] = {}
        imperial = units == "imperial"
        for name in self._names:
            given = derivs.get(name, ac.get(name)) if by_name(name).derivative else ac.get(name)
            val = 1.0 if given is None else float(given)
            unit = openmdao_unit(by_name(name).unit(imperial))
            self.add_input(name, val=np.full(n, val), units=unit, desc=by_name(name).label())
        rows = np.arange(n)
        for of in self._outputs_named():
            self.add_output(of, val=np.zeros(n), units=self._unit_of(of))
            self.declare_partials(of, list(self._names), rows=rows, cols=rows)

    def _outputs_named(self) -> list[str]:
        names = [f"{m}:{q}" for m in self._methods for q in QUANTITY_UNITS]
        if self._hq is not None:
            names += [f"{m}:{q}" for m in self._methods for q in MARGINS]
        return names

    @staticmethod
    def _unit_of(output: str) -> str | None:
        q = output.split(":", 1)[1]
        return QUANTITY_UNITS[q] if q in QUANTITY_UNITS else _MARGIN_UNITS[q]

    def _solve(self, inputs: Any) -> dict[str, NDArray[np.float64]]:
        """The kernel's columns at these inputs: solved once for compute and compute_partials."""
        values = {name: np.array(inputs[name], dtype=np.float64) for name in self._names}
        key = b"".join(v.tobytes() for v in values.values())
        if key == self._key:
            return self._columns
        cols: dict[str, Any] = dict(values)
        if self._gravity is not None:
            cols["gravity"] = float(self._gravity)
        params = [_parameter(name) for name in self._names]
        lv = self._level
        wanted = [f"{m}.{q}" for m in self._methods for q in QUANTITIES]
        wanted += [f"{m}.d.{q}.{p}" for m in self._methods for q in QUANTITIES for p in params]
        if self._hq is not None:
            hq = ("damping_ratio", "zeta_omega_n", "natural_frequency")
            wanted += [f"{m}.hq.{q}.min{lv}" for m in self._methods for q in hq]
            wanted += [f"{m}.hq.omega_n2_phi_beta" for m in self._methods]
        batch = normalize(cols, self._units, collect=True, handling_qualities=self._hq,
                          check=False)  # fmt: skip
        sol = solve(batch.raw, batch.given, batch.imperial, self._methods, wanted, hq=batch.hq)
        self.solves += 1
        add_failed_checks(batch, sol.status)
        if batch.errors:
            i = min(batch.errors)
            raise om.AnalysisError(f"{self.pathname} node {i}: {batch.errors[i]}")
        out = {name: np.array(sol.column(name)) for name in wanted}
        for m in self._methods:
            bad = ~np.isfinite(out[f"{m}.damping_ratio"]) | ~np.isfinite(
                out[f"{m}.natural_frequency_rad_s"]
            )
            if bad.any():
                i = int(np.flatnonzero(bad)[0])
                raise om.AnalysisError(
                    f"{self.pathname} node {i}: the {m} Dutch roll is not an oscillation (no "
                    "damping ratio or natural frequency)"
                )
        if "altitude" in self._names:  # d/dh = d/drho drho/dh
            grad = density_gradient(values["altitude"], self._units)
            for m in self._methods:
                for q in QUANTITIES:
                    out[f"{m}.d.{q}.altitude"] = out.pop(f"{m}.d.{q}.density") * grad
        self._key, self._columns = key, out
        return out

    def compute(self, inputs: Any, outputs: Any) -> None:
        out = self._solve(inputs)
        lv = self._level
        for m in self._methods:
            for q in QUANTITIES:
                outputs[f"{m}:{q}"] = out[f"{m}.{q}"]
            if self._hq is not None:
                outputs[f"{m}:damping_ratio_margin"] = (
                    out[f"{m}.damping_ratio"] - out[f"{m}.hq.damping_ratio.min{lv}"]
                )
                outputs[f"{m}:natural_frequency_margin_rad_s"] = (
                    out[f"{m}.natural_frequency_rad_s"] - out[f"{m}.hq.natural_frequency.min{lv}"]
                )

    def compute_partials(self, inputs: Any, partials: Any) -> None:
        out = self._solve(inputs)
        for m in self._methods:
            slope = self._required_zeta_slope(out, m) if self._hq is not None else None
            for name in self._names:
                d = {q: out[f"{m}.d.{q}.{name}"] for q in QUANTITIES}
                for q in QUANTITIES:
                    partials[f"{m}:{q}", name] = d[q]
                if slope is not None:
                    dw = d["natural_frequency_rad_s"]
                    partials[f"{m}:damping_ratio_margin", name] = d["damping_ratio"] - slope * dw
                    partials[f"{m}:natural_frequency_margin_rad_s", name] = dw

    def _required_zeta_slope(self, out: dict[str, NDArray[np.float64]], m: str) -> Any:
        """d(required zeta) / d omega_n at |phi/beta| held: zero where the Level's minimum zeta
        (or Class III's cap) governs; where min zeta omega_n / omega_n does, that quotient's
        slope, with the increment I (omega_n^2 |phi/beta| - 20) in the numerator above 20."""
        lv = self._level
        wn = out[f"{m}.natural_frequency_rad_s"]
        req = out[f"{m}.hq.damping_ratio.min{lv}"]
        zw = out[f"{m}.hq.zeta_omega_n.min{lv}"]
        x = out[f"{m}.hq.omega_n2_phi_beta"]
        on_quotient = np.abs(req * wn - zw) <= _SAME * np.abs(zw)
        assert self._row is not None
        inc = np.where(x > self._row[RQ_INC_FROM], self._row[RQ_INC + lv - 1], 0.0)
        # zeta_req = (zw0 - 20 I) / wn + I |phi/beta| wn, and |phi/beta| = x / wn^2
        slope = (2.0 * inc * x - zw) / (wn * wn)
        return np.where(on_quotient, slope, 0.0)


def _parameter(name: str) -> str:
    """The sensitivity parameter of an input (altitude enters through density)."""
    return "density" if name == "altitude" else name
