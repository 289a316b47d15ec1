"""The responses to the controls (SPEC section 10): the aileron or rudder input of
:func:`drcore.response`, and :func:`transfer_functions` with the frequency response.

The numbers are the compiled kernel's (:mod:`drcore.physics.response`,
:mod:`drcore.physics.transfer`); this module checks the requests and lays out the answers.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from drcore.errors import InputError
from drcore.inputs import Aircraft, add_failed_checks, normalize
from drcore.physics import transfer
from drcore.physics.controls import has_control

__all__ = [
    "CONTROLS",
    "INPUT_SHAPES",
    "MAX_FREQUENCIES",
    "TRANSFER_INPUTS",
    "TRANSFER_OUTPUTS",
    "missing_control",
    "response_input",
    "transfer_functions",
    "transfer_functions_columns",
]

CONTROLS = ("aileron", "rudder")
"""The controls, in the order of B's columns."""
INPUT_SHAPES = ("step", "pulse", "doublet")
TRANSFER_OUTPUTS = transfer.OUTPUTS
TRANSFER_INPUTS = transfer.INPUTS
MAX_FREQUENCIES = 2000
"""The most frequencies a frequency response takes (a request of as many stays within the
service's 64 KiB bound of an operation on one aircraft)."""
MODELS = ("exact", "full")
_SUFFIX = {"aileron": "da", "rudder": "dr"}


def _number(value: Any) -> bool:
    return (
        not isinstance(value, bool) and isinstance(value, int | float) and bool(np.isfinite(value))
    )


def missing_control(control: str, why: str, prefix: str = "derivatives.") -> InputError:
    """The error for a control the aircraft has none of the derivatives of, named by its yawing
    moment derivative (``derivatives.Cn_dr``) or rolling moment's for the aileron; ``prefix``
    ``""`` for columns, whose derivatives are at the top level."""
    d = _SUFFIX[control]
    main = f"Cl_{d}" if control == "aileron" else f"Cn_{d}"
    return InputError(
        f"{prefix}{main}",
        f"the {control}'s derivatives (CY_{d}, Cl_{d}, Cn_{d}): at least one",
        f"none of them ({why})",
    )


def response_input(
    spec: Any, given: NDArray[np.bool_]
) -> tuple[NDArray[np.float64], NDArray[np.float64], dict[str, Any]]:
    """The input of :func:`drcore.response` checked against the aircraft's ``given`` fields:
    the times (s) at which it changes, its (aileron, rudder) levels (deg) before, between and
    after them (see :func:`drcore.kernel.forced_response`), and the input as answered (its
    defaults filled in)."""
    if not isinstance(spec, Mapping):
        raise InputError("input", "an object with control, shape, amplitude_deg, width_s, "
                         "start_s", repr(spec)[:60])  # fmt: skip
    known = ("control", "shape", "amplitude_deg", "width_s", "start_s")
    for key in spec:
        if key not in known:
            raise InputError(f"input.{key}", "one of " + ", ".join(known), "an unknown field")
    control = spec.get("control")
    if control not in CONTROLS:
        raise InputError("input.control", "'aileron' or 'rudder'", repr(control)[:60])
    shape = spec.get("shape")
    if shape not in INPUT_SHAPES:
        raise InputError("input.shape", "'step', 'pulse' or 'doublet'", repr(shape)[:60])
    amplitude = spec.get("amplitude_deg", 1.0)
    if not _number(amplitude):
        raise InputError("input.amplitude_deg", "a finite number", repr(amplitude)[:60])
    start = spec.get("start_s", 0.0)
    if not (_number(start) and 0.0 <= start <= 1e6):
        raise InputError("input.start_s", "a number in 0 .. 1e6", repr(start)[:60])
    width = spec.get("width_s")
    if shape == "step":
        if width is not None:
            raise InputError("input.width_s", "absent for a step (a pulse or a doublet has a "
                             "width)", repr(width)[:60])  # fmt: skip
    else:
        width = 1.0 if width is None else width
        if not (_number(width) and 0.0 < width <= 1e6):
            raise InputError("input.width_s", "a number > 0 and <= 1e6", repr(width)[:60])
    j = CONTROLS.index(control)
    if not has_control(given, j):
        raise missing_control(control, f"input.control is {control!r}")
    amp, t0 = float(amplitude), float(start)
    if width is None:
        breaks, values = [t0], [0.0, amp]
    elif shape == "pulse":
        breaks, values = [t0, t0 + width], [0.0, amp, 0.0]
    else:
        breaks, values = [t0, t0 + width, t0 + 2 * width], [0.0, amp, -amp, 0.0]
    levels = np.zeros((len(values), 2))
    levels[:, j] = values
    echo = {"control": control, "shape": shape, "amplitude_deg": amp,
            "width_s": None if width is None else float(width), "start_s": t0}  # fmt: skip
    return np.array(breaks, dtype=np.float64), levels, echo


def _names(value: Any, allowed: Sequence[str], field: str) -> list[str] | None:
    if value is None:
        return None
    if isinstance(value, str) or not isinstance(value, Iterable):
        raise InputError(field, "a list of " + ", ".join(allowed), repr(value)[:60])
    names = list(value)
    if not names:
        raise InputError(field, "at least one of " + ", ".join(allowed), "an empty list")
    for k, name in enumerate(names):
        if name not in allowed:
            raise InputError(f"{field}.{k}", "one of " + ", ".join(allowed), repr(name)[:60])
    if len(set(names)) != len(names):
        raise InputError(field, "distinct names", repr(names)[:60])
    return names


def _frequencies(value: Any) -> NDArray[np.float64] | None:
    if value is None:
        return None
    if isinstance(value, str | Mapping) or not isinstance(value, Iterable):
        raise InputError("frequencies_rad_s", "a list of positive numbers", repr(value)[:60])
    w = list(value)
    if not 1 <= len(w) <= MAX_FREQUENCIES:
        raise InputError("frequencies_rad_s", f"1 .. {MAX_FREQUENCIES} frequencies",
                         f"{len(w)}")  # fmt: skip
    for k, x in enumerate(w):
        if not (_number(x) and 0.0 < x <= 1e12):
            raise InputError(f"frequencies_rad_s.{k}", "a number > 0 and <= 1e12 (rad/s)",
                             repr(x)[:60])  # fmt: skip
    return np.array(w, dtype=np.float64)


def _complex_list(z: NDArray[np.complex128]) -> list[dict[str, float] | None]:
    ok = np.isfinite(z).tolist()
    return [
        {"re": c.real, "im": c.imag} if good else None
        for c, good in zip(z.tolist(), ok, strict=True)
    ]


def _floats(x: NDArray[np.float64]) -> list[float | None]:
    ok = np.isfinite(x).tolist()
    return [v if good else None for v, good in zip(x.tolist(), ok, strict=True)]


def transfer_functions(
    aircraft: Aircraft | Mapping[str, Any],
    outputs: Iterable[str] | None = None,
    inputs: Iterable[str] | None = None,
    model: str = "exact",
    frequencies_rad_s: Iterable[float] | None = None,
) -> dict[str, Any]:
    """The transfer functions G(s) = C (s I - A_s)^-1 B_s of the lateral model from the aileron
    and the rudder to beta, p, r and phi (SPEC section 10), with their frequency response.

    Parameters
    ----------
    aircraft : Aircraft or mapping
        One aircraft with the derivatives of at least one control.
    outputs : list of str, optional
        Any of ``beta``, ``p``, ``r``, ``phi``; default all four.
    inputs : list of str, optional
        Any of ``aileron``, ``rudder``; default the controls the aircraft has. A control it has
        none of the derivatives of is an :class:`~drcore.InputError` naming them.
    model : str
        ``"exact"`` (Eq. 1) or ``"full"`` (with I_xz and C_Y,pbar).
    frequencies_rad_s : list of float, optional
        Where to evaluate G(j w), rad/s, > 0; default 200 points log-evenly from the smallest
        pole's modulus / 100 to the largest's * 100.

    Returns
    -------
    dict
        ``model``, ``frequencies_rad_s`` and ``functions``: per (output, input) pair
        ``output``, ``input``, ``numerator`` and ``denominator`` (coefficients, highest power
        of s first, s in 1/s, the numerator without leading zeros; outputs in rad or rad/s
        per rad), ``poles`` and ``zeros`` (``{"re", "im"}`` in 1/s, by modulus, a tie of
        moduli to 1e-6 by real part, a conjugate pair the upper first:
        :func:`drcore.physics.transfer.ordered`), ``gain``
        (scipy.signal.tf2zpk's k), ``magnitude_db`` and ``phase_deg`` (unwrapped) at the
        frequencies; null where a value does not exist.

    Examples
    --------
    >>> import drcore
    >>> from drcore.examples import CONTROL_DERIVATIVES
    >>> jet = drcore.examples()["jet-transport"]
    >>> jet["derivatives"] |= CONTROL_DERIVATIVES["jet-transport"]
    >>> tf = drcore.transfer_functions(jet, outputs=["r"], inputs=["rudder"])
    >>> f = tf["functions"][0]
    >>> len(f["denominator"]), round(f["gain"], 4)
    (5, -1.3191)
    """
    if model not in MODELS:
        raise InputError("model", "'exact' or 'full'", repr(model)[:60])
    outs = _names(outputs, TRANSFER_OUTPUTS, "outputs") or list(TRANSFER_OUTPUTS)
    ins = _names(inputs, TRANSFER_INPUTS, "inputs")
    w = _frequencies(frequencies_rad_s)
    batch = normalize([aircraft])
    has = [bool(has_control(batch.given[0], j)) for j in range(2)]
    if ins is None:
        ins = [c for c, h in zip(TRANSFER_INPUTS, has, strict=True) if h]
        if not ins:
            raise missing_control("aileron", "no control's derivatives are given")
    for c in ins:
        if not has[TRANSFER_INPUTS.index(c)]:
            raise missing_control(c, f"inputs asks for the {c}")
    codes = np.zeros(1, dtype=np.int64)
    den = np.empty((1, 5))
    num = np.empty((1, 4, 2, 4))
    has_out = np.zeros((1, 2), dtype=np.bool_)
    transfer.coefficient_rows(batch.raw, batch.given, batch.imperial, model == "full", codes,
                              den, num, has_out)  # fmt: skip
    pairs = [(TRANSFER_OUTPUTS.index(o), TRANSFER_INPUTS.index(c)) for o in outs for c in ins]
    k = len(pairs)
    nums = np.array([num[0, i, j] for i, j in pairs]).reshape(k, 4)
    pole_rows, _ = transfer.roots(den)
    poles = pole_rows[0]
    zeros, nzeros = transfer.roots(nums)
    if w is None:
        w = np.empty(transfer.DEFAULT_POINTS)
        transfer.default_frequencies(poles, w)
    mag = np.empty((k, w.size))
    phase = np.empty((k, w.size))
    transfer.frequency_rows(
        nums,
        np.repeat(den, k, axis=0),
        np.ascontiguousarray(zeros),
        nzeros,
        np.repeat(poles[None, :], k, axis=0),
        np.repeat(w[None, :], k, axis=0),
        mag,
        phase,
    )
    functions = []
    for t, (i, j) in enumerate(pairs):
        numerator = transfer.trimmed(nums[t])
        lead = float(numerator[0])
        functions.append({
            "output": TRANSFER_OUTPUTS[i],
            "input": TRANSFER_INPUTS[j],
            "numerator": _floats(numerator),
            "denominator": _floats(den[0]),
            "poles": _complex_list(poles),
            "zeros": _complex_list(zeros[t, : nzeros[t]]),
            "gain": lead if np.isfinite(lead) else None,
            "magnitude_db": _floats(mag[t]),
            "phase_deg": _floats(phase[t]),
        })  # fmt: skip
    return {"model": model, "frequencies_rad_s": w.tolist(), "functions": functions}


def transfer_functions_columns(
    columns: Mapping[str, ArrayLike | None],
    units: str | Sequence[str] | NDArray[Any] = "imperial",
    outputs: Iterable[str] | None = None,
    inputs: Iterable[str] | None = None,
    model: str = "exact",
    errors: str = "raise",
) -> dict[str, Any]:
    """:func:`transfer_functions` for a fleet given as columns (:func:`drcore.evaluate_columns`'
    form), in one call of the same compiled coefficient loop for all rows.

    Parameters
    ----------
    columns : mapping
        Field name to a number or a column (:func:`drcore.inputs.normalize`'s columns).
    units : str or sequence of str
        ``"imperial"`` or ``"si"``, for all rows or one per row.
    outputs, inputs, model
        As :func:`transfer_functions`'; ``inputs`` defaults to the controls that some row has.
        A control that no row has is an :class:`~drcore.InputError` naming it; a row that
        lacks a control asked for is NaN in that control's functions (not an error).
    errors : str
        ``"raise"``: the first bad row raises. ``"collect"``: a bad row is NaN throughout and
        its :class:`~drcore.InputError` is under ``"errors"`` (row index to error).

    Returns
    -------
    dict
        ``model`` and ``functions``: per (output, input) pair ``output``, ``input``,
        ``numerator`` (N, 4) and ``denominator`` (N, 5) (coefficients, highest power of s
        first, the numerator with its leading exact zeros where its degree is lower: a row's
        :func:`transfer_functions` numerator is its row without them), ``poles`` (N, 4) and
        ``zeros`` (N, 3) (complex, in :func:`transfer_functions`' order, NaN past a row's
        degree), ``gain`` (N,); NaN
        where a row has no such control or failed. No frequency response: ask
        :func:`transfer_functions` for one design's.

    Examples
    --------
    >>> import numpy as np, drcore
    >>> from drcore.examples import CONTROL_DERIVATIVES
    >>> jet = drcore.examples()["jet-transport"]
    >>> cols = {k: v for k, v in jet.items() if k not in ("name", "units", "derivatives")}
    >>> cols |= jet["derivatives"] | CONTROL_DERIVATIVES["jet-transport"]
    >>> cols["Cn_dr"] = np.array([-0.1, -0.05])
    >>> tf = drcore.transfer_functions_columns(cols, outputs=["r"], inputs=["rudder"])
    >>> r = tf["functions"][0]
    >>> r["numerator"].shape, r["denominator"].shape, np.round(r["gain"], 3).tolist()
    ((2, 4), (2, 5), [-1.319, -0.66])
    """
    if errors not in ("raise", "collect"):
        raise InputError("errors", "'raise' or 'collect'", repr(errors)[:60])
    if model not in MODELS:
        raise InputError("model", "'exact' or 'full'", repr(model)[:60])
    outs = _names(outputs, TRANSFER_OUTPUTS, "outputs") or list(TRANSFER_OUTPUTS)
    ins = _names(inputs, TRANSFER_INPUTS, "inputs")
    # The kernel checks each row as it computes it (check=False): each row is checked once.
    batch = normalize(columns, units, collect=True, check=False)
    n = batch.n
    codes = np.zeros(n, dtype=np.int64)
    den = np.empty((n, 5))
    num = np.empty((n, 4, 2, 4))
    has = np.zeros((n, 2), dtype=np.bool_)
    transfer.coefficient_rows(batch.raw, batch.given, batch.imperial, model == "full", codes,
                              den, num, has)  # fmt: skip
    add_failed_checks(batch, codes)
    some = [bool(has[:, j].any()) for j in range(2)]
    if ins is None:
        ins = [c for c, h in zip(TRANSFER_INPUTS, some, strict=True) if h]
        if not ins:
            raise missing_control("aileron", "no row gives any control's derivatives", "")
    for c in ins:
        if not some[TRANSFER_INPUTS.index(c)]:
            raise missing_control(c, f"inputs asks for the {c} and no row gives it", "")
    if batch.errors and errors == "raise":
        raise batch.errors[min(batch.errors)]
    bad = np.array(sorted(batch.errors), dtype=np.int64)
    den[bad] = np.nan
    num[bad] = np.nan
    for j in range(2):
        num[~has[:, j], :, j, :] = np.nan
    pairs = [(TRANSFER_OUTPUTS.index(o), TRANSFER_INPUTS.index(c)) for o in outs for c in ins]
    k = len(pairs)
    # (pair, row, coefficient): all pairs' numerators in one stacked roots call per shape.
    nums = np.ascontiguousarray(np.stack([num[:, i, j] for i, j in pairs]).reshape(k * n, 4))
    poles, _ = transfer.roots(den)
    zeros, _ = transfer.roots(nums)
    for z in (poles, zeros):  # a root that does not exist: NaN in both parts
        z[np.isnan(z)] = complex(np.nan, np.nan)
    nonzero = nums != 0.0
    lead = np.take_along_axis(nums, np.argmax(nonzero, axis=1)[:, None], axis=1)[:, 0]
    gains = np.where(nonzero.any(axis=1), lead, 0.0).reshape(k, n)
    nums3 = nums.reshape(k, n, 4)
    zeros3 = zeros.reshape(k, n, 3)
    functions = [
        {
            "output": TRANSFER_OUTPUTS[i],
            "input": TRANSFER_INPUTS[j],
            "numerator": nums3[t],
            "denominator": den,
            "poles": poles,
            "zeros": zeros3[t],
            "gain": gains[t],
        }
        for t, (i, j) in enumerate(pairs)
    ]
    out: dict[str, Any] = {"model": model, "functions": functions}
    if errors == "collect":
        out["errors"] = dict(sorted(batch.errors.items()))
    return out
