"""AVL's stability-derivative output (its ``ST`` command) read as drcore inputs.

AVL (M. Drela, H. Youngren) prints, after the run case's totals, a block headed
``Stability-axis derivatives...`` of ``name = value`` pairs: ``CYb``, ``Clb``, ``Cnb`` per
radian of sideslip and ``CYp``, ``Clp``, ``Cnp``, ``CYr``, ``Clr``, ``Cnr`` per unit of
p'b/2V and r'b/2V, in stability axes (its Cl' and Cn'); and, above it, ``Sref``, ``Bref`` and
the trim ``Alpha`` (degrees). Those are the contract's derivatives under AVL's names, the wing
area and span (in AVL's length unit) and alpha; the mass, inertias and flight condition are not
in the file and come from the aircraft's JSON.
"""

from __future__ import annotations

import math
import re
from collections.abc import Mapping
from typing import Any

from drcore.errors import InputError
from drcore.input_table import CONTROL_OF
from drcore.inputs import AVL_ALIASES

__all__ = ["merge_avl", "read_avl_st"]

_NUMBER = r"([-+]?(?:\d+\.?\d*|\.\d+)(?:[EeDd][-+]?\d+)?)"
_PAIR = re.compile(r"([A-Za-z][A-Za-z']*)\s*=\s*" + _NUMBER)
_CONTROL_VALUE = re.compile(r"\b(CY|Cl|Cn)d0*(\d+)\s*=\s*" + _NUMBER)
_CONTROL_NAME = re.compile(r"([A-Za-z_][\w.-]*)\s+d0*(\d+)\b(?!\s*=)")
_HEADER = "Stability-axis derivatives"
_PREFIX = {"aileron": "ail", "rudder": "rud"}
_PER_RADIAN = 180.0 / math.pi


def _number(text: str) -> float:
    return float(text.replace("D", "E").replace("d", "e"))


def _controls(block: str, numbers: Mapping[str, int] | None) -> dict[str, float]:
    """The aileron's and rudder's derivatives (contract names, per radian) of the block."""
    values: dict[tuple[str, int], float] = {}
    for coefficient, digits, value in _CONTROL_VALUE.findall(block):
        values.setdefault((coefficient, int(digits)), _number(value))
    names = {int(n): name for name, n in _CONTROL_NAME.findall(block)}
    out: dict[str, float] = {}
    for control, derivatives in CONTROL_OF.items():
        if numbers is not None and control in numbers:
            number: int | None = numbers[control]
            if not any((c, number) in values for c in ("CY", "Cl", "Cn")):
                raise InputError(f"avl.{control}", f"a control number of the file "
                                 f"({', '.join(map(str, sorted(names))) or 'none'})",
                                 repr(number))  # fmt: skip
        else:
            found = [n for n, name in names.items() if name.lower().startswith(_PREFIX[control])]
            number = found[0] if len(found) == 1 else None
        if number is None:
            continue
        for coefficient, name in zip(("CY", "Cl", "Cn"), derivatives, strict=True):
            if (coefficient, number) in values:
                out[name] = values[coefficient, number] * _PER_RADIAN
    return out


def read_avl_st(text: str, controls: Mapping[str, int] | None = None) -> dict[str, float]:
    """The derivatives (AVL's names), ``Sref``, ``Bref`` and ``Alpha`` of an ST file's text,
    and the aileron's and rudder's derivatives under the contract's names, per radian.

    Parameters
    ----------
    text : str
        The ST output.
    controls : mapping, optional
        ``{"aileron": n, "rudder": m}``: AVL's control numbers; default the controls named
        ``ail...`` and ``rud...`` in the file (each where exactly one is).

    Examples
    --------
    >>> st = '''
    ...  Sref =  8.0000       Cref =  1.0000       Bref =  8.0000
    ...  Alpha =   5.00000     pb/2V =  -0.00000     p'b/2V =  -0.00000
    ...  Stability-axis derivatives...
    ...  y  force CY |    CYa =   0.000000    CYb =  -0.250000
    ...  x' mom.  Cl'|    Cla =   0.000000    Clb =  -0.061000
    ...  z' mom.  Cn'|    Cna =   0.000000    Cnb =   0.061000
    ...  y  force CY |    CYp =   0.121000    CYq =   0.000000    CYr =   0.211000
    ...  x' mom.  Cl'|    Clp =  -0.452000    Clq =   0.000000    Clr =   0.105000
    ...  z' mom.  Cn'|    Cnp =  -0.051000    Cnq =   0.000000    Cnr =  -0.071000
    ... '''
    >>> read_avl_st(st)["Clp"], read_avl_st(st)["Bref"]
    (-0.452, 8.0)
    >>> st += '''
    ...                   aileron      d01     rudder       d02
    ...  y  force CY |  CYd01 =   0.000000   CYd02 =   0.003000
    ...  x' mom.  Cl'|  Cld01 =  -0.004000   Cld02 =   0.000300
    ...  z' mom.  Cn'|  Cnd01 =   0.000100   Cnd02 =  -0.001800
    ... '''
    >>> round(read_avl_st(st)["Cl_da"], 4), round(read_avl_st(st)["Cn_dr"], 4)  # per radian
    (-0.2292, -0.1031)
    """
    at = text.find(_HEADER)
    if at < 0:
        raise InputError("avl", f"AVL stability-derivative output (a '{_HEADER}...' block)",
                         "a file without one")  # fmt: skip
    head, block = text[:at], text[at:]
    out: dict[str, float] = {}
    for name, value in _PAIR.findall(head):
        if name in ("Sref", "Bref", "Alpha") and name not in out:
            out[name] = _number(value)
    for name, value in _PAIR.findall(block):
        if name in AVL_ALIASES and name not in out:
            out[name] = _number(value)
    missing = [a for a in AVL_ALIASES if a not in out]
    if missing:
        raise InputError(f"avl.{missing[0]}", "present in the stability-derivative block",
                         "nothing")  # fmt: skip
    return out | _controls(block, controls)


def merge_avl(aircraft: dict[str, Any], st: dict[str, float]) -> dict[str, Any]:
    """The aircraft with the ST file's derivatives (under AVL's names, so that a derivative
    also in the JSON is refused as given twice), and its ``Sref``/``Bref`` as wing area and
    span and ``Alpha`` as ``alpha_deg`` (with body-axis inertias) where the JSON lacks them;
    its control derivatives where the JSON has none of that name."""
    out = dict(aircraft)
    derivs = dict(out.get("derivatives") or {})
    for alias in AVL_ALIASES:
        derivs[alias] = st[alias]
    for control in CONTROL_OF.values():
        for name in control:
            if name in st and name not in derivs:
                derivs[name] = st[name]
    out["derivatives"] = derivs
    if "wing_area" not in out and "Sref" in st:
        out["wing_area"] = st["Sref"]
    if "span" not in out and "Bref" in st:
        out["span"] = st["Bref"]
    if out.get("inertia_axes") == "body" and "alpha_deg" not in out and "Alpha" in st:
        out["alpha_deg"] = st["Alpha"]
    return out
