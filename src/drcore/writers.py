"""The compiled writers: each puts one group of one aircraft's outputs into the rows of the
outputs a call wants (``slots``, from :func:`drcore.outputs.plan`), NaN where a quantity does not
exist: a method's Dutch roll, eigenvector and warning bits (:func:`_mode`), its sensitivities,
handling qualities and errors against exact, and the other modes. :func:`drcore.kernel._row`
calls them for each aircraft, and :func:`drcore.kernel._derived` the sensitivities and each
method's handling qualities.

A compiled function called with a constant (a module's int, ``True``) is compiled again for
that constant's literal type: the output indices and method numbers passed here are computed
(``base + k``) or made ``np.int64`` where they would be bare constants, so that each writer is
compiled once (bench/startup.py counts the specializations).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from drcore.outputs import (
    _NM,
    AGREES,
    ERRORS,
    EVALUABLE,
    EXACT,
    FULL,
    HQ_OTHER,
    LAM,
    LAM2,
    OSCILLATORY,
    OTHER_COUPLED,
    OTHER_OK,
    PART_VECTOR,
    PER_S,
    PHI_BETA,
    ROLL,
    ROLL_SPIRAL,
    SENS,
    SIGMA,
    SPIRAL,
    TRADITIONAL,
    VECTOR,
    W_DISAGREES,
    W_DIVERGENT,
    W_IMP,
    W_NONOSC,
    W_NOT_EVALUABLE,
    W_TRAD,
    W_VECTOR,
    WARNINGS,
    WITHIN,
)
from drcore.physics import exact, handling, sensitivity, traditional
from drcore.physics.modes import (
    LN2,
    NAN,
    Pair,
    Quantities,
    closed_form_eigenvector,
    modulus,
    normalize,
    null_vector,
    phase_degrees,
    quantities,
)
from drcore.physics.ratios import Ratios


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
def _mode(
    out: np.ndarray,
    zout: np.ndarray,
    slots: np.ndarray,
    i: int,
    base: int,
    r: Ratios,
    p: Pair,
    flags: int,
    agreement: float,
    parts: int,
) -> Quantities:
    """Write one method's Dutch-roll result and its warning bits (``flags`` and its own; the
    method, its index in :data:`drcore.outputs.METHODS`, is ``base // _NM``, and it is within its
    validity unless ``flags`` has its outside-validity bit); ``agreement`` is
    :func:`drcore.kernel.agrees` against exact (NaN for exact and full themselves); the
    eigenvector only where ``parts`` has the method's ``PART_VECTOR`` bit. Returns the pair's
    quantities."""
    kind = base // _NM
    within = flags & (W_TRAD | W_IMP) == 0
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
    cond: tuple[float, float, float], r: Ratios, p: Pair,
) -> None:  # fmt: skip
    """d(sigma, omega_d, omega_n, zeta) / d input of the exact or improved root (the method
    ``base // _NM``), where wanted (``cond``: the aircraft's resolved mass, density and
    gravity)."""
    k0 = base + SENS
    d = np.empty((4, len(sensitivity.PARAMETERS)))
    g = np.zeros(9, dtype=np.complex128)
    ok = p.ok and p.oscillatory
    if ok:
        if base // _NM == EXACT:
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
    out: np.ndarray, zout: np.ndarray, slots: np.ndarray, k: int, i: int, req: np.ndarray,
    zeta: float, wn: float, phi_beta: float,
) -> None:  # fmt: skip
    """Table VI of the aircraft's requirement set for one method's Dutch roll (``req``: the
    set's row for its class, category and phase, NaN where it asked for none)."""
    if math.isnan(req[handling.RQ_ZETA]):  # not asked for this aircraft (a batch may mix)
        for j in range(14):
            _put(out, zout, slots, k + j, i, NAN)
        return
    ok = math.isfinite(zeta) and math.isfinite(wn) and math.isfinite(phi_beta)
    m = handling.dutch_roll_minima(req, wn, phi_beta)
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
    out: np.ndarray, zout: np.ndarray, slots: np.ndarray, i: int, hq: np.ndarray,
    req: np.ndarray, modes: np.ndarray,
) -> None:  # fmt: skip
    """Tables VII-VIII and the roll-spiral rule of the aircraft's requirement set (``req``
    its row, ``hq`` its class, category, phase and set codes), from the exact solver's other
    modes as :func:`drcore.kernel._row` wrote them in ``modes``: the roll and spiral roots'
    real parts in 1/s (for a coupled pair, the roll root is the pair's), then 1 where they are
    two real roots, 2 where they are a coupled pair, 0 where the Dutch roll was not found."""
    k: int = np.int64(HQ_OTHER)  # type: ignore[assignment]
    if hq[0] < 0:  # not asked for this aircraft (a batch may mix)
        for j in range(19):
            _put(out, zout, slots, k + j, i, NAN)
        return
    _put(out, zout, slots, k, i, float(hq[0]))
    _put(out, zout, slots, k + 1, i, float(hq[1]))
    _put(out, zout, slots, k + 2, i, float(hq[2]))
    _put(out, zout, slots, k + 18, i, float(hq[3]))
    single = modes[2] == 1.0
    coupled = modes[2] == 2.0
    # The roll mode: its time constant, where it converges.
    rs = modes[0] if single else NAN
    tau = -1.0 / rs if rs < 0.0 else NAN
    limits = handling.roll_maxima(req)
    _put(out, zout, slots, k + 3, i, handling.level_at_most(tau, limits) if single else NAN)
    _put(out, zout, slots, k + 4, i, tau)
    for L in range(3):
        _put(out, zout, slots, k + 5 + L, i, limits[L] if single else NAN)
    # The spiral: its time to double, where it diverges (a convergent one meets Level 1).
    limits = handling.spiral_minima(req)
    level, t2 = handling.spiral_level(modes[1] if single else NAN, limits)
    _put(out, zout, slots, k + 8, i, level)
    _put(out, zout, slots, k + 9, i, t2)
    for L in range(3):
        _put(out, zout, slots, k + 10 + L, i, limits[L] if single else NAN)
    # The coupled roll-spiral oscillation: its zeta omega_n, the damping rate.
    zw = -modes[0] if coupled else NAN
    limits = handling.roll_spiral_minima(req)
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
    k_ok: int = np.int64(OTHER_OK)  # type: ignore[assignment]
    k_coupled: int = np.int64(OTHER_COUPLED)  # type: ignore[assignment]
    _put(out, zout, slots, k_ok, i, 1.0 if ok else 0.0)
    _put(out, zout, slots, k_coupled, i, 1.0 if coupled else 0.0)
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
    k_pair: int = np.int64(ROLL_SPIRAL)  # type: ignore[assignment]
    _put_complex(out, zout, slots, k_pair, i, sol.roll if coupled else complex(NAN, NAN))
    _put_complex(out, zout, slots, ROLL_SPIRAL + 2, i, q.per_s)
    _put(out, zout, slots, ROLL_SPIRAL + 4, i, q.damping_rate)
    _put(out, zout, slots, ROLL_SPIRAL + 5, i, q.damped_frequency)
    _put(out, zout, slots, ROLL_SPIRAL + 6, i, q.natural_frequency)
    _put(out, zout, slots, ROLL_SPIRAL + 7, i, q.damping_ratio)
    _put(out, zout, slots, ROLL_SPIRAL + 8, i, q.period)
    _put(out, zout, slots, ROLL_SPIRAL + 9, i, q.time_to_half)
    _put(out, zout, slots, ROLL_SPIRAL + 10, i, q.time_to_double)
