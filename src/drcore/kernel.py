"""The kernel: every requested method for N aircraft, row by row, in parallel, in passes.

:func:`solve` runs the per-aircraft physics of :mod:`drcore.physics` over the input columns with
numba's ``prange`` (every core by default; ``NUMBA_NUM_THREADS`` sets how many). One aircraft and
ten million take the same compiled code. The few aircraft whose exact roots Newton-Bairstow does
not settle are gathered, solved by LAPACK (``numpy.linalg.eigvals``, :mod:`drcore.lapack`) in one
stacked call, and passed through the same per-aircraft function again with those roots.

Three passes, each compiled apart and only when first run (numba compiles a function with
all it calls): the first (:func:`_row`: the roots, each method's mode and eigenvector, the other
modes, the plausibility) over every aircraft; the second over the aircraft that need LAPACK,
the same function given their roots; and, for a call that wants handling qualities or
sensitivities, :func:`_derived` over every aircraft, from what the first two wrote. A first
start is ready once the first is compiled (:func:`drcore.evaluate.warmup_small`).

The results are contiguous columns, N values per output named in :data:`OUTPUTS` (NaN where a
quantity does not exist, 0/1 for booleans, a bit per warning code): a float buffer with a row
per real output and a complex one with a row per complex output, so that every column of the
columnar answer is a view. :func:`plan` says which outputs a caller wants and where each goes,
so that a caller that wants two fields of a million aircraft holds two columns, not two hundred;
and which parts of the work they need (a method's result, its eigenvector, exact's roots), so
that the rest is not computed.

Here are the loop (:func:`solve`, :class:`Solution`, :func:`parallel`) and one aircraft's free
response. The output catalogue and :func:`plan` are in :mod:`drcore.outputs`, the compiled
writers of one aircraft's outputs in :mod:`drcore.writers`, the LAPACK pass in
:mod:`drcore.lapack`; this module re-exports their names, which it held before.

Compiled functions are cached on disk (numba's ``cache=True``; ``NUMBA_CACHE_DIR`` moves the
cache). numba checks only the file of the function it caches: after editing a module of
``drcore.physics`` in a source checkout, delete the ``*.nbi`` and ``*.nbc`` files under
``src/drcore`` (``make clean`` does, and removes the virtual environments too). An edit to
``drcore/outputs.py`` or ``drcore/writers.py`` drops the cache by itself (:mod:`drcore.physics`).
"""

from __future__ import annotations

import contextlib
import math
import threading
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from fractions import Fraction

import numba
import numpy as np
from numba import njit, prange
from numpy.typing import NDArray

# A name imported as itself is re-exported: it was defined here before the output catalogue,
# the writers and the LAPACK pass moved out, and callers import it from here. solve() calls
# _lapack_roots through this module's name, so that what drcore.kernel holds is what runs.
from drcore.lapack import _lapack_roots as _lapack_roots
from drcore.lapack import _matrices as _matrices
from drcore.outputs import _ERRORS_END as _ERRORS_END
from drcore.outputs import _HQ_END as _HQ_END
from drcore.outputs import _IM as _IM
from drcore.outputs import _INDEX as _INDEX
from drcore.outputs import _M as _M
from drcore.outputs import _NM as _NM
from drcore.outputs import _O as _O
from drcore.outputs import _RE as _RE
from drcore.outputs import _SINGLE as _SINGLE
from drcore.outputs import _VECTOR_END as _VECTOR_END
from drcore.outputs import AGREES as AGREES
from drcore.outputs import AIRCRAFT_BASE as AIRCRAFT_BASE
from drcore.outputs import (
    AIRCRAFT_OUTPUTS,
    APPROXIMATIONS,
    DEFAULT_METHODS,
    METHODS,
    MODE_OUTPUTS,
    OTHER_OUTPUTS,
    OUTPUTS,
    RATIO_OUTPUTS,
    WARNING_CODES,
    check_methods,
    jacobian_columns,
    offset,
    written,
)
from drcore.outputs import COMPONENTS as COMPONENTS
from drcore.outputs import ERRORS as ERRORS
from drcore.outputs import EVALUABLE as EVALUABLE
from drcore.outputs import EXACT as EXACT
from drcore.outputs import FULL as FULL
from drcore.outputs import HQ as HQ
from drcore.outputs import HQ_OTHER as HQ_OTHER
from drcore.outputs import HQ_QUANTITIES as HQ_QUANTITIES
from drcore.outputs import IMPROVED as IMPROVED
from drcore.outputs import LAM as LAM
from drcore.outputs import LAM2 as LAM2
from drcore.outputs import NSENS as NSENS
from drcore.outputs import OSCILLATORY as OSCILLATORY
from drcore.outputs import OTHER_COUPLED as OTHER_COUPLED
from drcore.outputs import OTHER_OK as OTHER_OK
from drcore.outputs import PART_EXACT as PART_EXACT
from drcore.outputs import PART_HQ as PART_HQ
from drcore.outputs import PART_MODE as PART_MODE
from drcore.outputs import PART_PLAUSIBLE as PART_PLAUSIBLE
from drcore.outputs import PART_SENS_EXACT as PART_SENS_EXACT
from drcore.outputs import PART_SENS_IMPROVED as PART_SENS_IMPROVED
from drcore.outputs import PART_TABLE_VI as PART_TABLE_VI
from drcore.outputs import PART_VECTOR as PART_VECTOR
from drcore.outputs import PER_S as PER_S
from drcore.outputs import PHI_BETA as PHI_BETA
from drcore.outputs import RATIO_BASE as RATIO_BASE
from drcore.outputs import ROLL as ROLL
from drcore.outputs import ROLL_SPIRAL as ROLL_SPIRAL
from drcore.outputs import SENS as SENS
from drcore.outputs import SENSITIVE as SENSITIVE
from drcore.outputs import SIGMA as SIGMA
from drcore.outputs import SPIRAL as SPIRAL
from drcore.outputs import TRADITIONAL as TRADITIONAL
from drcore.outputs import VECTOR as VECTOR
from drcore.outputs import W_COUPLED as W_COUPLED
from drcore.outputs import W_DISAGREES as W_DISAGREES
from drcore.outputs import W_DIVERGENT as W_DIVERGENT
from drcore.outputs import W_IMP as W_IMP
from drcore.outputs import W_NONOSC as W_NONOSC
from drcore.outputs import W_NOT_EVALUABLE as W_NOT_EVALUABLE
from drcore.outputs import W_TRAD as W_TRAD
from drcore.outputs import W_UNRELIABLE as W_UNRELIABLE
from drcore.outputs import W_VECTOR as W_VECTOR
from drcore.outputs import WARNINGS as WARNINGS
from drcore.outputs import WITHIN as WITHIN
from drcore.outputs import Plan as Plan
from drcore.outputs import _parts as _parts
from drcore.outputs import default_outputs as default_outputs
from drcore.outputs import plan as plan
from drcore.physics import controls, exact, improved, plausibility, response, traditional
from drcore.physics.checks import RAW, resolve_condition
from drcore.physics.handling import COMBINATIONS, RQ_WIDTH, combination
from drcore.physics.modes import NAN, Pair, modulus, quantities
from drcore.physics.ratios import Ratios, eq1, primed
from drcore.standards import RequirementSet, requirement_set
from drcore.writers import _errors as _errors
from drcore.writers import _handling as _handling
from drcore.writers import _handling_other as _handling_other
from drcore.writers import _mode as _mode
from drcore.writers import _other as _other
from drcore.writers import _put as _put
from drcore.writers import _put_complex as _put_complex
from drcore.writers import _roll_spiral as _roll_spiral
from drcore.writers import _sensitivities as _sensitivities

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
    "forced_response",
    "jacobian_columns",
    "offset",
    "parallel",
    "solve",
    "written",
]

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


@njit(cache=True, error_model="numpy")
def _estimate(imp: Pair, trad: Pair) -> Pair:
    """The Newton seed and identification yardstick: the improved root where it exists and
    oscillates, else the traditional one."""
    if imp.ok and imp.oscillatory:
        return imp
    return trad


@njit(cache=True, error_model="numpy")
def _exact_roots(
    r: Ratios, estimate: Pair, w: np.ndarray | None, k: np.int64
) -> tuple[exact.Exact, bool]:
    """The exact (``k`` 0; or, with primed ratios, full: 1) roots: Newton's; or, given
    LAPACK's roots ``w`` (2, 4) of an aircraft Newton did not settle, ``w[k]`` identified.
    ``w`` None is a type of its own to numba, which then drops the other branch: the first
    pass is compiled without LAPACK's identification, which only the second needs."""
    if w is None:
        return exact.newton(r, estimate)
    return exact.identify(r, estimate, w[k]), True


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
    w: np.ndarray | None,
    hq: np.ndarray,
    modes: np.ndarray,
    parts: int,
) -> int:
    """Everything for aircraft ``i`` but what :func:`_derived` makes of it (``parts``: the
    optional groups wanted, ``PART_*`` bits; ``hq`` its class, category, phase and
    requirement-set codes; ``modes`` a row per aircraft for what :func:`_derived` reads of the
    exact solver's other modes, where handling qualities are wanted). Returns 0, or (without
    writing a result) the bits of the exact (1) and full (2) solutions that need LAPACK's
    roots; given those roots ``w`` (2, 4), always 0."""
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
        sol_e, good = _exact_roots(r1, _estimate(imp, trad), w, np.int64(0))
        if not good:
            need |= 1
    if methods & 8:
        estimate = _estimate(improved.roots(rp, improved.components(rp)), traditional.roots(rp))
        sol_f, good = _exact_roots(rp, estimate, w, np.int64(1))
        if not good:
            need |= 2
    if need != 0:
        return need
    ratios = (r.Yb, r.Yp, r.Yr, r.gy, r.lb, r.lp, r.lr, r.nb, r.np, r.nr, r.ts)
    for j in range(len(ratios)):
        _put(out, zout, slots, RATIO_BASE + j, i, ratios[j])
    abs_lp = abs(r.lp)
    # Only the methods with a wanted output are written (``methods`` still says which solver
    # the other modes come from).
    if methods & 1 and parts & (PART_MODE << EXACT):
        q_e = _mode(out, zout, slots, i, EXACT * _NM, r1, sol_e.dutch,
                    W_COUPLED if sol_e.coupled else 0, NAN, parts)  # fmt: skip
    else:  # for the approximations' errors (NaN where exact did not run)
        q_e = quantities(sol_e.dutch, 1.0 / r1.ts)
    if methods & 2 and parts & (PART_MODE << TRADITIONAL):
        within = abs_lp >= traditional.VALIDITY_LIMIT
        q = _mode(out, zout, slots, i, TRADITIONAL * _NM, r, trad,
                  0 if within else W_TRAD, agrees(trad, sol_e.dutch), parts)  # fmt: skip
        if methods & 1:
            _errors(out, zout, slots, i, TRADITIONAL * _NM, trad, q, sol_e.dutch, q_e)
    if methods & 4 and parts & (PART_MODE << IMPROVED):
        within = abs_lp >= improved.VALIDITY_LIMIT
        flags = 0 if within else W_IMP
        # A Newton step from the improved root, for its warning alone.
        warned = slots[IMPROVED * _NM + WARNINGS] >= 0
        if warned and imp.ok and exact.newton_step(r1, imp.lam) > UNRELIABLE_STEP:
            flags |= W_UNRELIABLE
        q = _mode(out, zout, slots, i, IMPROVED * _NM, r, imp,
                  flags, agrees(imp, sol_e.dutch), parts)  # fmt: skip
        base = IMPROVED * _NM + COMPONENTS
        _put(out, zout, slots, base, i, c.R_Ds if imp.ok else NAN)
        _put(out, zout, slots, base + 1, i, c.R_Dc if imp.ok else NAN)
        _put(out, zout, slots, base + 2, i, c.R_Dp if imp.ok else NAN)
        _put(out, zout, slots, base + 3, i, c.yaw if imp.ok else NAN)
        _put(out, zout, slots, base + 4, i, c.coupling if imp.ok else NAN)
        _put(out, zout, slots, base + 5, i, c.phase if imp.ok else NAN)
        if methods & 1:
            _errors(out, zout, slots, i, IMPROVED * _NM, imp, q, sol_e.dutch, q_e)
    if methods & 8 and parts & (PART_MODE << FULL):
        _mode(out, zout, slots, i, FULL * _NM, rp, sol_f.dutch,
              W_COUPLED if sol_f.coupled else 0, NAN, parts)  # fmt: skip
    if methods & 1:
        _other(out, zout, slots, i, r1, sol_e)
    elif methods & 8:
        _other(out, zout, slots, i, rp, sol_f)
    if parts & PART_HQ:
        # What _derived's Tables VII-VIII read of the exact solver's other modes.
        modes[i, 0] = sol_e.roll.real / r1.ts
        modes[i, 1] = sol_e.spiral.real / r1.ts
        modes[i, 2] = (2.0 if sol_e.coupled else 1.0) if sol_e.dutch.ok else 0.0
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


@njit(cache=True, error_model="numpy")
def _requirement(codes: np.ndarray, reqs: np.ndarray) -> np.ndarray:
    """An aircraft's row of ``reqs`` (row 0, NaN: it asked for none) by its class, category,
    phase and requirement-set codes (class -1: none asked for)."""
    row: np.ndarray = reqs[0]
    if codes[0] >= 0:
        row = reqs[1 + codes[3] * COMBINATIONS + combination(codes[0], codes[1], codes[2])]
    return row


@njit(cache=True, error_model="numpy")
def _stored(out: np.ndarray, zout: np.ndarray, slots: np.ndarray, base: int, i: int) -> Pair:
    """The Dutch-roll root of the method ``base // _NM`` as :func:`_row` wrote it for aircraft
    ``i`` (its root, and whether it exists and oscillates)."""
    ok = out[slots[base + EVALUABLE], i] == 1.0
    oscillatory = out[slots[base + OSCILLATORY], i] == 1.0
    return Pair(zout[slots[base + LAM], i], 0j, ok, oscillatory)


@njit(cache=True, error_model="numpy")
def _derived(
    raw: np.ndarray,
    given: np.ndarray,
    imperial: np.ndarray,
    methods: int,
    slots: np.ndarray,
    out: np.ndarray,
    zout: np.ndarray,
    status: np.ndarray,
    i: int,
    hq: np.ndarray,
    reqs: np.ndarray,
    modes: np.ndarray,
    parts: int,
) -> None:
    """What is made of :func:`_row`'s outputs for aircraft ``i``: each method's Table VI (from
    its zeta, omega_n and |phi/beta|), Tables VII-VIII (from ``modes``, ``reqs`` the
    requirement sets' rows) and the sensitivities of the exact and improved roots.

    A pass of its own (:func:`solve` runs it only for a call that wants either, after every
    aircraft's roots are in), so that it is compiled apart: a first start is ready once
    :func:`_row` is, and compiles this after. What it reads, :func:`drcore.outputs.plan` has
    :func:`_row` write."""
    if status[i] != 0:
        return
    if parts & PART_HQ:
        codes = hq[i] if hq.shape[0] > 1 else hq[0]
        req = _requirement(codes, reqs)
        for kind in range(len(METHODS)):
            if parts & (PART_TABLE_VI << kind):  # set only for a method of the call
                base = kind * _NM
                zeta = out[slots[base + SIGMA + 3], i]
                wn = out[slots[base + SIGMA + 2], i]
                _handling(out, zout, slots, base + HQ, i, req, zeta, wn,
                          out[slots[base + PHI_BETA], i])  # fmt: skip
        _handling_other(out, zout, slots, i, codes, req, modes[i])
    if parts & (PART_SENS_EXACT | PART_SENS_IMPROVED):
        _, r, cond = resolve_condition(raw[i], given[i], imperial[i])
        if methods & 1 and parts & PART_SENS_EXACT:
            base = EXACT * _NM
            _sensitivities(out, zout, slots, base, i, raw[i], cond, eq1(r),
                           _stored(out, zout, slots, base, i))  # fmt: skip
        if methods & 4 and parts & PART_SENS_IMPROVED:
            base = IMPROVED * _NM
            _sensitivities(out, zout, slots, base, i, raw[i], cond, r,
                           _stored(out, zout, slots, base, i))  # fmt: skip


@njit(cache=True, error_model="numpy")
def _rows_serial(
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
    w: np.ndarray | None,
    hq: np.ndarray,
    modes: np.ndarray,
    parts: int,
) -> None:
    """:func:`_row` for every aircraft (``w`` None), ``need`` set where LAPACK's roots are
    needed; or, given those roots ``w`` (k, 2, 4), for the aircraft ``rows`` again; on the
    calling thread, with no parallel region (for the few aircraft :func:`parallel` runs so).

    A function of its own rather than a branch of :func:`_rows_parallel`: compiled apart, it is
    all a first start needs to answer single aircraft and small batches (the service is ready
    once it is), and the parallel loop is compiled after, or on the first large batch. So is
    the second pass (``w`` given), on the first aircraft that needs LAPACK."""
    if w is None:
        for t in range(raw.shape[0]):
            i: int = np.int64(t)  # type: ignore[assignment]
            need[i] = _row(raw, given, imperial, methods, slots, out, zout, status, i, None,
                           hq, modes, parts)  # fmt: skip
    else:
        for t in range(rows.shape[0]):
            j: int = np.int64(rows[t])  # type: ignore[assignment]
            need[j] = _row(raw, given, imperial, methods, slots, out, zout, status, j, w[t],
                           hq, modes, parts)  # fmt: skip


@njit(cache=True, parallel=True, error_model="numpy")
def _rows_parallel(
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
    w: np.ndarray | None,
    hq: np.ndarray,
    modes: np.ndarray,
    parts: int,
) -> None:
    """:func:`_rows_serial`'s loop over numba's threads (``prange``), for many aircraft."""
    # numba's prange index is unsigned: made int64, or _row would compile again for it.
    if w is None:
        for t in prange(raw.shape[0]):
            i: int = np.int64(t)  # type: ignore[assignment]
            need[i] = _row(raw, given, imperial, methods, slots, out, zout, status, i, None,
                           hq, modes, parts)  # fmt: skip
    else:
        for u in prange(rows.shape[0]):
            j: int = np.int64(rows[u])  # type: ignore[assignment]
            need[j] = _row(raw, given, imperial, methods, slots, out, zout, status, j, w[u],
                           hq, modes, parts)  # fmt: skip


@njit(cache=True, error_model="numpy")
def _derived_serial(
    raw: np.ndarray,
    given: np.ndarray,
    imperial: np.ndarray,
    methods: int,
    slots: np.ndarray,
    out: np.ndarray,
    zout: np.ndarray,
    status: np.ndarray,
    hq: np.ndarray,
    reqs: np.ndarray,
    modes: np.ndarray,
    parts: int,
) -> None:
    """:func:`_derived` for every aircraft, on the calling thread (as :func:`_rows_serial`)."""
    for t in range(raw.shape[0]):
        i: int = np.int64(t)  # type: ignore[assignment]
        _derived(raw, given, imperial, methods, slots, out, zout, status, i, hq, reqs, modes,
                 parts)  # fmt: skip


@njit(cache=True, parallel=True, error_model="numpy")
def _derived_parallel(
    raw: np.ndarray,
    given: np.ndarray,
    imperial: np.ndarray,
    methods: int,
    slots: np.ndarray,
    out: np.ndarray,
    zout: np.ndarray,
    status: np.ndarray,
    hq: np.ndarray,
    reqs: np.ndarray,
    modes: np.ndarray,
    parts: int,
) -> None:
    """:func:`_derived_serial`'s loop over numba's threads."""
    for t in prange(raw.shape[0]):
        i: int = np.int64(t)  # type: ignore[assignment]
        _derived(raw, given, imperial, methods, slots, out, zout, status, i, hq, reqs, modes,
                 parts)  # fmt: skip


@njit(cache=True, error_model="numpy")
def _unset_serial(
    real: np.ndarray, cplx: np.ndarray, missing: np.ndarray, missing_c: np.ndarray,
    anywhere: np.ndarray,
) -> None:  # fmt: skip
    """:meth:`Solution.unset`, a column at a time (``cplx`` as floats: re, im), on the calling
    thread; apart from :func:`_unset_parallel` as :func:`_rows_serial` is from its twin."""
    for k in range(real.shape[0] + cplx.shape[0]):
        _unset_column(k, real, cplx, missing, missing_c, anywhere)


@njit(cache=True, parallel=True, error_model="numpy")
def _unset_parallel(
    real: np.ndarray, cplx: np.ndarray, missing: np.ndarray, missing_c: np.ndarray,
    anywhere: np.ndarray,
) -> None:  # fmt: skip
    """:func:`_unset_serial`, its columns over numba's threads."""
    for k in prange(real.shape[0] + cplx.shape[0]):
        # prange's index is unsigned: made int64, or _unset_column compiles twice.
        c: int = np.int64(k)  # type: ignore[assignment]
        _unset_column(c, real, cplx, missing, missing_c, anywhere)


@njit(cache=True, error_model="numpy")
def _unset_column(
    k: int, real: np.ndarray, cplx: np.ndarray, missing: np.ndarray, missing_c: np.ndarray,
    anywhere: np.ndarray,
) -> None:  # fmt: skip
    """Column ``k`` of :func:`_unset_serial`: a row of ``real``, then the rows of ``cplx``."""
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
def _response(
    raw: np.ndarray, given: np.ndarray, imperial: bool, full: bool, x0_deg: np.ndarray,
    t_num: float, t_den: float, breaks_s: np.ndarray, levels_deg: np.ndarray,
    out: np.ndarray,
) -> bool:  # fmt: skip
    _, r, cond = resolve_condition(raw, given, imperial)
    mass, rho, _ = cond
    model = r if full else eq1(r)
    b6 = np.empty((6, 2))
    controls.control_matrix(raw, given, mass, rho, model, b6)
    return response.response_deg(primed(r) if full else model, b6, x0_deg, t_num, t_den,
                                 breaks_s, levels_deg, out)  # fmt: skip


_EXACT_INT = 2.0**53
"""Whole numbers up to this are exact doubles."""


def time_step(duration: float, num: int) -> tuple[float, float]:
    """The step ``duration / (num - 1)`` of :func:`forced_response` as a ratio (t_num, t_den),
    whole numbers where they can be: ``duration``'s shortest decimal p / q (its repr) over
    (num - 1) q, so that sample k's time (k p) / ((num - 1) q) is one correctly rounded
    division of exact numbers, the double nearest the decimal time (0.3, not 0.1 * 3). Where
    k p or (num - 1) q would not be exact, ``duration`` over ``num - 1``.

    Examples
    --------
    >>> time_step(30.0, 301), time_step(0.1, 3)
    ((30.0, 300.0), (1.0, 20.0))
    """
    if num < 2:
        return 0.0, 1.0
    p, q = Fraction(repr(float(duration))).as_integer_ratio()
    if p * (num - 1) <= _EXACT_INT and q * (num - 1) <= _EXACT_INT:
        return float(p), float(q * (num - 1))
    return float(duration), float(num - 1)


def forced_response(
    raw: NDArray[np.float64], given: NDArray[np.bool_], imperial: bool, model: str,
    x0_deg: NDArray[np.float64], duration: float, num: int,
    breaks_s: NDArray[np.float64] | None = None, levels_deg: NDArray[np.float64] | None = None,
) -> NDArray[np.float64] | None:  # fmt: skip
    """The response of one checked aircraft (SPEC sections 8 and 10): rows t (s), beta, p, r,
    phi, psi (deg, deg/s), aileron, rudder (deg) at ``num`` even steps from 0 to ``duration``;
    None where it does not stay finite. ``model``: ``"exact"`` (Eq. 1) or ``"full"``;
    ``x0_deg``: beta, p, r, phi; the input (default none): (aileron, rudder) ``levels_deg``
    (k + 1, 2) in deg, changing at the ascending ``breaks_s`` (k,) in s (see
    :func:`drcore.physics.response.forced_response`)."""
    out = np.empty((num, 8))
    t_num, t_den = time_step(duration, num)
    if breaks_s is None or levels_deg is None:
        breaks_s, levels_deg = np.empty(0), np.zeros((1, 2))
    ok = _response(np.ascontiguousarray(raw, dtype=np.float64), np.ascontiguousarray(given),
                   bool(imperial), model == "full", np.ascontiguousarray(x0_deg, dtype=np.float64),
                   t_num, t_den, np.ascontiguousarray(breaks_s, dtype=np.float64),
                   np.ascontiguousarray(levels_deg, dtype=np.float64), out)  # fmt: skip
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
class Solution:
    """The kernel's answer for N aircraft.

    Output ``OUTPUTS[k]`` is written where ``slots[k] >= 0`` (wanted, or read by the derived
    pass: :class:`drcore.outputs.Plan`). The kernel wrote it into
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
    standards: tuple[str, ...] = ("MIL-F-8785C",)
    """The names of the requirement sets, in the order ``other.hq.standard`` counts them."""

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
            unset = _unset_serial if serial else _unset_parallel
            unset(self.real, self.cplx.view(np.float64), missing[0], missing[1], anywhere)
        return missing[0], missing[1], anywhere

    def blank(self, rows: NDArray[np.intp]) -> None:
        """NaN in every output of the aircraft ``rows``."""
        self.real[:, rows] = np.nan
        self.cplx[:, rows] = complex(np.nan, np.nan)


def solve(
    raw: NDArray[np.float64],
    given: NDArray[np.bool_],
    imperial: NDArray[np.bool_],
    methods: tuple[str, ...],
    wanted: Sequence[str] | None = None,
    hq: NDArray[np.int64] | None = None,
    standards: Sequence[RequirementSet] = (),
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
    hq : ndarray of int, (N, 4), optional
        Class, category and flight-phase codes of :mod:`drcore.physics.handling` per
        aircraft, class -1 where not asked for, and the place of its requirement set in
        ``standards``.
    standards : sequence of RequirementSet
        The requirement sets ``hq`` names (:mod:`drcore.standards`; default MIL-F-8785C
        alone).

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
    sets = tuple(standards) or (requirement_set(),)
    reqs = np.vstack([_NO_REQ, *(s.table for s in sets)]) if with_hq else _NO_REQS
    p = plan(methods, None if wanted is None else tuple(wanted), with_hq)
    # A row per output: each is one contiguous column for the columnar answer; an aircraft is
    # written to K streams at once, which the cache holds for any K here.
    buf = (np.empty((p.n_real, n)), np.empty((p.n_complex, n), dtype=np.complex128))
    status = np.empty(n, dtype=np.int64)
    need = np.empty(n, dtype=np.int64)
    modes = np.empty((n, 3)) if p.parts & PART_HQ else _NO_MODES
    raw = np.ascontiguousarray(raw, dtype=np.float64)
    given = np.ascontiguousarray(given, dtype=np.bool_)
    imperial = np.ascontiguousarray(imperial, dtype=np.bool_)
    with parallel(n) as serial:
        loop = _rows_serial if serial else _rows_parallel
        loop(raw, given, imperial, p.methods, p.place, buf[0], buf[1], status, need, _ALL, None,
             codes, modes, p.parts)  # fmt: skip
        if np.count_nonzero(need):
            rows = np.flatnonzero(need).astype(np.int64)
            w = _lapack_roots(raw, given, imperial, rows)
            loop(raw, given, imperial, p.methods, p.place, buf[0], buf[1], status, need, rows, w,
                 codes, modes, p.parts)  # fmt: skip
        if p.parts & DERIVED:
            derive = _derived_serial if serial else _derived_parallel
            derive(raw, given, imperial, p.methods, p.place, buf[0], buf[1], status, codes, reqs,
                   modes, p.parts)  # fmt: skip
    return Solution(n=n, methods=methods, real=buf[0], cplx=buf[1], plan=p, status=status,
                    inputs=raw, standards=tuple(s.name for s in sets))  # fmt: skip


_ALL = np.empty(0, dtype=np.int64)
"""The rows of the first pass of :func:`_rows_serial` and :func:`_rows_parallel` (``w``
None: every aircraft, and the rows unread)."""
DERIVED = PART_HQ | PART_SENS_EXACT | PART_SENS_IMPROVED
"""The parts that :func:`_derived` makes."""
_NO_MODES = np.empty((1, 3))
"""No handling qualities wanted: :func:`_row` writes no other modes for :func:`_derived`."""
_NO_HQ = np.full((1, 4), -1, dtype=np.int64)
"""No aircraft asked for handling qualities (one row, read for every aircraft)."""
_NO_REQ = np.full((1, RQ_WIDTH), np.nan)
_NO_REQS = _NO_REQ
"""Row 0 of the requirement rows: an aircraft that asked for none."""
