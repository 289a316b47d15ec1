"""The library's entry points: one aircraft, a list of them, columns, or a sweep, all on one path:
:func:`drcore.inputs.normalize`, then :func:`drcore.kernel.solve`, then a writer of
:mod:`drcore.report`. One aircraft is N = 1 of the same path."""

from __future__ import annotations

import itertools
from collections.abc import Iterable, Iterator, Mapping, Sequence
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

__all__ = [
    "SWEEP_PARAMETERS",
    "evaluate",
    "evaluate_batch",
    "evaluate_batch_blocks",
    "evaluate_columns",
    "sweep",
    "warmup",
]


def _solve(batch: Batch, methods: tuple[str, ...], wanted: Sequence[str] | None = None) -> Solution:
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
    return list(
        itertools.chain.from_iterable(evaluate_batch_blocks(aircraft, methods, errors=errors))
    )


def evaluate_batch_blocks(
    aircraft: Sequence[Aircraft | Mapping[str, Any]],
    methods: Iterable[str] | str = DEFAULT_METHODS,
    *,
    errors: str = "raise",
    block: int = 1000,
) -> Iterator[list[Any]]:
    """:func:`evaluate_batch`, its answer a block of ``block`` aircraft at a time.

    Every aircraft is checked and solved at once, before the first block; each block's report
    dicts are built only when it is asked for, so that a writer that serializes a block and
    lets it go never holds the reports of a large batch all at once.

    Examples
    --------
    >>> from drcore import evaluate_batch_blocks, examples
    >>> jet = examples()["jet-transport"]
    >>> [len(b) for b in evaluate_batch_blocks([jet] * 5, block=2)]
    [2, 2, 1]
    """
    chosen = check_methods(methods)
    if errors not in ("raise", "collect"):
        raise InputError("errors", "'raise' or 'collect'", repr(errors)[:60])
    if isinstance(aircraft, Aircraft | Mapping | str | bytes):
        raise InputError("aircraft", "a list of aircraft", type(aircraft).__name__)
    if not (isinstance(block, int) and block >= 1):
        raise InputError("block", "an integer >= 1", repr(block)[:60])
    batch = normalize(aircraft, collect=errors == "collect")
    good = [i for i in range(batch.n) if i not in batch.errors]
    sol = _solve(batch, chosen) if good else None
    return _blocks(batch, good, sol, block)


def _blocks(batch: Batch, good: list[int], sol: Solution | None, block: int) -> Iterator[list[Any]]:
    done = 0  # aircraft of ``good`` whose reports are written
    for a in range(0, batch.n, block):
        b = min(a + block, batch.n)
        upto = done
        while upto < len(good) and good[upto] < b:
            upto += 1
        out: list[Any] = [batch.errors.get(i) for i in range(a, b)]
        if sol is not None and upto > done:
            rows = good[done:upto]
            for i, rep in zip(rows, reports(sol, batch.names, batch.units, rows), strict=True):
                out[i - a] = rep
        done = upto
        yield out


def evaluate_columns(
    columns: Mapping[str, ArrayLike | None],
    units: str | Sequence[str] | NDArray[Any] = "imperial",
    methods: Iterable[str] | str = DEFAULT_METHODS,
    *,
    nulls: bool = True,
    masked: bool = True,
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
        Whether a list may hold None for a row that does not give that field (the default);
        False refuses None as a value, as the HTTP contract's columns do.
    masked : bool
        True: a quantity that does not exist is masked. False: plain arrays with NaN there (for
        a serializer that writes NaN as null, as the service's does).

    Returns
    -------
    dict
        ``{method: {column: ndarray}}`` with the contract's mode-result fields: ``eigenvalue``,
        ``eigenvalue_per_s``, ``other_root`` and ``eigenvector_beta`` ... ``eigenvector_psi``
        complex; ``evaluable``, ``oscillatory``, ``within_validity`` and ``warn_<code>`` (one per
        warning code, always there) bool; the rest float, with errors against exact as
        ``error_eigenvalue``, ``error_damping_rate``, ``error_damped_frequency`` (when exact
        ran) and the improved components by their names. A quantity that does not exist is
        masked (``numpy.ma.MaskedArray``, zeros under the mask, never NaN).

    Raises
    ------
    InputError
        For the first bad row, with its index.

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
    chosen = check_methods(methods)
    batch = normalize(columns, units, nulls=nulls)
    return _columns.columns(_solve(batch, chosen, _columns.outputs(chosen)), masked)


SWEEP_PARAMETERS = RAW
_PAIRED = {"weight": "mass", "mass": "weight", "density": "altitude", "altitude": "density"}
_SERIES = ("damping_rate_per_s", "damped_frequency_rad_s", "damping_ratio")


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
    chosen_outputs = [
        *(f"{m}.{k}" for m in chosen for k in (
            "evaluable", "eigenvalue.re", "eigenvalue.im", *_SERIES, "within_validity",
            "warnings",
        )),
        "ratios.R_l_pbar",
    ]  # fmt: skip
    try:
        batch = normalize(cols, ac.units)
    except InputError as exc:
        if exc.param in (parameter, "aircraft") or parameter in exc.param.split("/"):
            raise InputError("values", exc.expected, exc.got, index=exc.index) from None
        raise
    sol = _solve(batch, chosen, chosen_outputs)
    series: dict[str, Any] = {}
    for m in chosen:
        re, im = sol.column(f"{m}.eigenvalue.re"), sol.column(f"{m}.eigenvalue.im")
        series[m] = {
            "eigenvalue": _complexes(re, im),
            **{k: _floats(sol.column(f"{m}.{k}")) for k in _SERIES},
            "within_validity": (sol.column(f"{m}.within_validity") == 1.0).tolist(),
        }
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
    return {
        "name": ac.name,
        "parameter": parameter,
        "values": arr.tolist(),
        "methods": series,
        "warnings": warnings,
    }


def warmup() -> None:
    """Compile, or load from numba's disk cache, every compiled function the entry points use:
    one small evaluation of every method in each form, an aircraft for LAPACK among them.

    Examples
    --------
    >>> import drcore
    >>> drcore.warmup()
    """
    from drcore.examples import examples
    from drcore.kernel import METHODS

    light = examples()["light-airplane"]
    # Almost no roll damping: a poor seed, so the exact roots come from LAPACK's rows.
    weak = {**light, "derivatives": {**light["derivatives"], "Cl_pbar": -1e-6}}
    evaluate_batch([light, weak], METHODS)
    columns = {k: v for k, v in light.items() if k not in ("name", "units", "derivatives")}
    columns |= light["derivatives"]
    evaluate_columns({**columns, "altitude": [0.0, 1000.0], "density": None}, "imperial", METHODS)
