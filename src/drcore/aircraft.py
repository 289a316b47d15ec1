"""The aircraft: its input type, and the one function that normalizes and checks inputs.

Every path into the solvers (one :class:`Aircraft`, a list of them, or columns of arrays) goes
through :func:`normalize_columns`, so a value is checked the same way whichever door it came in by.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass, fields
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from drcore.atmosphere import ALTITUDE_RANGE_M, FT, SLUG_PER_FT3
from drcore.atmosphere import density as standard_density
from drcore.errors import InputError

try:
    from drcore import _splice
except ImportError:  # built without a compiler: NumPy reads the lists, the same values
    _splice = None  # type: ignore[assignment]

_FLOATS = None if _splice is None else _splice.floats
"""The C reader of a list of plain numbers (``drcore/_splice.c``), or None (tests set it to
compare the two paths)."""

__all__ = [
    "DERIVATIVES",
    "GRAVITY",
    "UNITS",
    "Aircraft",
    "Checked",
    "Inputs",
    "check_columns",
    "normalize_columns",
]

UNITS = ("imperial", "si")
GRAVITY = {"imperial": 32.174, "si": 9.80665}
DERIVATIVES = (
    "CY_beta",
    "CY_pbar",
    "CY_rbar",
    "Cl_beta",
    "Cl_pbar",
    "Cl_rbar",
    "Cn_beta",
    "Cn_pbar",
    "Cn_rbar",
)
_POSITIVE = ("wing_area", "span", "ixx", "izz", "airspeed")
_OPTIONAL_DEFAULTS = {"ixz": 0.0, "CY_pbar": 0.0}
_KNOWN = frozenset(
    (*_POSITIVE, "weight", "mass", "ixz", "density", "altitude", "gravity", "units", "name")
) | frozenset(DERIVATIVES)

F64 = NDArray[np.float64]


@dataclass(frozen=True, slots=True)
class Inputs:
    """Checked inputs of N aircraft as float arrays of shape (N,), in one consistent unit system
    per row (the solvers only ever form dimensionless ratios, so units need not agree across rows).
    """

    wing_area: F64
    span: F64
    mass: F64
    ixx: F64
    izz: F64
    ixz: F64
    airspeed: F64
    density: F64
    gravity: F64
    CY_beta: F64
    CY_pbar: F64
    CY_rbar: F64
    Cl_beta: F64
    Cl_pbar: F64
    Cl_rbar: F64
    Cn_beta: F64
    Cn_pbar: F64
    Cn_rbar: F64

    @property
    def n(self) -> int:
        return int(self.span.shape[0])


class _Said(str):
    """A description standing in for a value in a message ("nothing", "both")."""

    def __repr__(self) -> str:
        return str(self)


def _got(value: Any) -> str:
    text = repr(value)
    return text if len(text) <= 60 else text[:57] + "..."


@dataclass(frozen=True, slots=True)
class Checked:
    """Inputs of the rows that passed, their positions in the original columns, and an error for
    each row that did not (first problem found, by row)."""

    inputs: Inputs
    rows: NDArray[np.intp]
    errors: dict[int, InputError]


class _Checker:
    """Collects failures row by row; in raise mode the first failure raises at once."""

    def __init__(self, n: int, collect: bool, nulls: bool = True) -> None:
        self.n = n
        self.collect = collect
        self.nulls = nulls  # whether None in a list of an optional field means "not given"
        self.errors: dict[int, InputError] = {}

    def fail(self, param: str, expected: str, bad: NDArray[np.bool_], values: Any) -> None:
        if not bad.any():
            return
        rows = np.flatnonzero(bad)
        if not self.collect:
            i = int(rows[0])
            raise InputError(param, expected, _got(_item(values, i)), index=self._index(i))
        for i in rows.tolist():
            if i not in self.errors:
                self.errors[i] = InputError(param, expected, _got(_item(values, i)), index=i)

    def _index(self, i: int) -> int | None:
        return None if self.n == 1 else i


def _item(values: Any, i: int) -> Any:
    if isinstance(values, np.ndarray):
        return values.item(i) if values.ndim else values.item()
    if isinstance(values, list | tuple):
        return values[i]
    return values


_NUMBER_TYPES = frozenset((float, int, np.float64, np.float32, np.int64, np.int32))


def _column(
    check: _Checker, name: str, value: Any, optional: bool
) -> tuple[F64, NDArray[np.bool_]]:
    """A field as floats (0 where absent) and the mask of rows that gave it."""
    n = check.n
    if value is None:
        return np.zeros(n), np.zeros(n, dtype=bool)
    if type(value) is list and len(value) == n and _FLOATS is not None:
        # A JSON column of plain numbers, the common case: read in one pass in C (a type scan
        # and NumPy's asarray cost some 20 times more), then checked like any array below.
        arr = np.empty(n)
        if _FLOATS(value, arr):
            value = arr
    kinds = set(map(type, value)) if isinstance(value, list | tuple) else None
    if kinds is not None and optional and check.nulls and type(None) in kinds:
        present = np.array([v is not None for v in value], dtype=bool)
        value = [0.0 if v is None else v for v in value]
        kinds = set(map(type, value))
    else:
        present = None
    if isinstance(value, bool | str | bytes):
        raise InputError(name, "a finite number", _got(value))
    # A list of plain numbers is the common case: one pass over the types, in C, clears it.
    if (
        kinds is not None
        and not kinds <= _NUMBER_TYPES
        and any(isinstance(v, bool | str | bytes) or v is None for v in value)
    ):
        bad = np.array([isinstance(v, bool | str | bytes) or v is None for v in value])
        check.fail(name, "a finite number", bad, value)
        value = [0.0 if isinstance(v, bool | str | bytes) or v is None else v for v in value]
    try:
        arr = np.asarray(value)
        if arr.dtype == np.bool_ or arr.dtype.kind not in "iuf":
            raise TypeError(arr.dtype)
        arr = np.atleast_1d(arr.astype(np.float64, copy=False))
    except (TypeError, ValueError) as exc:
        raise InputError(name, "a finite number or a 1-D array of them", _got(value)) from exc
    if arr.ndim != 1:
        raise InputError(name, "a number or a 1-D array", f"shape {arr.shape}")
    if arr.shape[0] != n:
        if arr.shape[0] != 1:
            raise InputError(
                name, f"of length {n} like the other columns", f"length {arr.shape[0]}"
            )
        arr = np.broadcast_to(arr, (n,))
    if present is None:
        present = np.ones(n, dtype=bool)
        if np.isfinite(arr).all():  # the usual column: nothing to set aside
            return arr, present
    bad = present & ~np.isfinite(arr)
    check.fail(name, "a finite number", bad, arr)
    return np.where(bad | ~present, 0.0, arr), present


def _units_column(units: str | Sequence[str] | NDArray[Any], n: int) -> NDArray[np.bool_]:
    """True where a row is imperial."""
    if isinstance(units, str):
        if units not in UNITS:
            raise InputError("units", "'imperial' or 'si'", _got(units))
        return np.full(n, units == "imperial")
    arr = np.asarray(units, dtype=object)
    if arr.shape != (n,):
        raise InputError("units", f"a string or {n} strings", f"shape {arr.shape}")
    imperial = arr == "imperial"
    bad = ~(imperial | (arr == "si"))
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise InputError("units", "'imperial' or 'si'", _got(arr[i]), index=None if n == 1 else i)
    return np.asarray(imperial, dtype=np.bool_)


def _length(columns: Mapping[str, Any]) -> int:
    for key, value in columns.items():
        if key in ("units", "name") or value is None:
            continue
        if isinstance(value, list | tuple):  # even a ragged one, which np.ndim cannot shape
            return len(value)
        if np.ndim(value) == 0:
            continue
        try:
            return len(value)
        except TypeError:
            continue
    return 1


def _normalize(
    columns: Mapping[str, ArrayLike | None],
    units: str | Sequence[str] | NDArray[Any],
    collect: bool,
    nulls: bool = True,
) -> Checked:
    # Extreme finite inputs may overflow on the way (weight / g, ixz^2); every such row is then
    # caught by a check below, so the warnings themselves say nothing new.
    with np.errstate(all="ignore"):
        return _normalize_quietly(columns, units, collect, nulls)


def _normalize_quietly(
    columns: Mapping[str, ArrayLike | None],
    units: str | Sequence[str] | NDArray[Any],
    collect: bool,
    nulls: bool,
) -> Checked:
    unknown = sorted(set(columns) - _KNOWN)
    if unknown:
        raise InputError(unknown[0], "one of the aircraft's fields", "an unknown field")
    n = _length(columns)
    if n == 0:
        raise InputError("columns", "at least one aircraft", "empty columns")
    check = _Checker(n, collect, nulls)
    imperial = _units_column(units, n)
    out: dict[str, F64] = {}
    for name in (*_POSITIVE, *DERIVATIVES, "ixz"):
        optional = name in _OPTIONAL_DEFAULTS
        value, present = _column(check, name, columns.get(name), optional)
        given = bool(present.all())
        if optional and not given:
            value = np.where(present, value, _OPTIONAL_DEFAULTS[name])
        elif not given:
            check.fail(name, "present (a finite number)", ~present, _Said("nothing"))
        out[name] = value
        # One reduction settles the usual column (NaN fails it and takes the row test).
        if name in _POSITIVE and not value.min() > 0.0:
            check.fail(name, "a finite number > 0", present & ~(value > 0.0), value)

    g, has_g = _column(check, "gravity", columns.get("gravity"), True)
    check.fail("gravity", "a finite number > 0", has_g & ~(g > 0.0), g)
    gravity = np.where(imperial, GRAVITY["imperial"], GRAVITY["si"])
    if has_g.any():
        gravity = np.where(has_g, g, gravity)
        gravity = np.where(gravity > 0.0, gravity, 1.0)

    w, has_w = _column(check, "weight", columns.get("weight"), True)
    m, has_m = _column(check, "mass", columns.get("mass"), True)
    check.fail("weight/mass", "exactly one of 'weight' or 'mass'", has_w & has_m, _Said("both"))
    check.fail(
        "weight/mass", "exactly one of 'weight' or 'mass'", ~has_w & ~has_m, _Said("neither")
    )
    check.fail("weight", "a finite number > 0", has_w & ~(w > 0.0), w)
    check.fail("mass", "a finite number > 0", has_m & ~(m > 0.0), m)
    mass = w / gravity if has_w.all() else np.where(has_w, w / gravity, m)
    check.fail("weight", "a value giving a finite mass (weight / gravity)", ~np.isfinite(mass), w)

    rho, has_rho = _column(check, "density", columns.get("density"), True)
    alt, has_alt = _column(check, "altitude", columns.get("altitude"), True)
    check.fail(
        "density/altitude",
        "exactly one of 'density' or 'altitude'",
        has_rho & has_alt,
        _Said("both"),
    )
    check.fail(
        "density/altitude",
        "exactly one of 'density' or 'altitude'",
        ~has_rho & ~has_alt,
        _Said("neither"),
    )
    check.fail("density", "a finite number > 0", has_rho & ~(rho > 0.0), rho)
    if has_alt.any():
        alt_m = np.where(imperial, alt * FT, alt)
        lo, hi = ALTITUDE_RANGE_M
        outside = has_alt & ~((alt_m >= lo) & (alt_m <= hi))
        expected = (
            f"within the standard atmosphere's range {lo:.0f} .. {hi:.0f} m "
            f"({lo / FT:.0f} .. {hi / FT:.0f} ft)"
        )
        check.fail("altitude", expected, outside, alt)
        rho_si = standard_density(np.clip(alt_m, lo, hi), "si")
        rho = np.where(has_alt, np.where(imperial, rho_si / SLUG_PER_FT3, rho_si), rho)

    # The roll-yaw mass matrix must be invertible: I_xz^2 < I_xx I_zz.
    ixz = out["ixz"]
    check.fail(
        "ixz", "smaller in magnitude than sqrt(ixx * izz)", ~(ixz**2 < out["ixx"] * out["izz"]), ixz
    )
    inputs = Inputs(mass=mass, density=rho, gravity=gravity, **out)
    if not check.errors:
        return Checked(inputs=inputs, rows=np.arange(n), errors={})
    keep = np.ones(n, dtype=bool)
    keep[list(check.errors)] = False
    rows = np.flatnonzero(keep)
    kept = Inputs(**{f: getattr(inputs, f)[rows] for f in Inputs.__slots__})
    return Checked(inputs=kept, rows=rows, errors=check.errors)


def normalize_columns(
    columns: Mapping[str, ArrayLike | None],
    units: str | Sequence[str] | NDArray[Any],
    *,
    nulls: bool = True,
) -> Inputs:
    """Check and normalize the inputs of one or many aircraft; raise on the first problem.

    Parameters
    ----------
    columns : mapping
        Field name (as in the HTTP contract, derivatives at top level) to a number or a 1-D
        sequence; scalars broadcast. ``weight`` or ``mass``, and ``density`` or ``altitude``:
        exactly one of each per row (a list may hold None where a row gives the other).
        ``ixz``, ``CY_pbar`` default to 0 and ``gravity`` to the units' standard g.
    units : str or sequence of str
        ``"imperial"`` or ``"si"``, for all rows or one per row.
    nulls : bool
        Whether a list may hold None for a row that does not give that field (the default);
        False refuses None as a value, as the HTTP contract's columns do.

    Returns
    -------
    Inputs
        Float arrays of shape (N,), mass and density resolved.

    Raises
    ------
    InputError
        Naming the first parameter that is missing, unknown, non-finite or out of range, what was
        expected, what was got, and the row index when there are several rows.

    Examples
    --------
    >>> from drcore import examples
    >>> jet = examples()["jet-transport"]
    >>> cols = {k: v for k, v in jet.items() if k not in ("name", "units", "derivatives")}
    >>> cols.update(jet["derivatives"], span=[120.0, -1.0])
    >>> normalize_columns(cols, "imperial")  # doctest: +ELLIPSIS
    Traceback (most recent call last):
    ...
    drcore.errors.InputError: Parameter 'span' must be a finite number > 0; got -1.0 at index 1...
    """
    return _normalize(columns, units, collect=False, nulls=nulls).inputs


def check_columns(
    columns: Mapping[str, ArrayLike | None],
    units: str | Sequence[str] | NDArray[Any],
) -> Checked:
    """Like :func:`normalize_columns`, but a bad row is set aside with its error instead of
    failing the rest (only whole-column problems, such as an unknown field, still raise)."""
    return _normalize(columns, units, collect=True)


@dataclass(frozen=True, slots=True, kw_only=True)
class Aircraft:
    """One aircraft at one flight condition, with its lateral stability derivatives.

    Units are those of ``units``: imperial (ft, ft^2, lbf, slug, slug ft^2, ft/s, slug/ft^3) or SI
    (m, m^2, N, kg, kg m^2, m/s, kg/m^3). Give exactly one of ``weight``/``mass`` and one of
    ``density``/``altitude`` (geometric, standard atmosphere). Rate derivatives are per
    p b/2V0 and r b/2V0, angles in radians. Checked on construction.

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
    weight: float | None = None
    mass: float | None = None
    density: float | None = None
    altitude: float | None = None
    gravity: float | None = None
    name: str | None = None

    def __post_init__(self) -> None:
        if self.name is not None and not isinstance(self.name, str):
            raise InputError("name", "a string", _got(self.name))
        normalize_columns(self.columns(), self.units)

    def columns(self) -> dict[str, Any]:
        """The aircraft's numeric fields, by contract name, None where not given."""
        return {
            f.name: getattr(self, f.name) for f in fields(self) if f.name not in ("units", "name")
        }

    @classmethod
    def from_dict(cls, data: Mapping[str, Any]) -> Aircraft:
        """Build from the HTTP contract's request shape (derivatives nested under ``derivatives``).

        Examples
        --------
        >>> from drcore import Aircraft, examples
        >>> Aircraft.from_dict(examples()["jet-transport"]).span
        120.0
        """
        if not isinstance(data, Mapping):
            raise InputError("aircraft", "an object", _got(type(data).__name__))
        flat = {k: v for k, v in data.items() if k not in ("derivatives", "methods")}
        derivs = data.get("derivatives")
        if derivs is None:
            raise InputError("derivatives", "an object of the nine derivatives", "nothing")
        if not isinstance(derivs, Mapping):
            raise InputError("derivatives", "an object", _got(derivs))
        unknown = sorted(set(derivs) - set(DERIVATIVES))
        if unknown:
            raise InputError(
                f"derivatives.{unknown[0]}", "one of " + ", ".join(DERIVATIVES), "an unknown field"
            )
        unknown = sorted(set(flat) - _KNOWN)
        if unknown:
            raise InputError(unknown[0], "one of the aircraft's fields", "an unknown field")
        misplaced = sorted(set(flat) & set(DERIVATIVES))
        if misplaced:
            raise InputError(misplaced[0], "inside 'derivatives'", "it at top level")
        if "units" not in flat:
            raise InputError("units", "'imperial' or 'si'", "nothing")
        for d in DERIVATIVES:
            if d not in derivs and d != "CY_pbar":
                raise InputError(d, "present (a finite number)", "nothing")
        return cls(**flat, **derivs)

    def to_dict(self) -> dict[str, Any]:
        """The contract's request shape, fields that were not given left out."""
        raw = asdict(self)
        out = {k: v for k, v in raw.items() if k not in DERIVATIVES and v is not None}
        out["derivatives"] = {d: raw[d] for d in DERIVATIVES}
        return out
