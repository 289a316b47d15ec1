"""Report dicts from the kernel's solution, laid out by :mod:`drcore.report.table`.

For each combination of methods the table is turned once into the source of a function that
builds one report from one row of the solution (``v``, the row's outputs as Python floats, None
where a quantity does not exist), as :mod:`dataclasses` writes its ``__init__``: the per-row work
is then only the dict literals, with no walk over the table per aircraft.
"""

from __future__ import annotations

import ast
import functools
import gc
from collections.abc import Callable, Sequence
from typing import Any

import numpy as np
from numpy.typing import NDArray

from drcore.kernel import Solution
from drcore.outputs import OUTPUTS, WARNING_CODES, Plan
from drcore.physics import plausibility
from drcore.physics.handling import CATEGORIES, CLASSES, PHASES
from drcore.physics.modes import STATES
from drcore.physics.ratios import RATIO_NAMES
from drcore.report import encoded
from drcore.report.columns import by_identity
from drcore.report.table import (
    EIGEN_PARTS,
    HQ_OTHER_MODES,
    HQ_REQUIREMENTS,
    OTHER_MODE_FIELDS,
    PLAUSIBILITY_QUOTED,
    SINGLE_MODE_FIELDS,
    Field,
    mode_fields,
    plausibility_warnings,
    warning_message,
)

__all__ = ["python_rows", "reports"]

Builder = Callable[[list[Any], str | None, str, Any, int, tuple[str, ...]], Any]


def python_rows(out: NDArray[np.float64]) -> list[list[Any]]:
    """The rows of ``out`` (C- or F-ordered) as lists of Python floats, None where not finite.

    The floats come straight from ``tolist``; only the entries that are not finite (about one
    in ten) are then replaced, rather than every entry boxed once more through an object array.
    """
    rows: list[list[Any]] = out.tolist()
    width = out.shape[1]
    for at in np.flatnonzero(~np.isfinite(out)).tolist():  # row-major positions
        rows[at // width][at % width] = None
    return rows


class _Source:
    """Expressions over ``v`` for the outputs at ``positions`` (output name to row position)."""

    def __init__(self, positions: dict[str, int]) -> None:
        self.positions = positions

    def at(self, name: str) -> str | None:
        i = self.positions.get(name)
        return None if i is None else f"v{i}"

    def complex(self, path: str) -> str:
        re, im = self.at(f"{path}.re"), self.at(f"{path}.im")
        if re is None or im is None:
            return "None"
        return f"(None if {re} is None or {im} is None else {{'re': {re}, 'im': {im}}})"

    def field(self, f: Field, prefix: str) -> str:
        path = prefix + f.key
        if f.kind == "bool":
            x = self.at(path)
            if x is None:
                return "None"
            return f"(None if {x} is None else {x} == 1.0)" if f.nullable else f"({x} == 1.0)"
        if f.kind == "float":
            return self.at(path) or "None"
        if f.kind == "complex":
            return self.complex(path)
        if f.kind == "roots":
            ok = self.at(prefix + "evaluable")
            pair = f"[{self.complex(prefix + 'eigenvalue')}, {self.complex(prefix + 'other_root')}]"
            return f"({pair} if {ok} == 1.0 else None)"
        if f.kind == "eigenvector":
            first = self.at(f"{path}.{STATES[0]}.re")
            if first is None:
                return "None"
            comps = ", ".join(
                f"{s!r}: {{"
                + ", ".join(f"{p!r}: {self.at(f'{path}.{s}.{p}')}" for p in EIGEN_PARTS)
                + "}"
                for s in STATES
            )
            return f"(None if {first} is None else {{{comps}}})"
        assert f.kind == "group", f.kind
        cond = self.at(prefix + (f.null_unless or ""))
        if cond is None:
            return "None"
        body = "{" + ", ".join(f"{c.key!r}: {self.field(c, path + '.')}" for c in f.children) + "}"
        if f.null_unless == "evaluable":
            return f"({body} if {cond} == 1.0 else None)"
        return f"(None if {cond} is None else {body})"

    def mode(self, method: str) -> str:
        prefix = f"{method}."
        items = ", ".join(f"{f.key!r}: {self.field(f, prefix)}" for f in mode_fields(method))
        return "{" + items + "}"

    def single(self, mode: str) -> str:
        items = []
        for f in SINGLE_MODE_FIELDS:
            x = self.at(f"other.{mode}.{f.key}")
            items.append(f"{f.key!r}: " + (f"{{'re': {x}, 'im': 0.0}}" if f.key.startswith(
                "eigenvalue") else f"{x}"))  # fmt: skip
        return "{" + ", ".join(items) + "}"

    def other(self, source: str) -> str:
        ok, coupled = self.at("other.ok"), self.at("other.coupled")
        single = f"{ok} == 1.0 and {coupled} == 0.0"
        rs = ", ".join(
            f"{f.key!r}: "
            + (self.complex(f"other.roll_spiral.{f.key}") if f.kind == "complex"
               else str(self.at(f"other.roll_spiral.{f.key}")))
            for f in OTHER_MODE_FIELDS
        )  # fmt: skip
        neutral = "{'eigenvalues': [{'re': 0.0, 'im': 0.0}, {'re': 0.0, 'im': 0.0}], " \
            "'states': ['xi', 'psi']}"  # fmt: skip
        return (
            f"{{'source': {source!r}, "
            f"'roll': ({self.single('roll')} if {single} else None), "
            f"'spiral': ({self.single('spiral')} if {single} else None), "
            f"'roll_spiral': ({{{rs}}} if {coupled} == 1.0 else None), "
            f"'neutral': {neutral}}}"
        )

    def level(self, name: str) -> str:
        x = self.at(name)
        return "None" if x is None else f"(None if {x} is None else int({x}))"

    def triple(self, prefix: str) -> str:
        return "[" + ", ".join(str(self.at(f"{prefix}{k}")) for k in (1, 2, 3)) + "]"

    def handling(self, methods: tuple[str, ...]) -> str:
        """MIL-F-8785C: null unless the aircraft asked for it."""
        cls = self.at("other.hq.class")
        if cls is None:
            return "None"
        per_method = []
        for m in methods:
            reqs = ", ".join(
                f"{{'quantity': {q!r}, 'value': {self.at(f'{m}.hq.{out}.value')}, "
                f"'minimum': {self.triple(f'{m}.hq.{out}.min')}}}"
                for q, out, _ in HQ_REQUIREMENTS
            )
            per_method.append(
                f"{m!r}: {{'level': {self.level(f'{m}.hq.level')}, 'requirements': [{reqs}], "
                f"'phi_beta': {self.at(f'{m}.phi_beta_ratio')}, "
                f"'omega_n2_phi_beta': {self.at(f'{m}.hq.omega_n2_phi_beta')}}}"
            )
        others = []
        for mode, value, limit, _ in HQ_OTHER_MODES:
            p = f"other.hq.{mode}."
            first = self.at(p + "limit1")
            out_key = "value" if mode == "roll_spiral" else value
            body = (
                f"{{'level': {self.level(p + 'level')}, {value!r}: {self.at(p + out_key)}, "
                f"{limit!r}: {self.triple(p + 'limit')}}}"
            )
            others.append(f"{mode!r}: (None if {first} is None else {body})")
        return (
            f"(None if {cls} is None else "
            f"{{'standard': standards[int({self.at('other.hq.standard')})], "
            f"'class': _CLASSES[int({cls})], "
            f"'category': _CATEGORIES[int({self.at('other.hq.category')})], "
            f"'flight_phase': _PHASES[int({self.at('other.hq.phase')})], "
            f"'dutch_roll': {{{', '.join(per_method)}}}, {', '.join(others)}}})"
        )


def _warning_writer(methods: tuple[str, ...]) -> Callable[..., list[dict[str, Any]]]:
    """``warnings(lp, *bits)``: the report's warnings from each method's warning bits (in the
    order of ``methods``), the codes and methods of each combination of bits worked out once."""
    plans: dict[tuple[float, ...], tuple[tuple[str, tuple[str, ...]], ...]] = {}

    def plan(bits: tuple[float, ...]) -> tuple[tuple[str, tuple[str, ...]], ...]:
        out = []
        for j, code in enumerate(WARNING_CODES):
            which = tuple(m for m, b in zip(methods, bits, strict=True) if int(b) >> j & 1)
            if which:
                out.append((code, which))
        if len(plans) >= 4096:  # a bound; a real fleet has a few dozen combinations
            plans.clear()
        plans[bits] = found = tuple(out)
        return found

    def warnings(lp: float, *bits: float) -> list[dict[str, Any]]:
        found = plans.get(bits)
        if found is None:
            found = plan(bits)
        return [
            {"code": code, "message": warning_message(code, lp), "methods": list(which)}
            for code, which in found
        ]

    return warnings


@functools.lru_cache(maxsize=64)
def _builder(methods: tuple[str, ...], position: bytes, structs: bool = False) -> Builder:
    layout = np.frombuffer(position, dtype=np.int64).tolist()
    src = _Source({name: s for name, s in zip(OUTPUTS, layout, strict=True) if s >= 0})
    ratios = ", ".join(f"{k!r}: {src.at(f'ratios.{k}')}" for k in RATIO_NAMES)
    modes = ", ".join(f"{m!r}: {src.mode(m)}" for m in methods)
    source = next((m for m in ("exact", "full") if m in methods), None)
    other = src.other(source) if source else "{}"
    bits = [str(src.at(f"{m}.warnings")) for m in methods]
    any_bits = " or ".join(bits)
    lp = src.at("ratios.R_l_pbar")
    warnings = f"(_warnings({lp}, {', '.join(bits)}) if {any_bits} else [])"
    words = [src.at(f"aircraft.{c}") for c in plausibility.CODES]
    if all(w is not None for w in words):
        quoted = ", ".join(str(src.at(f"aircraft.{q}")) for q in PLAUSIBILITY_QUOTED)
        plausible = (
            f"(_plausible(({', '.join(map(str, words))}), ({quoted}), inputs[i], unit) "
            f"if {' or '.join(map(str, words))} else [])"
        )
        warnings = f"{warnings} + {plausible}"
    # The row's values unpacked into locals once: each use is then one load, not a subscript.
    width = max(layout, default=-1) + 1
    unpack = "".join(f"v{i}, " for i in range(width)) + "= v\n" if width else ""
    code = (
        "def build(v, name, unit, inputs, i, standards):\n"
        f"    {unpack}"
        f"    return {{'name': name, 'units': unit, 'ratios': {{{ratios}}}, "
        f"'roll_damping_ratio': {lp}, 'time_scale_s': {src.at('ratios.time_scale_s')}, "
        f"'methods': {{{modes}}}, 'other_modes': {other}, "
        f"'warnings': {warnings}, "
        f"'handling_qualities': {src.handling(methods)}}}\n"
    )
    namespace: dict[str, Any] = {
        "_warnings": _warning_writer(methods),
        "_plausible": functools.partial(plausibility_warnings, methods=methods),
        "_CLASSES": CLASSES,
        "_CATEGORIES": CATEGORIES,
        "_PHASES": (None, *PHASES[1:]),
    }
    text: str | ast.Module = encoded.as_structs(code, namespace) if structs else code
    exec(compile(text, f"<drcore.report.dicts {','.join(methods)}>", "exec"), namespace)
    builder: Builder = namespace["build"]
    return builder


@by_identity
def _builders(plan: Plan) -> dict[bool, Builder]:
    # A (cached) plan's builders, dicts (False) and Structs (True), found by its identity: the
    # lookup then hashes no bytes.
    return {}


def builder(sol: Solution, structs: bool = False) -> Builder:
    """The function that builds a report from one row of ``sol`` (:func:`python_rows`), as
    dicts or (``structs``) as the Structs of :mod:`drcore.report.encoded`."""
    made = _builders(sol.plan)
    build = made.get(structs)
    if build is None:
        build = made[structs] = _builder(sol.methods, sol.plan.position.tobytes(), structs)
    return build


def reports(
    sol: Solution,
    names: Sequence[str | None],
    units: Sequence[str],
    rows: Sequence[int] | None = None,
    structs: bool = False,
) -> list[Any]:
    """The reports of the aircraft ``rows`` of ``sol`` (default all), in order: dicts, or
    (``structs``) the Structs of :mod:`drcore.report.encoded` with the same fields."""
    build = builder(sol, structs)
    idx = range(sol.n) if rows is None else rows
    if isinstance(idx, range) and idx.step == 1:
        out = sol.matrix(slice(idx.start, idx.stop))  # views of the buffers, gathered once
    else:
        out = sol.matrix(np.asarray(idx, dtype=np.intp))
    # Hundreds of small acyclic dicts per report (and a list of floats per row): the cyclic
    # collector would only rescan the growing heap again and again (most of the time of a
    # large batch).
    enabled = gc.isenabled()
    gc.disable()
    try:
        values = python_rows(out)
        x, standards = sol.inputs, sol.standards
        return [build(v, names[i], units[i], x, i, standards)
                for v, i in zip(values, idx, strict=True)]  # fmt: skip
    finally:
        if enabled:
            gc.enable()
