"""The one loop: every requested method for N aircraft, row by row, in parallel.

:func:`solve` runs the per-aircraft physics of :mod:`drcore.physics` over the input columns with
numba's ``prange`` (every core by default; ``NUMBA_NUM_THREADS`` sets how many). One aircraft and
ten million take the same compiled code. The few aircraft whose exact roots Newton-Bairstow does
not settle are gathered, solved by LAPACK (``numpy.linalg.eigvals``) in one stacked call, and
passed through the same per-aircraft function, in the same loop, again with those roots.

The results are contiguous columns, N values per output named in :data:`OUTPUTS` (NaN where a
quantity does not exist, 0/1 for booleans, a bit per warning code): a float buffer with a row
per real output and a complex one with a row per complex output, so that every column of the
columnar answer is a view. :func:`plan` says which outputs a caller wants and where each goes,
so that a caller that wants two fields of a million aircraft holds two columns, not two hundred;
and which parts of the work they need (a method's result, its eigenvector, exact's roots), so
that the rest is not computed.

Compiled functions are cached on disk (numba's ``cache=True``; ``NUMBA_CACHE_DIR`` moves the
cache). numba checks only the file of the function it caches: after editing a module of
``drcore.physics`` in a source checkout, delete the ``*.nbi`` and ``*.nbc`` files under
``src/drcore`` (``make clean`` does, and removes the virtual environments too).
"""

from __future__ import annotations

import contextlib
import functools
import math
import threading
from collections.abc import Iterable, Iterator, Sequence
from dataclasses import dataclass

import numba
import numpy as np
from numba import njit, prange
from numpy.typing import NDArray

from drcore.errors import InputError
from drcore.physics import (
    exact,
    handling,
    improved,
    plausibility,
    response,
    sensitivity,
    traditional,
)
from drcore.physics.checks import RAW, resolve, resolve_condition
from drcore.physics.modes import (
    LN2,
    NAN,
    STATES,
    Pair,
    Quantities,
    closed_form_eigenvector,
    modulus,
    normalize,
    null_vector,
    phase_degrees,
    quantities,
)
from drcore.physics.ratios import RATIO_NAMES, Ratios, eq1, primed, state4

__all__ = [
    "AIRCRAFT_OUTPUTS",
    "APPROXIMATIONS",
    "DEFAULT_METHODS",
    "METHODS",
    "MODE_OUTPUTS",
    "OTHER_OUTPUTS",
    "OUTPUTS",
    "RATIO_OUTPUTS",
    "WARNING_CODES",
    "Solution",
    "check_methods",
    "free_response",
    "jacobian_columns",
    "offset",
    "parallel",
    "solve",
    "written",
]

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
UNRELIABLE_STEP = 0.07
"""The improved root is flagged unreliable when one Newton step on Eq. 1's quartic would move
it by more than this fraction of its size (:func:`drcore.physics.exact.newton_step`): on wide
random fleets this catches 96% of its failures with 4% false alarms (bench/criterion.py)."""
AGREEMENT_LIMIT = 0.1
"""An approximation agrees with exact when its root is within this relative distance of the
exact one and its damping rate has the same sign."""
NRAW = len(RAW)
ROWS_PER_THREAD = 2000
"""Aircraft per thread at the least: a batch of fewer than twice this runs on one thread."""
SERIAL_ROWS = 2 * ROWS_PER_THREAD
"""The compiled loops run fewer aircraft than this serially, on the calling thread: the
parallel region's launch (some 6 us, and 7 us more to change numba's thread count around it)
is then more than the work it would share."""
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


def offset(method: str) -> int:
    """Where ``method``'s block of :data:`MODE_OUTPUTS` starts among :data:`OUTPUTS`."""
    return METHODS.index(method) * _NM


@njit(cache=True, error_model="numpy")
def _put(
    out: np.ndarray, zout: np.ndarray, slots: np.ndarray, k: int, i: int, value: float
) -> None:
    """Real output ``k`` of aircraft ``i`` into its row of ``out``, if wanted."""
    s = slots[k]
    if s >= 0:
        out[s, i] = value


@njit(cache=True, error_model="numpy")
def _put_complex(
    out: np.ndarray, zout: np.ndarray, slots: np.ndarray, k: int, i: int, z: complex
) -> None:
    """Complex output ``k`` (the ``.re`` of a pair) into its row of ``zout``, if wanted."""
    s = slots[k]
    if s >= 0:
        zout[s, i] = z


@njit(cache=True, error_model="numpy")
def _estimate(imp: Pair, trad: Pair) -> Pair:
    """The Newton seed and identification yardstick: the improved root where it exists and
    oscillates, else the traditional one."""
    if imp.ok and imp.oscillatory:
        return imp
    return trad


@njit(cache=True, error_model="numpy")
def _exact_roots(r: Ratios, estimate: Pair, use_w: bool, w: np.ndarray) -> tuple[exact.Exact, bool]:
    """The exact (or, with primed ratios, full) roots: Newton, or LAPACK's ``w`` identified."""
    if use_w:
        return exact.identify(r, estimate, w), True
    return exact.newton(r, estimate)


@njit(cache=True, error_model="numpy")
def _mode(
    out: np.ndarray,
    zout: np.ndarray,
    slots: np.ndarray,
    i: int,
    base: int,
    r: Ratios,
    p: Pair,
    within: bool,
    kind: int,
    flags: int,
    agreement: float,
    hq: np.ndarray,
    parts: int,
) -> Quantities:
    """Write one method's Dutch-roll result and its warning bits (``flags`` and its own);
    ``agreement`` is :func:`agrees` against exact (NaN for exact and full themselves); the
    eigenvector only where ``parts`` has the method's ``PART_VECTOR`` bit (``kind`` is its index
    in :data:`METHODS`). Returns the pair's quantities."""
    inv_ts = 1.0 / r.ts
    q = quantities(p, inv_ts)
    _put(out, zout, slots, base + EVALUABLE, i, 1.0 if p.ok else 0.0)
    _put(out, zout, slots, base + OSCILLATORY, i, (1.0 if p.oscillatory else 0.0) if p.ok else NAN)
    _put_complex(out, zout, slots, base + LAM, i, p.lam if p.ok else complex(NAN, NAN))
    _put_complex(out, zout, slots, base + LAM2, i, p.lam2 if p.ok else complex(NAN, NAN))
    _put_complex(out, zout, slots, base + PER_S, i, q.per_s)
    _put(out, zout, slots, base + SIGMA, i, q.damping_rate)
    _put(out, zout, slots, base + SIGMA + 1, i, q.damped_frequency)
    _put(out, zout, slots, base + SIGMA + 2, i, q.natural_frequency)
    _put(out, zout, slots, base + SIGMA + 3, i, q.damping_ratio)
    _put(out, zout, slots, base + SIGMA + 4, i, q.period)
    _put(out, zout, slots, base + SIGMA + 5, i, q.time_to_half)
    _put(out, zout, slots, base + SIGMA + 6, i, q.time_to_double)
    _put(out, zout, slots, base + WITHIN, i, 1.0 if within else 0.0)
    _put(out, zout, slots, base + AGREES, i, agreement)
    bits = flags
    if agreement == 0.0:
        bits |= W_DISAGREES
    if not p.ok:
        bits |= W_NOT_EVALUABLE
    else:
        if not p.oscillatory:
            bits |= W_NONOSC
        if p.lam.real > 0.0:
            bits |= W_DIVERGENT
    # The eigenvector: Eq. 7 (traditional), Eqs. 12-13 (improved), and for the exact roots
    # Eqs. 12-13 or, where beta is a poor anchor, the null vector.
    vok = False
    ratio = NAN
    vec = (0j, 0j, 0j, 0j, 0j, 0j)
    if p.ok and parts & (PART_VECTOR << kind):
        if kind == TRADITIONAL:
            v, vok = traditional.eigenvector(r, p.lam)
        else:
            v, vok = closed_form_eigenvector(r, p.lam)
            if not vok and (kind in (EXACT, FULL)):
                v, vok = null_vector(r, p.lam)
        if vok:
            b = modulus(v[0])
            # |phi / beta| before normalization, which scales both alike.
            ratio = modulus(v[4]) / b if b > 0.0 else NAN
            vec, vok = normalize(v)
        if not vok:
            bits |= W_VECTOR
            ratio = NAN
    _put(out, zout, slots, base + PHI_BETA, i, ratio)
    _put(out, zout, slots, base + WARNINGS, i, float(bits))
    if parts & PART_HQ:
        _handling(out, zout, slots, base + HQ, i, hq, q.damping_ratio, q.natural_frequency, ratio)
    for j in range(6):  # each component: re and im, and where wanted magnitude and phase
        k = base + VECTOR + 4 * j
        z = vec[j] if vok else complex(NAN, NAN)
        _put_complex(out, zout, slots, k, i, z)
        if slots[k + 2] >= 0:  # (the report's, not the columns')
            _put(out, zout, slots, k + 2, i, modulus(z) if vok else NAN)
        if slots[k + 3] >= 0:
            _put(out, zout, slots, k + 3, i, phase_degrees(z) if vok else NAN)
    return q


@njit(cache=True, error_model="numpy")
def _sensitivities(
    out: np.ndarray, zout: np.ndarray, slots: np.ndarray, base: int, i: int, x: np.ndarray,
    cond: tuple[float, float, float], r: Ratios, p: Pair, kind: int,
) -> None:  # fmt: skip
    """d(sigma, omega_d, omega_n, zeta) / d input of the exact or improved root, where wanted
    (``cond``: the aircraft's resolved mass, density and gravity)."""
    k0 = base + SENS
    d = np.empty((4, len(sensitivity.PARAMETERS)))
    g = np.zeros(9, dtype=np.complex128)
    ok = p.ok and p.oscillatory
    if ok:
        if kind == EXACT:
            ok = sensitivity.exact_dlam(r, p.lam, g)
        else:
            ok = sensitivity.improved_dlam(r, g)
    if ok:
        mass, rho, grav = cond
        jac = np.empty((9, len(sensitivity.PARAMETERS)))
        dts = np.empty(len(sensitivity.PARAMETERS))
        sensitivity.input_jacobian(r, mass, rho, grav, x, jac, dts)
        sensitivity.dimensional(p.lam, r.ts, g, jac, dts, d)
    else:
        d[:, :] = NAN
    n = len(sensitivity.PARAMETERS)
    for q in range(4):
        for j in range(n):
            v = d[q, j]
            _put(out, zout, slots, k0 + q * n + j, i, v if math.isfinite(v) else NAN)


@njit(cache=True, error_model="numpy")
def _handling(
    out: np.ndarray, zout: np.ndarray, slots: np.ndarray, k: int, i: int, hq: np.ndarray,
    zeta: float, wn: float, phi_beta: float,
) -> None:  # fmt: skip
    """MIL-F-8785C Table VI for one method's Dutch roll (``hq``: class, category, phase)."""
    if hq[0] < 0:  # not asked for this aircraft (a batch may mix)
        for j in range(14):
            _put(out, zout, slots, k + j, i, NAN)
        return
    ok = math.isfinite(zeta) and math.isfinite(wn) and math.isfinite(phi_beta)
    m = handling.dutch_roll_minima(hq[0], hq[1], hq[2], wn, phi_beta)
    _put(out, zout, slots, k, i, handling.dutch_roll_level(zeta, wn, m) if ok else NAN)
    values = (zeta, zeta * wn, wn)
    minima = (m.zeta, m.zeta_omega_n, m.omega_n)
    for j in range(3):
        _put(out, zout, slots, k + 1 + 4 * j, i, values[j] if ok else NAN)
        for L in range(3):
            _put(out, zout, slots, k + 2 + 4 * j + L, i, minima[j][L] if ok else NAN)
    _put(out, zout, slots, k + 13, i, wn * wn * phi_beta if ok else NAN)


@njit(cache=True, error_model="numpy")
def _handling_other(
    out: np.ndarray, zout: np.ndarray, slots: np.ndarray, i: int, hq: np.ndarray, r: Ratios,
    sol: exact.Exact,
) -> None:  # fmt: skip
    """MIL-F-8785C Tables VII-VIII and the roll-spiral rule, from the exact solver's modes."""
    k = HQ_OTHER
    if hq[0] < 0:  # not asked for this aircraft (a batch may mix)
        for j in range(18):
            _put(out, zout, slots, k + j, i, NAN)
        return
    _put(out, zout, slots, k, i, float(hq[0]))
    _put(out, zout, slots, k + 1, i, float(hq[1]))
    _put(out, zout, slots, k + 2, i, float(hq[2]))
    single = sol.dutch.ok and not sol.coupled
    coupled = sol.dutch.ok and sol.coupled
    # The roll mode: its time constant, where it converges.
    rs = sol.roll.real / r.ts if single else NAN
    tau = -1.0 / rs if rs < 0.0 else NAN
    limits = handling.roll_maxima(hq[0], hq[1])
    _put(out, zout, slots, k + 3, i, handling.level_at_most(tau, limits) if single else NAN)
    _put(out, zout, slots, k + 4, i, tau)
    for L in range(3):
        _put(out, zout, slots, k + 5 + L, i, limits[L] if single else NAN)
    # The spiral: its time to double, where it diverges (a convergent one meets Level 1).
    limits = handling.spiral_minima(hq[1])
    level, t2 = handling.spiral_level(sol.spiral.real / r.ts if single else NAN, limits)
    _put(out, zout, slots, k + 8, i, level)
    _put(out, zout, slots, k + 9, i, t2)
    for L in range(3):
        _put(out, zout, slots, k + 10 + L, i, limits[L] if single else NAN)
    # The coupled roll-spiral oscillation: its zeta omega_n, the damping rate.
    zw = -sol.roll.real / r.ts if coupled else NAN
    limits = handling.ROLL_SPIRAL_MIN
    _put(out, zout, slots, k + 13, i, handling.level_at_least(zw, limits) if coupled else NAN)
    _put(out, zout, slots, k + 14, i, zw)
    for L in range(3):
        _put(out, zout, slots, k + 15 + L, i, limits[L] if coupled else NAN)


@njit(cache=True, error_model="numpy")
def _errors(
    out: np.ndarray, zout: np.ndarray, slots: np.ndarray, i: int, base: int, p: Pair,
    qa: Quantities, e: Pair, qe: Quantities,
) -> None:  # fmt: skip
    """Relative errors against exact: |d lambda| / |lambda|, and signed for sigma and omega_d
    (``qa``, ``qe``: the quantities of the approximation's pair ``p`` and of exact's ``e``)."""
    if not (p.ok and e.ok):
        for j in range(3):
            _put(out, zout, slots, base + ERRORS + j, i, NAN)
        return
    _put(out, zout, slots, base + ERRORS, i, modulus(p.lam - e.lam) / modulus(e.lam))
    _put(
        out, zout, slots, base + ERRORS + 1, i,
        (qa.damping_rate - qe.damping_rate) / abs(qe.damping_rate),
    )  # fmt: skip
    _put(
        out, zout, slots, base + ERRORS + 2, i,
        (qa.damped_frequency - qe.damped_frequency) / abs(qe.damped_frequency),
    )  # fmt: skip


@njit(cache=True, error_model="numpy")
def agrees(p: Pair, e: Pair) -> float:
    """1 when the approximate root ``p`` agrees with the exact ``e`` (relative error at most
    :data:`AGREEMENT_LIMIT`, damping of the same sign, a zero real part agreeing with either),
    0 when not, NaN when either could not be evaluated."""
    if not (p.ok and e.ok):
        return NAN
    size = modulus(e.lam)
    if not size > 0.0:
        return NAN
    close = modulus(p.lam - e.lam) <= AGREEMENT_LIMIT * size
    same_sign = p.lam.real * e.lam.real >= 0.0
    return 1.0 if close and same_sign else 0.0


@njit(cache=True, error_model="numpy")
def _roll_spiral(r: Ratios, sol: exact.Exact) -> tuple[float, float, bool]:
    """The roll and spiral roots' real parts in 1/s, and whether the other modes exist (the
    Dutch roll found, both roots finite)."""
    rs_roll = sol.roll.real / r.ts
    rs_spiral = sol.spiral.real / r.ts
    ok = (
        sol.dutch.ok
        and math.isfinite(rs_roll)
        and math.isfinite(rs_spiral)
        and math.isfinite(sol.roll.imag / r.ts)
        and math.isfinite(sol.spiral.imag / r.ts)
    )
    return rs_roll, rs_spiral, ok


@njit(cache=True, error_model="numpy")
def _other(
    out: np.ndarray, zout: np.ndarray, slots: np.ndarray, i: int, r: Ratios, sol: exact.Exact
) -> None:
    """Roll, spiral and a coupled roll-spiral pair; a mode is reported whole or not at all."""
    rs_roll, rs_spiral, ok = _roll_spiral(r, sol)
    coupled = ok and sol.coupled
    single = ok and not sol.coupled
    _put(out, zout, slots, OTHER_OK, i, 1.0 if ok else 0.0)
    _put(out, zout, slots, OTHER_COUPLED, i, 1.0 if coupled else 0.0)
    for k, root, rs in ((ROLL, sol.roll, rs_roll), (SPIRAL, sol.spiral, rs_spiral)):
        t = -1.0 / rs
        decays = single and rs < 0.0
        _put(out, zout, slots, k, i, root.real if single else NAN)
        _put(out, zout, slots, k + 1, i, rs if single else NAN)
        _put(out, zout, slots, k + 2, i, t if decays else NAN)
        _put(out, zout, slots, k + 3, i, LN2 * t if decays else NAN)
        _put(out, zout, slots, k + 4, i, -LN2 * t if single and rs > 0.0 else NAN)
    pair = Pair(sol.roll, sol.spiral, coupled, coupled)
    q = quantities(pair, 1.0 / r.ts)
    _put_complex(out, zout, slots, ROLL_SPIRAL, i, sol.roll if coupled else complex(NAN, NAN))
    _put_complex(out, zout, slots, ROLL_SPIRAL + 2, i, q.per_s)
    _put(out, zout, slots, ROLL_SPIRAL + 4, i, q.damping_rate)
    _put(out, zout, slots, ROLL_SPIRAL + 5, i, q.damped_frequency)
    _put(out, zout, slots, ROLL_SPIRAL + 6, i, q.natural_frequency)
    _put(out, zout, slots, ROLL_SPIRAL + 7, i, q.damping_ratio)
    _put(out, zout, slots, ROLL_SPIRAL + 8, i, q.period)
    _put(out, zout, slots, ROLL_SPIRAL + 9, i, q.time_to_half)
    _put(out, zout, slots, ROLL_SPIRAL + 10, i, q.time_to_double)


@njit(cache=True, error_model="numpy")
def _row(
    raw: np.ndarray,
    given: np.ndarray,
    imperial: np.ndarray,
    methods: int,
    slots: np.ndarray,
    out: np.ndarray,
    zout: np.ndarray,
    status: np.ndarray,
    i: int,
    use_w: bool,
    w: np.ndarray,
    hq: np.ndarray,
    parts: int,
) -> int:
    """Everything for aircraft ``i`` (``parts``: the optional groups wanted, ``PART_*`` bits).
    Returns 0, or (without writing a result) the bits of the exact (1) and full (2) solutions
    that need LAPACK's roots ``w`` (2, 4)."""
    code, r, cond = resolve_condition(raw[i], given[i], imperial[i])
    status[i] = code
    if code != 0:
        return 0
    need = 0
    none = exact.Exact(Pair(0j, 0j, False, False), 0j, 0j, False)
    sol_e = none
    sol_f = none
    r1 = eq1(r)
    rp = primed(r) if methods & 8 else r1  # the full model's ratios, only for it
    # The closed forms, once: the approximations, and the estimate that seeds exact (neither
    # uses R_Y,pbar or I_xz, so Eq. 1's ratios give the same).
    trad = traditional.roots(r)
    c = improved.components(r)
    imp = improved.roots(r, c)
    # Exact also for the approximations' agreement with it, when only they are asked for.
    codes = hq[i] if hq.shape[0] > 1 else hq[0]  # one row: every aircraft's
    if parts & PART_EXACT or codes[0] >= 0:
        sol_e, good = _exact_roots(r1, _estimate(imp, trad), use_w, w[0])
        if not good:
            need |= 1
    if methods & 8:
        estimate = _estimate(improved.roots(rp, improved.components(rp)), traditional.roots(rp))
        sol_f, good = _exact_roots(rp, estimate, use_w, w[1])
        if not good:
            need |= 2
    if need != 0:
        return need
    _put(out, zout, slots, RATIO_BASE, i, r.Yb)
    _put(out, zout, slots, RATIO_BASE + 1, i, r.Yp)
    _put(out, zout, slots, RATIO_BASE + 2, i, r.Yr)
    _put(out, zout, slots, RATIO_BASE + 3, i, r.gy)
    _put(out, zout, slots, RATIO_BASE + 4, i, r.lb)
    _put(out, zout, slots, RATIO_BASE + 5, i, r.lp)
    _put(out, zout, slots, RATIO_BASE + 6, i, r.lr)
    _put(out, zout, slots, RATIO_BASE + 7, i, r.nb)
    _put(out, zout, slots, RATIO_BASE + 8, i, r.np)
    _put(out, zout, slots, RATIO_BASE + 9, i, r.nr)
    _put(out, zout, slots, RATIO_BASE + 10, i, r.ts)
    abs_lp = abs(r.lp)
    # Only the methods with a wanted output are written (``methods`` still says which solver
    # the other modes come from).
    if methods & 1 and parts & (PART_MODE << EXACT):
        q_e = _mode(out, zout, slots, i, EXACT * _NM, r1, sol_e.dutch, True, EXACT,
                    W_COUPLED if sol_e.coupled else 0, NAN, codes, parts)  # fmt: skip
    else:  # for the approximations' errors (NaN where exact did not run)
        q_e = quantities(sol_e.dutch, 1.0 / r1.ts)
    if methods & 2 and parts & (PART_MODE << TRADITIONAL):
        within = abs_lp >= traditional.VALIDITY_LIMIT
        q = _mode(out, zout, slots, i, TRADITIONAL * _NM, r, trad, within, TRADITIONAL,
                  0 if within else W_TRAD, agrees(trad, sol_e.dutch), codes, parts)  # fmt: skip
        if methods & 1:
            _errors(out, zout, slots, i, TRADITIONAL * _NM, trad, q, sol_e.dutch, q_e)
    if methods & 4 and parts & (PART_MODE << IMPROVED):
        within = abs_lp >= improved.VALIDITY_LIMIT
        flags = 0 if within else W_IMP
        # A Newton step from the improved root, for its warning alone.
        warned = slots[IMPROVED * _NM + WARNINGS] >= 0
        if warned and imp.ok and exact.newton_step(r1, imp.lam) > UNRELIABLE_STEP:
            flags |= W_UNRELIABLE
        q = _mode(out, zout, slots, i, IMPROVED * _NM, r, imp, within, IMPROVED,
                  flags, agrees(imp, sol_e.dutch), codes, parts)  # fmt: skip
        base = IMPROVED * _NM + COMPONENTS
        _put(out, zout, slots, base, i, c.R_Ds if imp.ok else NAN)
        _put(out, zout, slots, base + 1, i, c.R_Dc if imp.ok else NAN)
        _put(out, zout, slots, base + 2, i, c.R_Dp if imp.ok else NAN)
        _put(out, zout, slots, base + 3, i, c.yaw if imp.ok else NAN)
        _put(out, zout, slots, base + 4, i, c.coupling if imp.ok else NAN)
        _put(out, zout, slots, base + 5, i, c.phase if imp.ok else NAN)
        if methods & 1:
            _errors(out, zout, slots, i, IMPROVED * _NM, imp, q, sol_e.dutch, q_e)
    if methods & 1 and parts & PART_SENS_EXACT:
        _sensitivities(out, zout, slots, EXACT * _NM, i, raw[i], cond, r1, sol_e.dutch, EXACT)
    if methods & 4 and parts & PART_SENS_IMPROVED:
        _sensitivities(out, zout, slots, IMPROVED * _NM, i, raw[i], cond, r, imp, IMPROVED)
    if methods & 8 and parts & (PART_MODE << FULL):
        _mode(out, zout, slots, i, FULL * _NM, rp, sol_f.dutch, True, FULL,
              W_COUPLED if sol_f.coupled else 0, NAN, codes, parts)  # fmt: skip
    if methods & 1:
        _other(out, zout, slots, i, r1, sol_e)
    elif methods & 8:
        _other(out, zout, slots, i, rp, sol_f)
    if parts & PART_HQ:
        _handling_other(out, zout, slots, i, codes, r1, sol_e)
    if parts & PART_PLAUSIBLE:
        # Roll and spiral as the other modes report them, from the solver they come from.
        src = sol_f if (methods & 9) == 8 else sol_e
        roll, spiral, ok = _roll_spiral(r, src)
        single = ok and not src.coupled
        mass, rho, grav = cond
        pl = plausibility.check(raw[i], given[i], imperial[i], mass, rho, grav, methods,
                                roll if single else NAN, spiral if single else NAN)  # fmt: skip
        for j in range(len(pl.words)):
            _put(out, zout, slots, AIRCRAFT_BASE + j, i, pl.words[j])
        at = AIRCRAFT_BASE + len(pl.words)
        for j, v in enumerate(pl.values + pl.quoted):  # NaN where not finite, as elsewhere
            _put(out, zout, slots, at + j, i, v if math.isfinite(v) else NAN)
    return 0


@njit(cache=True, parallel=True, error_model="numpy")
def _rows(
    raw: np.ndarray,
    given: np.ndarray,
    imperial: np.ndarray,
    methods: int,
    slots: np.ndarray,
    out: np.ndarray,
    zout: np.ndarray,
    status: np.ndarray,
    need: np.ndarray,
    rows: np.ndarray,
    w: np.ndarray,
    hq: np.ndarray,
    parts: int,
    serial: bool,
) -> None:
    """:func:`_row` for every aircraft (``rows`` empty), ``need`` set where LAPACK's roots are
    needed; or, given those roots ``w`` (k, 2, 4), for the aircraft ``rows`` again. ``serial``
    (as :func:`parallel` says): on the calling thread, with no parallel region."""
    again = rows.shape[0] > 0
    m = rows.shape[0] if again else raw.shape[0]
    # The same body twice: a few aircraft run on this thread, with no parallel region to launch
    # (the body is one call: a shared function around it would be one more call an aircraft).
    if serial:
        for t in range(m):
            i: int = np.int64(rows[t]) if again else np.int64(t)  # type: ignore[assignment]
            wt = w[t] if again else w[0]
            need[i] = _row(raw, given, imperial, methods, slots, out, zout, status, i, again, wt,
                           hq, parts)  # fmt: skip
    else:
        for t in prange(m):
            # numba's prange index is unsigned: both made int64, or they would unify to a float.
            j: int = np.int64(rows[t]) if again else np.int64(t)  # type: ignore[assignment]
            wt = w[t] if again else w[0]
            need[j] = _row(raw, given, imperial, methods, slots, out, zout, status, j, again, wt,
                           hq, parts)  # fmt: skip


@njit(cache=True, parallel=True, error_model="numpy")
def _unset(
    real: np.ndarray, cplx: np.ndarray, missing: np.ndarray, missing_c: np.ndarray,
    anywhere: np.ndarray, serial: bool,
) -> None:  # fmt: skip
    """:meth:`Solution.unset`, a column at a time in parallel (``cplx`` as floats: re, im), or
    with ``serial`` on the calling thread."""
    columns = real.shape[0] + cplx.shape[0]
    if serial:
        for k in range(columns):
            _unset_column(k, real, cplx, missing, missing_c, anywhere)
    else:
        for k in prange(columns):
            _unset_column(k, real, cplx, missing, missing_c, anywhere)


@njit(cache=True, error_model="numpy")
def _unset_column(
    k: int, real: np.ndarray, cplx: np.ndarray, missing: np.ndarray, missing_c: np.ndarray,
    anywhere: np.ndarray,
) -> None:  # fmt: skip
    """Column ``k`` of :func:`_unset`: a row of ``real``, then the rows of ``cplx``."""
    nr = real.shape[0]
    found = False
    if k < nr:
        for i in range(real.shape[1]):
            bad = not math.isfinite(real[k, i])
            if bad:
                real[k, i] = 0.0
                found = True
            missing[k, i] = bad
    else:
        c = k - nr
        for i in range(missing_c.shape[1]):
            bad = not (math.isfinite(cplx[c, 2 * i]) and math.isfinite(cplx[c, 2 * i + 1]))
            if bad:
                cplx[c, 2 * i] = 0.0
                cplx[c, 2 * i + 1] = 0.0
                found = True
            missing_c[c, i] = bad
    anywhere[k] = found


@njit(cache=True, error_model="numpy")
def _matrices(
    raw: np.ndarray, given: np.ndarray, imperial: np.ndarray, rows: np.ndarray, a: np.ndarray
) -> None:
    """The (beta, pbar, rbar, phi) blocks of Eq. 1 (a[t, 0]) and of the full model (a[t, 1])
    for the aircraft ``rows``."""
    for t in range(rows.shape[0]):
        i = rows[t]
        _, r = resolve(raw[i], given[i], imperial[i])
        state4(eq1(r), a[t, 0])
        state4(primed(r), a[t, 1])


@njit(cache=True, error_model="numpy")
def _response(
    raw: np.ndarray, given: np.ndarray, imperial: bool, full: bool, x0_deg: np.ndarray, dt: float,
    out: np.ndarray,
) -> bool:  # fmt: skip
    _, r = resolve(raw, given, imperial)
    return response.free_response_deg(primed(r) if full else eq1(r), x0_deg, dt, out)


def free_response(
    raw: NDArray[np.float64], given: NDArray[np.bool_], imperial: bool, model: str,
    x0_deg: NDArray[np.float64], duration: float, num: int,
) -> NDArray[np.float64] | None:  # fmt: skip
    """The free response of one checked aircraft (SPEC section 8): rows t (s), beta, p, r,
    phi, psi (deg, deg/s) at ``num`` even steps from 0 to ``duration``; None where it does not
    stay finite. ``model``: ``"exact"`` (Eq. 1) or ``"full"``; ``x0_deg``: beta, p, r, phi."""
    out = np.empty((num, 6))
    dt = duration / (num - 1) if num > 1 else 0.0
    ok = _response(np.ascontiguousarray(raw, dtype=np.float64), np.ascontiguousarray(given),
                   bool(imperial), model == "full", np.ascontiguousarray(x0_deg, dtype=np.float64),
                   dt, out)  # fmt: skip
    return out if ok else None


_LOCK = threading.Lock()
"""One parallel region at a time: numba's fallback threading layer (workqueue) is not safe for
parallel regions launched from several threads at once, and each uses every core anyway."""


def parallel(n: int) -> contextlib.AbstractContextManager[bool]:
    """Around a compiled loop over ``n`` items, giving its ``serial`` argument: True for fewer
    than :data:`SERIAL_ROWS` (the loop runs on the calling thread, and this does nothing
    else); otherwise False, with one parallel loop at a time and a small one on fewer threads
    (waking an idle thread costs more than its share of a few rows)."""
    return _SERIAL if n < SERIAL_ROWS else _threads(n)


_SERIAL = contextlib.nullcontext(True)


@contextlib.contextmanager
def _threads(n: int) -> Iterator[bool]:
    with _LOCK:
        threads = numba.get_num_threads()
        use = max(1, min(threads, n // ROWS_PER_THREAD))
        if use != threads:
            numba.set_num_threads(use)
        try:
            yield False
        finally:
            if use != threads:
                numba.set_num_threads(threads)


@dataclass(frozen=True, slots=True)
class Plan:
    """Where the kernel puts the outputs a call wants (:func:`plan`).

    ``slots[k]`` is output ``OUTPUTS[k]``'s place in the order the caller wanted the outputs
    (-1: not wanted).
    ``place[k]`` is its row in the real buffer, or for a complex output (the ``.re`` of a pair:
    both parts) its row in the complex buffer (-1 for the ``.im``: written with its ``.re``).
    ``methods``: the methods' bits (1 << METHODS.index); ``parts``: the ``PART_*`` bits of the
    optional groups wanted. ``position[k]``: output ``OUTPUTS[k]``'s column in
    :meth:`Solution.matrix` (-1: not wanted).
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


@dataclass(frozen=True, slots=True)
class Solution:
    """The kernel's answer for N aircraft.

    Output ``OUTPUTS[k]`` is wanted where ``slots[k] >= 0``. The kernel wrote it into
    ``real[place[k]]`` (N floats) or, complex, into ``cplx[place[k]]`` (N complex), so that
    every column is a contiguous view. ``status`` is 0 for an aircraft that was evaluated and
    the code of its failed input check otherwise (its outputs are then unset). ``methods`` are
    the methods evaluated.
    """

    n: int
    methods: tuple[str, ...]
    real: NDArray[np.float64]
    cplx: NDArray[np.complex128]
    plan: Plan
    status: NDArray[np.int64]
    inputs: NDArray[np.float64] | None = None
    """The input rows solved (:func:`solve`'s ``raw``), which the plausibility warnings quote."""

    @property
    def slots(self) -> NDArray[np.int64]:
        """Output ``OUTPUTS[k]``'s place among the wanted outputs, -1 where not wanted (its
        column in :meth:`matrix` is ``plan.position[k]``)."""
        return self.plan.slots

    def column(self, name: str) -> NDArray[np.float64]:
        """Output ``name`` (one of :data:`OUTPUTS`), a view of N floats."""
        where, row = self.plan.where(name)
        col: NDArray[np.float64]
        if where == "real":
            col = self.real[row]
        elif where == "im":
            col = self.cplx[row].imag
        else:
            col = self.cplx[row].real
        return col

    def matrix(self, rows: NDArray[np.intp] | slice | None = None) -> NDArray[np.float64]:
        """The outputs of the aircraft ``rows`` (an index array or a slice; default all), a row
        each (the array F-ordered): column ``plan.position[k]`` is output ``OUTPUTS[k]``.

        The columns are the real buffer's rows, then the complex buffer's real parts, then its
        imaginary parts, so that one copy gathers them."""
        real = self.real if rows is None else self.real[:, rows]
        cplx = self.cplx if rows is None else self.cplx[:, rows]
        out: NDArray[np.float64] = np.concatenate((real, cplx.real, cplx.imag)).T
        return out

    def unset(self) -> tuple[NDArray[np.bool_], NDArray[np.bool_], NDArray[np.bool_]]:
        """Where each output does not exist (not finite), a row per row of ``real`` and of
        ``cplx``, with those values set to 0 in place; and whether each row has any."""
        missing = (np.empty(self.real.shape, dtype=np.bool_),
                   np.empty(self.cplx.shape, dtype=np.bool_))  # fmt: skip
        anywhere = np.empty(self.real.shape[0] + self.cplx.shape[0], dtype=np.bool_)
        with parallel(self.n) as serial:
            _unset(self.real, self.cplx.view(np.float64), missing[0], missing[1], anywhere,
                   serial)  # fmt: skip
        return missing[0], missing[1], anywhere

    def blank(self, rows: NDArray[np.intp]) -> None:
        """NaN in every output of the aircraft ``rows``."""
        self.real[:, rows] = np.nan
        self.cplx[:, rows] = complex(np.nan, np.nan)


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


def solve(
    raw: NDArray[np.float64],
    given: NDArray[np.bool_],
    imperial: NDArray[np.bool_],
    methods: tuple[str, ...],
    wanted: Sequence[str] | None = None,
    hq: NDArray[np.int64] | None = None,
) -> Solution:
    """Evaluate ``methods`` for the aircraft whose inputs are the rows of ``raw``.

    Parameters
    ----------
    raw : ndarray, (N, len(RAW))
        The inputs by :data:`drcore.physics.checks.RAW` order, NaN where not given.
    given : ndarray of bool, (N, len(RAW))
        Which fields each aircraft gave.
    imperial : ndarray of bool, (N,)
        Imperial (True) or SI units, per aircraft.
    methods : tuple of str
        Checked methods (:func:`check_methods`).
    wanted : iterable of str, optional
        The :data:`OUTPUTS` to keep; default every output of the methods, the other modes and
        the ratios (and the handling qualities, with ``hq``).
    hq : ndarray of int, (N, 3), optional
        MIL-F-8785C class, category and flight-phase codes of :mod:`drcore.physics.handling`
        per aircraft, class -1 where not asked for.

    Examples
    --------
    >>> import numpy as np
    >>> from drcore import examples
    >>> from drcore.inputs import normalize
    >>> batch = normalize([examples()["jet-transport"]])
    >>> sol = solve(batch.raw, batch.given, batch.imperial, ("exact",))
    >>> z = sol.column("exact.eigenvalue.re")[0], sol.column("exact.eigenvalue.im")[0]
    >>> np.round(z, 5)
    array([-0.00963,  0.11127])
    """
    n = raw.shape[0]
    with_hq = hq is not None and bool(np.count_nonzero(hq[:, 0] >= 0))
    codes = _NO_HQ if hq is None else np.ascontiguousarray(hq, dtype=np.int64)
    p = plan(methods, None if wanted is None else tuple(wanted), with_hq)
    # A row per output: each is one contiguous column for the columnar answer; an aircraft is
    # written to K streams at once, which the cache holds for any K here.
    buf = (np.empty((p.n_real, n)), np.empty((p.n_complex, n), dtype=np.complex128))
    status = np.empty(n, dtype=np.int64)
    need = np.empty(n, dtype=np.int64)
    raw = np.ascontiguousarray(raw, dtype=np.float64)
    given = np.ascontiguousarray(given, dtype=np.bool_)
    imperial = np.ascontiguousarray(imperial, dtype=np.bool_)
    with parallel(n) as serial:
        _rows(raw, given, imperial, p.methods, p.place, buf[0], buf[1], status, need, _ALL,
              _NO_ROOTS, codes, p.parts, serial)  # fmt: skip
        if np.count_nonzero(need):
            rows = np.flatnonzero(need).astype(np.int64)
            w = _lapack_roots(raw, given, imperial, rows)
            _rows(raw, given, imperial, p.methods, p.place, buf[0], buf[1], status, need, rows, w,
                  codes, p.parts, serial)  # fmt: skip
    return Solution(n=n, methods=methods, real=buf[0], cplx=buf[1], plan=p, status=status,
                    inputs=raw)  # fmt: skip


_ALL = np.empty(0, dtype=np.int64)
"""No rows given to :func:`_rows`: every aircraft."""
_NO_ROOTS = np.zeros((1, 2, 4), dtype=np.complex128)
_NO_HQ = np.full((1, 3), -1, dtype=np.int64)
"""No aircraft asked for handling qualities (one row, read for every aircraft)."""


@functools.lru_cache(maxsize=256)
def plan(methods: tuple[str, ...], wanted: tuple[str, ...] | None, with_hq: bool = False) -> Plan:
    """Where :func:`solve` puts the outputs ``wanted`` (default :func:`default_outputs`)."""
    # A name asked for twice gets one slot: the matrix has a column per distinct output.
    names = default_outputs(methods, with_hq) if wanted is None else tuple(dict.fromkeys(wanted))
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


def _lapack_roots(
    raw: NDArray[np.float64], given: NDArray[np.bool_], imperial: NDArray[np.bool_],
    rows: NDArray[np.intp],
) -> NDArray[np.complex128]:  # fmt: skip
    """The four non-zero roots of both models for the aircraft ``rows``, (k, 2, 4), by LAPACK;
    NaN for a matrix LAPACK fails on."""
    a = np.empty((rows.size, 2, 4, 4))
    _matrices(raw, given, imperial, rows.astype(np.int64), a)
    with np.errstate(all="ignore"):
        finite = np.isfinite(a).all(axis=(2, 3))
        a[~finite] = np.eye(4)
        try:
            w = np.linalg.eigvals(a)
        except np.linalg.LinAlgError:
            w = np.full((rows.size, 2, 4), np.nan + 0j)
            for t, m in np.ndindex(rows.size, 2):  # only when LAPACK failed on some matrix
                with contextlib.suppress(np.linalg.LinAlgError):
                    w[t, m] = np.linalg.eigvals(a[t, m])
    w = np.asarray(w, dtype=np.complex128)
    w[~finite] = np.nan
    return w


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
