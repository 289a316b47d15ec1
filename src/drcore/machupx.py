"""MachUpX's stability and damping derivatives (its JSON) read as drcore inputs.

MachUpX (USU AeroLab, the numerical lifting-line code of W. F. Phillips' group;
github.com/usuaero/MachUpX, ``machupX/scene.py``) computes them by central differences:
``Scene.stability_derivatives`` and ``Scene.damping_derivatives`` each return
``{aircraft_name: {key: value}}``, and ``Scene.derivatives(filename=...)`` writes
``{aircraft_name: {"stability": {...}, "damping": {...}, "control": {...}}}`` with
``json.dump``. A key is ``<coefficient>,<variable>``: the coefficient in body axes (``Cy``,
``Cl``, ``Cn``), in stability axes with ``_s`` (``Cy_s``, ``Cl_s``, ``Cn_s``; only when it is
run with ``stab_frame=True``) or in wind axes (``CS``, ``Cl_w``, ``Cn_w``); the variable ``b``
(sideslip, per radian) or ``pbar``, ``rbar`` (per unit of p b/2V and r b/2V).

The paper's derivatives are in stability axes, so the stability-axis keys are the ones taken:
``Cy_s,b``, ``Cl_s,b``, ``Cn_s,b``, ``Cy_s,pbar`` ... ``Cn_s,rbar``; a file without them (run
without ``stab_frame=True``) is refused rather than read in another frame. MachUpX perturbs the
rates in the frame the aircraft's angular rates are given in (its ``angular_rate_frame``,
``"body"`` unless set): for rate derivatives in stability axes too, set it to ``"stab"``; the
file does not record it. The geometry, mass, inertias and flight condition are not in the file
and come from the aircraft's JSON.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from typing import Any

from drcore.errors import InputError
from drcore.input_table import by_name

__all__ = ["MACHUPX_KEYS", "merge_machupx", "read_machupx"]

MACHUPX_KEYS = {
    "CY_beta": "Cy_s,b",
    "Cl_beta": "Cl_s,b",
    "Cn_beta": "Cn_s,b",
    "CY_pbar": "Cy_s,pbar",
    "Cl_pbar": "Cl_s,pbar",
    "Cn_pbar": "Cn_s,pbar",
    "CY_rbar": "Cy_s,rbar",
    "Cl_rbar": "Cl_s,rbar",
    "Cn_rbar": "Cn_s,rbar",
}
"""drcore's derivative names and the MachUpX stability-axis keys they are read from."""

_GROUPS = ("stability", "damping")


def _flat(entry: Mapping[str, Any]) -> dict[str, Any]:
    """One aircraft's keys: ``Scene.derivatives``' groups merged, or the keys as they are (a
    ``stability_derivatives`` or ``damping_derivatives`` dict, or both merged)."""
    out: dict[str, Any] = {}
    for group in _GROUPS:
        inner = entry.get(group)
        if isinstance(inner, Mapping):
            out.update(inner)
    out.update({k: v for k, v in entry.items() if k not in (*_GROUPS, "control")})
    return out


def read_machupx(text: str, aircraft: str | None = None) -> dict[str, float]:
    """The stability-axis derivatives of one aircraft of MachUpX's JSON, under drcore's names.

    Parameters
    ----------
    text : str
        What ``Scene.derivatives(filename=...)`` writes, or the JSON of a
        ``Scene.stability_derivatives()`` and ``Scene.damping_derivatives()`` result (merged,
        or one file each, read one at a time with ``partial``).
    aircraft : str, optional
        The aircraft's name in the file; default its only one.

    Returns
    -------
    dict
        ``CY_beta`` ... ``Cn_rbar`` (per radian, per unit of p b/2V and r b/2V), from the keys
        of :data:`MACHUPX_KEYS`.

    Raises
    ------
    InputError
        Not MachUpX's JSON, no such aircraft (or several and none named), a stability-axis key
        missing or not a finite number.

    Examples
    --------
    >>> import json
    >>> keys = {"Cy_s,b": -0.812, "Cl_s,b": -0.177, "Cn_s,b": 0.129, "Cy_s,pbar": 0.0,
    ...         "Cl_s,pbar": -0.312, "Cn_s,pbar": -0.011, "Cy_s,rbar": 0.0, "Cl_s,rbar": 0.153,
    ...         "Cn_s,rbar": -0.165, "Cn,b": 0.11}
    >>> derivs = read_machupx(json.dumps({"jet": keys}))
    >>> derivs["Cn_beta"], derivs["Cl_pbar"]
    (0.129, -0.312)
    """
    try:
        data = json.loads(text)
    except (json.JSONDecodeError, RecursionError) as exc:
        raise InputError("machupx", "MachUpX's derivatives as JSON", "not JSON") from exc
    if not (isinstance(data, dict) and data and all(isinstance(v, dict) for v in data.values())):
        got = "another object" if isinstance(data, dict) else type(data).__name__
        raise InputError("machupx", "an object of aircraft names to MachUpX derivatives", got)
    if aircraft is None:
        if len(data) != 1:
            names = ", ".join(repr(n)[:40] for n in list(data)[:5])
            raise InputError("machupx", "one aircraft, or its name given", f"{len(data)}: {names}")
        (entry,) = data.values()
    elif aircraft in data:
        entry = data[aircraft]
    else:
        raise InputError("machupx.aircraft", "one of " + ", ".join(map(str, data))[:200],
                         repr(aircraft)[:60])  # fmt: skip
    keys = _flat(entry)
    out: dict[str, float] = {}
    for name, key in MACHUPX_KEYS.items():
        if key not in keys:
            body = key.replace("_s,", ",")
            hint = f" (only the body-axis {body!r}: run MachUpX with stab_frame=True)"
            raise InputError(f"machupx.{key}", "present (a stability-axis derivative)",
                             "nothing" + (hint if body in keys else ""))  # fmt: skip
        value = keys[key]
        if (
            isinstance(value, bool)
            or not isinstance(value, int | float)
            or not math.isfinite(value)
        ):
            raise InputError(f"machupx.{key}", "a finite number", repr(value)[:60])
        out[name] = float(value)
    return out


def merge_machupx(aircraft: Mapping[str, Any], derivatives: Mapping[str, float]) -> dict[str, Any]:
    """The aircraft with MachUpX's derivatives (:func:`read_machupx`) as its own; one that the
    JSON gives too (by drcore's or AVL's name) is refused as given twice.

    Examples
    --------
    >>> merge_machupx({"name": "x", "derivatives": {}}, {"Cn_beta": 0.1})["derivatives"]
    {'Cn_beta': 0.1}
    """
    out = dict(aircraft)
    given = dict(out.get("derivatives") or {})
    for name, value in derivatives.items():
        alias = by_name(name).avl
        if name in given or (alias and alias in given):
            raise InputError(f"derivatives.{name}", "given once: in the JSON or the MachUpX file",
                             "both")  # fmt: skip
        given[name] = value
    out["derivatives"] = given
    return out
