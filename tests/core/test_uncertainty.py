"""drcore.uncertainty: P(Level) by Monte Carlo, against independent computations (a fine sweep
of the kernel for a Level boundary, scipy's Wilson interval, numpy's sample moments, the
gradients' first-order variance)."""

from __future__ import annotations

import importlib
import math
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy import stats

import drcore

# The module, not the function drcore.uncertainty that shares its name.
mc = importlib.import_module("drcore.uncertainty")

HQ = {"class": "III", "category": "B"}
DOCS = Path(__file__).resolve().parents[2] / "docs" / "uncertainty.md"


def _columns(aircraft: dict[str, Any]) -> dict[str, Any]:
    cols = {k: v for k, v in aircraft.items() if k not in ("name", "units", "derivatives")}
    cols.update(aircraft["derivatives"])
    return cols


def _walk(value: Any) -> list[float]:
    """Every float of an answer."""
    if isinstance(value, dict):
        return [x for v in value.values() for x in _walk(v)]
    if isinstance(value, list | tuple):
        return [x for v in value for x in _walk(v)]
    return [value] if isinstance(value, float) else []


def _fraction_level(jet: dict[str, Any], name: str, lo: float, hi: float, level: int) -> float:
    """The fraction of [lo, hi] where the exact Dutch roll meets ``level``: a sweep of 200,001
    points by evaluate_columns (the Level is monotonic in the input here)."""
    cols = _columns(jet)
    cols[name] = np.linspace(lo, hi, 200_001)
    res = drcore.evaluate_columns(cols, "imperial", ["exact"], handling_qualities=HQ,
                                  fields=["hq_level"])  # fmt: skip
    return float(np.mean(res["exact"]["hq_level"].filled(0) == level))


@pytest.mark.parametrize(
    ("name", "lo", "hi"),
    [("Cn_rbar", -0.4, -0.1), ("Cl_beta", -0.12, 0.0), ("Cn_rbar", -0.25, -0.15)],
)
def test_uniform_p_level_is_the_fraction_beyond_the_boundary(
    jet: dict[str, Any], name: str, lo: float, hi: float
) -> None:
    expected = _fraction_level(jet, name, lo, hi, 1)
    assert 0.05 < expected < 0.95  # the boundary inside the interval
    u = drcore.uncertainty(jet, HQ, {name: {"low": lo, "high": hi}}, samples=20_000, seed=7,
                           methods=["exact"], modes=["dutch_roll"])  # fmt: skip
    dr = u["methods"]["exact"]["dutch_roll"]
    low, high = dr["interval_95"]["1"]
    assert low <= expected <= high
    # The interval is the binomial one: about 2 sd of p wide each side.
    assert high - low == pytest.approx(2 * 1.96 * math.sqrt(expected * (1 - expected) / 2e4),
                                       rel=0.05)  # fmt: skip
    assert dr["p_level"]["1"] + dr["p_level"]["2"] + dr["p_level"]["3"] + dr["p_level"][
        "none"] == pytest.approx(1.0, abs=1e-12)  # fmt: skip


@pytest.mark.parametrize(("k", "n"), [(0, 10), (1, 10), (5, 10), (10, 10), (37, 1000),
                                      (999, 1000), (12345, 100000)])  # fmt: skip
def test_wilson_matches_scipy(k: int, n: int) -> None:
    ci = stats.binomtest(k, n).proportion_ci(confidence_level=0.95, method="wilson")
    lo, hi = mc.wilson(k, n)
    assert_allclose([float(lo), float(hi)], [ci.low, ci.high], rtol=1e-9, atol=1e-15)


def test_wilson_of_no_trials_is_nan() -> None:
    lo, hi = mc.wilson(0, 0)
    assert np.isnan(lo) and np.isnan(hi)


def test_seeded_runs_repeat_and_seeds_differ(jet: dict[str, Any]) -> None:
    unc = {"Cn_rbar": {"sd_rel": 0.3}, "Cl_beta": {"low": -0.15, "high": -0.05}}
    a = drcore.uncertainty(jet, HQ, unc, samples=3000, seed=42)
    b = drcore.uncertainty(jet, HQ, unc, samples=3000, seed=42)
    c = drcore.uncertainty(jet, HQ, unc, samples=3000, seed=43)
    assert a == b
    assert a["methods"]["exact"]["dutch_roll"] != c["methods"]["exact"]["dutch_roll"]
    drawn = drcore.uncertainty(jet, HQ, unc, samples=100)
    again = drcore.uncertainty(jet, HQ, unc, samples=100, seed=drawn["seed"])
    assert isinstance(drawn["seed"], int) and 0 <= drawn["seed"] < 2**53
    assert drawn == again


def test_designs_as_columns_are_each_the_single_run(jet: dict[str, Any]) -> None:
    """Common random numbers: each design's figures are its own single-aircraft run's."""
    unc = {"Cn_rbar": {"sd_rel": 0.3}}
    cols = _columns(jet)
    cols["Cl_beta"] = np.array([-0.05, -0.1, -0.2])
    many = drcore.uncertainty(cols, HQ, unc, samples=2000, seed=5, methods=["exact"],
                              units="imperial")  # fmt: skip
    for d, cl in enumerate(cols["Cl_beta"].tolist()):
        one_ac = {**jet, "derivatives": {**jet["derivatives"], "Cl_beta": cl}}
        one = drcore.uncertainty(one_ac, HQ, unc, samples=2000, seed=5, methods=["exact"])
        got, want = many["methods"]["exact"]["dutch_roll"], one["methods"]["exact"]["dutch_roll"]
        for key in ("1", "2", "3", "none"):
            assert got["p_level"][key][d] == want["p_level"][key]
            assert_allclose(got["interval_95"][key][d], want["interval_95"][key], rtol=1e-14)
        for q, value in want["damping_ratio"]["quantiles"].items():
            assert_allclose(got["damping_ratio"]["quantiles"][q][d], value, rtol=1e-14)
        assert_allclose(got["drivers"]["Cn_rbar"][d], 1.0)
        assert_allclose(many["roll"]["time_constant_s"]["mean"][d],
                        one["roll"]["time_constant_s"]["mean"], rtol=1e-12)  # fmt: skip


def test_a_small_normal_spread_agrees_with_the_first_order_estimate(jet: dict[str, Any]) -> None:
    """For sd of 1%, zeta is nearly linear in the inputs: the sampled sd and shares are the
    gradients' (independent inputs), and the mean is the nominal zeta."""
    unc = {"Cn_rbar": {"sd_rel": 0.01}, "Cn_beta": {"sd_rel": 0.01}, "Cl_pbar": {"sd_rel": 0.01},
           "ixx": {"sd": 1150.0}}  # fmt: skip
    u = drcore.uncertainty(jet, HQ, unc, samples=40_000, seed=3, methods=["exact", "improved"],
                           modes=["dutch_roll"])  # fmt: skip
    for m in ("exact", "improved"):
        dr = u["methods"][m]["dutch_roll"]
        fo = dr["first_order"]
        assert dr["damping_ratio"]["sd"] == pytest.approx(fo["sd"], rel=0.03)
        for name in unc:
            assert dr["drivers"][name] == pytest.approx(fo["drivers"][name], abs=0.02)
        nominal = drcore.evaluate(jet, [m])["methods"][m]["damping_ratio"]
        assert dr["damping_ratio"]["mean"] == pytest.approx(nominal, rel=1e-3)
        assert dr["damping_ratio"]["quantiles"]["0.5"] == pytest.approx(nominal, rel=1e-3)
    # The first order by hand: sqrt(sum (dzeta/dx sd_x)^2) from drcore.sensitivity.
    s = drcore.sensitivity(jet, list(unc), ["exact"])["methods"]["exact"]["damping_ratio"]
    sds = {k: u["uncertain"][k]["sd"] for k in unc}
    by_hand = math.sqrt(sum((s[k] * sds[k]) ** 2 for k in unc))
    assert u["methods"]["exact"]["dutch_roll"]["first_order"]["sd"] == pytest.approx(
        by_hand, rel=1e-12
    )


def test_the_normal_scores_have_the_asked_correlation_and_marginals() -> None:
    """The sampling itself: normal marginals, the copula's Pearson correlation of uniforms
    ((6/pi) asin(rho/2)) and of a normal with a uniform (rho sqrt(3/pi))."""
    c = np.array([[1.0, 0.6, 0.3], [0.6, 1.0, -0.5], [0.3, -0.5, 1.0]])
    factor = mc._factor(c)
    assert factor is not None
    z = np.random.default_rng(0).standard_normal((400_000, 3)) @ factor.T
    assert_allclose(np.corrcoef(z.T), c, atol=0.005)
    assert_allclose(z.std(axis=0), 1.0, atol=0.005)
    u = np.empty_like(z[:, 1])
    mc._normal_cdf(np.ascontiguousarray(z[:, 1]), u)
    assert_allclose(u, stats.norm.cdf(z[:, 1]), rtol=1e-12, atol=1e-300)
    assert_allclose([u.mean(), u.var()], [0.5, 1 / 12], atol=0.002)
    u2 = np.empty_like(u)
    mc._normal_cdf(np.ascontiguousarray(z[:, 2]), u2)
    kinds = [mc._Input("a", 0, "normal", np.zeros(1), np.ones(1)),
             mc._Input("b", 1, "uniform", np.zeros(1), np.ones(1)),
             mc._Input("c", 2, "uniform", np.zeros(1), np.ones(1))]  # fmt: skip
    pearson = mc._copula_pearson(c, kinds)
    sampled = np.corrcoef(np.stack([z[:, 0], u, u2]))
    assert_allclose(sampled, pearson, atol=0.005)


def test_sampled_inputs_follow_their_distributions(jet: dict[str, Any]) -> None:
    """Doubling the sd doubles the first-order sd exactly and the sampled one nearly (zeta is
    nearly linear in C_n,rbar over a few percent of it); the one input drives all of it."""
    one = drcore.uncertainty(jet, HQ, {"Cn_rbar": {"sd": 0.005}}, samples=1000, seed=1,
                             methods=["exact"])  # fmt: skip
    two = drcore.uncertainty(jet, HQ, {"Cn_rbar": {"sd": 0.010}}, samples=1000, seed=1,
                             methods=["exact"])  # fmt: skip
    a, b = (u["methods"]["exact"]["dutch_roll"] for u in (one, two))
    assert b["first_order"]["sd"] == pytest.approx(2 * a["first_order"]["sd"], rel=1e-12)
    assert a["drivers"] == {"Cn_rbar": 1.0}
    assert b["damping_ratio"]["sd"] == pytest.approx(2 * a["damping_ratio"]["sd"], rel=0.02)


@pytest.mark.parametrize(
    ("correlation", "param", "needle"),
    [
        ([[1.0, 0.5], [0.4, 1.0]], "correlation", "symmetric"),
        ([[1.0, 0.5], [0.5, 0.9]], "correlation", "1 on the diagonal"),
        ([[1.0, 0.5, 0.0], [0.5, 1.0, 0.0]], "correlation", "2 x 2"),
        ([[1.0, 1.5], [1.5, 1.0]], "correlation", "[-1, 1]"),
        ([[1.0, "x"], ["x", 1.0]], "correlation", "matrix of numbers"),
        ({"Cn_rbar,Cn_beta": 1.2}, "correlation.Cn_rbar,Cn_beta", "[-1, 1]"),
        ({"Cn_rbar,Cl_pbar": 0.2}, "correlation.Cn_rbar,Cl_pbar", "pair of the uncertain"),
        ({"Cn_rbar": 0.2}, "correlation.Cn_rbar", "'a,b'"),
        ({"Cn_rbar,Cn_rbar": 0.2}, "correlation.Cn_rbar,Cn_rbar", "two different"),
    ],
)
def test_a_bad_correlation_is_refused_by_name(
    jet: dict[str, Any], correlation: Any, param: str, needle: str
) -> None:
    unc = {"Cn_rbar": {"sd_rel": 0.1}, "Cn_beta": {"sd_rel": 0.1}}
    with pytest.raises(drcore.InputError) as err:
        drcore.uncertainty(jet, HQ, unc, samples=10, seed=0, correlation=correlation)
    assert err.value.param == param
    assert needle in err.value.expected


def test_a_correlation_that_is_not_positive_semi_definite_is_refused(jet: dict[str, Any]) -> None:
    unc = {"Cn_rbar": {"sd_rel": 0.1}, "Cn_beta": {"sd_rel": 0.1}, "Cl_pbar": {"sd_rel": 0.1}}
    bad = [[1.0, 0.9, -0.9], [0.9, 1.0, 0.9], [-0.9, 0.9, 1.0]]
    assert np.linalg.eigvalsh(np.array(bad)).min() < 0  # numpy agrees it is not
    with pytest.raises(drcore.InputError, match="positive semi-definite") as err:
        drcore.uncertainty(jet, HQ, unc, samples=10, seed=0, correlation=bad)
    assert err.value.param == "correlation"
    # Pairs too: the same matrix.
    pairs = {"Cn_rbar,Cn_beta": 0.9, "Cn_rbar,Cl_pbar": -0.9, "Cn_beta,Cl_pbar": 0.9}
    with pytest.raises(drcore.InputError, match="positive semi-definite"):
        drcore.uncertainty(jet, HQ, unc, samples=10, seed=0, correlation=pairs)


def test_a_correlation_of_one_makes_two_inputs_one(jet: dict[str, Any]) -> None:
    """Semi-definite (rho = 1) is accepted: the two inputs' scores are the same, so each
    drives zeta with the same share."""
    unc = {"Cn_rbar": {"sd_rel": 0.1}, "Cn_beta": {"sd_rel": 0.1}}
    u = drcore.uncertainty(jet, HQ, unc, samples=2000, seed=0, methods=["exact"],
                           correlation={"Cn_rbar,Cn_beta": 1.0})  # fmt: skip
    drivers = u["methods"]["exact"]["dutch_roll"]["drivers"]
    assert drivers["Cn_rbar"] == pytest.approx(0.5, abs=1e-5)
    assert u["correlation"] == [[1.0, 1.0], [1.0, 1.0]]


@pytest.mark.parametrize(
    ("uncertain", "param"),
    [
        ({"nonsense": {"sd": 1.0}}, "uncertain.nonsense"),
        ({"Cn_da": {"sd": 0.01}}, "uncertain.Cn_da"),  # a control derivative: no free mode
        ({"mass": {"sd": 1.0}}, "uncertain.mass"),  # the jet gives its weight
        ({"ixz": {"sd_rel": 0.1}}, "uncertain.ixz.sd_rel"),  # relative to 0
        ({"Cn_rbar": {"sd": -0.1}}, "uncertain.Cn_rbar.sd"),
        ({"Cn_rbar": {"sd": float("nan")}}, "uncertain.Cn_rbar.sd"),
        ({"Cn_rbar": {"sd": True}}, "uncertain.Cn_rbar.sd"),
        ({"Cn_rbar": {"low": 0.1, "high": 0.1}}, "uncertain.Cn_rbar.high"),
        ({"Cn_rbar": {"low": 0.1}}, "uncertain.Cn_rbar"),
        ({"Cn_rbar": {"sd": 0.1, "low": 0.0}}, "uncertain.Cn_rbar"),
        ({"Cn_rbar": 0.1}, "uncertain.Cn_rbar"),
        ({"Cn_rbar": {"sd": 0.1}, "Cnr": {"sd": 0.1}}, "uncertain.Cnr"),
        ({}, "uncertain"),
    ],
)
def test_a_bad_distribution_is_refused_by_name(
    jet: dict[str, Any], uncertain: Any, param: str
) -> None:
    with pytest.raises(drcore.InputError) as err:
        drcore.uncertainty(jet, HQ, uncertain, samples=10, seed=0)
    assert err.value.param == param


@pytest.mark.parametrize(
    ("options", "param"),
    [
        ({"samples": 0}, "samples"),
        ({"samples": 1.5}, "samples"),
        ({"samples": True}, "samples"),
        ({"seed": -1}, "seed"),
        ({"seed": 2**63}, "seed"),
        ({"methods": ["nope"]}, "methods"),
        ({"modes": ["nope"]}, "modes"),
    ],
)
def test_bad_options_are_refused_by_name(
    jet: dict[str, Any], options: dict[str, Any], param: str
) -> None:
    with pytest.raises(drcore.InputError) as err:
        drcore.uncertainty(jet, HQ, {"Cn_rbar": {"sd": 0.01}}, **{"samples": 10, **options})
    assert err.value.param == param


def test_handling_qualities_are_required(jet: dict[str, Any]) -> None:
    with pytest.raises(drcore.InputError) as err:
        drcore.uncertainty(jet, None, {"Cn_rbar": {"sd": 0.01}}, samples=10)
    assert err.value.param == "handling_qualities"
    own = {**jet, "handling_qualities": HQ}  # the aircraft's own serve
    assert drcore.uncertainty(own, None, {"Cn_rbar": {"sd": 0.01}}, samples=10)["samples"] == 10


def test_absent_modes_count_as_none_and_nothing_is_nan(jet: dict[str, Any]) -> None:
    """C_n,beta from -0.1 to 0.05: part of the samples have no oscillatory Dutch roll (zeta does not
    exist): they count as "none", and zeta's figures are over the others."""
    cols = _columns(jet)
    grid = np.linspace(-0.1, 0.05, 100_001)
    cols["Cn_beta"] = grid
    swept = drcore.evaluate_columns(cols, "imperial", ["exact"], fields=["damping_ratio"])
    absent = float(np.mean(np.ma.getmaskarray(swept["exact"]["damping_ratio"])))
    assert 0.05 < absent < 0.95
    u = drcore.uncertainty(jet, HQ, {"Cn_beta": {"low": -0.1, "high": 0.05}}, samples=20_000,
                           seed=11, methods=["exact"])  # fmt: skip
    dr = u["methods"]["exact"]["dutch_roll"]
    lo, hi = dr["interval_95"]["none"]
    assert dr["p_level"]["none"] >= absent - (hi - lo)
    assert dr["damping_ratio"]["samples"] == pytest.approx(20_000 * (1 - absent), rel=0.05)
    assert all(math.isfinite(x) for x in _walk(u))


def test_invalid_samples_are_left_out_and_warned(jet: dict[str, Any]) -> None:
    u = drcore.uncertainty(jet, HQ, {"ixx": {"sd_rel": 0.6}}, samples=5000, seed=2,
                           methods=["exact"])  # fmt: skip
    expected = stats.norm.cdf(-1 / 0.6) * 5000  # I_xx <= 0
    assert u["invalid_samples"] == pytest.approx(expected, rel=0.25)
    assert [w["code"] for w in u["warnings"]] == ["invalid_samples"]
    dr = u["methods"]["exact"]["dutch_roll"]
    assert dr["damping_ratio"]["samples"] == 5000 - u["invalid_samples"]
    # Every sample invalid: a valid request answered with nulls, never NaN.
    none = drcore.uncertainty(jet, HQ, {"ixx": {"low": -2.0, "high": -1.0}}, samples=50, seed=0)
    assert none["invalid_samples"] == 50
    ex = none["methods"]["exact"]["dutch_roll"]
    assert ex["p_level"] == {"1": None, "2": None, "3": None, "none": None}
    assert ex["interval_95"]["1"] is None and ex["damping_ratio"]["quantiles"]["0.5"] is None
    assert all(math.isfinite(x) for x in _walk(none))


def test_the_other_modes_are_the_exact_solvers(jet: dict[str, Any]) -> None:
    """The roll's Level from a sweep of I_xx beside the Monte Carlo's."""
    u = drcore.uncertainty(jet, HQ, {"ixx": {"low": 5e4, "high": 2e6}}, samples=20_000, seed=4,
                           methods=["exact"])  # fmt: skip
    cols = _columns(jet)
    cols["ixx"] = np.linspace(5e4, 2e6, 100_001)
    swept = drcore.evaluate_columns(cols, "imperial", ["exact"], handling_qualities=HQ,
                                    fields=["roll_level"])  # fmt: skip
    levels = swept["handling_qualities"]["roll_level"].filled(0)
    for key, level in (("1", 1), ("2", 2)):
        lo, hi = u["roll"]["interval_95"][key]
        assert lo <= float(np.mean(levels == level)) <= hi
    assert set(u) >= {"roll", "spiral", "roll_spiral"}


@pytest.mark.parametrize("methods", [["improved"], ["traditional"], ["full"], ["exact"]])
def test_the_other_modes_quantities_are_the_exact_solvers_whatever_the_methods(
    jet: dict[str, Any], methods: list[str]
) -> None:
    """Each design's roll time constant and spiral root statistics are those of
    evaluate_columns' exact solver at the same samples, redrawn here from the seed's stream
    (chunk 0's), whichever Dutch-roll methods are asked for: the kernel writes the other modes
    only when it runs exact (with improved alone they were whatever the buffer held: zeros
    from a fresh page for a fleet's 20,000 rows)."""
    n, seed, sd_rel = 5000, 11, 0.3
    cl_p = jet["derivatives"]["Cl_pbar"] * np.array([0.5, 1.0, 1.5, 2.0])
    fleet = _columns(jet) | {"Cl_pbar": cl_p}
    u = drcore.uncertainty(fleet, HQ, {"Cl_pbar": {"sd_rel": sd_rel}}, samples=n, seed=seed,
                           methods=methods, units="imperial")  # fmt: skip
    score = np.random.default_rng(np.random.SeedSequence(seed).spawn(1)[0]).standard_normal(n)
    for d, value in enumerate(cl_p.tolist()):
        cols = _columns(jet) | {"Cl_pbar": value + sd_rel * abs(value) * score}
        other = drcore.evaluate_columns(cols, "imperial", ["exact"], masked=False)["other_modes"]
        tau, spiral = other["roll_time_constant_s"], other["spiral_eigenvalue_per_s"].real
        got = u["roll"]["time_constant_s"]
        assert got["samples"][d] == n
        assert_allclose([got["quantiles"][f"{q:g}"][d] for q in mc.QUANTILES],
                        np.quantile(tau, mc.QUANTILES), rtol=1e-12)  # fmt: skip
        assert_allclose([got["mean"][d], got["sd"][d]], [tau.mean(), tau.std(ddof=1)],
                        rtol=1e-12)  # fmt: skip
        assert_allclose(u["spiral"]["eigenvalue_per_s"]["mean"][d], spiral.mean(), rtol=1e-12)


def test_levels_of_samples_counts_the_kernels_levels(jet: dict[str, Any]) -> None:
    cols = _columns(jet)
    cols["Cn_rbar"] = np.random.default_rng(0).uniform(-0.4, -0.1, 5000)
    got = mc.levels_of_samples(cols, "imperial", HQ, ["exact"])
    ref = drcore.evaluate_columns(cols, "imperial", ["exact"], handling_qualities=HQ,
                                  fields=["hq_level"])["exact"]["hq_level"]  # fmt: skip
    assert got["methods"]["exact"]["dutch_roll"]["p_level"]["1"] == float(np.mean(ref == 1))


def test_the_docs_example_runs_and_its_table_is_measured() -> None:
    text = DOCS.read_text(encoding="utf-8")
    code = re.search(r"```python\n(.*?)```", text, re.S)
    assert code is not None
    namespace: dict[str, Any] = {}
    exec(compile(code.group(1), str(DOCS), "exec"), namespace)
    assert "| N |" in text and "python bench/uncertainty.py --table" in text


def test_levels_of_dask_samples_are_the_numpy_samples(jet: dict[str, Any]) -> None:
    da = pytest.importorskip("dask.array")
    import dask

    cols = _columns(jet)
    samples = np.random.default_rng(1).uniform(-0.4, -0.1, 3000)
    want = mc.levels_of_samples({**cols, "Cn_rbar": samples}, "imperial", HQ, ["exact"])
    lazy = {**cols, "Cn_rbar": da.from_array(samples, chunks=700), "ixx": np.full(3000, 1.15e5)}
    with dask.config.set(scheduler="sync"):
        got = mc.levels_of_samples(lazy, "imperial", HQ, ["exact"])
    assert got == want
    assert got["samples"] == 3000


@pytest.mark.parametrize(
    "uncertain",
    [
        {"Cn_beta": {"sd": 1e300}},
        {"ixx": {"sd_rel": 1e300}, "Cn_rbar": {"low": -1e300, "high": 1e300}},
        {"airspeed": {"half_width_rel": 0.999999}, "span": {"sd": 1e-300}},
    ],
)
def test_extreme_spreads_answer_nulls_not_nan_or_warnings(
    jet: dict[str, Any], uncertain: dict[str, Any]
) -> None:
    """pytest turns warnings into errors: an overflow anywhere would fail this."""
    u = drcore.uncertainty(jet, HQ, uncertain, samples=500, seed=0)
    assert all(math.isfinite(x) for x in _walk(u))
    assert u["samples"] == 500


def test_the_requirement_set_is_the_one_asked_for(jet: dict[str, Any]) -> None:
    """The set's name echoed, and its Levels are the ones sampled: P(Level 1) of a uniform
    input is the fraction of a sweep judged by the same set."""
    u = drcore.uncertainty(jet, HQ, {"Cn_rbar": {"sd": 0.01}}, samples=10, seed=0)
    assert u["standard"] == "MIL-F-8785C"
    hq = {**HQ, "requirements": "MIL-F-8785C (textbook)"}
    cols = _columns(jet)
    cols["Cn_rbar"] = np.linspace(-0.4, -0.1, 200_001)
    swept = drcore.evaluate_columns(cols, "imperial", ["exact"], handling_qualities=hq,
                                    fields=["hq_level"])  # fmt: skip
    expected = float(np.mean(swept["exact"]["hq_level"].filled(0) == 1))
    t = drcore.uncertainty(jet, hq, {"Cn_rbar": {"low": -0.4, "high": -0.1}}, samples=20_000,
                           seed=9, methods=["exact"], modes=["dutch_roll"])  # fmt: skip
    assert t["standard"] == "MIL-F-8785C (textbook)"
    lo, hi = t["methods"]["exact"]["dutch_roll"]["interval_95"]["1"]
    assert lo <= expected <= hi
