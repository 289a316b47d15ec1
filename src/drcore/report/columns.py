"""The columnar answer from the kernel's solution, laid out by :mod:`drcore.report.table`:
``{method: {column: array}}``, complex columns complex, booleans boolean, the rest float, and a
quantity that does not exist masked (``numpy.ma.MaskedArray``, zeros under the mask, never NaN).

The arrays are views of the solution's matrix: nothing is copied but the masks.
"""

from __future__ import annotations

import functools
from typing import Any

import numpy as np
from numpy.typing import NDArray

from drcore.kernel import OUTPUTS, Solution
from drcore.physics.modes import STATES
from drcore.report.table import WARNING_COLUMNS, Field, mode_fields

__all__ = ["columns", "outputs"]


@functools.cache
def _leaves(method: str) -> list[tuple[str, str, str]]:
    """(column, kind, output path) of ``method``'s columns."""
    out: list[tuple[str, str, str]] = []

    def walk(f: Field, prefix: str) -> None:
        path = prefix + f.key
        if f.kind == "group":
            for c in f.children:
                walk(c, path + ".")
        elif f.kind == "eigenvector":
            out.extend((f"eigenvector_{s}", "complex", f"{path}.{s}") for s in STATES)
        elif f.kind == "roots":
            out.append(("other_root", "complex", f"{prefix}other_root"))
        else:
            name = f.column_key
            if name is not None:
                out.append((name, f.kind, path))

    for f in mode_fields(method):
        walk(f, f"{method}.")
    return out


_HQ_MODES = ("roll", "spiral", "roll_spiral")


@functools.cache
def outputs(methods: tuple[str, ...], with_hq: bool = False) -> tuple[str, ...]:
    """The kernel outputs the columns of ``methods`` are made of (and, ``with_hq``, their
    MIL-F-8785C Levels)."""
    names: list[str] = []
    if with_hq:
        names += [f"{m}.hq.level" for m in methods]
        names += [f"other.hq.{mode}.level" for mode in _HQ_MODES]
    for m in methods:
        for _, kind, path in _leaves(m):
            if path.startswith(f"{m}.error_vs_exact") and "exact" not in methods:
                continue
            names += [f"{path}.re", f"{path}.im"] if kind == "complex" else [path]
        names.append(f"{m}.warnings")
    return tuple(names)


def _masked(x: NDArray[Any]) -> np.ma.MaskedArray[Any, Any]:
    """Not finite to a mask over zeros, in place: the solution is not used again."""
    missing = ~np.isfinite(x)
    if missing.any():
        np.copyto(x, 0, where=missing)
    return np.ma.MaskedArray(x, mask=missing)


def _plain(x: NDArray[Any]) -> NDArray[Any]:
    return x


def columns(sol: Solution, masked: bool = True) -> dict[str, dict[str, NDArray[Any]]]:
    """``{method: {column: array}}`` of every method of ``sol`` (made with :func:`outputs`);
    with ``masked`` False, plain arrays with NaN where a quantity does not exist (for a
    serializer that writes NaN as null).

    Consumes ``sol``: its matrix becomes the answer's arrays.
    """
    wrap = _masked if masked else _plain
    index = {name: int(s) for name, s in zip(OUTPUTS, sol.slots.tolist(), strict=True) if s >= 0}
    out = sol.out
    answer: dict[str, dict[str, NDArray[Any]]] = {}
    for m in sol.methods:
        res: dict[str, NDArray[Any]] = {}
        for name, kind, path in _leaves(m):
            if kind == "complex":
                s = index.get(f"{path}.re")
                if s is None:
                    continue
                res[name] = wrap(out[:, s : s + 2].view(np.complex128)[:, 0])
                continue
            s = index.get(path)
            if s is None:
                continue
            res[name] = out[:, s] == 1.0 if kind == "bool" else wrap(out[:, s])
        bits = out[:, index[f"{m}.warnings"]].astype(np.int64)
        for j, name in enumerate(WARNING_COLUMNS):
            res[name] = (bits >> j & 1).astype(bool)
        s = index.get(f"{m}.hq.level")
        if s is not None:
            res["hq_level"] = _masked(out[:, s])
        answer[m] = res
    if "other.hq.roll.level" in index:
        answer["handling_qualities"] = {
            f"{mode}_level": wrap(out[:, index[f"other.hq.{mode}.level"]]) for mode in _HQ_MODES
        }
    return answer
