"""The columnar answer from the kernel's solution, laid out by :mod:`drcore.report.table`:
``{group: {column: array}}``, a group per method, ``other_modes`` (with exact or full) and
``ratios``. Complex columns are complex, booleans boolean, the rest float, and a quantity that
does not exist is masked (``numpy.ma.MaskedArray``, zeros under the mask, never NaN).

Which columns a group has depends on the request (methods, ``fields``), never on the data: a
warning is a boolean column that is always there. The float and complex arrays are views of
the solution's buffers (the kernel writes a complex output as complex): nothing is copied but
the masks, and a column without gaps has no mask array (``numpy.ma.nomask``;
``numpy.ma.getmaskarray`` still gives one). The booleans are computed from the kernel's
outputs, and with ``complex_parts`` (for JSON) each complex column's parts are copies.
"""

from __future__ import annotations

import difflib
import functools
from collections.abc import Callable, Iterable, Sequence
from typing import Any, TypeVar

import numpy as np
from numpy.typing import NDArray

from drcore.errors import InputError
from drcore.kernel import Solution
from drcore.outputs import METHODS, WARNING_CODES, Plan
from drcore.physics.sensitivity import QUANTITIES as SENSITIVITY_QUANTITIES
from drcore.report.table import (
    COLUMN_GROUPS,
    HQ_COLUMNS,
    HQ_GROUP,
    JACOBIAN_COLUMNS,
    Column,
    field_names,
    group_columns,
    hq_level_column,
    jacobian_names,
)

__all__ = ["Layout", "by_identity", "columns", "layout", "narrow", "outputs"]

Layout = dict[str, tuple[Column, ...]]
"""The columns of each group of an answer, in order."""
R = TypeVar("R")
_Entry = tuple[str, str, str, int, int]

_FIELD_NAMES = frozenset(field_names())
_WORD: type[np.signedinteger[Any]] = np.int16 if len(WARNING_CODES) < 15 else np.int64
_BITS: NDArray[np.signedinteger[Any]] = np.arange(len(WARNING_CODES), dtype=_WORD)[:, None]
"""Each warning's bit, a row each: a method's warning word shifted by them gives its columns
(int16, while it holds the words, keeps the shifted copies small: 18 MB for a million rows)."""


def _check_fields(fields: Iterable[str] | str, jacobian: tuple[str, ...]) -> frozenset[str]:
    if isinstance(fields, str):
        raise InputError("fields", "a list of field names", repr(fields)[:60])
    chosen = list(fields)
    named = {c.name for c in _jacobian(jacobian)}
    for name in chosen:
        if name in _JACOBIAN_NAMES and name not in named:
            listed = f"lists {', '.join(jacobian)}" if jacobian else "is not given"
            expected = (
                "a d_<quantity>_d_<input> column of an input 'jacobian' lists, in the columnar "
                f"form ('jacobian' {listed})"
            )
            raise InputError("fields", expected, repr(name)[:60])
        if name not in _FIELD_NAMES and name not in named:
            close = difflib.get_close_matches(str(name), sorted(_FIELD_NAMES | named), n=1)
            hint = f" (did you mean {close[0]!r}?)" if close else ""
            got = repr(name)[:60] + hint
            raise InputError("fields", "a list of report fields, column names or groups", got)
    if not chosen:
        raise InputError("fields", "at least one field name", "an empty list")
    return frozenset(chosen)


def layout(
    methods: Sequence[str],
    fields: Iterable[str] | str | None = None,
    with_hq: bool = False,
    jacobian: Sequence[str] = (),
) -> Layout:
    """The groups and columns of the answer for ``methods`` and ``fields`` (None: all).

    A column is kept when ``fields`` names it, its report field or its group. The errors against
    exact are columns only when exact is among the methods; ``other_modes`` only with exact or
    full. ``with_hq``: each method's ``hq_level`` and the ``handling_qualities`` group too.
    ``jacobian`` (checked input names): exact's and improved's ``d_<quantity>_d_<input>`` for
    each, last; ``fields`` narrows them to those it names, and keeps them all when it names
    none of them (the columns they come with are then narrowed alone).

    The layout of a request shape is made once and shared: read it, do not change it.
    """
    params = tuple(jacobian)
    chosen = None if fields is None else _check_fields(fields, params)
    return _layout(tuple(methods), chosen, with_hq, params)


@functools.lru_cache(maxsize=256)
def _layout(
    methods: tuple[str, ...],
    chosen: frozenset[str] | None,
    with_hq: bool,
    jacobian: tuple[str, ...],
) -> Layout:
    # One layout object per request shape, shared (callers read it): the kernel's plan and
    # outputs() are then found by its identity.
    out: Layout = {}
    groups = [*methods, *(g for g in COLUMN_GROUPS if g != "other_modes" or _other(methods))]
    if with_hq:
        groups.append(HQ_GROUP)
    some = None if chosen is None or chosen.isdisjoint(_JACOBIAN_NAMES) else chosen
    for g in groups:
        cols = []
        members = HQ_COLUMNS if g == HQ_GROUP else group_columns(g)
        if with_hq and g in METHODS:
            members = (*members, hq_level_column(g))
        for c in members:
            if c.output.startswith(f"{g}.error_vs_exact") and "exact" not in methods:
                continue
            if chosen is None or not chosen.isdisjoint((c.name, c.field, g)):
                cols.append(c)
        if g in JACOBIAN_COLUMNS:
            cols += [c for c in _jacobian(jacobian, g) if some is None or c.name in some]
        if g in METHODS or cols:
            out[g] = tuple(cols)
    return out


_JACOBIAN_NAMES = frozenset(jacobian_names())


def _jacobian(parameters: tuple[str, ...], method: str = "exact") -> tuple[Column, ...]:
    """``method``'s columns of d quantity / d input for the inputs ``parameters``: by quantity,
    then by input in the order given."""
    return tuple(_BY_DERIVATIVE[method, q, p] for q in SENSITIVITY_QUANTITIES for p in parameters)


_BY_DERIVATIVE = {
    (m, *c.output.split(".")[2:]): c for m, cols in JACOBIAN_COLUMNS.items() for c in cols
}


def _other(methods: Sequence[str]) -> bool:
    return "exact" in methods or "full" in methods


def by_identity(make: Callable[..., R]) -> Callable[..., R]:
    """``make(*objs)`` remembered by the identities of ``objs`` (cached, shared objects such as
    a layout or a plan; they need not be hashable), each entry holding its ``objs`` so that the
    identities stay their own."""
    made: dict[tuple[int, ...], tuple[tuple[Any, ...], R]] = {}

    def remembered(*objs: Any) -> R:
        key = tuple(map(id, objs))
        hit = made.get(key)
        if hit is not None and all(a is b for a, b in zip(hit[0], objs, strict=True)):
            return hit[1]
        value = make(*objs)
        if len(made) >= 256:
            made.clear()
        made[key] = (objs, value)
        return value

    return remembered


def outputs(lay: Layout) -> list[str]:
    """The kernel outputs the columns of ``lay`` are made of."""
    return list(_outputs(lay))


@by_identity
def _outputs(lay: Layout) -> tuple[str, ...]:
    names: dict[str, None] = {}
    for cols in lay.values():
        for c in cols:
            if c.kind == "complex":
                names[f"{c.output}.re"] = names[f"{c.output}.im"] = None
            else:
                names[c.output] = None
    return tuple(names)


def columns(
    sol: Solution, lay: Layout, masked: bool = True, complex_parts: bool = False
) -> dict[str, dict[str, Any]]:
    """``{group: {column: array}}`` of ``lay`` from ``sol`` (solved with :func:`outputs`); with
    ``masked`` False, plain arrays with NaN where a quantity does not exist (for a serializer
    that writes NaN as null), and with ``complex_parts`` too, each complex column as
    ``{"re": floats, "im": floats}``, contiguous, both NaN where the value does not exist.

    Consumes ``sol``: its buffers become the answer's arrays. A row whose inputs failed their
    check (``sol.status`` not 0) is masked in every float and complex column and False in
    every boolean one.
    """
    bad = np.flatnonzero(sol.status)
    if bad.size:
        sol.blank(bad)
    real, cplx = sol.real, sol.cplx
    buffers: dict[str, Any] = {"real": real, "re": cplx.real, "im": cplx.imag, "complex": cplx}
    if masked:
        # Every gap found and zeroed in one pass over the buffers (a column at a time, on every
        # core); a column without gaps gets no mask array.
        missing, missing_c, anywhere = sol.unset()
        nr = missing.shape[0]

        def value(where: str, k: int) -> Any:
            if where == "real":
                return np.ma.MaskedArray(real[k], mask=missing[k] if anywhere[k] else np.ma.nomask)
            mask = missing_c[k] if anywhere[nr + k] else np.ma.nomask
            return np.ma.MaskedArray(buffers[where][k], mask=mask)
    elif complex_parts:
        # Every complex output's parts made contiguous at once, a part NaN where the other is.
        re, im = np.ascontiguousarray(cplx.real), np.ascontiguousarray(cplx.imag)
        gap = ~(np.isfinite(re) & np.isfinite(im))
        if np.count_nonzero(gap):
            re[gap] = im[gap] = np.nan

        def value(where: str, k: int) -> Any:
            if where == "complex":
                return {"re": re[k], "im": im[k]}
            return buffers[where][k]
    else:

        def value(where: str, k: int) -> Any:
            return buffers[where][k]

    answer: dict[str, dict[str, Any]] = {}
    bits: dict[int, NDArray[np.bool_]] = {}  # a warning word (by its row): a row per bit
    for g, entries in _recipe(lay, sol.plan):
        res: dict[str, Any] = {}
        for name, kind, where, k, bit in entries:
            if kind == "warning":
                flags = bits.get(k)
                if flags is None:
                    word = np.where(np.isfinite(real[k]), real[k], 0.0).astype(_WORD)
                    flags = bits[k] = (word >> _BITS & 1).astype(bool)
                res[name] = flags[bit]
            elif kind == "bool":
                res[name] = real[k] == 1.0
            elif kind == "flag":
                res[name] = (real[k] != 0.0) & np.isfinite(real[k])
            else:
                res[name] = value(where, k)
        answer[g] = res
    return answer


@by_identity
def _recipe(lay: Layout, plan: Plan) -> tuple[tuple[str, tuple[_Entry, ...]], ...]:
    """Each group of ``lay`` with its columns as (name, kind, buffer, row, bit): where
    ``plan`` has the kernel write each (the buffer ``"real"``, ``"re"`` or ``"im"`` of
    :meth:`Plan.where`, or ``"complex"`` for a complex column's row), found once per layout
    and plan rather than once per column and call."""
    groups: list[tuple[str, tuple[_Entry, ...]]] = []
    for g, cols in lay.items():
        entries: list[_Entry] = []
        for c in cols:
            if c.kind == "complex":
                entries.append((c.name, c.kind, "complex", plan.where(f"{c.output}.re")[1], -1))
            else:
                where, k = plan.where(c.output)
                entries.append((c.name, c.kind, where, k, c.bit))
        groups.append((g, tuple(entries)))
    return tuple(groups)


def narrow(reports: list[Any], methods: Sequence[str], fields: Iterable[str] | str) -> list[Any]:
    """Row reports (or errors, left as they are) with only the keys ``fields`` select, as
    :func:`layout` selects columns: a mode result keeps a field when a column of it is chosen;
    ``warnings``, ``other_modes``, ``ratios`` (with ``roll_damping_ratio``) and
    ``time_scale_s`` stay when chosen; ``name`` and ``units`` always."""
    lay = layout(methods, fields)
    keep = {m: {c.field for c in lay[m]} - {"warnings"} for m in methods}
    top = {"name", "units", "methods"}
    if any(c.field == "warnings" for m in methods for c in lay[m]):
        top.add("warnings")
    if "other_modes" in lay:
        top.add("other_modes")
    for c in lay.get("ratios", ()):
        top.update(("time_scale_s",) if c.name == "time_scale_s" else ("ratios",
                   "roll_damping_ratio"))  # fmt: skip
    out: list[Any] = []
    for rep in reports:
        if not isinstance(rep, dict):
            out.append(rep)
            continue
        small = {k: v for k, v in rep.items() if k in top}
        small["methods"] = {
            m: {k: v for k, v in res.items() if k in keep[m]} for m, res in rep["methods"].items()
        }
        out.append(small)
    return out
