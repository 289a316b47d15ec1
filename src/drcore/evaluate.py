"""The library's entry points: one aircraft, a list of them, columns, or a sweep, all on one path:
:func:`drcore.inputs.normalize`, then :func:`drcore.kernel.solve`, then a writer of
:mod:`drcore.report`. One aircraft is N = 1 of the same path."""

from __future__ import annotations

import bisect
import itertools
from collections.abc import Iterable, Iterator, Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from drcore.controls import CONTROLS, response_input
from drcore.errors import InputError
from drcore.input_table import INPUTS, SENSITIVITY_DEFAULT
from drcore.inputs import RAW, Aircraft, Batch, add_failed_checks, in_stability_axes, normalize
from drcore.kernel import SERIAL_ROWS, Solution, forced_response, solve
from drcore.outputs import (
    AIRCRAFT_OUTPUTS,
    DEFAULT_METHODS,
    SENSITIVE,
    WARNING_CODES,
    check_methods,
    default_outputs,
)
from drcore.physics.plausibility import CODES as PLAUSIBILITY_CODES
from drcore.physics.sensitivity import PARAMETERS
from drcore.physics.sensitivity import QUANTITIES as SENSITIVITY_QUANTITIES
from drcore.physics.sensitivity import ranking as rank_by_effect
from drcore.report import columns as _columns
from drcore.report.dicts import reports
from drcore.report.encoded import AXES_FIELD
from drcore.report.table import (
    HQ_GROUP,
    HQ_LEVEL_COLUMN,
    PLAUSIBILITY_QUOTED,
    plausibility_warnings,
    warning_message,
)
from drcore.report.types import DutchRollReport

__all__ = [
    "DEFAULT_SENSITIVITY_PARAMETERS",
    "SENSITIVITY_PARAMETERS",
    "SWEEP_PARAMETERS",
    "evaluate",
    "evaluate_batch",
    "evaluate_batch_blocks",
    "evaluate_columns",
    "mode_shape",
    "response",
    "sensitivity",
    "sweep",
    "warmup",
]


def _solve(batch: Batch, methods: tuple[str, ...], wanted: Sequence[str] | None = None) -> Solution:
    return solve(batch.raw, batch.given, batch.imperial, methods, wanted, hq=batch.hq,
                 standards=batch.standards)  # fmt: skip


def evaluate(
    aircraft: Aircraft | Mapping[str, Any],
    methods: Iterable[str] | str = DEFAULT_METHODS,
    *,
    handling_qualities: Mapping[str, Any] | None = None,
) -> DutchRollReport:
    """Evaluate one aircraft's Dutch roll by each requested method.

    Parameters
    ----------
    aircraft : Aircraft or mapping
        A mapping is read in the contract's request shape (derivatives nested under
        ``derivatives``).
    methods : iterable of str
        Any of ``"exact"``, ``"traditional"``, ``"improved"``, ``"full"``; default the first three.
    handling_qualities : mapping, optional
        MIL-F-8785C ``{"class": "I" | "II-C" | "II-L" | "III" | "IV", "category": "A" | "B" |
        "C", "flight_phase": "CO" | "GA"}`` (a mapping aircraft may carry it itself): the
        report's ``handling_qualities`` then gives the Levels.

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
    report: DutchRollReport = evaluate_batch(
        [aircraft], methods, handling_qualities=handling_qualities
    )[0]
    return report


def evaluate_batch(
    aircraft: Sequence[Aircraft | Mapping[str, Any]],
    methods: Iterable[str] | str = DEFAULT_METHODS,
    *,
    errors: str = "raise",
    handling_qualities: Mapping[str, Any] | None = None,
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
    handling_qualities : mapping, optional
        MIL-F-8785C class and category for every aircraft that does not give its own.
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
    blocks = evaluate_batch_blocks(
        aircraft, methods, errors=errors, handling_qualities=handling_qualities, fields=fields
    )
    return list(itertools.chain.from_iterable(blocks))


def evaluate_batch_blocks(
    aircraft: Sequence[Aircraft | Mapping[str, Any]],
    methods: Iterable[str] | str = DEFAULT_METHODS,
    *,
    errors: str = "raise",
    handling_qualities: Mapping[str, Any] | None = None,
    fields: Iterable[str] | None = None,
    block: int = 1000,
    encodable: bool = False,
) -> Iterator[list[Any]]:
    """:func:`evaluate_batch`, its answer a block of ``block`` aircraft at a time.

    Every aircraft is checked and solved at once, before the first block; each block's report
    dicts are built only when it is asked for, so that a writer that serializes a block and
    lets it go never holds the reports of a large batch all at once. With ``encodable`` the
    reports are made for :func:`drcore.report.encoded.encode` to write (msgspec Structs with
    the dicts' fields in order; dicts still where ``fields`` narrows them): the same JSON as
    the dicts', in less time.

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
    if fields is not None:
        _columns.layout(chosen, fields)  # the names checked before any work
        fields = tuple(fields)
    # Each aircraft's values are checked by the kernel as it solves it, once (not here too).
    batch = normalize(aircraft, collect=True, handling_qualities=handling_qualities, check=False)
    shaped = len(batch.errors) < batch.n
    sol = _solve(batch, chosen) if shaped else None
    if sol is not None:
        add_failed_checks(batch, sol.status)
    if batch.errors and errors == "raise":
        raise batch.errors[min(batch.errors)]
    good = (
        [i for i in range(batch.n) if i not in batch.errors] if batch.errors else [*range(batch.n)]
    )
    return _blocks(batch, good, sol, block, chosen, fields, encodable and fields is None)


def _blocks(
    batch: Batch,
    good: list[int],
    sol: Solution | None,
    block: int,
    methods: tuple[str, ...],
    fields: tuple[str, ...] | None,
    structs: bool = False,
) -> Iterator[list[Any]]:
    done = 0  # aircraft of ``good`` whose reports are written
    for a in range(0, batch.n, block):
        b = min(a + block, batch.n)
        upto = bisect.bisect_left(good, b, done)
        if sol is None or upto == done:
            out: list[Any] = [batch.errors.get(i) for i in range(a, b)]
        else:
            # ``good`` increases: when every aircraft of the block is good, they are a range.
            rows = range(a, b) if upto - done == b - a else good[done:upto]
            reps = reports(sol, batch.names, batch.units, rows, structs)
            if batch.body_axes is not None:
                for i, rep in zip(rows, reps, strict=True):
                    if batch.body_axes[i]:  # the stability-axis inertias used, echoed
                        ixx, izz, ixz = (float(batch.raw[i, RAW.index(k)]) for k in _INERTIAS)
                        axes = {"ixx": ixx, "izz": izz, "ixz": ixz}
                        if structs:
                            setattr(rep, AXES_FIELD, axes)
                        else:
                            rep[AXES_FIELD] = axes
            if len(reps) == b - a:
                out = reps
            else:
                out = [batch.errors.get(i) for i in range(a, b)]
                for i, rep in zip(rows, reps, strict=True):
                    out[i - a] = rep
        done = upto
        yield out if fields is None else _columns.narrow(out, methods, fields)


_INERTIAS = ("ixx", "izz", "ixz")


def evaluate_columns(
    columns: Mapping[str, ArrayLike | None],
    units: str | Sequence[str] | NDArray[Any] = "imperial",
    methods: Iterable[str] | str = DEFAULT_METHODS,
    *,
    nulls: bool = True,
    masked: bool = True,
    handling_qualities: Mapping[str, Any] | None = None,
    jacobian: Iterable[str] | None = None,
    fields: Iterable[str] | None = None,
    errors: str = "raise",
    complex_parts: bool = False,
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
    masked : bool
        True: a quantity that does not exist is masked. False: plain arrays with NaN there (for
        a serializer that writes NaN as null, as the service's does).
    handling_qualities : mapping, optional
        MIL-F-8785C class and category of every row: each method's columns then have
        ``hq_level`` (its Dutch-roll Level) and the answer a ``handling_qualities`` entry with
        ``roll_level``, ``spiral_level`` and ``roll_spiral_level`` from the exact solver.
    jacobian : iterable of str, optional
        Inputs (:data:`SENSITIVITY_PARAMETERS`): the exact and improved columns then also have
        ``d_<quantity>_d_<input>`` for the damping rate, damped and natural frequency and
        damping ratio (SPEC section 9), so that an optimiser gets values and gradients of
        many points in one call. ``fields`` naming some of them keeps only those; naming none,
        all of them.
    fields : iterable of str, optional
        Only these columns (default all): report fields (``"damping_ratio"``,
        ``"eigenvalue"``, ``"eigenvector"``, ``"warnings"``), column names
        (``"eigenvector_beta"``, ``"warn_divergent"``, ``"roll_time_constant_s"``) or groups
        (``"other_modes"``, ``"ratios"``, or within them ``"roll"``, ``"spiral"``,
        ``"roll_spiral"``), and with ``jacobian`` its ``d_<quantity>_d_<input>`` columns.
        Only what they need is computed and kept.
    errors : {"raise", "collect"}
        ``"raise"``: the first bad row raises :class:`InputError`. ``"collect"``: a bad row is
        masked in every column (False in the boolean ones) and its error kept under the
        answer's key ``"errors"``, ``{row: InputError}``; the other rows are still evaluated.
    complex_parts : bool
        With ``masked`` False: each complex column as ``{"re": floats, "im": floats}``, both
        NaN where the value does not exist (the HTTP contract's form).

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

        if handling_qualities is not None:
            raise InputError("handling_qualities", "not given with dask columns", "it")
        if jacobian is not None:  # refused, not ignored
            raise InputError("jacobian", "not given with dask columns", "it")
        if errors != "raise":
            raise InputError("errors", "'raise' for dask columns", repr(errors)[:60])
        return dask.evaluate_columns(columns, units, methods, nulls=nulls, fields=fields)
    chosen = check_methods(methods)
    if errors not in ("raise", "collect"):
        raise InputError("errors", "'raise' or 'collect'", repr(errors)[:60])
    params = () if jacobian is None else _check_parameters(jacobian, name="jacobian")
    lay = _columns.layout(chosen, fields, handling_qualities is not None, params)
    # Each row's values are checked by the kernel as it solves it, once (not here too).
    batch = normalize(columns, units, nulls=nulls, collect=True,
                      handling_qualities=handling_qualities, check=False)  # fmt: skip
    sol = _solve(batch, chosen, _columns.outputs(lay))
    add_failed_checks(batch, sol.status)
    if batch.errors and errors == "raise":
        raise batch.errors[min(batch.errors)]
    answer: dict[str, Any] = _columns.columns(sol, lay, masked, complex_parts and not masked)
    if errors == "collect":
        answer["errors"] = dict(sorted(batch.errors.items()))
    return answer


SWEEP_PARAMETERS = tuple(i.name for i in INPUTS if not i.control)
"""The inputs a sweep can vary: every input but the control derivatives, which no free mode
reads."""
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
    handling_qualities: Mapping[str, Any] | None = None,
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
    handling_qualities : mapping, optional
        MIL-F-8785C class and category (or the aircraft mapping's own): each method's series
        then has ``handling_level``, and the result ``handling_qualities`` with the series
        ``roll_level``, ``spiral_level``, ``roll_spiral_level``.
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
    if handling_qualities is None:  # the aircraft's own, a mapping's or an Aircraft's
        handling_qualities = ac.handling_qualities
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
    lay = _columns.layout(chosen, fields, handling_qualities is not None)
    if fields is None:
        lay = _sweep_layout(lay)
    chosen_outputs = [
        *_columns.outputs(lay),
        *(f"{m}.warnings" for m in chosen),
        "ratios.R_l_pbar",
        *(f"aircraft.{name}" for name in AIRCRAFT_OUTPUTS),
    ]
    try:
        batch = normalize(cols, ac.units, handling_qualities=handling_qualities)
    except InputError as exc:
        if exc.param in (parameter, "aircraft") or parameter in exc.param.split("/"):
            raise InputError("values", exc.expected, exc.got, index=exc.index) from None
        raise
    if ac.inertia_axes == "body":  # every point's inertias into the stability axes, as evaluate's
        batch = in_stability_axes(batch, np.full(batch.n, float(ac.alpha_deg or 0.0)))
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
    warnings += _sweep_plausibility(sol, chosen, ac.units)
    answer = _columns.columns(sol, lay)
    series = {m: _series(answer.pop(m)) for m in chosen}
    for m in chosen:  # the Levels as whole numbers
        if HQ_LEVEL_COLUMN in series[m]:
            series[m]["handling_level"] = _levels(series[m].pop(HQ_LEVEL_COLUMN))
    answer_hq = answer.pop(HQ_GROUP, None)
    result: dict[str, Any] = {
        "name": ac.name,
        "parameter": parameter,
        "values": arr.tolist(),
        "methods": series,
        **{g: _series(group) for g, group in answer.items()},
        "warnings": warnings,
    }
    if answer_hq is not None:
        result[HQ_GROUP] = {name: _levels(s) for name, s in _series(answer_hq).items()}
    return result


def _sweep_plausibility(sol: Solution, methods: tuple[str, ...], unit: str) -> list[dict[str, Any]]:
    """The sweep's plausibility warnings: each code once, with the first point's message, the
    inputs of every point's and the number of points."""
    words = np.stack([sol.column(f"aircraft.{c}") for c in PLAUSIBILITY_CODES])
    hit = np.flatnonzero(np.nan_to_num(words).any(axis=0))
    if not hit.size or sol.inputs is None:
        return []
    quoted = np.stack([sol.column(f"aircraft.{q}") for q in PLAUSIBILITY_QUOTED])
    found: dict[str, dict[str, Any]] = {}
    for i in hit.tolist():
        q = [None if not np.isfinite(v) else float(v) for v in quoted[:, i]]
        for w in plausibility_warnings(words[:, i].tolist(), q, sol.inputs[i], unit, methods):
            seen = found.get(w["code"])
            if seen is None:
                found[w["code"]] = {**w, "points": 1}
            else:
                seen["points"] += 1
                seen["inputs"] = list(dict.fromkeys([*seen["inputs"], *w["inputs"]]))
    return list(found.values())


@_columns.by_identity
def _sweep_layout(lay: _columns.Layout) -> _columns.Layout:
    """The sweep's default columns: ``lay``'s but the eigenvector's and the warnings', made once
    per (cached, shared) layout."""
    return {g: tuple(c for c in group if c.field not in ("eigenvector", "warnings"))
            for g, group in lay.items()}  # fmt: skip


def _levels(series: list[Any]) -> list[int | None]:
    return [None if x is None else int(x) for x in series]


SENSITIVITY_PARAMETERS = PARAMETERS
DEFAULT_SENSITIVITY_PARAMETERS = SENSITIVITY_DEFAULT


def _check_parameters(
    parameters: Iterable[str] | None,
    valid: tuple[str, ...] = PARAMETERS,
    default: tuple[str, ...] = DEFAULT_SENSITIVITY_PARAMETERS,
    name: str = "parameters",
) -> tuple[str, ...]:
    """The input names asked for, each once, in order (``default`` when none): each one of
    ``valid``; an error names the argument ``name``."""
    if parameters is None:
        return default
    if isinstance(parameters, str):
        parameters = (parameters,)
    out: list[str] = []
    for p in parameters:
        if not isinstance(p, str) or p not in valid:
            raise InputError(name, "a list of " + ", ".join(valid), repr(p)[:60])
        if p not in out:
            out.append(p)
    if not out:
        raise InputError(name, "at least one input name", "an empty list")
    return tuple(out)


def _check_sensitive(methods: Iterable[str] | str) -> tuple[str, ...]:
    chosen = check_methods(methods)
    for m in chosen:
        if m not in SENSITIVE:
            raise InputError("methods", "a list of 'exact', 'improved'", repr(m)[:60])
    return chosen


def jacobian_outputs(methods: tuple[str, ...], parameters: tuple[str, ...]) -> list[str]:
    """The kernel outputs of the sensitivities of ``methods`` to ``parameters``."""
    return [f"{m}.d.{q}.{p}" for m in methods for q in SENSITIVITY_QUANTITIES for p in parameters]


def sensitivity(
    aircraft: Aircraft | Mapping[str, Any],
    parameters: Iterable[str] | None = None,
    methods: Iterable[str] | str = SENSITIVE,
    *,
    units: str | Sequence[str] | NDArray[Any] | None = None,
) -> dict[str, Any]:
    """Partial derivatives of the Dutch roll's damping rate, damped and natural frequency and
    damping ratio with respect to each of ``parameters`` (SPEC section 9).

    ``exact``: from the right and left eigenvectors of Eq. 1; ``improved``: Eqs. 28-31
    differentiated analytically. Each d is in the output's unit per the input's unit.

    Parameters
    ----------
    aircraft : Aircraft or mapping, or columns
        One aircraft (the contract's request shape), or columns (with ``units``).
    parameters : iterable of str, optional
        Inputs among :data:`SENSITIVITY_PARAMETERS`; default the nine derivatives, ``ixx``,
        ``izz``, ``airspeed``, ``density``.
    methods : iterable of str
        ``"exact"`` and/or ``"improved"``.
    units : str, optional
        Given: ``aircraft`` is columns, and the answer is ``{method: {quantity: {parameter:
        array}}}`` (NaN where a root has no derivative).

    Returns
    -------
    dict
        One aircraft: ``name``, ``units``, ``parameters``, ``methods`` (``{method: {quantity:
        {parameter: d}}}``, None where it does not exist), ``ranking`` (the parameters by the
        size of their effect on the exact (else improved) damping rate, |d sigma / d x| |x|,
        largest first) and the report's ``warnings``.

    Examples
    --------
    >>> from drcore import examples, sensitivity
    >>> s = sensitivity(examples()["jet-transport"], ["Cn_beta"])
    >>> round(s["methods"]["exact"]["damping_rate_per_s"]["Cn_beta"], 4)
    0.0887
    """
    chosen = _check_sensitive(methods)
    params = _check_parameters(parameters)
    wanted = jacobian_outputs(chosen, params)
    if units is not None:
        batch = normalize(aircraft, units)
        sol = _solve(batch, chosen, wanted)
        return {
            m: {q: {p: sol.column(f"{m}.d.{q}.{p}") for p in params}
                for q in SENSITIVITY_QUANTITIES}
            for m in chosen
        }  # fmt: skip
    if not isinstance(aircraft, Aircraft | Mapping):
        raise InputError("aircraft", "an aircraft (or columns with units)", type(aircraft).__name__)
    batch = normalize([aircraft])
    sol = _solve(batch, chosen, [*default_outputs(chosen, batch.hq is not None), *wanted])
    report = reports(sol, batch.names, batch.units)[0]
    out: dict[str, Any] = {}
    for m in chosen:
        out[m] = {}
        for q in SENSITIVITY_QUANTITIES:
            values = _floats(np.array([sol.column(f"{m}.d.{q}.{p}")[0] for p in params]))
            out[m][q] = dict(zip(params, values, strict=True))
    lead = chosen[0]
    row = batch.raw[0]
    d = np.array([sol.column(f"{lead}.d.damping_rate_per_s.{p}")[0] for p in params])
    x = np.array([row[RAW.index(p)] if p in RAW else np.nan for p in params])
    ranking = [params[j] for j in rank_by_effect(d, x).tolist()]
    return {
        "name": batch.names[0],
        "units": batch.units[0],
        "parameters": list(params),
        "methods": out,
        "ranking": ranking,
        "warnings": report["warnings"],
    }


def mode_shape(aircraft: Aircraft | Mapping[str, Any], method: str = "exact") -> dict[str, Any]:
    """The Dutch-roll eigenvector of one method as magnitudes and phases (the paper's Fig. 1).

    Returns
    -------
    dict
        ``method``, ``eigenvalue`` and ``components``: ``{state: {"magnitude", "phase_deg"}}``
        for beta, pbar, rbar, xi, phi, psi, normalized as the report's eigenvector (None where
        no eigenvector exists); ``warnings`` as in the report.

    Examples
    --------
    >>> from drcore import examples, mode_shape
    >>> round(mode_shape(examples()["jet-transport"])["components"]["phi"]["magnitude"], 4)
    0.9303
    """
    (m,) = check_methods(method)
    report = evaluate(aircraft, [m])
    res = report["methods"][m]
    vector = res["eigenvector"]
    return {
        "method": m,
        "eigenvalue": res["eigenvalue"],
        "components": {
            s: {"magnitude": None if vector is None else vector[s]["magnitude"],
                "phase_deg": None if vector is None else vector[s]["phase_deg"]}
            for s in ("beta", "pbar", "rbar", "xi", "phi", "psi")
        },
        "warnings": report["warnings"],
    }  # fmt: skip


RESPONSE_INITIAL = ("beta_deg", "p_deg_s", "r_deg_s", "phi_deg")
RESPONSE_MODELS = ("exact", "full")


def response(
    aircraft: Aircraft | Mapping[str, Any],
    initial: Mapping[str, float] | None = None,
    duration_s: float = 30.0,
    num: int = 301,
    model: str = "exact",
    input: Mapping[str, Any] | None = None,
) -> dict[str, Any]:
    """The response of the linear lateral model after an initial disturbance (SPEC section 8),
    forced by an aileron or rudder input if one is given (section 10): x(tau) = exp(A tau) x0
    free, with A Eq. 1's matrix (``"exact"``) or the full model's (``"full"``, with I_xz and
    C_Y,pbar); with the input dx/dtau = A x + B u, exact for its piecewise-constant shapes.

    Parameters
    ----------
    initial : mapping, optional
        Any of ``beta_deg``, ``p_deg_s``, ``r_deg_s``, ``phi_deg``; default 1 degree of sideslip.
    duration_s : float
        The record's length (s), > 0.
    num : int
        Samples, 2 .. 100001, evenly from 0 to ``duration_s`` inclusive.
    input : mapping, optional
        ``control`` (``"aileron"`` or ``"rudder"``: one the aircraft has derivatives of),
        ``shape`` (``"step"``, ``"pulse"``: ``amplitude_deg`` for ``width_s``, or
        ``"doublet"``: ``amplitude_deg`` for ``width_s`` then its opposite for ``width_s``),
        ``amplitude_deg`` (default 1), ``width_s`` (default 1; none for a step), ``start_s``
        (default 0). Default none: the free response.

    Returns
    -------
    dict
        ``model``, ``initial``, ``t_s``, ``beta_deg``, ``p_deg_s``, ``r_deg_s``, ``phi_deg``,
        ``psi_deg`` (lists); with an input also ``input`` (as given, defaults filled in) and
        the control's deflection (``aileron_deg`` or ``rudder_deg``) at each sample, from a
        change on (a series is right-continuous).

    Examples
    --------
    >>> from drcore import examples, response
    >>> r = response(examples()["jet-transport"], num=3, duration_s=2.0)
    >>> r["t_s"], round(r["beta_deg"][0], 3)
    ([0.0, 1.0, 2.0], 1.0)
    """
    if model not in RESPONSE_MODELS:
        raise InputError("model", "'exact' or 'full'", repr(model)[:60])
    if initial is None:
        initial = {"beta_deg": 1.0}
    if not isinstance(initial, Mapping):
        raise InputError(
            "initial", "an object of " + ", ".join(RESPONSE_INITIAL), repr(initial)[:60]
        )
    x0 = np.zeros(4)
    for key, value in initial.items():
        if key not in RESPONSE_INITIAL:
            raise InputError(f"initial.{key}", "one of " + ", ".join(RESPONSE_INITIAL),
                             "an unknown field")  # fmt: skip
        if isinstance(value, bool) or not isinstance(value, int | float) or not np.isfinite(value):
            raise InputError(f"initial.{key}", "a finite number", repr(value)[:60])
        x0[RESPONSE_INITIAL.index(key)] = float(value)
    if (
        isinstance(duration_s, bool)
        or not isinstance(duration_s, int | float)
        or not (np.isfinite(duration_s) and duration_s > 0)
    ):
        raise InputError("duration_s", "a finite number > 0", repr(duration_s)[:60])
    if isinstance(num, bool) or not isinstance(num, int) or not 2 <= num <= 100_001:
        raise InputError("num", "an integer in 2 .. 100001", repr(num)[:60])
    batch = normalize([aircraft])
    forcing = None if input is None else response_input(input, batch.given[0])
    breaks, levels = (None, None) if forcing is None else forcing[:2]
    out = forced_response(batch.raw[0], batch.given[0], bool(batch.imperial[0]), model, x0,
                          float(duration_s), num, breaks, levels)  # fmt: skip
    if out is None:
        raise InputError("duration_s", "a duration over which the response stays finite "
                         "(a divergent mode overflows)", repr(duration_s)[:60])  # fmt: skip
    cols = out.T.tolist()
    answer = {
        "model": model,
        "initial": {k: float(x0[i]) for i, k in enumerate(RESPONSE_INITIAL)},
        "t_s": cols[0],
        "beta_deg": cols[1],
        "p_deg_s": cols[2],
        "r_deg_s": cols[3],
        "phi_deg": cols[4],
        "psi_deg": cols[5],
    }
    if forcing is not None:
        control = forcing[2]["control"]
        answer["input"] = forcing[2]
        answer[f"{control}_deg"] = cols[6 + CONTROLS.index(control)]
    return answer


def warmup() -> None:
    """Compile, or load from numba's disk cache, every compiled function the entry points use:
    :func:`warmup_small`'s, then a small evaluation with handling qualities and sensitivities
    and one with an aircraft for LAPACK, the same for enough aircraft for the parallel loops,
    and the yaw damper's passes.

    Examples
    --------
    >>> import drcore
    >>> drcore.warmup()
    """
    from drcore.examples import CONTROL_DERIVATIVES, examples
    from drcore.yaw_damper import yaw_damper

    warmup_small()
    light = examples()["light-airplane"]
    # Almost no roll damping: a poor seed, so the exact roots come from LAPACK's rows.
    weak = {**light, "derivatives": {**light["derivatives"], "Cl_pbar": -1e-6}}
    hq = {"class": "I", "category": "B"}
    evaluate_batch([light, weak], ("exact", "improved"), handling_qualities=hq)
    sensitivity(light)
    columns = _warmup_columns()
    many = {k: np.full(SERIAL_ROWS, v) for k, v in columns.items()}
    many["Cl_pbar"][-1] = -1e-6
    evaluate_columns(many, "imperial", ["exact"], fields=["eigenvalue"])
    evaluate_columns(many, "imperial", ("exact", "improved"), handling_qualities=hq,
                     jacobian=["Cn_beta"], fields=["eigenvalue", "hq_level"])  # fmt: skip
    # The yaw damper's passes (its own operation's): a target's scan and bisection, and a
    # Level's checks.
    rudder = {**light["derivatives"], **CONTROL_DERIVATIVES["light-airplane"]}
    yaw_damper({**light, "derivatives": rudder}, target={"damping_ratio": 0.3}, washout_s=2.0,
               locus_points=3, handling_qualities={"class": "I", "category": "A"})  # fmt: skip


def warmup_small() -> None:
    """What a service waits for before it is ready: the first pass of an aircraft, or of a
    batch or columns of fewer than :data:`drcore.kernel.SERIAL_ROWS`, every method in each
    form, with the outputs that a request names none of. With an empty cache, the greater part
    of the compile. The rest of :func:`warmup` (handling qualities and sensitivities, the
    second pass of an aircraft that needs LAPACK, the parallel loops and the yaw damper) a
    service compiles after it is ready; a request that needs one of them before then compiles
    it itself.

    Examples
    --------
    >>> from drcore.evaluate import warmup_small
    >>> warmup_small()
    """
    from drcore.examples import examples
    from drcore.outputs import METHODS

    evaluate_batch([examples()["light-airplane"]], METHODS)
    columns = _warmup_columns()
    evaluate_columns({**columns, "altitude": [0.0, 1000.0], "density": None}, "imperial", METHODS)


def _warmup_columns() -> dict[str, Any]:
    from drcore.examples import examples

    light = examples()["light-airplane"]
    columns: dict[str, Any] = {k: v for k, v in light.items() if k not in ("name", "units")}
    derivatives: dict[str, Any] = columns.pop("derivatives")
    return columns | derivatives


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
