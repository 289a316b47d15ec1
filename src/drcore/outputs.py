"""The kernel's output catalogue and plan.

Every output :func:`drcore.kernel.solve` can write (:data:`OUTPUTS`, in slot order: a block of
:data:`MODE_OUTPUTS` per method of :data:`METHODS`, the other modes, the ratios, the aircraft's
plausibility); the indices, warning bits (:data:`WARNING_CODES`) and ``PART_*`` bits the
compiled writers and loop write by; and :func:`plan`, which says for a call which outputs it
wants, where each goes and which parts of the work they need. Nothing here is compiled, but the
compiled code of :mod:`drcore.writers` and :mod:`drcore.kernel` holds these values as constants
(so an edit here drops the compiled cache: :mod:`drcore.physics`). :mod:`drcore.kernel`
re-exports every name.
"""

from __future__ import annotations

import functools
from collections.abc import Iterable, Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from drcore.errors import InputError
from drcore.physics import plausibility, sensitivity
from drcore.physics.modes import STATES
from drcore.physics.ratios import RATIO_NAMES

METHODS = ("exact", "traditional", "improved", "full")
DEFAULT_METHODS = ("exact", "traditional", "improved")
APPROXIMATIONS = ("traditional", "improved")
WARNING_CODES = (
    "traditional_outside_validity",
    "improved_outside_validity",
    "non_oscillatory",
    "divergent",
    "not_evaluable",
    "roll_spiral_coupled",
    "eigenvector_unavailable",
    "approximation_disagrees",
    "improved_unreliable",
)

HQ_QUANTITIES = ("damping_ratio", "zeta_omega_n", "natural_frequency")
"""The Dutch-roll requirements of MIL-F-8785C Table VI, in report order."""

MODE_OUTPUTS = (
    "evaluable",
    "oscillatory",
    "eigenvalue.re",
    "eigenvalue.im",
    "other_root.re",
    "other_root.im",
    "eigenvalue_per_s.re",
    "eigenvalue_per_s.im",
    "damping_rate_per_s",
    "damped_frequency_rad_s",
    "natural_frequency_rad_s",
    "damping_ratio",
    "period_s",
    "time_to_half_s",
    "time_to_double_s",
    "phi_beta_ratio",
    "within_validity",
    "agrees_with_exact",
    *(f"eigenvector.{s}.{part}" for s in STATES for part in ("re", "im", "magnitude", "phase_deg")),
    "error_vs_exact.eigenvalue",
    "error_vs_exact.damping_rate",
    "error_vs_exact.damped_frequency",
    "components.R_Ds",
    "components.R_Dc",
    "components.R_Dp",
    "components.yaw_damping_per_s",
    "components.coupling_damping_per_s",
    "components.phase_damping_per_s",
    "hq.level",
    *(f"hq.{q}.{part}" for q in HQ_QUANTITIES for part in ("value", "min1", "min2", "min3")),
    "hq.omega_n2_phi_beta",
    *(f"d.{q}.{p}" for q in sensitivity.QUANTITIES for p in sensitivity.PARAMETERS),
    "warnings",
)
"""A method's outputs; ``warnings`` holds a bit per :data:`WARNING_CODES` entry."""
_SINGLE = (
    "eigenvalue",
    "eigenvalue_per_s",
    "time_constant_s",
    "time_to_half_s",
    "time_to_double_s",
)
OTHER_OUTPUTS = (
    "ok",
    "coupled",
    *(f"{mode}.{key}" for mode in ("roll", "spiral") for key in _SINGLE),
    "roll_spiral.eigenvalue.re",
    "roll_spiral.eigenvalue.im",
    "roll_spiral.eigenvalue_per_s.re",
    "roll_spiral.eigenvalue_per_s.im",
    "roll_spiral.damping_rate_per_s",
    "roll_spiral.damped_frequency_rad_s",
    "roll_spiral.natural_frequency_rad_s",
    "roll_spiral.damping_ratio",
    "roll_spiral.period_s",
    "roll_spiral.time_to_half_s",
    "roll_spiral.time_to_double_s",
    "hq.class",
    "hq.category",
    "hq.phase",
    *(f"hq.{mode}.{part}" for mode, value in (
        ("roll", "time_constant_s"), ("spiral", "time_to_double_s"), ("roll_spiral", "value"),
    ) for part in ("level", value, "limit1", "limit2", "limit3")),
    "hq.standard",  # the requirement set's place in the solve's list of them
)  # fmt: skip
"""The other lateral modes, from the exact solver (or the full one without it)."""
RATIO_OUTPUTS = (*RATIO_NAMES, "time_scale_s")
AIRCRAFT_OUTPUTS = (*plausibility.CODES, *plausibility.VALUES, *plausibility.QUOTED)
"""The aircraft's plausibility (:mod:`drcore.physics.plausibility`): a word per warning code,
the combinations' values, and what its messages quote."""

_NM = len(MODE_OUTPUTS)
OUTPUTS = (
    *(f"{m}.{name}" for m in METHODS for name in MODE_OUTPUTS),
    *(f"other.{name}" for name in OTHER_OUTPUTS),
    *(f"ratios.{name}" for name in RATIO_OUTPUTS),
    *(f"aircraft.{name}" for name in AIRCRAFT_OUTPUTS),
)
"""Every output the kernel can write, in slot order: method blocks, other modes, ratios, the
aircraft's plausibility."""

_M = {name: i for i, name in enumerate(MODE_OUTPUTS)}
EVALUABLE = _M["evaluable"]
OSCILLATORY = _M["oscillatory"]
LAM = _M["eigenvalue.re"]
LAM2 = _M["other_root.re"]
PER_S = _M["eigenvalue_per_s.re"]
SIGMA = _M["damping_rate_per_s"]
PHI_BETA = _M["phi_beta_ratio"]
WITHIN = _M["within_validity"]
AGREES = _M["agrees_with_exact"]
VECTOR = _M["eigenvector.beta.re"]
ERRORS = _M["error_vs_exact.eigenvalue"]
COMPONENTS = _M["components.R_Ds"]
HQ = _M["hq.level"]
SENS = _M[f"d.{sensitivity.QUANTITIES[0]}.{sensitivity.PARAMETERS[0]}"]
NSENS = len(sensitivity.QUANTITIES) * len(sensitivity.PARAMETERS)
SENSITIVE = ("exact", "improved")
"""The methods with sensitivities (SPEC section 9)."""
WARNINGS = _M["warnings"]
_VECTOR_END = _M["eigenvector.psi.phase_deg"] + 1
_ERRORS_END = _M["error_vs_exact.damped_frequency"] + 1
_HQ_END = _M["hq.omega_n2_phi_beta"] + 1
_O = {name: i + len(METHODS) * _NM for i, name in enumerate(OTHER_OUTPUTS)}
OTHER_OK = _O["ok"]
OTHER_COUPLED = _O["coupled"]
ROLL = _O["roll.eigenvalue"]
SPIRAL = _O["spiral.eigenvalue"]
ROLL_SPIRAL = _O["roll_spiral.eigenvalue.re"]
HQ_OTHER = _O["hq.class"]
RATIO_BASE = len(METHODS) * _NM + len(OTHER_OUTPUTS)
AIRCRAFT_BASE = RATIO_BASE + len(RATIO_OUTPUTS)
EXACT, TRADITIONAL, IMPROVED, FULL = range(4)
(W_TRAD, W_IMP, W_NONOSC, W_DIVERGENT, W_NOT_EVALUABLE, W_COUPLED, W_VECTOR, W_DISAGREES,
 W_UNRELIABLE) = (1 << j for j in range(len(WARNING_CODES)))  # fmt: skip
# Which optional groups of outputs a call wants at all (bits of ``parts``), decided once per
# call from the slots rather than by testing every slot of the group for every aircraft.
PART_SENS_EXACT = 1
PART_SENS_IMPROVED = 2
PART_HQ = 4
PART_EXACT = 8
"""Exact's roots are wanted: for its own outputs, the other modes it gives, an approximation's
agreement, errors or warnings, or full's outputs beside another method (a row that either
solver hands to LAPACK is solved again with LAPACK's roots for both)."""
PART_MODE = 16
"""Shifted by the method's index in :data:`METHODS`: the method has a wanted output."""
PART_VECTOR = 256
"""Shifted likewise: the method's eigenvector is wanted (the vector itself, |phi/beta|, the
handling qualities that use it, or the warnings, one of which says whether it exists)."""
PART_PLAUSIBLE = 4096
"""The aircraft's plausibility is wanted (:data:`AIRCRAFT_OUTPUTS`)."""
PART_TABLE_VI = 8192
"""Shifted by the method's index: its handling qualities (Table VI) are wanted."""


def offset(method: str) -> int:
    """Where ``method``'s block of :data:`MODE_OUTPUTS` starts among :data:`OUTPUTS`."""
    return METHODS.index(method) * _NM


@dataclass(frozen=True, slots=True)
class Plan:
    """Where the kernel puts the outputs a call wants (:func:`plan`).

    ``slots[k]`` is output ``OUTPUTS[k]``'s place in the order the caller wanted the outputs
    (-1: not written), those the derived pass reads (:func:`_derived_inputs`) after them.
    ``place[k]`` is its row in the real buffer, or for a complex output (the ``.re`` of a pair:
    both parts) its row in the complex buffer (-1 for the ``.im``: written with its ``.re``).
    ``methods``: the methods' bits (1 << METHODS.index); ``parts``: the ``PART_*`` bits of the
    optional groups wanted. ``position[k]``: output ``OUTPUTS[k]``'s column in
    :meth:`drcore.kernel.Solution.matrix` (-1: not wanted).
    """

    methods: int
    slots: NDArray[np.int64]
    place: NDArray[np.int64]
    n_real: int
    n_complex: int
    parts: int
    position: NDArray[np.int64]

    def where(self, name: str) -> tuple[str, int]:
        """Where output ``name`` is written: ``("real", row)`` in the real buffer, or ``("re",
        row)`` / ``("im", row)`` for a part of row ``row`` of the complex buffer."""
        k = _INDEX[name]
        if self.slots[k] < 0:
            raise KeyError(name)
        if k in _IM:
            return "im", int(self.place[k - 1])
        return "re" if k in _RE else "real", int(self.place[k])


_INDEX = {name: k for k, name in enumerate(OUTPUTS)}
_RE = frozenset(
    k for k, name in enumerate(OUTPUTS[:-1])
    if name.endswith(".re") and OUTPUTS[k + 1] == f"{name[:-3]}.im"
)  # fmt: skip
"""The ``.re`` of each complex output; its ``.im`` is the next."""
_IM = frozenset(k + 1 for k in _RE)


def check_methods(methods: Iterable[str] | str) -> tuple[str, ...]:
    """The requested methods, checked and de-duplicated in order."""
    if isinstance(methods, str):
        methods = (methods,)
    out: list[str] = []
    for m in methods:
        if not isinstance(m, str) or m not in METHODS:
            allowed = ", ".join(f"'{x}'" for x in METHODS)
            raise InputError("methods", f"a list of {allowed}", repr(m)[:60])
        if m not in out:
            out.append(m)
    if not out:
        raise InputError("methods", "at least one method", "an empty list")
    return tuple(out)


@functools.lru_cache(maxsize=256)
def plan(methods: tuple[str, ...], wanted: tuple[str, ...] | None, with_hq: bool = False) -> Plan:
    """Where :func:`drcore.kernel.solve` puts the outputs ``wanted`` (default
    :func:`default_outputs`)."""
    # A name asked for twice gets one slot: the matrix has a column per distinct output.
    names = default_outputs(methods, with_hq) if wanted is None else tuple(dict.fromkeys(wanted))
    names = (*names, *_derived_inputs(methods, names))
    slots = np.full(len(OUTPUTS), -1, dtype=np.int64)
    for s, name in enumerate(names):
        slots[_INDEX[name]] = s
    # A complex output is written whole when either part is wanted: both get a column.
    for k in _RE:
        if slots[k] >= 0 or slots[k + 1] >= 0:
            for j in (k, k + 1):
                if slots[j] < 0:
                    slots[j] = slots.max() + 1
    place = np.full(len(OUTPUTS), -1, dtype=np.int64)
    n_real = n_complex = 0
    for k in np.flatnonzero(slots >= 0).tolist():
        if k in _RE:
            place[k] = n_complex
            n_complex += 1
        elif k not in _IM:
            place[k] = n_real
            n_real += 1
    # The matrix's columns: the real rows, then the complex rows' real parts, then their
    # imaginary parts.
    position = np.full(len(OUTPUTS), -1, dtype=np.int64)
    for k in np.flatnonzero(slots >= 0).tolist():
        if k in _IM:
            position[k] = n_real + n_complex + place[k - 1]
        else:
            position[k] = place[k] + (n_real if k in _RE else 0)
    bits = sum(1 << METHODS.index(m) for m in methods)
    return Plan(bits, slots, place, n_real, n_complex, _parts(methods, slots), position)


_DERIVED_FROM = {
    "hq.": ("damping_ratio", "natural_frequency_rad_s", "phi_beta_ratio"),
    "d.": ("evaluable", "oscillatory", "eigenvalue.re"),
}
"""What :func:`drcore.kernel._derived` reads of a method's outputs to make its handling
qualities (``hq.``) and its sensitivities (``d.``)."""


def _derived_inputs(methods: tuple[str, ...], names: Sequence[str]) -> list[str]:
    """The outputs that the derived pass reads for the wanted ``names`` and that they lack:
    written (after the wanted ones) though not asked for. They are rows of the buffers the
    answer's columns view (three per method with its handling qualities or sensitivities, at
    most 12 of N floats each)."""
    have = set(names)
    extra: list[str] = []
    for m in methods:
        for group, inputs in _DERIVED_FROM.items():
            if any(name.startswith(f"{m}.{group}") for name in names):
                for name in (f"{m}.{x}" for x in inputs):
                    if name not in have:
                        extra.append(name)
                        have.add(name)
    return extra


def _parts(methods: tuple[str, ...], slots: NDArray[np.int64]) -> int:
    """The ``PART_*`` bits of the wanted ``slots``: which parts of the work a call needs."""
    parts = 0
    for m, bit in (("exact", PART_SENS_EXACT), ("improved", PART_SENS_IMPROVED)):
        k = offset(m) + SENS
        if (slots[k : k + NSENS] >= 0).any():
            parts |= bit
    if any(slots[_INDEX[name]] >= 0 for name in OUTPUTS if ".hq." in name):
        parts |= PART_HQ
    exact_wanted = False
    others = bool((slots[OTHER_OK:RATIO_BASE] >= 0).any())
    for j, m in enumerate(METHODS):
        if m not in methods:
            continue
        block = slots[offset(m) : offset(m) + _NM] >= 0
        if block.any():
            parts |= PART_MODE << j
        vector = block[VECTOR:_VECTOR_END], block[HQ:_HQ_END], block[[PHI_BETA, WARNINGS]]
        if any(part.any() for part in vector):
            parts |= PART_VECTOR << j
        if block[HQ:_HQ_END].any():
            parts |= PART_TABLE_VI << j
        if m == "exact":
            exact_wanted |= bool(block.any() or others)
        elif m in APPROXIMATIONS:
            exact_wanted |= bool(block[[AGREES, WARNINGS]].any() or block[ERRORS:_ERRORS_END].any())
    # A row where either solver needs LAPACK is solved again with LAPACK's roots for both: full's
    # outputs (and the other modes it gives without exact) are the whole answer's only when
    # exact runs as it would there, that is whenever another method is asked for.
    if "full" in methods and len(methods) > 1:
        exact_wanted |= bool(parts & (PART_MODE << FULL) or ("exact" not in methods and others))
    if (slots[AIRCRAFT_BASE:] >= 0).any():
        parts |= PART_PLAUSIBLE
        # Its roll and spiral come from exact, or from full alone (beside another method, full
        # runs as it would with exact: above).
        exact_wanted |= methods != ("full",)
    return parts | (PART_EXACT if exact_wanted else 0)


def jacobian_columns(quantity: str, parameter: str) -> str:
    """The columnar answer's name of d quantity / d parameter."""
    return f"d_{quantity}_d_{parameter}"


def written(method: str, methods: tuple[str, ...], with_hq: bool = False) -> tuple[str, ...]:
    """The :data:`MODE_OUTPUTS` the kernel writes for ``method`` when ``methods`` run: errors
    against exact only for an approximation beside exact, components only for improved,
    handling qualities only when asked for."""
    errors = method in APPROXIMATIONS and "exact" in methods
    return tuple(
        name
        for name in MODE_OUTPUTS
        if (errors or not name.startswith("error_vs_exact."))
        and (method in APPROXIMATIONS or name != "agrees_with_exact")
        and (with_hq or not name.startswith("hq."))
        and not name.startswith("d.")
        and (method == "improved" or not name.startswith("components."))
    )


def default_outputs(methods: Iterable[str], with_hq: bool = False) -> list[str]:
    """Every output of ``methods``, of the other modes when exact or full is among them, the
    ratios and the aircraft's plausibility (and the handling qualities, ``with_hq``)."""
    chosen = tuple(methods)
    names = [f"{m}.{name}" for m in chosen for name in written(m, chosen, with_hq)]
    if "exact" in chosen or "full" in chosen:
        names += [f"other.{name}" for name in OTHER_OUTPUTS if not name.startswith("hq.")]
    if with_hq:
        names += [f"other.{name}" for name in OTHER_OUTPUTS if name.startswith("hq.")]
    names += [f"ratios.{name}" for name in RATIO_OUTPUTS]
    names += [f"aircraft.{name}" for name in AIRCRAFT_OUTPUTS]
    return names
