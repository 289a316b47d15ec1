"""``evaluate_columns`` over dask arrays: lazy, one task per chunk, on any dask scheduler.

:func:`drcore.evaluate_columns` hands its call here when any column is a dask array, so the
same call evaluates a laptop's columns in process, or columns of any length on the threads of
one machine or on a ``dask.distributed`` cluster::

    import dask.array as da
    from dask.distributed import Client

    Client("tcp://scheduler:8786")                    # or Client(LocalCluster(...)), or none
    cl_pbar = da.random.uniform(-0.9, -0.05, 20_000_000, chunks=1_000_000)
    result = drcore.evaluate_columns({**jet_columns, "Cl_pbar": cl_pbar}, "imperial")
    result["exact"]["damping_ratio"].mean().compute()  # nothing runs until here

Each chunk of rows is one task that calls the library's compiled :func:`drcore.evaluate_columns`
on the chunk's numpy blocks; every answer column is a dask array over those tasks' results,
chunked as the input, masked where the library masks (``dask.array.ma``: its chunks are
``numpy.ma.MaskedArray``), so computing it gives what the library gives on the whole columns.
Computing several columns in one ``dask.compute`` evaluates each chunk once.

Two differences from the in-process answer, both of laziness: every ``warn_<code>`` column is
present (False where a row lacks the warning; the library leaves out a warning no row has, which
cannot be known before computing), and a bad value raises :class:`drcore.InputError` when the
chunk holding it is computed (its ``index`` counts from the start of the whole column).

Needs the ``dask`` extra (``pip install 'drcore[dask]'``); ``import drcore`` does not import
dask.
"""

from __future__ import annotations

from collections.abc import Callable, Iterable, Mapping, Sequence
from typing import Any, TypeVar

import dask.array as da
import numpy as np
from dask.base import compute
from dask.delayed import delayed
from numpy.typing import ArrayLike, NDArray

from drcore.errors import InputError
from drcore.evaluate import evaluate_columns as library_columns
from drcore.examples import examples
from drcore.outputs import DEFAULT_METHODS, check_methods

__all__ = ["evaluate_columns", "is_dask", "map_chunks"]


def is_dask(value: object) -> bool:
    """Whether ``value`` is a dask collection (without importing dask to find out)."""
    return type(value).__module__.partition(".")[0] == "dask"


def _structure(
    methods: tuple[str, ...], fields: tuple[str, ...] | None
) -> dict[str, dict[str, np.dtype[Any] | None]]:
    """The answer's columns for these methods and their dtypes (None: bool, never masked),
    from the library's answer for one aircraft, and every warning column."""
    jet = examples()["jet-transport"]
    probe = {k: v for k, v in jet.items() if k not in ("name", "units", "derivatives")}
    probe.update(jet["derivatives"])
    answer = library_columns(probe, "imperial", methods, fields=fields)
    out: dict[str, dict[str, np.dtype[Any] | None]] = {}
    for m, group in answer.items():
        kinds: dict[str, np.dtype[Any] | None] = {
            name: (col.dtype if isinstance(col, np.ma.MaskedArray) else None)
            for name, col in group.items()
        }
        out[m] = kinds
    return out


def _block(
    names: Sequence[str],
    fixed: Mapping[str, Any],
    units: Any,
    methods: tuple[str, ...],
    nulls: bool,
    fields: tuple[str, ...] | None,
    offset: int,
    *blocks: NDArray[Any],
) -> dict[str, dict[str, NDArray[Any]]]:
    """One chunk: the library's evaluation of its rows."""
    columns = {**fixed, **dict(zip(names, blocks, strict=True))}
    if isinstance(units, np.ndarray):  # one unit per row: a column of the chunk's
        units = columns.pop("\0units")
    try:
        answer = library_columns(columns, units, methods, nulls=nulls, fields=fields)
    except InputError as exc:
        index = None if exc.index is None else exc.index + offset
        raise InputError(exc.param, exc.expected, exc.got, index) from None
    return answer


def _pick(answer: dict[str, dict[str, NDArray[Any]]], method: str, name: str) -> NDArray[Any]:
    return answer[method][name]


def evaluate_columns(
    columns: Mapping[str, ArrayLike | None],
    units: str | Sequence[str] | NDArray[Any] = "imperial",
    methods: Iterable[str] | str = DEFAULT_METHODS,
    *,
    nulls: bool = True,
    fields: Iterable[str] | None = None,
) -> dict[str, dict[str, Any]]:
    """:func:`drcore.evaluate_columns` with dask arrays in and dask arrays out, lazily.

    Parameters are the library's. Columns may mix dask arrays, numpy arrays of the same length
    (chunked like the first dask column) and scalars (broadcast); ``units`` may be a dask or
    numpy array of one unit per row.

    Returns
    -------
    dict
        ``{method: {field: dask.array.Array}}``: float and complex columns with masked chunks,
        bool columns plain, each chunked as the input's rows.

    Examples
    --------
    >>> import dask.array as da
    >>> import drcore
    >>> jet = drcore.examples()["jet-transport"]
    >>> cols = {k: v for k, v in jet.items() if k not in ("name", "units", "derivatives")}
    >>> cols.update(jet["derivatives"], Cl_pbar=da.linspace(-0.05, -0.6, 3, chunks=2))
    >>> res = drcore.evaluate_columns(cols, "imperial", ["exact", "improved"])
    >>> res["improved"]["within_validity"].compute(scheduler="sync")
    array([False,  True,  True])
    """
    chosen = tuple(check_methods(methods))
    wanted = None if fields is None else tuple(fields)
    lazy = {k: v for k, v in columns.items() if is_dask(v)}
    if is_dask(units):
        lazy["\0units"] = units
    if not lazy:
        raise InputError("columns", "at least one dask array", "none")
    first = da.asarray(next(iter(lazy.values())))
    if first.ndim != 1:
        raise InputError(next(iter(lazy)), "a 1-D array", f"{first.ndim} dimensions")
    n, chunks = first.shape[0], first.chunks[0]
    aligned: dict[str, da.Array] = {}
    fixed: dict[str, Any] = {}
    per_row_units = not isinstance(units, str)
    everything: dict[str, Any] = dict(columns)
    if per_row_units:
        everything["\0units"] = units
    for name, value in everything.items():
        if is_dask(value) or (value is not None and np.ndim(value) >= 1):
            array = da.asarray(value)
            if array.shape != (n,):
                raise InputError(name, f"a column of {n} rows", f"shape {array.shape}")
            aligned[name] = array.rechunk((chunks,))
        else:
            fixed[name] = value
    names = list(aligned)
    block_units: Any = np.empty(0) if per_row_units else units
    offsets = np.concatenate([[0], np.cumsum(chunks)[:-1]]).tolist()
    parts = [a.to_delayed(optimize_graph=True).ravel() for a in aligned.values()]
    evaluate = delayed(_block, pure=True)
    pick = delayed(_pick, pure=True)
    tasks = [
        evaluate(
            names, fixed, block_units, chosen, nulls, wanted, offsets[i], *(p[i] for p in parts)
        )
        for i in range(len(chunks))
    ]
    out: dict[str, dict[str, Any]] = {}
    for method, kinds in _structure(chosen, wanted).items():
        group: dict[str, Any] = {}
        for name, dtype in kinds.items():
            if dtype is None:
                meta: NDArray[Any] = np.empty(0, dtype=np.bool_)
            else:
                meta = np.ma.MaskedArray(np.empty(0, dtype=dtype), mask=np.empty(0, np.bool_))
            pieces = [
                da.from_delayed(pick(task, method, name), (size,), dtype=meta.dtype, meta=meta)
                for task, size in zip(tasks, chunks, strict=True)
            ]
            group[name] = da.concatenate(pieces) if len(pieces) > 1 else pieces[0]
        out[method] = group
    return out


R = TypeVar("R")


def map_chunks(
    func: Callable[..., R], columns: Mapping[str, ArrayLike | None], *args: Any
) -> list[R]:
    """``func(chunk_columns, *args)`` for each chunk of rows of ``columns`` (dask arrays, numpy
    arrays of the same length and scalars, as :func:`evaluate_columns` takes them), one dask
    task each on the current scheduler; their results, computed, in order of the rows.

    Examples
    --------
    >>> import dask.array as da
    >>> cols = {"x": da.arange(5, chunks=2), "y": 10.0}
    >>> map_chunks(lambda c, k: float((c["x"] + c["y"]).sum() * k), cols, 2)
    [42.0, 50.0, 28.0]
    """
    lazy = [v for v in columns.values() if is_dask(v)]
    if not lazy:
        raise InputError("columns", "at least one dask array", "none")
    first = da.asarray(lazy[0])
    if first.ndim != 1:
        raise InputError("columns", "1-D arrays", f"{first.ndim} dimensions")
    n, chunks = first.shape[0], first.chunks[0]
    parts: dict[str, Any] = {}
    fixed: dict[str, Any] = {}
    for name, value in columns.items():
        if is_dask(value) or (value is not None and np.ndim(value) >= 1):
            array = da.asarray(value)
            if array.shape != (n,):
                raise InputError(name, f"a column of {n} rows", f"shape {array.shape}")
            parts[name] = array.rechunk((chunks,)).to_delayed().ravel()
        else:
            fixed[name] = value
    call = delayed(func, pure=True)
    tasks = [
        call({**fixed, **{k: p[i] for k, p in parts.items()}}, *args) for i in range(len(chunks))
    ]
    results: list[R] = list(compute(*tasks))
    return results
