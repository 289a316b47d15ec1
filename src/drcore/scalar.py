"""The scalar fast path: one ordinary aircraft in plain Python floats, for :func:`drcore.evaluate`.

Why a second path exists
------------------------
The service answers ``POST /v1/dutch-roll`` one aircraft at a time, and its latency target is
a p50 within 1.3x that of a bare FastAPI endpoint echoing the same body. The columnar kernel
(``drcore.kernel``) is built for N aircraft: for N = 1 it spends about 1.2 ms in some eight
hundred NumPy calls on one-element arrays (checking the row of columns alone takes ~100 us).
The same arithmetic on Python floats and complexes takes about 50 us, report included.

What it does
------------
The kernel's algorithms, step for step and in the same order of operations: the ratios of
Eq. 4 (``ratios.compute_ratios``; ``ratios.primed`` for ``full``); traditional Eqs. 6-7;
improved Eqs. 28-31 with the eigenvector of Eqs. 12-13; exact = Newton on the quadratic factor
of the quartic in Bairstow's form (``exact.quartic``, ``exact._bairstow``: the same seed, step
count and convergence tests), deflation for roll and spiral, Eqs. 12-13 for its eigenvector; the
normalization of ``modes.normalize_eigenvectors``; the dimensional quantities of
``kernel._mode_columns``; the errors against exact, the improved components, the other modes and
the warnings (``reporting.warning_message``). The ratios (their one power taken by NumPy, whose
SIMD ``power`` is not libm's ``pow`` to the last bit) and the roots come out equal to the
kernel's bit for bit, so every threshold (convergence, oscillation, validity, divergence) is
decided the same way; complex products and moduli differ from NumPy's (fused, SIMD) in the last
bits, so eigenvector components agree to ~1e-14 of their size.

What it hands to the kernel
---------------------------
It is a fast path for the normal aircraft only: anything unusual goes, whole, to the kernel,
which stays the one authority (:func:`attempt` says why):

- input that is not plainly valid (not a ``dict`` or :class:`Aircraft` of floats, NumPy
  float64s and ints, or anything missing, unknown, non-finite, out of range, or ratios out of
  range): the kernel's own checks then raise exactly the :class:`InputError` they always raised;
- a non-oscillatory pair (traditional, improved, or the improved seed of exact and full), an
  improved approximation that cannot be evaluated, Newton on the quartic not converging (the
  kernel's LAPACK fallback), real exact Dutch-roll roots, roll and spiral coupled into a pair;
- a closed-form eigenvector that does not hold (the kernel's SVD null vector), one whose two
  largest components tie to rounding or that has a component at the 180-degree cut of the phase
  (where the kernel's last bits, not this path's, decide), one whose normalization overflows;
- any division by zero, overflow or non-finite intermediate.

What keeps it honest
--------------------
``tests/core/test_scalar.py``: over realistic aircraft (hypothesis) and fixed wide random
fleets, every field of this path's report equals the kernel's (the same keys in the same order,
None where the kernel has None, the same warnings; floats to rtol 1e-12, eigenvalues to 1e-10,
ratios and roots bit for bit); each reason to delegate really goes to the kernel and gives its
answer; bad input raises the same exceptions with the same messages; the closed-form threshold
and the overflow range copied here are pinned against the kernel's.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping
from functools import partial
from typing import Any, NamedTuple, cast

import numpy as np

from drcore.aircraft import _KNOWN, DERIVATIVES, GRAVITY, Aircraft
from drcore.atmosphere import ALTITUDE_RANGE_M, FT, SLUG_PER_FT3
from drcore.atmosphere import density as standard_density
from drcore.exact import _CONVERGED, _REAL, EXTRA_STEPS, NEWTON_STEPS
from drcore.improved import VALIDITY_LIMIT as IMPROVED_LIMIT
from drcore.kernel import _LN2, APPROXIMATIONS, COMPONENT_FIELDS, WARNING_CODES, check_methods
from drcore.modes import ANCHOR, SINGULAR_D, TINY
from drcore.ratios import RATIO_NAMES
from drcore.report import DutchRollReport
from drcore.reporting import warning_message
from drcore.traditional import VALIDITY_LIMIT as TRADITIONAL_LIMIT

__all__ = ["Attempt", "attempt"]

# The thresholds of modes.closed_form_eigenvector and traditional.eigenvector (literals there).
# Two eigenvector magnitudes (squared) this close are a tie to rounding, and a negative
# component this close to the real axis has its phase (+180 or -180 degrees) decided by rounding:
# both delegate, since the kernel's last bits are not this path's.
_TIE = 1e-10
_OVERFLOW = 1e150  # api._RANGE (not importable here: api imports this module); a test pins it
_INT_LIMIT = 2**53  # ints converted exactly either way (float() here, astype in the kernel)
_TWO_PI = 2.0 * np.pi
_DEGREES = 180.0 / np.pi  # np.degrees and math.degrees both multiply by this
# Aircraft.from_dict takes these at the top (a derivative there is refused or delegated).
_TOP_ALLOWED = (_KNOWN - frozenset(DERIVATIVES)) | {"derivatives", "methods"}
_DERIV_SET = frozenset(DERIVATIVES)
_REQUIRED_DERIVS = tuple(d for d in DERIVATIVES if d != "CY_pbar")


class _Delegate(Exception):
    """This aircraft is not for the fast path; the argument says why."""


class Attempt(NamedTuple):
    """The outcome of :func:`attempt`.

    ``report`` is the fast path's report, or None when the aircraft goes to the kernel; then
    ``methods`` is what to pass it (the caller's own argument, or the checked tuple once the
    argument has been consumed) and ``reason`` says why it was delegated.
    """

    report: DutchRollReport | None
    methods: Iterable[str] | str
    reason: str | None


# (Yb, Yp, Yr, gy, lb, lp, lr, nb, np, nr, ts, ex, ez), as in ratios.Ratios
_R = tuple[float, float, float, float, float, float, float, float, float, float, float, float,
           float]  # fmt: skip


def _number(x: Any) -> float:
    t = type(x)
    if t is float or t is np.float64:
        v = float(x)
        if v - v == 0.0:  # finite
            return v
    elif t is int and -_INT_LIMIT <= x <= _INT_LIMIT:
        return float(x)
    raise _Delegate("input")


def _finite(x: float) -> float | None:
    """``x``, or None where it overflowed: the kernel's NaN-or-infinity-to-None of
    ``reporting.floats``, for the quantities (times, ratios) that a tiny rate can overflow."""
    return x if x - x == 0.0 else None


def _positive(x: Any) -> float:
    v = _number(x)
    if v > 0.0:
        return v
    raise _Delegate("input")


def _read(get: Callable[[str], Any], dget: Callable[[str], Any], units: str) -> tuple[float, ...]:
    """The inputs of ``aircraft.normalize_columns`` for one plainly valid aircraft, as floats;
    anything the kernel's checks could refuse delegates (and they then raise)."""
    area = _positive(get("wing_area"))
    span = _positive(get("span"))
    ixx = _positive(get("ixx"))
    izz = _positive(get("izz"))
    speed = _positive(get("airspeed"))
    cyb = _number(dget("CY_beta"))
    cyp = dget("CY_pbar")
    cyp = 0.0 if cyp is None else _number(cyp)
    cyr = _number(dget("CY_rbar"))
    clb = _number(dget("Cl_beta"))
    clp = _number(dget("Cl_pbar"))
    clr = _number(dget("Cl_rbar"))
    cnb = _number(dget("Cn_beta"))
    cnp = _number(dget("Cn_pbar"))
    cnr = _number(dget("Cn_rbar"))
    ixz = get("ixz")
    ixz = 0.0 if ixz is None else _number(ixz)
    g = get("gravity")
    g = GRAVITY[units] if g is None else _positive(g)
    w, m = get("weight"), get("mass")
    if w is not None:
        if m is not None:
            raise _Delegate("input")
        mass = _positive(w) / g
        if not mass - mass == 0.0:
            raise _Delegate("input")
    elif m is not None:
        mass = _positive(m)
    else:
        raise _Delegate("input")
    rho, alt = get("density"), get("altitude")
    if rho is not None:
        if alt is not None:
            raise _Delegate("input")
        rho = _positive(rho)
    elif alt is not None:
        alt = _number(alt)
        imperial = units == "imperial"
        alt_m = alt * FT if imperial else alt
        lo, hi = ALTITUDE_RANGE_M
        if not lo <= alt_m <= hi:
            raise _Delegate("input")
        rho_si = float(standard_density(np.array([alt_m]), "si")[0])
        rho = rho_si / SLUG_PER_FT3 if imperial else rho_si
    else:
        raise _Delegate("input")
    if not ixz * ixz < ixx * izz:
        raise _Delegate("input")
    return (area, span, mass, ixx, izz, ixz, speed, rho, g,
            cyb, cyp, cyr, clb, clp, clr, cnb, cnp, cnr)  # fmt: skip


def _inputs(aircraft: Any) -> tuple[tuple[float, ...], str, str | None]:
    if type(aircraft) is dict:
        derivs = aircraft.get("derivatives")
        if type(derivs) is not dict:
            raise _Delegate("input")
        for k in aircraft:
            if k not in _TOP_ALLOWED:
                raise _Delegate("input")
        for k in derivs:
            if k not in _DERIV_SET:
                raise _Delegate("input")
        for k in _REQUIRED_DERIVS:
            if k not in derivs:
                raise _Delegate("input")
        units = aircraft.get("units")
        name = aircraft.get("name")
        get: Callable[[str], Any] = aircraft.get
        dget: Callable[[str], Any] = derivs.get
    elif type(aircraft) is Aircraft:
        units, name = aircraft.units, aircraft.name
        get = dget = partial(getattr, aircraft)
    else:
        raise _Delegate("input")
    if type(units) is not str or units not in GRAVITY:
        raise _Delegate("input")
    if name is not None and type(name) is not str:
        raise _Delegate("input")
    return _read(get, dget, units), units, name


def _ratios(inp: tuple[float, ...]) -> _R:
    """ratios.compute_ratios for one aircraft; ratios that overflow delegate (they raise there)."""
    (area, span, mass, ixx, izz, ixz, speed, rho, g,
     cyb, cyp, cyr, clb, clp, clr, cnb, cnp, cnr) = inp  # fmt: skip
    if not span < 1e100:  # the cube would overflow (NumPy warns): the kernel's checks decide
        raise _Delegate("input")
    side = rho * area * span / (4.0 * mass)
    # b^3 as ratios.compute_ratios forms it, two products (IEEE products are the same bits in
    # NumPy and here; its power and libm's pow are not): the ratios, and with them the roots and
    # every threshold decision, are the kernel's exactly.
    lat = rho * area * (span * span * span) / 8.0
    roll = lat / ixx
    yaw = lat / izz
    r = (
        side * cyb,
        side * cyp,
        side * cyr,
        g * span / (2.0 * (speed * speed)),
        roll * clb,
        roll * clp,
        roll * clr,
        yaw * cnb,
        yaw * cnp,
        yaw * cnr,
        span / (2.0 * speed),
        ixz / ixx,
        ixz / izz,
    )
    for x in r:
        if not abs(x) <= _OVERFLOW:
            raise _Delegate("input")
    if not 1.0 / r[10] <= _OVERFLOW:  # the time scale either way up, as api._overflow_rows
        raise _Delegate("input")
    return r


def _primed(r: _R) -> _R:
    """ratios.primed: the product of inertia folded into the moment ratios."""
    yb, yp, yr, gy, lb, lp, lr, nb, np_, nr, ts, ex, ez = r
    d = 1.0 - ex * ez
    return (yb, yp, yr, gy, (lb + ex * nb) / d, (lp + ex * np_) / d, (lr + ex * nr) / d,
            (nb + ez * lb) / d, (np_ + ez * lp) / d, (nr + ez * lr) / d, ts, 0.0, 0.0)  # fmt: skip


def _traditional(r: _R) -> complex:
    """traditional.roots: the upper root; a non-oscillatory pair delegates."""
    yb, _, yr, _, _, _, _, nb, _, nr = r[:10]
    center = 0.5 * (yb + nr)
    radicand = (1.0 - yr) * nb + yb * nr - center * center
    if not (radicand > 0.0 and center - center == 0.0 and radicand - radicand == 0.0):
        raise _Delegate("traditional pair")
    return complex(center + 0.0, math.sqrt(radicand))


def _improved(r: _R) -> tuple[complex, tuple[float, ...]]:
    """improved.roots: the upper root and the components; not evaluable or not oscillatory
    delegates."""
    yb, _, yr, gy, lb, lp, lr, nb, np_, nr, ts = r[:11]
    if lp == 0.0:
        raise _Delegate("improved not evaluable")
    denom = nb + yb * nr
    if denom == 0.0:
        raise _Delegate("improved not evaluable")
    ds = (lb * (gy - (1.0 - yr) * np_) - yb * lr * np_) / lp
    dc = lr * np_ / lp
    dp = gy * (lr * nb - lb * nr) / (lp * denom) - ds / lp
    center = 0.5 * (yb + nr - dc + dp)
    half = 0.5 * (yb + nr)
    radicand = (1.0 - yr) * nb + yb * nr + ds - half * half
    half_rate = 0.5 / ts
    comp = (ds, dc, dp, -half_rate * (yb + nr), half_rate * dc, -half_rate * dp)
    for x in (center, radicand, *comp):
        if not x - x == 0.0:
            raise _Delegate("improved not evaluable")
    if not radicand > 0.0:
        raise _Delegate("improved pair")
    return complex(center + 0.0, math.sqrt(radicand)), comp


def _exact(r: _R, seed: complex) -> tuple[complex, float, float]:
    """exact.solve's Newton path: the Dutch-roll root, roll and spiral. Whatever the kernel would
    send to LAPACK (not converged, real roots, roll and spiral coupled) delegates."""
    yb, yp, yr, gy, lb, lp, lr, nb, np_, nr = r[:10]
    yr1 = 1.0 - yr
    a3 = -(yb + lp + nr)
    a2 = yb * (lp + nr) + lp * nr - lr * np_ + yr1 * nb - yp * lb
    a1 = yb * (lr * np_ - lp * nr) + yp * (lb * nr - lr * nb) + yr1 * (lb * np_ - lp * nb) - gy * lb
    a0 = gy * (lb * nr - lr * nb)
    sr, si = seed.real, seed.imag
    u = 2.0 * sr
    v = -(sr * sr + si * si)
    du = dv = 0.0

    def converged() -> bool:  # exact._converged
        return du * du <= _CONVERGED**2 * abs(v) and abs(dv) <= -_CONVERGED * v

    for step in range(NEWTON_STEPS + EXTRA_STEPS):  # exact._bairstow, and its extra steps
        if step >= NEWTON_STEPS and converged():
            break
        b3 = a3 + u
        b2 = a2 + u * b3 + v
        b1 = a1 + u * b2 + v * b3
        b0 = a0 + u * b1 + v * b2
        c3 = b3 + u
        c2 = b2 + u * c3 + v
        c1 = b1 + u * c2 + v * c3
        inv = 1.0 / (c2 * c2 - c3 * c1)
        du = (b0 * c3 - b1 * c2) * inv
        dv = (b1 * c1 - b0 * c2) * inv
        u = u + du
        v = v + dv
    prod = -v
    omega2 = prod - 0.25 * u * u
    b1 = a3 + u
    b0 = a0 / prod
    disc = b1 * b1 - 4.0 * b0
    if not converged():
        raise _Delegate("exact: Newton not converged")
    if not omega2 > _REAL**2 * abs(prod):
        raise _Delegate("exact: Dutch-roll roots real")
    if not disc >= 0.0:
        raise _Delegate("exact: roll and spiral coupled")
    big = -0.5 * (b1 + math.copysign(math.sqrt(disc), b1))
    small = b0 / big
    if not (big - big == 0.0 and small - small == 0.0):
        raise _Delegate("exact: non-finite roll or spiral")
    lam = complex(0.5 * u, math.sqrt(omega2))
    if not 2.0 * abs(lam - seed) <= abs(small - seed) + abs(big - seed):
        raise _Delegate("exact: the real roots nearer the estimate")
    if abs(small - lp) < abs(big - lp):
        return lam, small, big
    return lam, big, small


def _closed_form(r: _R, lam: complex) -> list[complex]:
    """modes.closed_form_eigenvector (Eqs. 12-13); where it does not hold, delegate."""
    lb, lp, lr, nb, np_, nr = r[4:10]
    a = lp - lam
    c = nr - lam
    coupling = lr * np_
    d = a * c - coupling
    if not (abs(d) > SINGULAR_D * (abs(a * c) + abs(coupling)) and abs(lam) > TINY):
        raise _Delegate("closed-form eigenvector")
    inv_d = 1.0 / d
    inv = 1.0 / lam
    rx = (nb * lr - lb * c) * inv_d
    rz = (lb * np_ - nb * a) * inv_d
    psi = rz * inv
    vec = [1.0 + 0j, rx, rz, (1.0 + psi) * inv, rx * inv, psi]
    if not all(abs(z) < ANCHOR for z in vec[1:]):
        raise _Delegate("closed-form eigenvector")
    return vec


def _traditional_vector(r: _R, lam: complex) -> list[complex]:
    """traditional.eigenvector (Eq. 7)."""
    nb, nr = r[7], r[9]
    c = lam - nr
    if not (abs(c) > TINY and abs(lam) > TINY):
        raise _Delegate("traditional eigenvector")
    inv = 1.0 / lam
    rz = nb / c
    psi = rz * inv
    return [1.0 + 0j, 0j, rz, (1.0 + psi) * inv, 0j, psi]


def _eigenvector(v: list[complex]) -> tuple[dict[str, dict[str, float]], float]:
    """modes.normalize_eigenvectors and the report's eigenvector, with |phi / beta|."""
    mag2 = [m * m for m in map(abs, v)]
    norm2 = mag2[0] + mag2[1] + mag2[2] + mag2[3] + mag2[4] + mag2[5]
    if not 0.0 < norm2 < math.inf:  # also every component finite: |z| is inf or nan if not
        raise _Delegate("eigenvector norm")
    best = max(mag2)
    k = mag2.index(best)  # the first of equals, as the kernel's argmax
    if sorted(mag2)[4] >= best * (1.0 - _TIE):
        raise _Delegate("eigenvector: tied largest components")
    scale = best * norm2
    if not scale < math.inf:  # the kernel's normalization overflows here: its answer stands
        raise _Delegate("eigenvector: normalization overflows")
    f = v[k].conjugate() / math.sqrt(scale)
    out = [z * f for z in v]
    out[k] = complex(math.sqrt(best / norm2), 0.0)
    for z in out:
        if z.real < 0.0 and abs(z.imag) <= _TIE * -z.real:
            raise _Delegate("eigenvector: a phase at the 180-degree cut")
    atan2 = math.atan2
    mags = list(map(abs, out))
    b, p, r, x, ph, ps = out
    mb, mp, mr, mx, mph, mps = mags
    if not mb > 0.0:
        raise _Delegate("eigenvector: beta vanishes")
    deg = _DEGREES
    # modes.phase_degrees: +0 for a zero component, never a signed zero (the 180-degree cut
    # has delegated above).
    vec = {
        "beta": {"re": b.real, "im": b.imag, "magnitude": mb,
                 "phase_deg": atan2(b.imag, b.real) * deg + 0.0 if mb else 0.0},
        "pbar": {"re": p.real, "im": p.imag, "magnitude": mp,
                 "phase_deg": atan2(p.imag, p.real) * deg + 0.0 if mp else 0.0},
        "rbar": {"re": r.real, "im": r.imag, "magnitude": mr,
                 "phase_deg": atan2(r.imag, r.real) * deg + 0.0 if mr else 0.0},
        "xi": {"re": x.real, "im": x.imag, "magnitude": mx,
               "phase_deg": atan2(x.imag, x.real) * deg + 0.0 if mx else 0.0},
        "phi": {"re": ph.real, "im": ph.imag, "magnitude": mph,
                "phase_deg": atan2(ph.imag, ph.real) * deg + 0.0 if mph else 0.0},
        "psi": {"re": ps.real, "im": ps.imag, "magnitude": mps,
                "phase_deg": atan2(ps.imag, ps.real) * deg + 0.0 if mps else 0.0},
    }  # fmt: skip
    return vec, mph / mb


def _mode(
    lam: complex, lam2: complex, ts: float, v: list[complex], within: bool
) -> tuple[dict[str, Any], float, float]:
    """kernel._mode_columns and reporting._mode_results for an oscillatory pair; returns the
    mode result, sigma and omega_d."""
    # lam / ts as NumPy divides a complex by a real: times the reciprocal (bit for bit).
    inv_ts = 1.0 / ts
    lr, li = lam.real, lam.imag
    re, wd = lr * inv_ts, li * inv_ts
    sigma = -re
    wn = abs(complex(re, wd))  # |ls| of a conjugate pair (NumPy's abs may differ in the last bit)
    if not (wd > 0.0 and 0.0 < wn < math.inf and sigma - sigma == 0.0):
        raise _Delegate("mode quantities")
    vec, pbr = _eigenvector(v)
    ev = {"re": lr, "im": li}
    return (
        {
            "evaluable": True,
            "eigenvalue": ev,
            "eigenvalue_per_s": {"re": re, "im": wd},
            "roots": [ev, {"re": lam2.real, "im": lam2.imag}],
            "oscillatory": True,
            "damping_rate_per_s": sigma,
            "damped_frequency_rad_s": wd,
            "natural_frequency_rad_s": wn,
            "damping_ratio": _finite(sigma / wn),
            "period_s": _finite(_TWO_PI / wd),
            "time_to_half_s": _finite(_LN2 / sigma) if sigma > 0.0 else None,
            "time_to_double_s": _finite(-_LN2 / sigma) if sigma < 0.0 else None,
            "eigenvector": vec,
            "phi_beta_ratio": _finite(pbr),
            "within_validity": within,
        },
        sigma,
        wd,
    )


def _real_mode(root: float, ts: float) -> dict[str, Any]:
    rs = root / ts
    if not rs - rs == 0.0:
        raise _Delegate("roll or spiral not finite per second")
    t = -1.0 / rs if rs else 0.0  # kernel._other_modes: one division, as there
    half = _LN2 * t
    return {
        "eigenvalue": {"re": root, "im": 0.0},
        "eigenvalue_per_s": {"re": rs, "im": 0.0},
        "time_constant_s": _finite(t) if rs < 0.0 else None,
        "time_to_half_s": _finite(half) if rs < 0.0 else None,
        "time_to_double_s": _finite(-half) if rs > 0.0 else None,
    }


def _report(r: _R, chosen: tuple[str, ...], units: str, name: str | None) -> DutchRollReport:
    ts = r[10]
    lp = r[5]
    abs_lp = abs(lp)
    eq1 = (*r[:1], 0.0, *r[2:11], 0.0, 0.0)
    methods: dict[str, dict[str, Any]] = {}
    lams: dict[str, complex] = {}
    rates: dict[str, tuple[float, float]] = {}
    others: dict[str, tuple[float, float]] = {}
    improved: tuple[complex, tuple[float, ...]] | None = None
    for m in chosen:
        if m == "traditional":
            lam = _traditional(r)
            v = _traditional_vector(r, lam)
            within = abs_lp >= TRADITIONAL_LIMIT
        elif m == "improved":
            if improved is None:
                improved = _improved(r)
            lam = improved[0]
            v = _closed_form(r, lam)
            within = abs_lp >= IMPROVED_LIMIT
        else:  # exact, full
            if m == "exact":
                rr = eq1
                if improved is None:
                    improved = _improved(r)
                seed = improved[0]
            else:
                rr = _primed(r)
                seed = _improved(rr)[0]
            lam, roll, spiral = _exact(rr, seed)
            others[m] = (roll, spiral)
            v = _closed_form(rr, lam)
            within = True
        mode, sigma, wd = _mode(lam, lam.conjugate(), ts, v, within)
        if m in APPROXIMATIONS:
            mode["error_vs_exact"] = None  # filled in below when exact was computed
        if m == "improved" and improved is not None:
            mode["components"] = dict(zip(COMPONENT_FIELDS, improved[1], strict=True))
        methods[m] = mode
        lams[m] = lam
        rates[m] = (sigma, wd)
    if "exact" in methods:
        e = lams["exact"]
        es, ew = rates["exact"]
        abs_e, abs_es, abs_ew = abs(e), abs(es), abs(ew)
        if not (abs_e > 0.0 and abs_es > 0.0 and abs_ew > 0.0):
            raise _Delegate("errors against exact")
        for m in APPROXIMATIONS:
            if m in methods:
                sigma, wd = rates[m]
                errors = {
                    "eigenvalue": abs(lams[m] - e) / abs_e,
                    "damping_rate": (sigma - es) / abs_es,
                    "damped_frequency": (wd - ew) / abs_ew,
                }
                for x in errors.values():
                    if not x - x == 0.0:
                        raise _Delegate("errors against exact")
                methods[m]["error_vs_exact"] = errors
    source = "exact" if "exact" in others else "full" if "full" in others else None
    if source is None:
        other: dict[str, Any] = {}
    else:
        roll, spiral = others[source]
        other = {
            "source": source,
            "roll": _real_mode(roll, ts),
            "spiral": _real_mode(spiral, ts),
            "roll_spiral": None,
            "neutral": {
                "eigenvalues": [{"re": 0.0, "im": 0.0}, {"re": 0.0, "im": 0.0}],
                "states": ["xi", "psi"],
            },
        }
    flagged: dict[str, list[str]] = {}
    if "traditional" in methods and not abs_lp >= TRADITIONAL_LIMIT:
        flagged["traditional_outside_validity"] = ["traditional"]
    if "improved" in methods and not abs_lp >= IMPROVED_LIMIT:
        flagged["improved_outside_validity"] = ["improved"]
    divergent = [m for m in methods if lams[m].real > 0.0]
    if divergent:
        flagged["divergent"] = divergent
    warnings = [
        {"code": code, "message": warning_message(code, lp), "methods": flagged[code]}
        for code in WARNING_CODES
        if code in flagged
    ]
    report = {
        "name": name,
        "units": units,
        "ratios": dict(zip(RATIO_NAMES, r[:10], strict=True)),
        "roll_damping_ratio": lp,
        "time_scale_s": ts,
        "methods": methods,
        "other_modes": other,
        "warnings": warnings,
    }
    return cast(DutchRollReport, report)


def attempt(aircraft: Aircraft | Mapping[str, Any], methods: Iterable[str] | str) -> Attempt:
    """Evaluate one aircraft on the fast path, or say why it must go to the kernel.

    Raises :class:`InputError` only for bad ``methods`` of a valid aircraft (exactly when the
    kernel path would); every other problem is left for the kernel path to raise.

    Examples
    --------
    >>> from drcore import examples
    >>> fast = attempt(examples()["jet-transport"], ("exact",))
    >>> fast.reason is None, round(fast.report["methods"]["exact"]["eigenvalue"]["im"], 5)
    (True, 0.11127)
    >>> attempt({**examples()["jet-transport"], "span": -1.0}, ("exact",)).reason
    'input'
    """
    try:
        inp, units, name = _inputs(aircraft)
        r = _ratios(inp)
    except _Delegate as why:
        return Attempt(None, methods, str(why))
    except (ArithmeticError, ValueError):
        return Attempt(None, methods, "input")
    chosen = check_methods(methods)
    try:
        return Attempt(_report(r, chosen, units, name), chosen, None)
    except _Delegate as why:
        return Attempt(None, chosen, str(why))
    except (ArithmeticError, ValueError):
        return Attempt(None, chosen, "arithmetic")
