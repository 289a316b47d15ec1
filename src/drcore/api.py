"""The library's entry points: one aircraft, a list of them, or columns, all on one kernel."""

from __future__ import annotations

import operator
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass
from itertools import repeat
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from drcore.aircraft import DERIVATIVES, Aircraft, Checked, Inputs, check_columns, normalize_columns
from drcore.errors import InputError
from drcore.kernel import (
    DEFAULT_METHODS,
    WARNING_CODES,
    Solution,
    check_methods,
    masked_columns,
    solve,
)
from drcore.ratios import Ratios, compute_ratios
from drcore.report import DutchRollReport
from drcore.report_json import Dumps, report_blocks, report_texts, stdlib_dumps
from drcore.reporting import complexes, floats, reports, warning_message
from drcore.scalar import attempt

__all__ = [
    "SWEEP_PARAMETERS",
    "BatchText",
    "evaluate",
    "evaluate_batch",
    "evaluate_batch_json",
    "evaluate_columns",
    "evaluate_plain",
    "inputs_of",
    "sweep",
]

_FIELDS = (
    "wing_area",
    "span",
    "weight",
    "mass",
    "ixx",
    "izz",
    "ixz",
    "airspeed",
    "density",
    "altitude",
    "gravity",
    *DERIVATIVES,
)
_TOP = frozenset((*_FIELDS, "units", "name")) - frozenset(DERIVATIVES)
_DERIVS = frozenset(DERIVATIVES)
_TOP_AND_DERIVS = _TOP | {"derivatives"}


def _flat(a: Aircraft | Mapping[str, Any], i: int) -> dict[str, Any]:
    """One aircraft's fields, flat, checked for shape only (values are checked in columns)."""
    if type(a) is dict:  # the JSON case, without the cost of abstract-class checks
        derivs = a.get("derivatives")
        if (
            type(derivs) is dict
            and _TOP_AND_DERIVS.issuperset(a)
            and _DERIVS.issuperset(derivs)
            and type(a.get("name", "")) is str
        ):
            return {**a, **derivs}
    if isinstance(a, Aircraft):
        return {**a.columns(), "units": a.units, "name": a.name}
    if not isinstance(a, Mapping):
        raise InputError("aircraft", "an object", type(a).__name__, index=i)
    derivs = a.get("derivatives")
    if not isinstance(derivs, Mapping):
        raise InputError(
            "derivatives", "an object of the nine derivatives", repr(derivs)[:60], index=i
        )
    if not _TOP_AND_DERIVS.issuperset(a.keys()):
        extra = set(a) - _TOP - {"derivatives"}
        raise InputError(
            sorted(extra)[0], "one of the aircraft's fields", "an unknown field", index=i
        )
    if not _DERIVS.issuperset(derivs.keys()):
        extra = set(derivs) - _DERIVS
        name = sorted(extra)[0]
        raise InputError(
            f"derivatives.{name}", "one of " + ", ".join(DERIVATIVES), "an unknown field", index=i
        )
    label = a.get("name")
    if label is not None and not isinstance(label, str):
        raise InputError("name", "a string", repr(label)[:60], index=i)
    return {**a, **derivs}


def _stack_rows(
    rows: list[dict[str, Any]],
) -> tuple[dict[str, list[Any]], list[Any], list[str | None]]:
    cols = _columns_of(rows, _FIELDS)
    units = list(map(dict.get, rows, repeat("units")))
    return cols, units, list(map(dict.get, rows, repeat("name")))


def _columns_of(
    rows: list[dict[str, Any]], fields: Iterable[str], keys: set[str] | None = None
) -> dict[str, list[Any]]:
    """The fields as columns (``keys``, if given, holds every key that any row has)."""
    cols: dict[str, list[Any]] = {}
    for k in fields:
        if keys is not None and k not in keys:
            continue
        try:  # most fields are in every row: itemgetter over map runs in C
            cols[k] = list(map(operator.itemgetter(k), rows))
        except KeyError:  # an optional field: absent from some rows, perhaps from all
            if any(map(operator.contains, rows, repeat(k))):
                values = list(map(dict.get, rows, repeat(k)))
                if any(x is not None for x in values):
                    cols[k] = values
    return cols


_TOP_FIELDS = tuple(f for f in _FIELDS if f in _TOP)
_UNITS = frozenset(("imperial", "si"))


def _stack_json(
    aircraft: Sequence[Any],
) -> tuple[dict[str, list[Any]], list[Any], list[str | None]] | None:
    """``_stack_rows`` of ``_flat`` of every aircraft, for a batch of JSON objects that are all
    plainly the contract's shape; None if any is not (the row-by-row path then says which).
    Every check is one pass in C over the whole batch rather than a few per aircraft."""
    if not isinstance(aircraft, list) or set(map(type, aircraft)) != {dict}:
        return None
    derivs: list[Any] = list(map(dict.get, aircraft, repeat("derivatives")))
    if set(map(type, derivs)) != {dict}:
        return None
    top_keys: set[str] = set().union(*aircraft)
    deriv_keys: set[str] = set().union(*derivs)
    if not (_TOP_AND_DERIVS.issuperset(top_keys) and _DERIVS.issuperset(deriv_keys)):
        return None
    names = list(map(dict.get, aircraft, repeat("name")))
    if not {type(x) for x in names} <= {str, type(None)}:
        return None
    units = list(map(dict.get, aircraft, repeat("units")))
    if set(map(type, units)) != {str} or not _UNITS.issuperset(units):
        return None
    cols = _columns_of(aircraft, _TOP_FIELDS, top_keys)
    cols.update(_columns_of(derivs, DERIVATIVES, deriv_keys))
    return {k: cols[k] for k in _FIELDS if k in cols}, units, names


def _check_units(units: list[Any]) -> None:
    for i, u in enumerate(units):
        if u not in ("imperial", "si"):
            got = "nothing" if u is None else repr(u)[:60]
            raise InputError(
                "units", "'imperial' or 'si'", got, index=None if len(units) == 1 else i
            )


def _overflow_rows(inp: Inputs) -> NDArray[np.bool_]:
    return _checked_ratios(inp)[0]


def _checked_ratios(inp: Inputs) -> tuple[NDArray[np.bool_], Ratios]:
    """Rows whose ratios, or whose time scale b/(2 V0) either way up, leave the range where
    every derived quantity stays finite; and the ratios, for the solver to reuse."""
    r = compute_ratios(inp)
    bad = np.zeros(inp.n, dtype=bool)
    with np.errstate(all="ignore"):
        for value in (*r.as_named().values(), r.ts, r.ex, r.ez):
            # Two reductions settle the usual column; NaN fails them and takes the row check.
            if inp.n and value.min() >= -_RANGE and value.max() <= _RANGE:
                continue
            bad |= ~(np.abs(value) <= _RANGE)
        if inp.n and not r.ts.min() >= 1.0 / _RANGE:  # ts > 0 here: 1 / ts <= _RANGE
            bad |= ~(np.abs(r.ts) >= 1.0 / _RANGE)
    return bad, r


_RANGE = 1e150
_OVERFLOW = (
    "aircraft",
    "inputs whose dimensionless ratios and time scale b/(2 V0) are representable "
    f"(|R| <= {_RANGE:g} and {1 / _RANGE:g} <= b/(2 V0) <= {_RANGE:g})",
)


def inputs_of(aircraft: Sequence[Aircraft | Mapping[str, Any]]) -> Inputs:
    """Stack aircraft (objects or contract-shaped mappings) into checked input columns.

    Raises
    ------
    InputError
        For the first bad aircraft, with its index.
    """
    cols, units, _ = _stack_rows([_flat(a, i) for i, a in enumerate(aircraft)])
    _check_units(units)
    inp = normalize_columns(cols, units)
    bad = _overflow_rows(inp)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise InputError(*_OVERFLOW, "values that overflow them", index=None if inp.n == 1 else i)
    return inp


def evaluate_batch(
    aircraft: Sequence[Aircraft | Mapping[str, Any]],
    methods: Iterable[str] | str = DEFAULT_METHODS,
    *,
    errors: str = "raise",
) -> list[Any]:
    """Evaluate many aircraft in one vectorized call; one report each, in order.

    Parameters
    ----------
    aircraft : sequence of Aircraft or mappings
        Mappings in the contract's request shape (derivatives nested under ``derivatives``).
    methods : iterable of str
        Any of ``"exact"``, ``"traditional"``, ``"improved"``, ``"full"``.
    errors : {"raise", "collect"}
        ``"raise"``: the first bad aircraft raises :class:`InputError` (with its index).
        ``"collect"``: a bad aircraft gets its :class:`InputError` in its place in the result and
        the others are still evaluated.

    Returns
    -------
    list
        Report dicts shaped like the contract's ``DutchRollReport`` (and, with
        ``errors="collect"``, InputError instances where an aircraft was invalid).

    Examples
    --------
    >>> from drcore import evaluate_batch, examples
    >>> reps = evaluate_batch(list(examples().values()))
    >>> [round(r["methods"]["exact"]["eigenvalue"]["im"], 5) for r in reps]
    [0.2179, 0.11127]
    """
    chosen = check_methods(methods)
    if errors not in ("raise", "collect"):
        raise InputError("errors", "'raise' or 'collect'", repr(errors))
    prepared = _prepare(aircraft)
    out: list[Any] = [None] * len(aircraft)
    for i, err in prepared.errors.items():
        out[i] = err
    if errors == "raise" and prepared.errors:
        raise prepared.errors[min(prepared.errors)]
    if prepared.rows:
        sol = solve(prepared.inputs, chosen)
        for i, rep in zip(prepared.rows, reports(sol, prepared.names, prepared.units), strict=True):
            out[i] = rep
    return out


@dataclass(frozen=True, slots=True)
class _Prepared:
    """A batch after checking: the inputs of the good rows, where they were, the errors."""

    inputs: Inputs
    rows: list[int]
    names: list[str | None]
    units: list[str]
    errors: dict[int, InputError]


def _prepare(aircraft: Sequence[Aircraft | Mapping[str, Any]]) -> _Prepared:
    n = len(aircraft)

    def at(i: int) -> int | None:
        return None if n == 1 else i

    errors: dict[int, InputError] = {}
    stacked = _stack_json(aircraft) if n > 1 else None
    if stacked is not None:
        good = list(range(n))
        cols, units, names = stacked
        return _checked(good, cols, units, names, errors, at)
    good = []
    flat_rows: list[dict[str, Any]] = []
    for i, a in enumerate(aircraft):
        try:
            flat = _flat(a, i)
            if flat.get("units") not in ("imperial", "si"):
                _check_units([flat.get("units")])
        except InputError as exc:
            errors[i] = InputError(exc.param, exc.expected, exc.got, index=at(i))
            continue
        good.append(i)
        flat_rows.append(flat)
    if not flat_rows:
        return _Prepared(Inputs(*(np.zeros(0) for _ in Inputs.__slots__)), [], [], [], errors)
    cols, units, names = _stack_rows(flat_rows)
    return _checked(good, cols, units, names, errors, at)


def _checked(
    good: list[int],
    cols: dict[str, list[Any]],
    units: list[Any],
    names: list[str | None],
    errors: dict[int, InputError],
    at: Callable[[int], int | None],
) -> _Prepared:
    """The rows ``good`` of a batch (stacked as ``cols``), checked by value."""
    checked: Checked = check_columns(cols, units)
    for k, e in checked.errors.items():
        errors[good[k]] = InputError(e.param, e.expected, e.got, index=at(good[k]))
    kept, inp = checked.rows, checked.inputs
    bad = _overflow_rows(inp)
    if bad.any():
        for k in kept[bad].tolist():
            errors[good[k]] = InputError(*_OVERFLOW, "values that overflow them", index=at(good[k]))
        kept = kept[~bad]
        inp = Inputs(**{f: getattr(inp, f)[~bad] for f in Inputs.__slots__})
    ks = kept.tolist()
    return _Prepared(
        inp, [good[k] for k in ks], [names[k] for k in ks], [units[k] for k in ks], errors
    )


@dataclass(frozen=True, slots=True)
class BatchText:
    """A batch evaluated, its reports still to be written as JSON text.

    ``errors`` maps the position of each invalid aircraft to its InputError; ``blocks()`` yields
    the JSON text (UTF-8 bytes) of the other aircraft's reports, in order, a list per block of up to
    ``report_json.BLOCK`` of them. ``n`` is the number of aircraft sent.
    """

    n: int
    errors: dict[int, InputError]
    rows: list[int]
    _solution: Solution | None
    _names: list[str | None]
    _units: list[str]
    _dumps: Dumps

    def blocks(self) -> Iterator[list[bytes]]:
        if self._solution is not None:
            yield from report_texts(self._solution, self._names, self._units, self._dumps)

    def items_json(self, errors: Mapping[int, bytes]) -> Iterator[bytes]:
        """The items of the batch's results array, comma-separated, in request order: the
        reports, and ``errors[i]`` (JSON text, one for each position in ``self.errors``) in
        their places. Joined, the chunks are the text between ``[`` and ``]``.

        A block with no error among its rows is written as one text in one pass, which spares
        a large answer a copy.
        """
        if missing := self.errors.keys() - errors.keys():
            raise InputError("errors", "a text for every invalid aircraft", f"none for {missing}")
        rows = self.rows
        pos = 0  # next position of the request to write
        lead = b""  # the separator before the next item
        if self._solution is not None:
            for block in report_blocks(self._solution, self._names, self._units, self._dumps):
                lo, hi = rows[block.start], rows[block.stop - 1]
                head = b"".join([lead, *(errors[p] + b"," for p in range(pos, lo))])
                if hi - lo == block.stop - block.start - 1:  # no error among the block's rows
                    if head:
                        yield head
                    yield block.joined(b",")
                else:
                    pieces: list[bytes] = []
                    for row, text in zip(
                        rows[block.start : block.stop], block.texts(), strict=True
                    ):
                        pieces.extend(errors[p] for p in range(lo, row))
                        pieces.append(text)
                        lo = row + 1
                    yield head + b",".join(pieces)
                pos, lead = hi + 1, b","
        tail = [errors[p] for p in range(pos, self.n)]
        if tail:
            yield lead + b",".join(tail)


def evaluate_batch_json(
    aircraft: Sequence[Aircraft | Mapping[str, Any]],
    methods: Iterable[str] | str = DEFAULT_METHODS,
    *,
    dumps: Dumps = stdlib_dumps,
) -> BatchText:
    """Like ``evaluate_batch(..., errors="collect")``, with the reports as JSON text.

    For a service answering a large batch: no report dict is ever built (the text comes from
    the kernel's columns, a block at a time), and the text can be sent while the rest is still
    being written. ``json.loads`` of each text equals the dict ``evaluate_batch`` returns.

    Parameters
    ----------
    aircraft, methods
        As for :func:`evaluate_batch`.
    dumps : callable
        Serializes a C-contiguous float matrix (NaN and infinity as null) and a dict to JSON
        bytes; ``orjson.dumps`` with ``OPT_SERIALIZE_NUMPY`` is the fast choice.

    Examples
    --------
    >>> import json
    >>> from drcore import evaluate_batch_json, examples
    >>> out = evaluate_batch_json([examples()["jet-transport"], {"units": "si"}])
    >>> sorted(out.errors), out.rows
    ([1], [0])
    >>> texts = [t for block in out.blocks() for t in block]
    >>> round(json.loads(texts[0])["methods"]["exact"]["eigenvalue"]["im"], 6)
    0.111269
    """
    chosen = check_methods(methods)
    prepared = _prepare(aircraft)
    sol = solve(prepared.inputs, chosen) if prepared.rows else None
    return BatchText(
        n=len(aircraft),
        errors=prepared.errors,
        rows=prepared.rows,
        _solution=sol,
        _names=prepared.names,
        _units=prepared.units,
        _dumps=dumps,
    )


def evaluate(
    aircraft: Aircraft | Mapping[str, Any],
    methods: Iterable[str] | str = DEFAULT_METHODS,
) -> DutchRollReport:
    """Evaluate one aircraft's Dutch roll by each requested method.

    Parameters
    ----------
    aircraft : Aircraft or mapping
        A mapping is read in the contract's request shape (``Aircraft.from_dict``).
    methods : iterable of str
        Any of ``"exact"``, ``"traditional"``, ``"improved"``, ``"full"``; default the first three.

    Returns
    -------
    dict
        The contract's ``DutchRollReport``: ratios, one mode result per method, the other modes,
        warnings. Every float is finite; a quantity that does not exist is None.

    Raises
    ------
    InputError
        Naming the bad parameter, what was expected and what was got.

    Examples
    --------
    >>> from drcore import evaluate, examples
    >>> rep = evaluate(examples()["light-airplane"])
    >>> ev = rep["methods"]["traditional"]["eigenvalue"]
    >>> round(ev["re"], 5), round(ev["im"], 5)
    (-0.04695, 0.19635)
    >>> [w["code"] for w in rep["warnings"]]
    ['traditional_outside_validity']
    """
    # The common case in plain floats (drcore.scalar); the kernel for anything unusual.
    fast = attempt(aircraft, methods)
    if fast.report is not None:
        return fast.report
    ac = aircraft if isinstance(aircraft, Aircraft) else Aircraft.from_dict(aircraft)
    result: DutchRollReport = evaluate_batch([ac], fast.methods)[0]
    return result


def evaluate_plain(
    aircraft: Aircraft | Mapping[str, Any],
    methods: Iterable[str] | str = DEFAULT_METHODS,
) -> DutchRollReport | None:
    """:func:`evaluate`'s report for a plainly valid aircraft, or None.

    None where :func:`evaluate` would go on to the kernel (anything unusual in the aircraft or
    its roots) or raise (a bad aircraft or bad ``methods``): the caller then asks
    :func:`evaluate`, or a validator of its own for the message. For a service this is the
    cheap first try on a request parsed by a plain JSON parser.

    Examples
    --------
    >>> from drcore import evaluate_plain, examples
    >>> jet = examples()["jet-transport"]
    >>> evaluate_plain(jet) == evaluate(jet)
    True
    >>> evaluate_plain({**jet, "span": "wide"}) is None
    True
    """
    try:
        return attempt(aircraft, methods).report
    except InputError:
        return None


def _solution_of_columns(
    columns: Mapping[str, ArrayLike | None],
    units: str | Sequence[str] | NDArray[Any],
    methods: Iterable[str] | str,
    nulls: bool = True,
) -> Solution:
    chosen = check_methods(methods)
    inp = normalize_columns(columns, units, nulls=nulls)
    bad, r = _checked_ratios(inp)
    if bad.any():
        i = int(np.flatnonzero(bad)[0])
        raise InputError(*_OVERFLOW, "values that overflow them", index=None if inp.n == 1 else i)
    return solve(inp, chosen, r)


def evaluate_columns(
    columns: Mapping[str, ArrayLike | None],
    units: str | Sequence[str] | NDArray[Any] = "imperial",
    methods: Iterable[str] | str = DEFAULT_METHODS,
    *,
    nulls: bool = True,
) -> dict[str, dict[str, NDArray[Any]]]:
    """Evaluate many aircraft given as columns; answer in columns.

    Parameters
    ----------
    columns : mapping
        The contract's field names to equal-length 1-D arrays (scalars broadcast): ``wing_area``,
        ``span``, ``weight`` or ``mass``, ``ixx``, ``izz``, ``ixz`` (default 0), ``airspeed``,
        ``density`` or ``altitude``, ``gravity`` (optional) and the nine derivatives at top level
        (``columns["Cl_pbar"]``; ``CY_pbar`` defaults to 0).
    units : str or sequence of str
        ``"imperial"`` or ``"si"``, for all rows or per row.
    methods : iterable of str
        Default ``("exact", "traditional", "improved")``.
    nulls : bool
        Whether a list may hold None for a row that does not give that field (the default:
        ``weight`` or ``mass``, ``density`` or ``altitude``, the defaults of ``ixz``, ``CY_pbar``
        and ``gravity``); False refuses None as a value, as the HTTP contract's columns do.

    Returns
    -------
    dict
        ``{method: {field: ndarray}}`` with the contract's mode-result fields: ``eigenvalue``,
        ``eigenvalue_per_s``, ``other_root`` and ``eigenvector_beta`` ... ``eigenvector_psi``
        complex; ``evaluable``, ``oscillatory``, ``within_validity`` and ``warn_<code>`` bool; the
        rest float, with errors against exact as ``error_eigenvalue``, ``error_damping_rate``,
        ``error_damped_frequency`` and the improved components by their names. A quantity that
        does not exist is masked (``numpy.ma.MaskedArray``, zeros under the mask, never NaN).

    Examples
    --------
    >>> import numpy as np
    >>> from drcore import evaluate_columns, examples
    >>> jet = examples()["jet-transport"]
    >>> cols = {k: v for k, v in jet.items() if k not in ("name", "units", "derivatives")}
    >>> cols.update(jet["derivatives"])
    >>> cols["Cl_pbar"] = np.linspace(-0.05, -0.6, 3)
    >>> res = evaluate_columns(cols, "imperial", ["exact", "improved"])
    >>> res["improved"]["within_validity"]
    array([False,  True,  True])
    """
    if any(type(c).__module__.startswith("dask.") for c in columns.values()):  # lazily, by chunk
        from drcore import dask

        return dask.evaluate_columns(columns, units, methods, nulls=nulls)
    return masked_columns(_solution_of_columns(columns, units, methods, nulls))


SWEEP_PARAMETERS = _FIELDS
_PAIRED = {"weight": "mass", "mass": "weight", "density": "altitude", "altitude": "density"}


def sweep(
    aircraft: Aircraft | Mapping[str, Any],
    parameter: str,
    values: ArrayLike,
    methods: Iterable[str] | str = DEFAULT_METHODS,
) -> dict[str, Any]:
    """Vary one input of an aircraft and follow each method's Dutch-roll root.

    Parameters
    ----------
    aircraft : Aircraft or mapping
    parameter : str
        A derivative name (``"Cl_pbar"``) or ``wing_area``, ``span``, ``weight``, ``mass``,
        ``ixx``, ``izz``, ``ixz``, ``airspeed``, ``density``, ``altitude``, ``gravity``.
    values : array_like
        The values it takes, in the aircraft's units.
    methods : iterable of str

    Returns
    -------
    dict
        ``name``, ``parameter``, ``values`` and, per method, the series ``eigenvalue``,
        ``damping_rate_per_s``, ``damped_frequency_rad_s``, ``damping_ratio`` and
        ``within_validity`` (None where a point has no such quantity); ``warnings`` lists each
        code once with its methods and the number of points it applies to.

    Examples
    --------
    >>> from drcore import examples, sweep
    >>> s = sweep(examples()["jet-transport"], "ixx", [1.15e5, 2.3e5], ["exact"])
    >>> [round(z["re"], 5) for z in s["methods"]["exact"]["eigenvalue"]]
    [-0.00963, -0.00839]
    """
    chosen = check_methods(methods)
    ac = aircraft if isinstance(aircraft, Aircraft) else Aircraft.from_dict(aircraft)
    if parameter not in SWEEP_PARAMETERS:
        raise InputError("parameter", "one of " + ", ".join(SWEEP_PARAMETERS), repr(parameter)[:60])
    try:
        arr = np.asarray(values, dtype=np.float64).ravel()
    except (TypeError, ValueError) as exc:
        raise InputError("values", "a list of finite numbers", repr(values)[:60]) from exc
    if arr.size == 0:
        raise InputError("values", "at least one value", "an empty list")
    cols: dict[str, Any] = ac.columns()
    cols[parameter] = arr
    if parameter in _PAIRED:
        cols[_PAIRED[parameter]] = None
    try:
        sol = _solution_of_columns(cols, ac.units, chosen)
    except InputError as exc:
        if exc.param in (parameter, "aircraft") or parameter in exc.param.split("/"):
            raise InputError("values", exc.expected, exc.got, index=exc.index) from None
        raise
    series: dict[str, Any] = {}
    for m, c in sol.methods.items():
        series[m] = {
            "eigenvalue": complexes(c["eigenvalue"]),
            "damping_rate_per_s": floats(c["damping_rate_per_s"]),
            "damped_frequency_rad_s": floats(c["damped_frequency_rad_s"]),
            "damping_ratio": floats(c["damping_ratio"]),
            "within_validity": c["within_validity"].tolist(),
        }
    warnings = []
    for code in WARNING_CODES:
        per_method = sol.warnings.get(code)
        if not per_method:
            continue
        hit = np.logical_or.reduce(list(per_method.values()))
        first = int(np.argmax(hit))
        warnings.append(
            {
                "code": code,
                "message": warning_message(code, float(sol.ratios.lp[first])),
                "methods": list(per_method),
                "points": int(hit.sum()),
            }
        )
    return {
        "name": ac.name,
        "parameter": parameter,
        "values": arr.tolist(),
        "methods": series,
        "warnings": warnings,
    }
