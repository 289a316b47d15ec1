"""The columnar kernel: every requested method for N aircraft at once.

Everything is array expressions and stacked solves over N. Long inputs are taken in chunks of
:data:`CHUNK` rows so that the temporaries stay in cache: the chunk loop is the only Python loop,
and it runs N / CHUNK times, never once per aircraft.

Inside the kernel a quantity that does not exist is NaN; nothing here is public, and the public
wrappers turn NaN into a mask (:func:`masked_columns`) or into None (``drcore.reporting``).
"""

from __future__ import annotations

import math
from collections.abc import Iterable
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import NDArray

from drcore import exact as _exact
from drcore import improved as _improved
from drcore import traditional as _traditional
from drcore.aircraft import Inputs
from drcore.errors import InputError
from drcore.modes import (
    STATES,
    Pair,
    closed_form_eigenvector,
    finish_eigenvectors,
    normalize_eigenvectors,
)
from drcore.ratios import Ratios, compute_ratios, eq1, primed

__all__ = [
    "APPROXIMATIONS",
    "CHUNK",
    "COMPONENT_FIELDS",
    "DEFAULT_METHODS",
    "ERROR_FIELDS",
    "FLOAT_FIELDS",
    "METHODS",
    "WARNING_CODES",
    "Solution",
    "check_methods",
    "masked_columns",
    "solve",
]

METHODS = ("exact", "traditional", "improved", "full")
DEFAULT_METHODS = ("exact", "traditional", "improved")
APPROXIMATIONS = ("traditional", "improved")
CHUNK = 16384

FLOAT_FIELDS = (
    "damping_rate_per_s",
    "damped_frequency_rad_s",
    "natural_frequency_rad_s",
    "damping_ratio",
    "period_s",
    "time_to_half_s",
    "time_to_double_s",
)
ERROR_FIELDS = ("error_eigenvalue", "error_damping_rate", "error_damped_frequency")
COMPONENT_FIELDS = (
    "R_Ds",
    "R_Dc",
    "R_Dp",
    "yaw_damping_per_s",
    "coupling_damping_per_s",
    "phase_damping_per_s",
)
WARNING_CODES = (
    "traditional_outside_validity",
    "improved_outside_validity",
    "non_oscillatory",
    "divergent",
    "not_evaluable",
    "roll_spiral_coupled",
    "eigenvector_unavailable",
)

C128 = NDArray[np.complex128]
F64 = NDArray[np.float64]
B = NDArray[np.bool_]
Columns = dict[str, NDArray[Any]]

_LN2 = math.log(2.0)
_NAN = float("nan")


@dataclass(frozen=True, slots=True)
class Solution:
    """What the kernel computed for N aircraft (NaN where a quantity does not exist).

    ``methods[m]`` holds the mode-result columns of method ``m`` (``eigenvector`` as (N, 6));
    ``other_modes`` the roll, spiral and coupled roll-spiral columns of the exact solver (or of
    the full one without it); ``warnings[code][method]`` a bool column per warning.
    """

    n: int
    ratios: Ratios
    methods: dict[str, Columns]
    other_modes: Columns | None
    other_modes_source: str | None
    warnings: dict[str, dict[str, B]]


def check_methods(methods: Iterable[str] | str) -> tuple[str, ...]:
    """The requested methods, checked and de-duplicated in order."""
    if isinstance(methods, str):
        methods = (methods,)
    out: list[str] = []
    for m in methods:
        if not isinstance(m, str) or m not in METHODS:
            allowed = ", ".join(f"'{x}'" for x in METHODS)
            raise InputError("methods", f"a list of {allowed}", repr(m))
        if m not in out:
            out.append(m)
    if not out:
        raise InputError("methods", "at least one method", "an empty list")
    return tuple(out)


def _blank(x: NDArray[Any], valid: B) -> NDArray[Any]:
    """``x`` with NaN where not ``valid``, in place: ``x`` is an array no other column holds."""
    if not valid.all():
        x[~valid] = _NAN
    return x


def _mode_columns(pair: Pair, inv_ts: F64, arena: F64) -> Columns:
    """SPEC section 3: the dimensional quantities of a root pair (``inv_ts`` is 2 V0 / b).

    The float columns are rows of ``arena``, (len(FLOAT_FIELDS), N): one allocation large
    enough for huge pages, where a dozen fresh columns would each fault their pages in. Takes
    over ``pair``'s root arrays: they are blanked in place.
    """
    ok, osc = pair.ok, pair.oscillatory
    sigma, wd, wn, zeta, period, half, double = arena
    # lambda V0 / (b/2) part by part: the same values as the complex product, without the cast
    # of inv_ts to complex and the products with its zero imaginary part.
    ls = np.empty_like(pair.lam)
    np.multiply(pair.lam.real, inv_ts, out=ls.real)
    np.multiply(pair.lam.imag, inv_ts, out=ls.imag)
    np.negative(ls.real, out=sigma)
    np.copyto(wd, ls.imag)
    np.abs(ls, out=wn)  # of a conjugate pair
    np.divide(sigma, wn, out=zeta)
    has_wn = ok & (wn > 0.0)
    real = ok & ~osc
    if real.any():  # two real roots: omega_n = sqrt(l1 l2) where their product is positive
        idx = np.flatnonzero(real)
        l1, l2 = ls[idx], pair.lam2[idx] * inv_ts[idx]
        prod = (l1 * l2).real
        wn[idx] = np.sqrt(np.abs(prod))
        zeta[idx] = -0.5 * (l1.real + l2.real) / wn[idx]
        has_wn[idx] &= (prod > 0.0) & (wn[idx] > 0.0)
    np.divide(2.0 * np.pi, wd, out=period)
    np.divide(_LN2, sigma, out=half)
    np.negative(half, out=double)
    return {
        "evaluable": ok,
        "oscillatory": osc,
        "eigenvalue": _blank(pair.lam, ok),
        "other_root": _blank(pair.lam2, ok),
        "eigenvalue_per_s": _blank(ls, ok),
        "damping_rate_per_s": _blank(sigma, ok),
        "damped_frequency_rad_s": _blank(wd, osc),
        "natural_frequency_rad_s": _blank(wn, has_wn),
        "damping_ratio": _blank(zeta, has_wn),
        "period_s": _blank(period, osc & (wd > 0.0)),
        "time_to_half_s": _blank(half, ok & (sigma > 0.0)),
        "time_to_double_s": _blank(double, ok & (sigma < 0.0)),
    }


def _errors(approx: Columns, exact: Columns, scale: tuple[F64, F64, F64], arena: F64) -> Columns:
    """Relative errors against exact: |d lambda| / |lambda|, and signed for sigma and omega_d,
    into the rows of ``arena`` (3, N).

    ``scale`` holds |lambda|, |sigma| and |omega_d| of exact, shared by the approximations.
    """
    abs_e, abs_es, abs_ew = scale
    e_lam, e_sigma, e_wd = arena
    np.abs(approx["eigenvalue"] - exact["eigenvalue"], out=e_lam)
    e_lam /= abs_e
    np.subtract(approx["damping_rate_per_s"], exact["damping_rate_per_s"], out=e_sigma)
    e_sigma /= abs_es
    np.subtract(approx["damped_frequency_rad_s"], exact["damped_frequency_rad_s"], out=e_wd)
    e_wd /= abs_ew
    return dict(zip(ERROR_FIELDS, (e_lam, e_sigma, e_wd), strict=True))


def _other_modes(sol: _exact.ExactSolution, ts: F64, inv_ts: F64) -> Columns:
    # A mode is reported whole or not at all: never a complex with a null part.
    coupled = sol.coupled
    any_coupled = bool(coupled.any())
    ok = sol.dutch.ok.copy()
    per_s = {}
    for name, root in (("roll", sol.roll), ("spiral", sol.spiral)):
        per_s[name] = rs = root.real / ts
        ok &= np.isfinite(rs)
        if any_coupled:
            ok &= np.isfinite(root.imag / ts)
    single = ok & ~coupled
    out: Columns = {"ok": ok, "coupled": coupled & ok}
    # Each mode's four other columns are rows of one arena (see _mode_columns).
    arena = np.empty((8, coupled.shape[0]))
    for (name, root), (lam, t, half, double) in zip(
        (("roll", sol.roll), ("spiral", sol.spiral)), (arena[:4], arena[4:]), strict=True
    ):
        rs = per_s[name]
        decays = single & (rs < 0.0)
        np.divide(-1.0, rs, out=t)
        np.multiply(_LN2, t, out=half)
        np.negative(half, out=double)
        np.copyto(lam, root.real)
        out[f"{name}_eigenvalue"] = _blank(lam, single)
        out[f"{name}_eigenvalue_per_s"] = rs
        out[f"{name}_time_constant_s"] = _blank(t, decays)
        out[f"{name}_time_to_half_s"] = half
        out[f"{name}_time_to_double_s"] = _blank(double, single & (rs > 0.0))
        _blank(half, decays)
        _blank(rs, single)
    if any_coupled:
        c = out["coupled"]
        pair = Pair(lam=sol.roll.copy(), lam2=sol.spiral.copy(), oscillatory=c, ok=c)
        coupled_cols = _mode_columns(pair, inv_ts, np.empty((len(FLOAT_FIELDS), c.shape[0])))
    else:  # read-only placeholders, which take no memory
        nan_c = np.broadcast_to(np.complex128(complex(_NAN, _NAN)), coupled.shape)
        nan_f = np.broadcast_to(np.float64(_NAN), coupled.shape)
        coupled_cols = {"eigenvalue": nan_c, "eigenvalue_per_s": nan_c}
        coupled_cols.update(dict.fromkeys(FLOAT_FIELDS, nan_f))
    for key in ("eigenvalue", "eigenvalue_per_s", *FLOAT_FIELDS):
        out[f"roll_spiral_{key}"] = coupled_cols[key]
    return out


def _estimate(e_imp: Pair, e_trad: Pair) -> Pair:
    """The Newton seed: the improved root where it exists and oscillates, else the traditional."""
    pick = e_imp.ok & e_imp.oscillatory
    if pick.all():
        return e_imp
    return Pair(
        lam=np.where(pick, e_imp.lam, e_trad.lam),
        lam2=np.where(pick, e_imp.lam2, e_trad.lam2),
        oscillatory=np.where(pick, True, e_trad.oscillatory),
        ok=np.where(pick, True, e_trad.ok),
    )


def _solve_chunk(
    r: Ratios, chosen: tuple[str, ...], vectors: dict[str, C128]
) -> tuple[dict[str, Columns], Columns | None, dict[str, dict[str, B]]]:
    """The chunk's primary columns; each method's normalized eigenvectors are written into
    ``vectors[m]``, its (6, chunk) slice of the output, rather than gathered afterwards."""
    n = r.ts.shape[0]
    abs_lp = np.abs(r.lp)
    out: dict[str, Columns] = {}
    warnings: dict[str, dict[str, B]] = {code: {} for code in WARNING_CODES}
    trad = _traditional.roots(r)
    imp, comp = _improved.roots(r)
    solutions: dict[str, _exact.ExactSolution] = {}
    for m in chosen:
        mag: F64
        if m in ("exact", "full"):
            if m == "exact":
                rr, estimate = eq1(r), _estimate(imp, trad)
            else:
                rr = primed(r)
                estimate = _estimate(_improved.roots(rr)[0], _traditional.roots(rr))
            sol = _exact.solve(rr, estimate)
            solutions[m] = sol
            pair = sol.dutch
            mag = np.empty((len(STATES), n))
            v, vok = closed_form_eigenvector(rr, pair.lam, mag)
            v, vok = finish_eigenvectors(rr, pair.lam, v, vok, pair.ok, mag)
            within = np.ones(n, dtype=bool)
            warnings["roll_spiral_coupled"][m] = sol.coupled
        elif m == "traditional":
            pair = trad
            mag = np.empty((len(STATES), n))
            v, vok = _traditional.eigenvector(r, pair.lam, mag)
            vok &= pair.ok
            within = abs_lp >= _traditional.VALIDITY_LIMIT
            warnings["traditional_outside_validity"][m] = ~within
        else:
            pair = imp
            mag = np.empty((len(STATES), n))
            v, vok = _improved.eigenvector(r, pair.lam, mag)
            vok &= pair.ok
            within = abs_lp >= _improved.VALIDITY_LIMIT
            warnings["improved_outside_validity"][m] = ~within
        # Only what needs the chunk's intermediates; the dimensional quantities, which follow
        # from these elementwise, are formed once on the whole batch (``solve``).
        cols: Columns = {
            "lam": pair.lam,
            "lam2": pair.lam2,
            "oscillatory": pair.oscillatory,
            "evaluable": pair.ok,
            "within_validity": within,
        }
        # |phi / beta| from the moduli before normalization (which scales both alike, and uses
        # the moduli up); where normalization gives no vector (a column of NaN), no ratio.
        ratio = _blank(np.divide(mag[4], mag[0]), mag[0] > 0.0)
        normalize_eigenvectors(v, vok, out=vectors[m], mag=mag)
        cols["phi_beta_ratio"] = _blank(ratio, pair.ok & np.isfinite(vectors[m][0].real))
        if m == "improved":
            values = (comp.R_Ds, comp.R_Dc, comp.R_Dp, comp.yaw, comp.coupling, comp.phase)
            for key, value in zip(COMPONENT_FIELDS, values, strict=True):
                # The chunk's own arrays, which nothing else reads: blanked in place.
                cols[key] = _blank(value, pair.ok)
        warnings["not_evaluable"][m] = ~pair.ok
        warnings["non_oscillatory"][m] = pair.ok & ~pair.oscillatory
        warnings["divergent"][m] = pair.ok & (pair.lam.real > 0.0)
        warnings["eigenvector_unavailable"][m] = pair.ok & ~vok
        out[m] = cols
    source = next((m for m in ("exact", "full") if m in solutions), None)
    other = None
    if source:
        sol = solutions[source]
        other = {"ok": sol.dutch.ok, "coupled": sol.coupled, "roll": sol.roll, "spiral": sol.spiral}
    return out, other, warnings


def _finish(
    primary: dict[str, Columns], other: Columns | None, ts: F64
) -> tuple[dict[str, Columns], Columns | None]:
    """The mode-result columns of every method from the gathered primary ones."""
    out: dict[str, Columns] = {}
    inv_ts = 1.0 / ts
    arenas: dict[str, F64] = {}
    for m, p in primary.items():
        # The method's float columns: its mode quantities and its errors.
        rows = len(FLOAT_FIELDS) + (len(ERROR_FIELDS) if m in APPROXIMATIONS else 0)
        arenas[m] = arena = np.empty((rows, ts.shape[0]))
        pair = Pair(lam=p["lam"], lam2=p["lam2"], oscillatory=p["oscillatory"], ok=p["evaluable"])
        cols = _mode_columns(pair, inv_ts, arena[: len(FLOAT_FIELDS)])
        cols["eigenvector"] = p["eigenvector"]
        cols["phi_beta_ratio"] = p["phi_beta_ratio"]
        cols["within_validity"] = p["within_validity"]
        for key in COMPONENT_FIELDS:
            if key in p:
                cols[key] = p[key]
        out[m] = cols
    if "exact" in out and any(m in out for m in APPROXIMATIONS):
        ex = out["exact"]
        scale = (
            np.abs(ex["eigenvalue"]),
            np.abs(ex["damping_rate_per_s"]),
            np.abs(ex["damped_frequency_rad_s"]),
        )
        for m in APPROXIMATIONS:
            if m in out:
                out[m].update(_errors(out[m], ex, scale, arenas[m][len(FLOAT_FIELDS) :]))
    if other is None:
        return out, None
    sol = _exact.ExactSolution(
        dutch=Pair(lam=other["roll"], lam2=other["roll"], oscillatory=other["ok"], ok=other["ok"]),
        roll=other["roll"],
        spiral=other["spiral"],
        coupled=other["coupled"],
        lapack=other["ok"],
    )
    return out, _other_modes(sol, ts, inv_ts)


def _sub(r: Ratios, a: int, b: int) -> Ratios:
    return Ratios(*(getattr(r, f)[a:b] for f in Ratios.__slots__))


class _Gather:
    """Full-length outputs filled chunk by chunk, along the aircraft axis (the last one).

    Copying each chunk's columns out at once (rather than keeping every chunk and joining them
    at the end) lets the allocator reuse the chunk's memory for the next: an order of magnitude
    fewer fresh pages, which was a third of the kernel's time.
    """

    def __init__(self, n: int) -> None:
        self.n = n
        self.out: dict[str, NDArray[Any]] | None = None

    def put(self, cols: dict[str, NDArray[Any]], a: int) -> None:
        if self.out is None:
            if not cols or self.n == next(iter(cols.values())).shape[-1]:
                self.out = cols
                return
            self.out = {k: np.empty((*v.shape[:-1], self.n), v.dtype) for k, v in cols.items()}
        for k, v in cols.items():
            self.out[k][..., a : a + v.shape[-1]] = v


def solve(inp: Inputs, chosen: tuple[str, ...], ratios: Ratios | None = None) -> Solution:
    """Evaluate ``chosen`` methods for the checked inputs ``inp``.

    Examples
    --------
    >>> import numpy as np
    >>> from drcore import examples
    >>> from drcore.aircraft import Aircraft
    >>> from drcore.api import inputs_of
    >>> sol = solve(inputs_of([Aircraft.from_dict(examples()["jet-transport"])]), ("exact",))
    >>> np.round(sol.methods["exact"]["eigenvalue"], 5)
    array([-0.00963+0.11127j])
    """
    r = compute_ratios(inp) if ratios is None else ratios
    n = inp.n
    methods = {m: _Gather(n) for m in chosen}
    vectors = {m: np.empty((len(STATES), n), dtype=np.complex128) for m in chosen}
    other = _Gather(n)
    flags = {code: _Gather(n) for code in WARNING_CODES}
    with np.errstate(all="ignore"):
        for a in range(0, n, CHUNK):
            b = min(a + CHUNK, n)
            views = {m: vec[:, a:b] for m, vec in vectors.items()}
            chunk, chunk_other, chunk_warnings = _solve_chunk(_sub(r, a, b), chosen, views)
            for m, cols in chunk.items():
                methods[m].put(cols, a)
            if chunk_other is not None:
                other.put(chunk_other, a)
            for code, per_method in chunk_warnings.items():
                flags[code].put(per_method, a)
            del chunk, chunk_other, chunk_warnings
        primary = {m: {**(g.out or {}), "eigenvector": vectors[m]} for m, g in methods.items()}
        full, other_modes = _finish(primary, other.out, r.ts)
    warnings: dict[str, dict[str, B]] = {}
    for code, gathered in flags.items():
        per_method = {m: w for m, w in (gathered.out or {}).items() if w.any()}
        if per_method:
            warnings[code] = per_method
    source = next((m for m in ("exact", "full") if m in chosen), None)
    return Solution(
        n=n,
        ratios=r,
        methods=full,
        other_modes=other_modes,
        other_modes_source=source,
        warnings=warnings,
    )


def _masked(x: NDArray[Any]) -> np.ma.MaskedArray[Any, Any]:
    """NaN to a mask over zeros, in place: the solution's columns are not used again."""
    missing = ~np.isfinite(x)
    if missing.any():
        np.copyto(x, 0, where=missing)
    return np.ma.MaskedArray(x, mask=missing)


def masked_columns(sol: Solution) -> dict[str, dict[str, NDArray[Any]]]:
    """The public column form: NaN becomes a mask over zeros, warnings become ``warn_<code>``.

    Consumes ``sol``: its arrays become those of the answer.
    """
    out: dict[str, dict[str, NDArray[Any]]] = {}
    for m, cols in sol.methods.items():
        res: dict[str, NDArray[Any]] = {}
        for key, value in cols.items():
            if key == "eigenvector":
                # normalize_eigenvectors leaves a column all finite or all NaN: one test serves
                # the six components.
                missing = ~np.isfinite(value[0].real)
                gaps = bool(missing.any())
                for i, s in enumerate(STATES):
                    if gaps:
                        np.copyto(value[i], 0, where=missing)
                    res[f"eigenvector_{s}"] = np.ma.MaskedArray(value[i], mask=missing.copy())
            elif value.dtype == np.bool_:
                res[key] = value
            else:
                res[key] = _masked(value)
        for code, per_method in sol.warnings.items():
            if m in per_method:
                res[f"warn_{code}"] = per_method[m]
        out[m] = res
    return out
