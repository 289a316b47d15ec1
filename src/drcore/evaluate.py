"""The library's entry points: one aircraft, a list of them, columns, or a sweep, all on one path:
:func:`drcore.inputs.normalize`, then :func:`drcore.kernel.solve`, then a writer of
:mod:`drcore.report`. One aircraft is N = 1 of the same path."""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from drcore.errors import InputError
from drcore.inputs import RAW, Aircraft, Batch, normalize
from drcore.kernel import DEFAULT_METHODS, WARNING_CODES, Solution, check_methods, solve
from drcore.report import columns as _columns
from drcore.report.dicts import reports
from drcore.report.table import warning_message
from drcore.report.types import DutchRollReport

__all__ = ["SWEEP_PARAMETERS", "evaluate", "evaluate_batch", "evaluate_columns", "sweep"]


def _solve(batch: Batch, methods: tuple[str, ...], wanted: list[str] | None = None) -> Solution:
    return solve(batch.raw, batch.given, batch.imperial, methods, wanted)


def evaluate(
    aircraft: Aircraft | Mapping[str, Any],
    methods: Iterable[str] | str = DEFAULT_METHODS,
) -> DutchRollReport:
    """Evaluate one aircraft's Dutch roll by each requested method.

    Parameters
    ----------
    aircraft : Aircraft or mapping
        A mapping is read in the contract's request shape (derivatives nested under
        ``derivatives``).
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
    report: DutchRollReport = evaluate_batch([aircraft], methods)[0]
    return report


def evaluate_batch(
    aircraft: Sequence[Aircraft | Mapping[str, Any]],
    methods: Iterable[str] | str = DEFAULT_METHODS,
    *,
    errors: str = "raise",
    fields: Iterable[str] | None = None,
) -> list[Any]:
    """Evaluate many aircraft in one call; one report each, in order.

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
    fields : iterable of str, optional
        Only these fields of each report (as :func:`evaluate_columns` takes them; ``name`` and
        ``units`` always); default all.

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
        raise InputError("errors", "'raise' or 'collect'", repr(errors)[:60])
    if isinstance(aircraft, Aircraft | Mapping | str | bytes):
        raise InputError("aircraft", "a list of aircraft", type(aircraft).__name__)
    if fields is not None:
        _columns.layout(chosen, fields)  # the names checked before any work
        fields = tuple(fields)
    batch = normalize(aircraft, collect=errors == "collect")
    out: list[Any] = [None] * batch.n
    good = [i for i in range(batch.n) if i not in batch.errors]
    for i, err in batch.errors.items():
        out[i] = err
    if good:
        sol = _solve(batch, chosen)
        for i, rep in zip(good, reports(sol, batch.names, batch.units, good), strict=True):
            out[i] = rep
    return out if fields is None else _columns.narrow(out, chosen, fields)


def evaluate_columns(
    columns: Mapping[str, ArrayLike | None],
    units: str | Sequence[str] | NDArray[Any] = "imperial",
    methods: Iterable[str] | str = DEFAULT_METHODS,
    *,
    nulls: bool = True,
    fields: Iterable[str] | None = None,
    errors: str = "raise",
) -> dict[str, Any]:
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
        Whether a list may hold None for a row that does not give that field (the default);
        False refuses None as a value, as the HTTP contract's columns do.
    fields : iterable of str, optional
        Only these columns (default all): report fields (``"damping_ratio"``,
        ``"eigenvalue"``, ``"eigenvector"``, ``"warnings"``), column names
        (``"eigenvector_beta"``, ``"warn_divergent"``, ``"roll_time_constant_s"``) or groups
        (``"other_modes"``, ``"ratios"``, or within them ``"roll"``, ``"spiral"``,
        ``"roll_spiral"``). Only what they need is computed and kept.
    errors : {"raise", "collect"}
        ``"raise"``: the first bad row raises :class:`InputError`. ``"collect"``: a bad row is
        masked in every column (False in the boolean ones) and its error kept under the
        answer's key ``"errors"``, ``{row: InputError}``; the other rows are still evaluated.

    Returns
    -------
    dict
        ``{group: {column: ndarray}}``, a group per method and ``other_modes`` (with exact or
        full) and ``ratios``, every column of the group whatever the data (the table in
        :mod:`drcore.report.table`: ``METHOD_COLUMNS``, ``OTHER_MODE_COLUMNS``,
        ``RATIO_COLUMNS``). A method's columns are the mode-result fields: ``eigenvalue``,
        ``eigenvalue_per_s``, ``other_root`` and ``eigenvector_beta`` ... ``eigenvector_psi``
        complex; ``evaluable``, ``oscillatory``, ``within_validity`` and ``warn_<code>`` (one per
        warning code, always there) bool; the rest float, with errors against exact as
        ``error_eigenvalue``, ``error_damping_rate``, ``error_damped_frequency`` (when exact
        ran) and the improved components by their names. A quantity that does not exist is
        masked (``numpy.ma.MaskedArray``, zeros under the mask, never NaN).

    Raises
    ------
    InputError
        For the first bad row, with its index (with ``errors="raise"``); for a bad column, an
        unknown field name or method, always.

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
    >>> res = evaluate_columns(cols, "imperial", ["exact"], fields=["damping_ratio"])
    >>> list(res["exact"]), list(res)
    (['damping_ratio'], ['exact'])
    """
    if any(type(c).__module__.startswith("dask.") for c in columns.values()):  # lazily, by chunk
        from drcore import dask

        if errors != "raise":
            raise InputError("errors", "'raise' for dask columns", repr(errors)[:60])
        return dask.evaluate_columns(columns, units, methods, nulls=nulls, fields=fields)
    chosen = check_methods(methods)
    if errors not in ("raise", "collect"):
        raise InputError("errors", "'raise' or 'collect'", repr(errors)[:60])
    lay = _columns.layout(chosen, fields)
    batch = normalize(columns, units, nulls=nulls, collect=errors == "collect")
    answer: dict[str, Any] = _columns.columns(_solve(batch, chosen, _columns.outputs(lay)), lay)
    if errors == "collect":
        answer["errors"] = dict(sorted(batch.errors.items()))
    return answer


SWEEP_PARAMETERS = RAW
_PAIRED = {"weight": "mass", "mass": "weight", "density": "altitude", "altitude": "density"}


def _complexes(re: NDArray[np.float64], im: NDArray[np.float64]) -> list[dict[str, float] | None]:
    ok = (np.isfinite(re) & np.isfinite(im)).tolist()
    return [
        {"re": a, "im": b} if good else None
        for a, b, good in zip(re.tolist(), im.tolist(), ok, strict=True)
    ]


def _floats(col: NDArray[np.float64]) -> list[float | None]:
    ok = np.isfinite(col).tolist()
    return [x if good else None for x, good in zip(col.tolist(), ok, strict=True)]


def sweep(
    aircraft: Aircraft | Mapping[str, Any],
    parameter: str,
    values: ArrayLike,
    methods: Iterable[str] | str = DEFAULT_METHODS,
    *,
    fields: Iterable[str] | None = None,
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
    fields : iterable of str, optional
        Only these series (names as :func:`evaluate_columns` takes them).

    Returns
    -------
    dict
        ``name``, ``parameter``, ``values`` and, per method, a series per scalar of the mode
        result, named as the columnar answer's columns (``eigenvalue``, ``eigenvalue_per_s``,
        ``other_root``, ``natural_frequency_rad_s``, ``damping_ratio``, ``damping_rate_per_s``,
        ``damped_frequency_rad_s``, ``period_s``..., ``within_validity``; None where a point has
        no such quantity); ``other_modes`` (with exact or full) and ``ratios`` the same;
        ``warnings`` lists each code once with its methods and the number of points it
        applies to.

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
    # By default every column of the columnar answer (drcore.report.table) but the
    # eigenvector's and the warnings' (the sweep lists its warnings once, with their points).
    lay = _columns.layout(chosen, fields)
    if fields is None:
        lay = {g: tuple(c for c in group if c.field not in ("eigenvector", "warnings"))
               for g, group in lay.items()}  # fmt: skip
    chosen_outputs = [
        *_columns.outputs(lay),
        *(f"{m}.warnings" for m in chosen),
        "ratios.R_l_pbar",
    ]
    try:
        batch = normalize(cols, ac.units)
    except InputError as exc:
        if exc.param in (parameter, "aircraft") or parameter in exc.param.split("/"):
            raise InputError("values", exc.expected, exc.got, index=exc.index) from None
        raise
    sol = _solve(batch, chosen, chosen_outputs)
    lp = sol.column("ratios.R_l_pbar")
    bits = {m: sol.column(f"{m}.warnings").astype(np.int64) for m in chosen}
    warnings = []
    for j, code in enumerate(WARNING_CODES):
        per_method = {m: (b >> j & 1).astype(bool) for m, b in bits.items()}
        per_method = {m: hit for m, hit in per_method.items() if hit.any()}
        if not per_method:
            continue
        hit = np.logical_or.reduce(list(per_method.values()))
        first = int(np.argmax(hit))
        warnings.append(
            {
                "code": code,
                "message": warning_message(code, float(lp[first])),
                "methods": list(per_method),
                "points": int(hit.sum()),
            }
        )
    answer = _columns.columns(sol, lay)
    series = {m: _series(answer.pop(m)) for m in chosen}
    return {
        "name": ac.name,
        "parameter": parameter,
        "values": arr.tolist(),
        "methods": series,
        **{g: _series(group) for g, group in answer.items()},
        "warnings": warnings,
    }


def _series(group: dict[str, Any]) -> dict[str, list[Any]]:
    """Columns as JSON series: None where masked, complex as ``{"re", "im"}``."""
    out: dict[str, list[Any]] = {}
    for name, col in group.items():
        if not np.ma.isMaskedArray(col):
            out[name] = col.tolist()
            continue
        data, mask = np.ma.getdata(col), np.ma.getmaskarray(col)
        if np.iscomplexobj(data):
            re, im = data.real.copy(), data.imag.copy()
            re[mask] = im[mask] = np.nan
            out[name] = _complexes(re, im)
        else:
            out[name] = _floats(np.where(mask, np.nan, data))
    return out
