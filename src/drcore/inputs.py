"""Every input form, normalized and checked by one function: :func:`normalize`.

An :class:`Aircraft`, a mapping in the HTTP contract's request shape, a sequence of either, or
columns of a batch (a mapping of field name to numbers or 1-D arrays, derivatives at top level)
become one :class:`Batch`: a float matrix with a row per aircraft, its fields in the order of
:data:`~drcore.physics.checks.RAW`, which fields each gave, and the units. The shape and types are
checked here; the values (finite, positive, exactly one of weight or mass...) by the compiled
:func:`drcore.physics.checks.resolve`, the same function the kernel resolves them with.
"""

from __future__ import annotations

import difflib
import itertools
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import asdict, dataclass, field, fields, replace
from typing import Any

import numpy as np
from numba import njit, prange
from numpy.typing import ArrayLike, NDArray

from drcore.errors import InputError
from drcore.input_table import AVL_ALIASES, DERIVATIVES, INPUTS, PAIRS, TOP_FIELDS
from drcore.kernel import parallel
from drcore.physics import checks, handling
from drcore.physics.atmosphere import ALTITUDE_RANGE_M, FT
from drcore.physics.checks import GRAVITY, RAW, resolve
from drcore.physics.ratios import stability_axes
from drcore.standards import RequirementSet, requirement_set

__all__ = [
    "AVL_ALIASES",
    "DERIVATIVES",
    "GRAVITY",
    "RAW",
    "UNITS",
    "Aircraft",
    "Batch",
    "in_stability_axes",
    "input_error",
    "normalize",
    "suggest",
]

UNITS = ("imperial", "si")
_ALIAS_KEYS = frozenset(AVL_ALIASES)
OPTIONS = ("handling_qualities", "inertia_axes", "alpha_deg")
"""Per-aircraft options beside its numbers: MIL-F-8785C class and category, inertia axes."""
INERTIA_AXES = ("stability", "body")
_TOP = frozenset((*TOP_FIELDS, "units", "name", *OPTIONS))
_TOP_AND_DERIVATIVES = _TOP | {"derivatives"}
_DERIVATIVES = frozenset(DERIVATIVES)
_COLUMNS = frozenset(RAW)
_COLUMN_NAMES = _COLUMNS | set(AVL_ALIASES) | {"alpha_deg"}
_NUMBERS = frozenset((float, int))
_NUMPY_NUMBERS = (np.floating, np.integer)
_INDEX = {name: k for k, name in enumerate(RAW)}
F64 = NDArray[np.float64]
B = NDArray[np.bool_]


def suggest(name: object, valid: Iterable[str]) -> str:
    """`` (did you mean 'Cn_rbar'?)`` for the valid name nearest ``name``, or nothing."""
    close = difflib.get_close_matches(str(name), list(valid), n=1, cutoff=0.6)
    return f" (did you mean {close[0]!r}?)" if close else ""


def _unknown(name: object, valid: Iterable[str], expected: str, index: int | None) -> InputError:
    return InputError(str(name), expected, "an unknown field" + suggest(name, valid), index=index)


def _got(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


@dataclass(frozen=True, slots=True)
class Batch:
    """N aircraft's inputs, normalized.

    ``raw[i, k]`` is field ``RAW[k]`` of aircraft i (NaN where not given, ``given[i, k]`` then
    False); ``imperial[i]`` its units. ``names`` and ``units`` are as given. ``errors`` maps the
    position of each aircraft that failed a check to its :class:`InputError` (collected with
    ``collect=True``; otherwise the first one raised).
    """

    raw: F64
    given: B
    imperial: B
    names: list[str | None]
    units: list[str]
    errors: dict[int, InputError] = field(default_factory=dict)
    hq: NDArray[np.int64] | None = None
    """(class, category, phase, requirement set) codes per aircraft, class -1 where not asked
    for, the set its place in ``standards``; None when no aircraft asked."""
    body_axes: B | None = None
    """Which aircraft gave body-axis inertias (then rotated, in ``raw``); None when none did."""
    standards: tuple[RequirementSet, ...] = ()
    """The requirement sets the aircraft asked to be judged by (:mod:`drcore.standards`)."""

    @property
    def n(self) -> int:
        return int(self.raw.shape[0])


_ALT_LO, _ALT_HI = ALTITUDE_RANGE_M
_EXPECTED = {
    checks.MISSING: "present (a finite number)",
    checks.NOT_FINITE: "a finite number",
    checks.NOT_POSITIVE: "a finite number > 0",
    checks.BOTH_WEIGHT_MASS: "exactly one of 'weight' or 'mass'",
    checks.NEITHER_WEIGHT_MASS: "exactly one of 'weight' or 'mass'",
    checks.BOTH_DENSITY_ALTITUDE: "exactly one of 'density' or 'altitude'",
    checks.NEITHER_DENSITY_ALTITUDE: "exactly one of 'density' or 'altitude'",
    checks.ALTITUDE_RANGE: (
        f"within the standard atmosphere's range {_ALT_LO:.0f} .. {_ALT_HI:.0f} m "
        f"({_ALT_LO / FT:.0f} .. {_ALT_HI / FT:.0f} ft)"
    ),
    checks.IXZ_BOUND: "smaller in magnitude than sqrt(ixx * izz)",
    checks.MASS_OVERFLOW: "a value giving a finite mass (weight / gravity)",
    checks.RATIO_RANGE: (
        "inputs whose dimensionless ratios and time scale b/(2 V0) are representable "
        f"(|R| <= {checks.RANGE:g} and {1 / checks.RANGE:g} <= b/(2 V0) <= {checks.RANGE:g})"
    ),
}
_SAID = {
    checks.MISSING: "nothing",
    checks.BOTH_WEIGHT_MASS: "both",
    checks.NEITHER_WEIGHT_MASS: "neither",
    checks.BOTH_DENSITY_ALTITUDE: "both",
    checks.NEITHER_DENSITY_ALTITUDE: "neither",
    checks.RATIO_RANGE: "values that overflow them",
}
_PAIRS = {
    checks.BOTH_WEIGHT_MASS: "weight/mass",
    checks.NEITHER_WEIGHT_MASS: "weight/mass",
    checks.BOTH_DENSITY_ALTITUDE: "density/altitude",
    checks.NEITHER_DENSITY_ALTITUDE: "density/altitude",
    checks.RATIO_RANGE: "aircraft",
}


def input_error(code: int, raw: F64, i: int, index: int | None) -> InputError:
    """The :class:`InputError` for the failed-check ``code`` of aircraft ``i``."""
    kind, f = divmod(int(code), 32)
    param = _PAIRS.get(kind, RAW[f])
    got = _SAID.get(kind)
    if got is None:
        got = _got(float(raw[i, f]))
    return InputError(param, _EXPECTED[kind], got, index=index)


@njit(cache=True, parallel=True, error_model="numpy")
def _check(
    raw: np.ndarray, given: np.ndarray, imperial: np.ndarray, status: np.ndarray, serial: bool
) -> None:
    if serial:  # a few aircraft: on this thread (kernel.parallel)
        for i in range(raw.shape[0]):
            status[i] = resolve(raw[i], given[i], imperial[i])[0]
    else:
        for i in prange(raw.shape[0]):
            status[i] = resolve(raw[i], given[i], imperial[i])[0]


def _flatten(a: Any, i: int | None) -> tuple[list[Any], str, str | None]:
    """One aircraft's values in the order of :data:`RAW` (None where not given), with its units
    and name; its shape checked."""
    if isinstance(a, Aircraft):
        return list(map(a.columns().get, RAW)), a.units, a.name
    if not (type(a) is dict or isinstance(a, Mapping)):
        raise InputError("aircraft", "an object", _got(type(a).__name__), index=i)
    derivs = a.get("derivatives")
    if derivs is None:
        raise InputError("derivatives", "an object of the nine derivatives", "nothing", index=i)
    if not (type(derivs) is dict or isinstance(derivs, Mapping)):
        raise InputError("derivatives", "an object", _got(derivs), index=i)
    derivs = _unalias(derivs, "derivatives.", i)
    if not (_TOP_AND_DERIVATIVES.issuperset(a) and _DERIVATIVES.issuperset(derivs)):
        unknown = sorted(set(derivs) - _DERIVATIVES, key=str)
        if unknown:
            expected = "one of " + ", ".join(DERIVATIVES)
            got = "an unknown field" + suggest(unknown[0], DERIVATIVES)
            raise InputError(f"derivatives.{unknown[0]}", expected, got, index=i)
        extra = sorted(set(a) - _TOP_AND_DERIVATIVES, key=str)
        if extra[0] in _DERIVATIVES:
            raise InputError(extra[0], "inside 'derivatives'", "it at top level", index=i)
        raise _unknown(extra[0], sorted(_TOP_AND_DERIVATIVES), "one of the aircraft's fields", i)
    units = a.get("units")
    if units not in UNITS:
        got = "nothing" if units is None else _got(units)
        raise InputError("units", "'imperial' or 'si'", got, index=i)
    name = a.get("name")
    if name is not None and not isinstance(name, str):
        raise InputError("name", "a string", _got(name), index=i)
    # The top level holds no derivative and ``derivs`` nothing else (checked above).
    return [*map(a.get, TOP_FIELDS), *map(derivs.get, DERIVATIVES)], units, name


def _unalias(data: Mapping[str, Any], prefix: str, i: int | None) -> Mapping[str, Any]:
    """AVL's names turned into the contract's; a name and its alias both: an error."""
    if _ALIAS_KEYS.isdisjoint(data):  # the usual case, in one set operation
        return data
    out = dict(data)
    for alias, name in AVL_ALIASES.items():
        if alias in out:
            if name in data:
                raise InputError(
                    f"{prefix}{alias}", f"given once: '{name}' or its AVL alias '{alias}'",
                    "both", index=i,
                )  # fmt: skip
            out[name] = out.pop(alias)
    return out


_HQ_KEYS = ("class", "category", "flight_phase", "requirements")


class _Standards:
    """The requirement sets of a batch, each given a place once (by identity: a named set is
    one object; an inline one is checked where it is given)."""

    def __init__(self) -> None:
        self.sets: list[RequirementSet] = []
        self._places: dict[int, int] = {}

    def place(self, value: Any, i: int | None) -> int:
        found = requirement_set(value, "handling_qualities.requirements", i)
        k = self._places.get(id(found))
        if k is None:
            k = self._places[id(found)] = len(self.sets)
            self.sets.append(found)
        return k


def _hq_codes(value: Any, i: int | None, standards: _Standards) -> tuple[int, int, int, int]:
    """``{"class", "category", "flight_phase", "requirements"}`` as codes (class -1: None),
    the requirement set's place in ``standards``."""
    if value is None:
        return -1, 0, 0, 0
    if not isinstance(value, Mapping):
        raise InputError("handling_qualities", "an object", _got(value), index=i)
    extra = sorted(set(value) - set(_HQ_KEYS), key=str)
    if extra:
        raise InputError(f"handling_qualities.{extra[0]}", "one of 'class', 'category', "
                         "'flight_phase', 'requirements'", "an unknown field",
                         index=i)  # fmt: skip
    cls, cat, phase = value.get("class"), value.get("category"), value.get("flight_phase")
    if cls not in handling.CLASSES:
        raise InputError("handling_qualities.class", "one of " + ", ".join(
            f"'{c}'" for c in handling.CLASSES), _got(cls), index=i)  # fmt: skip
    if cat not in handling.CATEGORIES:
        raise InputError("handling_qualities.category", "one of 'A', 'B', 'C'", _got(cat), index=i)
    if phase is not None and phase not in handling.PHASES[1:]:
        raise InputError("handling_qualities.flight_phase", "'CO' or 'GA' (or absent)",
                         _got(phase), index=i)  # fmt: skip
    if phase is not None and cat != "A":
        raise InputError("handling_qualities.flight_phase", "given only with category 'A' "
                         "(CO and GA are Category A phases)", _got(phase), index=i)  # fmt: skip
    return (
        handling.CLASSES.index(cls),
        handling.CATEGORIES.index(cat),
        0 if phase is None else handling.PHASES.index(phase),
        standards.place(value.get("requirements"), i),
    )


def requirement_row(
    handling_qualities: Any,
) -> tuple[RequirementSet, tuple[int, int, int], NDArray[np.float64]] | None:
    """The requirement set ``handling_qualities`` names, its (class, category, phase) codes and
    the row of its table the compiled Level functions read for them; None for None.

    Examples
    --------
    >>> found = requirement_row({"class": "III", "category": "B"})
    >>> found[0].name, found[1]
    ('MIL-F-8785C', (3, 1, 0))
    """
    standards = _Standards()
    cls, cat, phase, k = _hq_codes(handling_qualities, None, standards)
    if cls < 0:
        return None
    chosen = standards.sets[k]
    row = np.ascontiguousarray(chosen.table[handling.combination(cls, cat, phase)])
    return chosen, (cls, cat, phase), row


def _axes(value: Any, i: int | None) -> bool:
    """Whether ``inertia_axes`` says body axes."""
    if value is None or value == "stability":
        return False
    if value == "body":
        return True
    raise InputError("inertia_axes", "'stability' or 'body'", _got(value), index=i)


def _number(value: Any) -> bool:
    return (type(value) in _NUMBERS) or (
        isinstance(value, _NUMPY_NUMBERS) and not isinstance(value, np.bool_)
    )


def _bad_value(values: Sequence[Any], i: int | None) -> InputError | None:
    """The first field of one aircraft (its values in :data:`RAW` order) that is not a number
    (nor absent), if any."""
    for f, value in zip(RAW, values, strict=True):
        if value is None:
            continue
        if not _number(value):
            return InputError(f, "a finite number", _got(value), index=i)
        try:
            float(value)
        except OverflowError:
            return InputError(f, "a finite number", "a number too large to represent", index=i)
    return None


_NOT_GIVEN = [None] * len(RAW)


def _from_rows(items: Sequence[Any]) -> Batch:
    n = len(items)
    multi = n > 1
    values: list[list[Any]] = []
    units: list[str] = []
    names: list[str | None] = []
    errors: dict[int, InputError] = {}
    # The options, of the aircraft that give them (most give none): MIL-F-8785C codes, and the
    # trim angle of attack of those whose inertias are in body axes.
    quality: dict[int, tuple[int, int, int, int]] = {}
    standards = _Standards()
    body: dict[int, float] = {}
    for i, a in enumerate(items):
        try:
            vals, unit, name = _flatten(a, i if multi else None)
            options = a.options() if isinstance(a, Aircraft) else a
            hq = options.get("handling_qualities")
            if hq is not None:
                quality[i] = _hq_codes(hq, i if multi else None, standards)
            axes, angle = options.get("inertia_axes"), options.get("alpha_deg")
            if axes is not None or angle is not None:
                in_body = _axes(axes, i if multi else None)
                alpha = _alpha(angle, in_body, i if multi else None)
                if in_body:
                    body[i] = alpha
        except InputError as exc:
            errors[i] = exc
            vals, unit, name = _NOT_GIVEN, "imperial", None
            quality.pop(i, None)
        values.append(vals)
        units.append(unit)
        names.append(name)
    codes = None
    if quality:  # class -1 where not asked for (and -1 throughout for a malformed aircraft)
        codes = np.array([_hq_codes(None, None, standards)] * n, dtype=np.int64).reshape(n, 4)
        codes[list(errors)] = -1
        codes[list(quality)] = list(quality.values())
    kinds = set(map(type, itertools.chain.from_iterable(values)))
    try:
        if not kinds <= _NUMBERS | {type(None)}:
            raise TypeError
        raw = np.array(values, dtype=np.float64).reshape(n, len(RAW))
    except (TypeError, ValueError, OverflowError):
        # A value that is not a plain number somewhere: find it, aircraft by aircraft.
        for i in range(n):
            if i in errors:
                continue
            bad = _bad_value(values[i], i if multi else None)
            if bad is not None:
                errors[i] = bad
                values[i] = _NOT_GIVEN
            else:
                values[i] = [None if v is None else float(v) for v in values[i]]
        raw = np.array(values, dtype=np.float64).reshape(n, len(RAW))
    # Given: not None. A None became NaN in ``raw``; a NaN sent as a value is given (when
    # there are more NaN than None, find them).
    missing = np.isnan(raw)
    given = ~missing
    if np.count_nonzero(missing) != sum(v.count(None) for v in values):
        for i, k in zip(*(ix.tolist() for ix in np.nonzero(missing)), strict=True):
            given[i, k] = values[i][k] is not None
    imperial = np.array([u == "imperial" for u in units], dtype=np.bool_)
    batch = Batch(raw, given, imperial, names, units, errors, codes,
                  standards=tuple(standards.sets))  # fmt: skip
    if not body:
        return batch
    axes_given = np.zeros(n, dtype=np.bool_)
    axes_given[list(body)] = True
    alphas = np.full(n, np.nan)
    alphas[list(body)] = list(body.values())
    return _rotated(replace(batch, body_axes=axes_given), alphas)


def _alpha(value: Any, body: bool, i: int | None) -> float:
    if value is None:
        if body:
            raise InputError("alpha_deg", "the trim angle of attack in degrees, with "
                             "inertia_axes 'body'", "nothing", index=i)  # fmt: skip
        return float("nan")
    if not body:
        raise InputError("alpha_deg", "given only with inertia_axes 'body'", _got(value), index=i)
    if not _number(value) or not np.isfinite(value) or not -90.0 <= float(value) <= 90.0:
        raise InputError("alpha_deg", "a finite number of degrees in -90 .. 90", _got(value),
                         index=i)  # fmt: skip
    return float(value)


def in_stability_axes(batch: Batch, alpha: F64) -> Batch:
    """Every aircraft's inertias, given in body axes at the angles of attack ``alpha`` (deg),
    turned into the stability axes (SPEC section 7), in place."""
    return _rotated(replace(batch, body_axes=np.ones(batch.n, dtype=np.bool_)), alpha)


def _rotated(batch: Batch, alpha: F64) -> Batch:
    """Body-axis inertias into the stability axes (SPEC section 7), in place."""
    if batch.body_axes is None:
        return batch
    ixx, izz, ixz = (_INDEX[k] for k in ("ixx", "izz", "ixz"))
    rows = np.flatnonzero(batch.body_axes).astype(np.int64)
    ok = batch.given[rows][:, [ixx, izz]].all(axis=1) & np.isfinite(
        batch.raw[rows][:, [ixx, izz]]
    ).all(axis=1)
    rows = rows[ok]
    x = batch.raw[:, ixz]
    x[rows] = np.where(batch.given[rows, ixz], x[rows], 0.0)
    batch.given[rows, ixz] = True
    cols = [np.ascontiguousarray(batch.raw[:, k]) for k in (ixx, izz, ixz)]
    stability_axes(cols[0], cols[1], cols[2], np.ascontiguousarray(alpha), rows)
    for c, k in zip(cols, (ixx, izz, ixz), strict=True):
        batch.raw[:, k] = c
    return batch


def _length(columns: Mapping[str, Any]) -> int:
    for value in columns.values():
        if value is None:
            continue
        if isinstance(value, list | tuple):
            return len(value)
        if np.ndim(value) == 0:
            continue
        try:
            return len(value)
        except TypeError:
            continue
    return 1


def _column(name: str, value: Any, n: int, nulls: bool) -> tuple[F64, B]:
    """A column as floats of length ``n`` (NaN where not given) and the mask of rows giving it."""
    if value is None:
        return np.full(n, np.nan), np.zeros(n, dtype=bool)
    if isinstance(value, bool | str | bytes):
        raise InputError(name, "a finite number", _got(value))
    if isinstance(value, list | tuple):
        kinds = set(map(type, value))
        if not kinds <= _NUMBERS:
            if nulls and type(None) in kinds:
                present = np.array([v is not None for v in value], dtype=bool)
            else:
                present = None
            for j, v in enumerate(value):
                if not (v is None and present is not None) and not _number(v):
                    where = None if n == 1 else j
                    raise InputError(name, "a finite number", _got(v), index=where)
            values: Sequence[Any] = [0.0 if v is None else v for v in value]
        else:
            present, values = None, value
        try:
            arr = np.array(values, dtype=np.float64)
        except OverflowError:
            raise InputError(name, "a finite number", "a number too large to represent") from None
        if present is not None:
            arr[~present] = np.nan
    else:
        try:
            arr = np.asarray(value)
            if arr.dtype == np.bool_ or arr.dtype.kind not in "iuf":
                raise TypeError(arr.dtype)
            arr = arr.astype(np.float64, copy=False)
        except (TypeError, ValueError) as exc:
            expected = "a finite number or a 1-D array of them"
            raise InputError(name, expected, _got(value)) from exc
        present = None
    scalar = arr.ndim == 0
    arr = np.atleast_1d(arr)
    if arr.ndim != 1:
        raise InputError(name, "a number or a 1-D array", f"shape {arr.shape}")
    if arr.shape[0] != n:
        # Only a number is every row's: a column of another length (one, say) is a mistake.
        if not scalar:
            expected = f"of length {n} like the other columns"
            raise InputError(name, expected, f"length {arr.shape[0]}")
        arr = np.broadcast_to(arr, (n,))
        present = None if present is None else np.broadcast_to(present, (n,))
    return arr, (np.ones(n, dtype=bool) if present is None else present)


def _units(units: str | Sequence[str] | NDArray[Any], n: int) -> tuple[B, list[str]]:
    if isinstance(units, str):
        if units not in UNITS:
            raise InputError("units", "'imperial' or 'si'", _got(units))
        return np.full(n, units == "imperial"), [units] * n
    arr = np.asarray(units, dtype=object)
    if arr.shape != (n,):
        raise InputError("units", f"a string or {n} strings", f"shape {arr.shape}")
    imperial = arr == "imperial"
    bad = ~(imperial | (arr == "si"))
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise InputError("units", "'imperial' or 'si'", _got(arr[i]), index=None if n == 1 else i)
    return np.asarray(imperial, dtype=np.bool_), [str(u) for u in arr]


_REQUIRED = tuple(i.name for i in INPUTS if i.required)
_CONTROL_PLACES = frozenset(k for k, i in enumerate(INPUTS) if i.control)


def _whole_columns(columns: Mapping[str, Any], nulls: bool) -> None:
    """The rules a whole column breaks for every row at once: a required field or both of an
    exactly-one pair absent, or (without ``nulls``, where no row can leave one out) both of a
    pair given."""
    for name in _REQUIRED:
        if columns.get(name) is None:
            raise InputError(name, "present (a column, or one number for every row)", "nothing")
    for a, b in PAIRS:
        has_a, has_b = columns.get(a) is not None, columns.get(b) is not None
        if has_a == has_b and not (has_a and nulls):
            raise InputError(f"{a}/{b}", f"exactly one of '{a}' or '{b}'",
                             "both" if has_a else "neither")  # fmt: skip


def _from_columns(
    columns: Mapping[str, ArrayLike | None], units: str | Sequence[str] | NDArray[Any], nulls: bool
) -> Batch:
    if not isinstance(columns, Mapping):
        raise InputError("columns", "a mapping of field names to columns", _got(columns))
    columns = _unalias(columns, "", None)
    unknown = sorted(set(columns) - _COLUMNS, key=str)
    if unknown:
        raise _unknown(unknown[0], RAW, "one of the aircraft's fields", None)
    n = _length(columns)
    if n == 0:
        raise InputError("columns", "at least one aircraft", "empty columns")
    imperial, unit_list = _units(units, n)
    values: list[Any] = [columns.get(name) for name in RAW]
    lists = [v for v in values if v is not None]
    if (
        all(type(v) is list and len(v) == n for v in lists)
        and set(map(type, itertools.chain.from_iterable(lists))) <= _NUMBERS
    ):
        # The usual columns, lists of plain numbers of one length: converted at once.
        try:
            given_row = np.array([v is not None for v in values])
            raw = np.array([[np.nan] * n if v is None else v for v in values], dtype=np.float64)
            _whole_columns(columns, nulls)
            return Batch(np.ascontiguousarray(raw.T), np.tile(given_row, (n, 1)), imperial,
                         [None] * n, unit_list)  # fmt: skip
        except OverflowError:
            pass  # a number too large: found and named below
    raw = np.empty((n, len(RAW)))
    given = np.empty((n, len(RAW)), dtype=bool)
    for k, name in enumerate(RAW):
        # A control column may always leave a row out: that design has no such control.
        raw[:, k], given[:, k] = _column(name, values[k], n, nulls or k in _CONTROL_PLACES)
    _whole_columns(columns, nulls)  # after each column's own values: their errors come first
    return Batch(raw, given, imperial, [None] * n, unit_list)


def normalize(
    data: Any,
    units: str | Sequence[str] | NDArray[Any] | None = None,
    *,
    collect: bool = False,
    nulls: bool = True,
    handling_qualities: Mapping[str, Any] | None = None,
    check: bool = True,
) -> Batch:
    """Normalize and check one or many aircraft, in any of drcore's input forms.

    Parameters
    ----------
    data : Aircraft, mapping, sequence of them, or columns
        Without ``units``: an :class:`Aircraft`, a mapping in the contract's request shape
        (derivatives nested under ``derivatives``, ``units`` inside), or a sequence of them.
        With ``units``: columns, a mapping of field name (derivatives at top level) to a number
        or a 1-D sequence; scalars broadcast.
    units : str or sequence of str, optional
        The columns' units, ``"imperial"`` or ``"si"``, for all rows or one per row.
    collect : bool
        False: the first bad aircraft raises. True: each bad aircraft's error is kept in
        ``Batch.errors`` and the others are still checked (problems of a whole column, such as
        an unknown field, still raise).
    nulls : bool
        For columns: whether a list may hold None where a row does not give that field (a
        control derivative's always may: that aircraft has no such control).
    handling_qualities : mapping, optional
        MIL-F-8785C ``{"class", "category", "flight_phase"}`` for every aircraft that does not
        give its own.
    check : bool
        Whether to check each aircraft's values (ranges, pairs, the inertia bound) here. False
        for a caller that solves the batch next: the kernel checks each row as it solves it
        (``Solution.status``, which :func:`add_failed_checks` turns into these errors), so that
        an aircraft is checked once. The shape of each input is checked either way.

    Returns
    -------
    Batch

    Raises
    ------
    InputError
        Naming the parameter that is missing, unknown, of the wrong kind or out of range, what
        was expected, what was got, and the row index when there are several rows.

    Examples
    --------
    >>> from drcore import examples
    >>> jet = examples()["jet-transport"]
    >>> normalize([jet, jet]).n
    2
    >>> cols = {k: v for k, v in jet.items() if k not in ("name", "units", "derivatives")}
    >>> cols.update(jet["derivatives"], span=[120.0, -1.0])
    >>> normalize(cols, "imperial")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    drcore.errors.InputError: Parameter 'span' must be a finite number > 0; got -1.0 at index 1...
    """
    if units is not None:
        batch = _from_columns(data, units, nulls)
    elif isinstance(data, Aircraft | Mapping):
        batch = _from_rows([data])
    elif isinstance(data, Sequence) and not isinstance(data, str | bytes):
        batch = _from_rows(data)
    else:
        raise InputError("aircraft", "an aircraft or a list of them", _got(type(data).__name__))
    if handling_qualities is not None:
        standards = _Standards()
        for s in batch.standards:  # the aircraft's own keep their places
            standards.place(s, None)
        codes = _hq_codes(handling_qualities, None, standards)
        hq = batch.hq if batch.hq is not None else np.full((batch.n, 4), -1, dtype=np.int64)
        hq[hq[:, 0] < 0] = codes
        batch = Batch(batch.raw, batch.given, batch.imperial, batch.names, batch.units,
                      batch.errors, hq, batch.body_axes, tuple(standards.sets))  # fmt: skip
    if check:
        status = np.empty(batch.n, dtype=np.int64)
        with parallel(batch.n) as serial:
            _check(batch.raw, batch.given, batch.imperial, status, serial)
        add_failed_checks(batch, status)
    if batch.errors and not collect:
        raise batch.errors[min(batch.errors)]
    return batch


def add_failed_checks(batch: Batch, status: NDArray[np.int64]) -> None:
    """Each aircraft's failed check (``status``, a row's code of :func:`checks.resolve`, 0 where
    it passed: this module's or the kernel's, which checks each row as it solves it) as its
    :class:`InputError` in ``batch.errors``, where it has none already."""
    multi = batch.n > 1
    for i in np.flatnonzero(status).tolist() if np.count_nonzero(status) else ():
        if i not in batch.errors:
            batch.errors[i] = input_error(int(status[i]), batch.raw, i, i if multi else None)


@dataclass(frozen=True, slots=True, kw_only=True)
class Aircraft:
    """One aircraft at one flight condition, with its lateral stability derivatives.

    Units are those of ``units``: imperial (ft, ft^2, lbf, slug, slug ft^2, ft/s, slug/ft^3) or SI
    (m, m^2, N, kg, kg m^2, m/s, kg/m^3). Give exactly one of ``weight``/``mass`` and one of
    ``density``/``altitude`` (geometric, standard atmosphere). Rate derivatives are per
    p b/2V0 and r b/2V0, angles in radians. The control derivatives (``CY_da`` ... ``Cn_dr``, per
    radian of aileron and rudder) are optional: None, the aircraft has no such control. Checked
    on construction.

    Examples
    --------
    >>> from drcore import Aircraft
    >>> ac = Aircraft(units="imperial", wing_area=185, span=33, weight=2800, ixx=1000,
    ...               izz=3500, airspeed=180, density=0.0023769, CY_beta=-0.56, CY_rbar=0.24,
    ...               Cl_beta=-0.075, Cl_pbar=-0.41, Cl_rbar=0.105, Cn_beta=0.07,
    ...               Cn_pbar=-0.0575, Cn_rbar=-0.125)
    >>> ac.span
    33
    """

    units: str
    wing_area: float
    span: float
    ixx: float
    izz: float
    airspeed: float
    CY_beta: float
    CY_rbar: float
    Cl_beta: float
    Cl_pbar: float
    Cl_rbar: float
    Cn_beta: float
    Cn_pbar: float
    Cn_rbar: float
    CY_pbar: float = 0.0
    ixz: float = 0.0
    CY_da: float | None = None
    CY_dr: float | None = None
    Cl_da: float | None = None
    Cl_dr: float | None = None
    Cn_da: float | None = None
    Cn_dr: float | None = None
    weight: float | None = None
    mass: float | None = None
    density: float | None = None
    altitude: float | None = None
    gravity: float | None = None
    name: str | None = None
    handling_qualities: Mapping[str, str] | None = None
    inertia_axes: str | None = None
    alpha_deg: float | None = None

    def options(self) -> dict[str, Any]:
        """The options beside the numbers: handling qualities, inertia axes (None: not given)."""
        return {k: getattr(self, k) for k in OPTIONS}

    def __post_init__(self) -> None:
        if self.name is not None and not isinstance(self.name, str):
            raise InputError("name", "a string", _got(self.name))
        if self.units not in UNITS:
            raise InputError("units", "'imperial' or 'si'", _got(self.units))
        normalize(self)

    def columns(self) -> dict[str, Any]:
        """The aircraft's numeric fields, by contract name, None where not given."""
        return {f.name: getattr(self, f.name) for f in fields(self) if f.name in _COLUMNS}

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> Aircraft:
        """Build from the HTTP contract's request shape (derivatives nested under
        ``derivatives``).

        Examples
        --------
        >>> from drcore import Aircraft, examples
        >>> Aircraft.from_dict(examples()["jet-transport"]).span
        120.0
        """
        normalize(data)  # every check, with its message, once
        flat, units, name = _flatten(data, None)
        given = {k: v for k, v in zip(RAW, flat, strict=True) if v is not None}
        given |= {k: data[k] for k in OPTIONS if data.get(k) is not None}
        given |= {"units": units, "name": name}
        # Checked above: the fields are set as the constructor would, without its second check.
        obj = object.__new__(cls)
        for f in fields(cls):
            object.__setattr__(obj, f.name, given.get(f.name, f.default))
        return obj

    def to_dict(self) -> dict[str, Any]:
        """The contract's request shape, fields that were not given left out."""
        raw = asdict(self)
        out = {k: v for k, v in raw.items() if k not in DERIVATIVES and v is not None}
        if self.handling_qualities is not None:
            out["handling_qualities"] = dict(self.handling_qualities)
        out["derivatives"] = {d: raw[d] for d in DERIVATIVES if raw[d] is not None}
        return out
