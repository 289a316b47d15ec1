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

import re
from typing import Any

from drcore.errors import InputError
from drcore.inputs import AVL_ALIASES

__all__ = ["merge_avl", "read_avl_st"]

_PAIR = re.compile(r"([A-Za-z][A-Za-z']*)\s*=\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[EeDd][-+]?\d+)?)")
_HEADER = "Stability-axis derivatives"


def read_avl_st(text: str) -> dict[str, float]:
    """The derivatives (AVL's names), ``Sref``, ``Bref`` and ``Alpha`` of an ST file's text.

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
    """
    at = text.find(_HEADER)
    if at < 0:
        raise InputError("avl", f"AVL stability-derivative output (a '{_HEADER}...' block)",
                         "a file without one")  # fmt: skip
    head, block = text[:at], text[at:]
    out: dict[str, float] = {}
    for name, value in _PAIR.findall(head):
        if name in ("Sref", "Bref", "Alpha") and name not in out:
            out[name] = float(value.replace("D", "E").replace("d", "e"))
    for name, value in _PAIR.findall(block):
        if name in AVL_ALIASES and name not in out:
            out[name] = float(value.replace("D", "E").replace("d", "e"))
    missing = [a for a in AVL_ALIASES if a not in out]
    if missing:
        raise InputError(f"avl.{missing[0]}", "present in the stability-derivative block",
                         "nothing")  # fmt: skip
    return out


def merge_avl(aircraft: dict[str, Any], st: dict[str, float]) -> dict[str, Any]:
    """The aircraft with the ST file's derivatives (under AVL's names, so that a derivative
    also in the JSON is refused as given twice), and its ``Sref``/``Bref`` as wing area and
    span and ``Alpha`` as ``alpha_deg`` (with body-axis inertias) where the JSON lacks them."""
    out = dict(aircraft)
    derivs = dict(out.get("derivatives") or {})
    for alias in AVL_ALIASES:
        derivs[alias] = st[alias]
    out["derivatives"] = derivs
    if "wing_area" not in out and "Sref" in st:
        out["wing_area"] = st["Sref"]
    if "span" not in out and "Bref" in st:
        out["span"] = st["Bref"]
    if out.get("inertia_axes") == "body" and "alpha_deg" not in out and "Alpha" in st:
        out["alpha_deg"] = st["Alpha"]
    return out
