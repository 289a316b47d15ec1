"""The scalar fast path (drcore.scalar) against the kernel: the same report, field by field, for
every aircraft it takes; the kernel's own answer for every aircraft it hands over; the same
errors for bad input."""

from __future__ import annotations

import math
from collections import Counter
from collections.abc import Iterable, Mapping
from typing import Any

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings

import drcore
from drcore import Aircraft, InputError, api, scalar
from drcore.api import evaluate_batch
from drcore.modes import closed_form_eigenvector
from drcore.ratios import Ratios

from .reference import random_columns, row, with_derivs
from .test_exact import COUPLED
from .test_properties import anything_finite, realistic

METHODS = ("exact", "traditional", "improved", "full")
EIGENVALUE_KEYS = frozenset(("eigenvalue", "eigenvalue_per_s", "roots"))


def kernel(ac: Aircraft | Mapping[str, Any], methods: Iterable[str] | str = METHODS) -> Any:
    """What drcore.evaluate gave before the fast path: one aircraft through the kernel."""
    one = ac if isinstance(ac, Aircraft) else Aircraft.from_dict(ac)
    return evaluate_batch([one], methods)[0]


def _close(a: float, b: float, rel: float, abs_: float = 1e-15) -> bool:
    return abs(a - b) <= max(rel * abs(b), abs_)


def assert_same(fast: Any, ref: Any, path: str = "", eigen: bool = False) -> None:
    """Same keys in the same order, same types, None where None; floats to rtol 1e-12 (abs
    1e-15), eigenvalues to 1e-10 relative, eigenvector components as below."""
    if isinstance(ref, dict):
        assert isinstance(fast, dict), path
        assert list(fast) == list(ref), path
        if path.endswith("eigenvector"):
            for s in ref:
                _assert_component(fast[s], ref[s], f"{path}.{s}")
            return
        for k in ref:
            assert_same(fast[k], ref[k], f"{path}.{k}", eigen or k in EIGENVALUE_KEYS)
    elif isinstance(ref, list):
        assert isinstance(fast, list) and len(fast) == len(ref), path
        for i, (x, y) in enumerate(zip(fast, ref, strict=True)):
            assert_same(x, y, f"{path}[{i}]", eigen)
    elif isinstance(ref, float):
        assert type(fast) is float, path
        assert _close(fast, ref, 1e-10 if eigen else 1e-12), (path, fast, ref)
    else:
        assert type(fast) is type(ref) and fast == ref, (path, fast, ref)


def _assert_component(fast: dict[str, float], ref: dict[str, float], path: str) -> None:
    """One eigenvector component: as a complex number, |dz| <= 1e-12 |z| + 1e-15.

    Not re and im to rtol 1e-12 each: a component nearly in phase with the reference component
    has a small part that is a difference of products, and NumPy's complex multiply (fused, in
    SIMD) and Python's round it differently, some 1e-14 of |z|. The phase then agrees to
    that fraction of a radian, and exactly (signed zeros and all) for an exactly zero component.
    """
    assert list(fast) == list(ref), path
    z, w = complex(fast["re"], fast["im"]), complex(ref["re"], ref["im"])
    size = abs(w)
    assert abs(z - w) <= 1e-12 * size + 1e-15, (path, z, w)
    assert _close(fast["magnitude"], ref["magnitude"], 1e-12), (path, fast, ref)
    if size == 0.0:
        assert fast == ref, (path, fast, ref)
    else:
        tol = math.degrees(1e-12 + 1e-15 / size)
        assert abs(fast["phase_deg"] - ref["phase_deg"]) <= tol, (path, fast, ref)


def check(ac: Any, methods: Iterable[str] | str = METHODS) -> str | None:
    """The fast path's report equals the kernel's, or it delegated and drcore.evaluate gives the
    kernel's exactly; returns the reason for delegating (None when it did not)."""
    ref = kernel(ac, methods)
    fast = scalar.attempt(ac, methods)
    got = drcore.evaluate(ac, methods)
    if fast.report is None:
        assert fast.reason
        assert got == ref
    else:
        assert fast.reason is None
        assert_same(fast.report, ref)
        assert_same(got, ref)
    return fast.reason


# --- the paper's aircraft, realistic ones, and a wide fleet ---------------------------------


@pytest.mark.parametrize("case", ["jet-transport", "light-airplane"])
@pytest.mark.parametrize("methods", [METHODS, drcore.DEFAULT_METHODS, ("improved",), ("full",),
                                     ("traditional", "exact"), "exact"])  # fmt: skip
def test_the_paper_aircraft_take_the_fast_path(case: str, methods: Any) -> None:
    assert check(drcore.examples()[case], methods) is None


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(ac=realistic())
def test_realistic_aircraft_equal_the_kernel(ac: dict[str, Any]) -> None:
    # A realistic aircraft is valid input (its ixz a NumPy float): never refused for it.
    assert check(ac) != "input"
    assert check(ac, drcore.DEFAULT_METHODS) != "input"


@pytest.mark.parametrize("ixz", [False, True])
def test_a_wide_fleet_equals_the_kernel(ixz: bool) -> None:
    cols = random_columns(1500, seed=51, ixz=ixz)
    reasons = Counter(check(row(cols, i)) for i in range(1500))
    # Most take the fast path; the fleet reaches the usual reasons to delegate.
    assert reasons[None] > 600, reasons
    assert reasons["exact: Newton not converged"] > 0
    assert reasons["improved pair"] > 0


@pytest.mark.parametrize("cl_beta", [-5e-324, -1e-310, 1e-320])
def test_a_vanishing_spiral_root_equals_the_kernel(cl_beta: float) -> None:
    """Times to half or double that overflow are None, as the kernel has them."""
    light = drcore.examples()["light-airplane"]
    assert check(with_derivs(light, Cl_beta=cl_beta, Cl_rbar=0.0)) is None


def test_ratios_and_roots_are_the_kernels_to_the_bit() -> None:
    """Same ratios and the same real arithmetic for the roots: every threshold the kernel tests
    (convergence, oscillation, validity, sign of damping) is decided the same way."""
    cols = random_columns(1000, seed=52, ixz=True)
    keys = ("eigenvalue", "eigenvalue_per_s", "damping_rate_per_s", "damped_frequency_rad_s",
            "period_s", "time_to_half_s", "time_to_double_s", "within_validity")  # fmt: skip
    fast_rows = 0
    for i in range(1000):
        ac = row(cols, i)
        fast = scalar.attempt(ac, METHODS).report
        if fast is None:
            continue
        fast_rows += 1
        ref = kernel(ac)
        assert fast["ratios"] == ref["ratios"] and fast["time_scale_s"] == ref["time_scale_s"]
        for m in METHODS:
            for key in keys:
                assert fast["methods"][m][key] == ref["methods"][m][key], (i, m, key)
        assert fast["other_modes"] == ref["other_modes"]
        assert fast["warnings"] == ref["warnings"]
    assert fast_rows > 400


# --- what it hands to the kernel ------------------------------------------------------------

JET = drcore.examples()["jet-transport"]
LIGHT = drcore.examples()["light-airplane"]
# From random_columns(5000, seed=11) row 2664 and seed=10 row 276.
COUPLED_AFTER_NEWTON = {
    "units": "imperial", "wing_area": 200.6800318431286, "span": 28.972516170694277,
    "weight": 2381.7289507336764, "ixx": 1814.5587737592552, "izz": 3153.986421808338,
    "airspeed": 189.9468376336728, "density": 0.0017757599895453812,
    "derivatives": {
        "CY_beta": -0.9751078391639467, "CY_pbar": 0.0, "CY_rbar": 0.11676588609349492,
        "Cl_beta": -0.23727161431061117, "Cl_pbar": -0.1052844612219157,
        "Cl_rbar": 0.05563885626658811, "Cn_beta": 0.2827947583541141,
        "Cn_pbar": 0.04023981975878513, "Cn_rbar": -0.39235701211449575,
    },
}  # fmt: skip
REAL_AFTER_NEWTON = {
    "units": "imperial", "wing_area": 315.8924480790514, "span": 42.82465397143447,
    "weight": 1821.1525577924717, "ixx": 1514.9521839571637, "izz": 1969.5248330853442,
    "airspeed": 117.61293161046517, "density": 0.004642831632845587,
    "derivatives": {
        "CY_beta": -0.9060711680406768, "CY_pbar": 0.0, "CY_rbar": 0.4716635209777296,
        "Cl_beta": -0.34503703968060956, "Cl_pbar": -0.5163422346381328,
        "Cl_rbar": 0.3480945992935279, "Cn_beta": 0.21017037936978655,
        "Cn_pbar": -0.03263145719852632, "Cn_rbar": -0.37007534947021226,
    },
}  # fmt: skip

# Low roll damping: the seed is poor and NEWTON_STEPS + EXTRA_STEPS do not converge.
NOT_CONVERGED = {
    "units": "imperial", "wing_area": 3970.3645175545653, "span": 104.70386443103082,
    "weight": 202519.26931324942, "ixx": 136371.00641091718, "izz": 3560803.97848469,
    "airspeed": 757.5541184671404, "density": 0.0004735180483107961,
    "derivatives": {
        "CY_beta": -0.46928092360989204, "CY_pbar": 0.0, "CY_rbar": 0.3779070595754773,
        "Cl_beta": -0.3405364104666999, "Cl_pbar": -0.034453320617305695,
        "Cl_rbar": 0.049731214395259696, "Cn_beta": 0.10653150232138194,
        "Cn_pbar": -0.043487521294685264, "Cn_rbar": -0.1543432219743036,
    },
}  # fmt: skip

DELEGATED = {
    "Newton does not converge (low roll damping)": (
        NOT_CONVERGED, METHODS, "exact: Newton not converged"),
    "coupled roll-spiral, low roll damping": (
        with_derivs(LIGHT, **COUPLED), METHODS, "exact: roll and spiral coupled"),
    "roll and spiral coupled after Newton": (
        COUPLED_AFTER_NEWTON, METHODS, "exact: roll and spiral coupled"),
    "exact Dutch roll two real roots": (
        REAL_AFTER_NEWTON, ("exact",), "exact: Dutch-roll roots real"),
    "improved pair not oscillatory": (
        with_derivs(JET, Cn_beta=-0.05), ("improved",), "improved pair"),
    "exact seed not oscillatory": (with_derivs(JET, Cn_beta=-0.05), ("exact",), "improved pair"),
    "full seed not oscillatory": (with_derivs(JET, Cn_beta=-0.05), ("full",), "improved pair"),
    "traditional pair not oscillatory": (
        with_derivs(JET, Cn_beta=-0.05), ("traditional",), "traditional pair"),
    "improved not evaluable": (with_derivs(JET, Cl_pbar=0.0), METHODS, "improved not evaluable"),
    "all derivatives zero": (
        with_derivs(JET, **dict.fromkeys(JET["derivatives"], 0.0)), METHODS,
        "improved not evaluable"),
    "ratios overflow": ({**JET, "span": 1e120}, METHODS, "input"),
}  # fmt: skip


@pytest.mark.parametrize(("ac", "methods", "reason"), DELEGATED.values(), ids=list(DELEGATED))
def test_unusual_aircraft_go_to_the_kernel(ac: Any, methods: Any, reason: str) -> None:
    fast = scalar.attempt(ac, methods)
    assert fast.report is None and fast.reason == reason
    if reason == "input":
        with pytest.raises(InputError) as info:
            kernel(ac, methods)
        with pytest.raises(InputError) as mine:
            drcore.evaluate(ac, methods)
        assert str(mine.value) == str(info.value)
    else:
        assert drcore.evaluate(ac, methods) == kernel(ac, methods)


def test_the_delegated_cases_are_what_the_kernel_says_they_are() -> None:
    rep = kernel(COUPLED_AFTER_NEWTON)
    assert rep["other_modes"]["roll_spiral"] is not None
    assert "roll_spiral_coupled" in [w["code"] for w in rep["warnings"]]
    assert kernel(REAL_AFTER_NEWTON, ["exact"])["methods"]["exact"]["oscillatory"] is False
    assert kernel(with_derivs(JET, Cn_beta=-0.05))["methods"]["improved"]["oscillatory"] is False
    assert kernel(with_derivs(JET, Cl_pbar=0.0))["methods"]["improved"]["evaluable"] is False


def test_a_failing_closed_form_eigenvector_goes_to_the_kernel(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setattr(scalar, "SINGULAR_D", math.inf)
    fast = scalar.attempt(JET, METHODS)
    assert fast.report is None and fast.reason == "closed-form eigenvector"
    assert drcore.evaluate(JET, METHODS) == kernel(JET)


def test_the_overflow_range_is_the_kernels() -> None:
    assert scalar._OVERFLOW == api._RANGE


def test_the_closed_form_threshold_is_the_kernels() -> None:
    """Roots approaching an eigenvalue of the roll-yaw block, where D = 0: the fast path refuses
    Eqs. 12-13 exactly where modes.closed_form_eigenvector does."""
    base = (-0.5, 0.0, 0.1, 0.01, -0.2, -3.0, 0.4, 0.5, -0.05, -0.3, 0.07, 0.0, 0.0)
    lp, lr, np_, nr = base[5], base[6], base[8], base[9]
    mean, det = 0.5 * (lp + nr), lp * nr - lr * np_
    block = mean + math.sqrt(mean * mean - det)  # a root of (lp - x)(nr - x) = lr np
    r = Ratios(*(np.full(1, x) for x in base))
    for eps in (0.0, 1e-16, 1e-14, 1e-13, 1e-12, 1e-11, 1e-10, 1e-6):
        for lam in (complex(block + eps * abs(block), 0.0), complex(block, eps * abs(block))):
            _, ok = closed_form_eigenvector(r, np.array([lam]))
            try:
                scalar._closed_form(base, lam)
                refused = False
            except scalar._Delegate:
                refused = True
            assert refused is not bool(ok[0]), (eps, lam)


def test_tied_components_and_phases_at_the_cut_go_to_the_kernel() -> None:
    with pytest.raises(scalar._Delegate, match="tied"):
        scalar._eigenvector([1.0 + 0j, 1j, 0.5 + 0j, 0j, 0j, 0j])
    with pytest.raises(scalar._Delegate, match="cut"):
        scalar._eigenvector([1.0 + 0j, -0.5 + 1e-14j, 0.5 + 0.5j, 0j, 0.1j, 0j])
    with pytest.raises(scalar._Delegate, match="overflows"):
        scalar._eigenvector([1.0 + 0j, 0j, -1.2e111 + 0j, -4e114 + 0j, 0j, 7e112 + 0j])
    vec, _ = scalar._eigenvector([1.0 + 0j, -0.5 + 1e-6j, 0.5 + 0.5j, 0j, 0.1j, 0j])
    assert vec["pbar"]["phase_deg"] > 179.9


@settings(max_examples=300, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(ac=anything_finite())
def test_any_finite_input_gives_the_kernels_answer_or_error(ac: dict[str, Any]) -> None:
    try:
        ref = kernel(ac)
    except InputError as exc:
        with pytest.raises(InputError) as info:
            drcore.evaluate(ac, METHODS)
        assert str(info.value) == str(exc) and info.value.param == exc.param
        assert scalar.attempt(ac, METHODS).report is None
        return
    fast = scalar.attempt(ac, METHODS)
    if fast.report is None:
        assert drcore.evaluate(ac, METHODS) == ref
    else:
        assert_same(fast.report, ref)


# --- input: the same answers and the same errors --------------------------------------------


def _jet(**over: Any) -> dict[str, Any]:
    ac = drcore.examples()["jet-transport"]
    ac.update(over)
    return {k: v for k, v in ac.items() if v is not None}


FT, SLUG = 0.3048, 14.593903
VALID_VARIANTS = {
    "integers": _jet(span=120, weight=126000, ixx=115000, izz=4070000),
    "mass": _jet(weight=None, mass=126000.0 / 32.174),
    "altitude (ft)": _jet(density=None, altitude=35000.0),
    "altitude (m), SI": {
        "units": "si", "wing_area": 2000.0 * FT**2, "span": 120.0 * FT,
        "mass": 126000.0 / 32.174 * SLUG, "ixx": 115000.0 * SLUG * FT**2,
        "izz": 4070000.0 * SLUG * FT**2, "airspeed": 778.5 * FT, "altitude": 35000.0 * FT,
        "derivatives": JET["derivatives"],
    },
    "gravity given": _jet(gravity=32.2),
    "ixz given": _jet(ixz=2.0e4),
    "ixz None": {**_jet(), "ixz": None, "gravity": None, "mass": None, "altitude": None},
    "no name": {k: v for k, v in _jet().items() if k != "name"},
    "name None": {**_jet(), "name": None},
    "no CY_pbar": {**_jet(), "derivatives": {k: v for k, v in JET["derivatives"].items()
                                             if k != "CY_pbar"}},
    "CY_pbar given": with_derivs(JET, CY_pbar=0.1),
    "CY_pbar None": with_derivs(JET, CY_pbar=None),  # type: ignore[arg-type]
    "a methods key": {**_jet(), "methods": ["full"]},
    "numpy floats": _jet(span=np.float64(120.0), ixx=np.float64(115000.0)),
    "numpy float32": _jet(ixx=np.float32(115000.0)),
    "a float subclass name": {**_jet(), "name": type("Name", (str,), {})("jet")},
    "huge integer": _jet(ixx=2**60),
}  # fmt: skip
FAST = {"numpy floats", "integers", "mass", "altitude (ft)", "altitude (m), SI",
        "gravity given", "ixz given", "ixz None", "no name", "name None", "no CY_pbar",
        "CY_pbar given", "CY_pbar None", "a methods key"}  # fmt: skip


@pytest.mark.parametrize("name", list(VALID_VARIANTS))
def test_valid_variants_give_the_kernels_report(name: str) -> None:
    ac = VALID_VARIANTS[name]
    assert (check(ac) is None) is (name in FAST)
    assert check(Aircraft.from_dict(ac)) is None or name not in FAST


def test_an_aircraft_object_takes_the_fast_path() -> None:
    ac = Aircraft.from_dict(JET)
    assert scalar.attempt(ac, METHODS).reason is None
    assert_same(drcore.evaluate(ac, METHODS), kernel(ac))
    assert drcore.evaluate(ac)["name"] == JET["name"]


BAD = {
    "span 0": _jet(span=0.0),
    "negative area": _jet(wing_area=-3.0),
    "nan": _jet(ixx=float("nan")),
    "inf": _jet(airspeed=float("inf")),
    "string": _jet(izz="big"),
    "bool": _jet(ixx=True),
    "both weight and mass": _jet(mass=3900.0),
    "neither weight nor mass": _jet(weight=None),
    "both density and altitude": _jet(altitude=1000.0),
    "neither density nor altitude": _jet(density=None),
    "altitude out of range": _jet(density=None, altitude=400000.0),
    "units": _jet(units="metric"),
    "no units": {k: v for k, v in _jet().items() if k != "units"},
    "ixz too large": _jet(ixz=1e7),
    "gravity negative": _jet(gravity=-9.0),
    "unknown field": _jet(colour="red"),
    "name not a string": _jet(name=5),
    "derivative at top level": _jet(Cl_pbar=-0.3),
    "derivatives not an object": _jet(derivatives=[1.0]),
    "no derivatives": {k: v for k, v in _jet().items() if k != "derivatives"},
    "missing derivative": {**_jet(), "derivatives": {k: v for k, v in JET["derivatives"].items()
                                                     if k != "Cn_beta"}},
    "unknown derivative": with_derivs(JET, Cn_gamma=0.1),
    "derivative None": with_derivs(JET, Cl_beta=None),  # type: ignore[arg-type]
    "derivative a list": with_derivs(JET, Cl_beta=[0.1]),  # type: ignore[arg-type]
    "span a list": _jet(span=[120.0]),
    "span a huge integer": _jet(span=10**400),
    "weight overflowing the mass": _jet(weight=1e308, gravity=1e-10),
    "ratios overflow": _jet(span=1e120),
    "not a mapping": "jet",  # type: ignore[dict-item]
}  # fmt: skip


@pytest.mark.parametrize("name", list(BAD))
def test_bad_input_raises_the_kernels_error(name: str) -> None:
    ac = BAD[name]
    try:
        kernel(ac)
    except Exception as exc:  # whatever the kernel path raised
        expected: Exception = exc
    else:
        pytest.fail("the kernel path accepted it")
    with pytest.raises(type(expected)) as info:
        drcore.evaluate(ac, METHODS)
    assert str(info.value) == str(expected)
    assert scalar.attempt(ac, METHODS).report is None


def test_methods_are_checked_as_before() -> None:
    for bad in (["exact", "magic"], [], [3]):
        with pytest.raises(InputError) as expected:
            kernel(JET, bad)
        with pytest.raises(InputError) as got:
            drcore.evaluate(JET, bad)
        assert str(got.value) == str(expected.value)
    # A bad aircraft is reported before bad methods, as before.
    with pytest.raises(InputError, match="'span'"):
        drcore.evaluate(_jet(span=-1.0), ["magic"])
    # An iterator of methods is read once, whichever path answers.
    assert_same(
        drcore.evaluate(JET, iter(["exact", "improved"])), kernel(JET, ["exact", "improved"])
    )
    unstable = with_derivs(JET, Cn_beta=-0.05)
    assert drcore.evaluate(unstable, iter(["traditional"])) == kernel(unstable, ["traditional"])
