"""Requirement sets as data: the handling-quality tables a Level is judged by.

A requirement set is a JSON-shaped mapping (the HTTP contract's ``handling_qualities.
requirements`` object, so that a caller's own set, a company standard, a UAV criterion or a
MIL-STD-1797A reading, is given inline in the same shape):

- ``name``: echoed in the report as ``handling_qualities.standard``;
- ``dutch_roll``: ``{"rules": [...], "increment": {"above", "per_level"}, "zeta_cap": [...]}``.
  Each rule gives, for the ``categories`` and ``classes`` it lists (and, optionally, only the
  ``flight_phases`` it lists), the minimum ``zeta``, ``zeta_omega_n`` (rad/s) and ``omega_n``
  (rad/s) of Levels 1, 2, 3; the first rule that matches an aircraft's class, category and
  phase is its rule. The minimum zeta omega_n rises by ``per_level[L]`` times (omega_n^2
  |phi/beta| - ``above``) where that is positive. A ``zeta_cap`` entry caps the damping ratio
  required of the classes it lists; ``omega_n_excused`` lists the classes excused the minimum
  omega_n at every Level (MIL-F-8785C: "Class III may be excused"; neither named set takes
  the excuse, a caller's set can);
- ``roll``: rules with ``max_time_constant_s`` (Levels 1-3);
- ``spiral``: rules with ``min_time_to_double_s`` (Levels 1-3);
- ``roll_spiral``: ``{"min_zeta_omega_n": [L1, L2, L3]}``.

Every (class, category) and Category A flight phase must be covered by some rule of each table,
and each Level's minimum damping ratio and frequency, roll maximum and spiral minimum must be no
stricter than the better Level's (a set where Level 2 asks more than Level 1 is a typing error).
:func:`requirement_set` checks a set and turns it into the table the compiled Level functions of
:mod:`drcore.physics.handling` read.

Public copies of MIL-F-8785C disagree on some cells. The default, ``"MIL-F-8785C"``, reads
them as SPEC section 6 does (the project's reference; also the less strict reading wherever the
two differ, so that a design it fails fails both):
Table VIII by flight-phase category (Categories A and C 12 s, Category B 20 s at Level 1; 8 s
at Level 2) and Table VI's Category C, Classes II-L and III minimum zeta omega_n 0.10 rad/s.
``"MIL-F-8785C (textbook)"`` is the other reading, as textbook reproductions give it: Table
VIII by class (Classes I and IV in Category A 12 s, all else 20 s at Level 1; 12 s at Level 2)
and 0.15 rad/s for that Table VI cell.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np
from numpy.typing import NDArray

from drcore.errors import InputError
from drcore.physics import handling as hq

__all__ = ["DEFAULT", "NAMED", "RequirementSet", "requirement_set"]

_ALL = list(hq.CLASSES)
_DR_LEVEL2 = {"zeta": 0.02, "zeta_omega_n": 0.05, "omega_n": 0.4}
_DR_LEVEL3 = {"zeta": 0.0, "zeta_omega_n": 0.0, "omega_n": 0.4}


def _dr(categories: list[str], classes: list[str], z: float, zw: float, w: float,
        phases: list[str] | None = None) -> dict[str, Any]:  # fmt: skip
    rule: dict[str, Any] = {"categories": categories, "classes": classes}
    if phases is not None:
        rule["flight_phases"] = phases
    for key, first in (("zeta", z), ("zeta_omega_n", zw), ("omega_n", w)):
        rule[key] = [first, _DR_LEVEL2[key], _DR_LEVEL3[key]]
    return rule


def _limits(categories: list[str], classes: list[str], key: str, *levels: float) -> dict[str, Any]:
    return {"categories": categories, "classes": classes, key: list(levels)}


def _mil(textbook: bool) -> dict[str, Any]:
    c_heavy = 0.15 if textbook else 0.10
    if textbook:
        spiral = [
            _limits(["A"], ["I", "IV"], "min_time_to_double_s", 12.0, 12.0, 4.0),
            _limits(["A", "B", "C"], _ALL, "min_time_to_double_s", 20.0, 12.0, 4.0),
        ]
    else:
        spiral = [
            _limits(["A", "C"], _ALL, "min_time_to_double_s", 12.0, 8.0, 4.0),
            _limits(["B"], _ALL, "min_time_to_double_s", 20.0, 8.0, 4.0),
        ]
    return {
        "name": "MIL-F-8785C (textbook)" if textbook else "MIL-F-8785C",
        "dutch_roll": {
            "rules": [
                _dr(["A"], ["IV"], 0.4, 0.0, 1.0, phases=["CO", "GA"]),
                _dr(["A"], ["I", "IV"], 0.19, 0.35, 1.0),
                _dr(["A"], ["II-C", "II-L", "III"], 0.19, 0.35, 0.4),
                _dr(["B"], _ALL, 0.08, 0.15, 0.4),
                _dr(["C"], ["I", "II-C", "IV"], 0.08, 0.15, 1.0),
                _dr(["C"], ["II-L", "III"], 0.08, c_heavy, 0.4),
            ],
            "increment": {"above": 20.0, "per_level": [0.014, 0.009, 0.005]},
            "zeta_cap": [{"classes": ["III"], "value": 0.7}],
        },
        "roll": [
            _limits(["A", "C"], ["I", "IV"], "max_time_constant_s", 1.0, 1.4, 10.0),
            _limits(["C"], ["II-C"], "max_time_constant_s", 1.0, 1.4, 10.0),
            _limits(["A", "B", "C"], _ALL, "max_time_constant_s", 1.4, 3.0, 10.0),
        ],
        "spiral": spiral,
        "roll_spiral": {"min_zeta_omega_n": [0.5, 0.3, 0.15]},
    }


DEFAULT = "MIL-F-8785C"
NAMED: dict[str, dict[str, Any]] = {DEFAULT: _mil(False), "MIL-F-8785C (textbook)": _mil(True)}
"""The requirement sets known by name, as data in the contract's shape."""


@dataclass(frozen=True, slots=True, eq=False)
class RequirementSet:
    """A checked requirement set: its ``name``, its data as given (``source``) and the
    ``table`` (one row of :data:`~drcore.physics.handling.RQ_WIDTH` values per
    :func:`~drcore.physics.handling.combination` of class, category and phase; NaN in the
    rows of a phase outside Category A) that the compiled Level functions read."""

    name: str
    source: Mapping[str, Any] = field(repr=False)
    table: NDArray[np.float64] = field(repr=False)


def _got(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


class _Reader:
    """Checks a set's parts, naming each bad one by its path."""

    def __init__(self, prefix: str, index: int | None) -> None:
        self.prefix = prefix
        self.index = index

    def name(self, path: str) -> str:
        return f"{self.prefix}.{path}" if path else self.prefix

    def error(self, path: str, expected: str, value: Any) -> InputError:
        return InputError(self.name(path), expected, _got(value), index=self.index)

    def mapping(self, value: Any, path: str, keys: Sequence[str],
                optional: Sequence[str] = ()) -> Mapping[str, Any]:  # fmt: skip
        if not isinstance(value, Mapping):
            raise self.error(path, "an object", value)
        for key in keys:
            if key not in value:
                raise InputError(self.name(path) + f".{key}", "present", "nothing",
                                 index=self.index)  # fmt: skip
        extra = sorted(set(map(str, value)) - set(keys) - set(optional))
        if extra:
            raise InputError(self.name(path) + f".{extra[0]}",
                             "one of " + ", ".join(f"'{k}'" for k in (*keys, *optional)),
                             "an unknown field", index=self.index)  # fmt: skip
        return value

    def number(self, value: Any, path: str, low: float = 0.0, inf: bool = False) -> float:
        ok = isinstance(value, int | float) and not isinstance(value, bool)
        x = float(value) if ok else math.nan
        if not (ok and (math.isfinite(x) or (inf and x == math.inf)) and x >= low):
            raise self.error(path, f"a finite number >= {low:g}", value)
        return x

    def levels(self, value: Any, path: str, order: str) -> tuple[float, float, float]:
        """Three values, Levels 1-3, ``order`` "down" (a minimum: no larger at a worse
        Level) or "up" (a maximum: no smaller)."""
        if not (isinstance(value, Sequence) and not isinstance(value, str) and len(value) == 3):
            raise self.error(path, "a list of 3 numbers (Levels 1, 2, 3)", value)
        a, b, c = (self.number(v, f"{path}[{k}]") for k, v in enumerate(value))
        if (order == "down" and not a >= b >= c) or (order == "up" and not a <= b <= c):
            expected = ("no larger at a worse Level (Level 1 >= 2 >= 3)" if order == "down"
                        else "no smaller at a worse Level (Level 1 <= 2 <= 3)")  # fmt: skip
            raise self.error(path, expected, value)
        return a, b, c

    def names(self, value: Any, path: str, valid: Sequence[str]) -> list[str]:
        if not (isinstance(value, Sequence) and not isinstance(value, str) and value):
            raise self.error(path, "a non-empty list of " + ", ".join(map(repr, valid)), value)
        for k, v in enumerate(value):
            if v not in valid:
                raise self.error(f"{path}[{k}]", "one of " + ", ".join(map(repr, valid)), v)
        return list(value)

    def rules(
        self, value: Any, path: str, quantities: Sequence[str], order: Sequence[str], phases: bool
    ) -> list[tuple[set[tuple[int, int, int]], list[tuple[float, float, float]]]]:
        """Each rule's combinations (class, category, phase codes) and its values."""
        if not (isinstance(value, Sequence) and not isinstance(value, str) and value):
            raise self.error(path, "a non-empty list of rules", value)
        out = []
        for k, rule in enumerate(value):
            at = f"{path}[{k}]"
            self.mapping(rule, at, ("categories", "classes", *quantities),
                         ("flight_phases",) if phases else ())  # fmt: skip
            cats = self.names(rule["categories"], f"{at}.categories", hq.CATEGORIES)
            classes = self.names(rule["classes"], f"{at}.classes", hq.CLASSES)
            if "flight_phases" in rule:
                if cats != ["A"]:
                    expected = (
                        "given only in a rule of Category 'A' alone (CO and GA are its phases)"
                    )
                    raise self.error(f"{at}.flight_phases", expected, cats)
                given = self.names(rule["flight_phases"], f"{at}.flight_phases", hq.PHASES[1:])
                ph = [hq.PHASES.index(p) for p in given]
            else:
                ph = list(range(len(hq.PHASES)))
            combos = {
                (hq.CLASSES.index(c), hq.CATEGORIES.index(g), p)
                for c in classes for g in cats for p in ph
                if p == hq.PH_NONE or g == "A"
            }  # fmt: skip
            vals = [self.levels(rule[q], f"{at}.{q}", o) for q, o in zip(quantities, order,
                                                                        strict=True)]  # fmt: skip
            out.append((combos, vals))
        return out


def _combinations() -> list[tuple[int, int, int]]:
    return [
        (c, g, p)
        for c in range(len(hq.CLASSES)) for g in range(len(hq.CATEGORIES))
        for p in range(len(hq.PHASES)) if p == hq.PH_NONE or g == hq.CAT_A
    ]  # fmt: skip


def _label(combo: tuple[int, int, int]) -> str:
    c, g, p = combo
    phase = f", flight phase {hq.PHASES[p]}" if p else ""
    return f"Class {hq.CLASSES[c]}, Category {hq.CATEGORIES[g]}{phase}"


def _fill(table: NDArray[np.float64], rules: list[Any], path: str, reader: _Reader,
          at: Sequence[int]) -> None:  # fmt: skip
    """The first matching rule's values into each combination's row at ``at``."""
    for combo in _combinations():
        row = hq.combination(*combo)
        for combos, vals in rules:
            if combo in combos:
                for place, three in zip(at, vals, strict=True):
                    table[row, place : place + 3] = three
                break
        else:
            raise InputError(f"{reader.prefix}.{path}", f"a rule for every class and category "
                             f"(none for {_label(combo)})", "rules without one",
                             index=reader.index)  # fmt: skip


def _build(data: Any, prefix: str, index: int | None) -> RequirementSet:
    r = _Reader(prefix, index)
    r.mapping(data, "", ("name", "dutch_roll", "roll", "spiral", "roll_spiral"))
    name = data["name"]
    if not (isinstance(name, str) and 0 < len(name) <= 200):
        raise r.error("name", "a string of 1 to 200 characters", name)
    table = np.full((hq.COMBINATIONS, hq.RQ_WIDTH), np.nan)
    dr = r.mapping(data["dutch_roll"], "dutch_roll", ("rules",),
                   ("increment", "zeta_cap", "omega_n_excused"))  # fmt: skip
    # zeta omega_n alone may rise at a worse Level (MIL-F-8785C's CO and GA row: Level 1 asks
    # zeta 0.4 and no zeta omega_n, Level 2 zeta omega_n 0.05).
    rules = r.rules(dr["rules"], "dutch_roll.rules", ("zeta", "zeta_omega_n", "omega_n"),
                    ("down", "any", "down"), phases=True)  # fmt: skip
    _fill(table, rules, "dutch_roll.rules", r, (hq.RQ_ZETA, hq.RQ_ZETA_OMEGA_N, hq.RQ_OMEGA_N))
    excused = []
    if "omega_n_excused" in dr:
        excused = r.names(dr["omega_n_excused"], "dutch_roll.omega_n_excused", hq.CLASSES)
    above, per_level = math.inf, (0.0, 0.0, 0.0)
    if "increment" in dr:
        inc = r.mapping(dr["increment"], "dutch_roll.increment", ("above", "per_level"))
        above = r.number(inc["above"], "dutch_roll.increment.above")
        per_level = r.levels(inc["per_level"], "dutch_roll.increment.per_level", "any")
    caps = np.full(len(hq.CLASSES), math.inf)
    if "zeta_cap" in dr:
        entries = dr["zeta_cap"]
        if not (isinstance(entries, Sequence) and not isinstance(entries, str)):
            raise r.error("dutch_roll.zeta_cap", "a list of {'classes', 'value'}", entries)
        for k, entry in enumerate(entries):
            at = f"dutch_roll.zeta_cap[{k}]"
            r.mapping(entry, at, ("classes", "value"))
            value = r.number(entry["value"], f"{at}.value")
            for c in r.names(entry["classes"], f"{at}.classes", hq.CLASSES):
                caps[hq.CLASSES.index(c)] = min(caps[hq.CLASSES.index(c)], value)
    for combo in _combinations():
        row = hq.combination(*combo)
        table[row, hq.RQ_INC_FROM] = above
        table[row, hq.RQ_INC : hq.RQ_INC + 3] = per_level
        table[row, hq.RQ_CAP] = caps[combo[0]]
        if hq.CLASSES[combo[0]] in excused:
            table[row, hq.RQ_OMEGA_N : hq.RQ_OMEGA_N + 3] = 0.0
    rules = r.rules(data["roll"], "roll", ("max_time_constant_s",), ("up",), phases=False)
    _fill(table, rules, "roll", r, (hq.RQ_ROLL,))
    rules = r.rules(data["spiral"], "spiral", ("min_time_to_double_s",), ("down",), phases=False)
    _fill(table, rules, "spiral", r, (hq.RQ_SPIRAL,))
    rs = r.mapping(data["roll_spiral"], "roll_spiral", ("min_zeta_omega_n",))
    three = r.levels(rs["min_zeta_omega_n"], "roll_spiral.min_zeta_omega_n", "down")
    for combo in _combinations():
        table[hq.combination(*combo), hq.RQ_ROLL_SPIRAL : hq.RQ_ROLL_SPIRAL + 3] = three
    table.setflags(write=False)
    return RequirementSet(name, copy.deepcopy(dict(data)), table)


_NAMED_SETS = {name: _build(data, "requirements", None) for name, data in NAMED.items()}


def requirement_set(
    value: str | Mapping[str, Any] | RequirementSet | None = None,
    prefix: str = "handling_qualities.requirements",
    index: int | None = None,
) -> RequirementSet:
    """A checked requirement set: by name (default MIL-F-8785C), or a caller's own in the
    contract's shape (see the module's text).

    Parameters
    ----------
    value : str, mapping or RequirementSet, optional
        A name of :data:`NAMED`, or the set's data.
    prefix, index
        Where it was given, for the errors' names (a batch's aircraft ``index``).

    Raises
    ------
    InputError
        Naming the part that is wrong: an unknown name, a rule that does not parse, a Level
        stricter than the better one, a class and category no rule covers.

    Examples
    --------
    >>> from drcore.standards import requirement_set
    >>> requirement_set().name
    'MIL-F-8785C'
    >>> own = requirement_set("MIL-F-8785C").source | {"name": "Company DR-1"}
    >>> requirement_set(own).name
    'Company DR-1'
    """
    if value is None:
        return _NAMED_SETS[DEFAULT]
    if isinstance(value, RequirementSet):
        return value
    if isinstance(value, str):
        found = _NAMED_SETS.get(value)
        if found is None:
            raise InputError(prefix, "one of " + ", ".join(map(repr, NAMED)) + " or a "
                             "requirement set object", _got(value), index=index)  # fmt: skip
        return found
    return _build(value, prefix, index)
