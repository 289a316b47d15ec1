"""The library API: evaluate, evaluate_batch, evaluate_columns and sweep share one kernel."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from numpy.testing import assert_allclose

import drcore
from drcore import InputError

from .reference import assert_finite_report, random_columns, row

STATES = ("beta", "pbar", "rbar", "xi", "phi", "psi")
METHODS = ("exact", "traditional", "improved", "full")


def _close(a: Any, b: Any) -> None:
    if isinstance(a, dict):
        assert a.keys() == b.keys()
        for k in a:
            _close(a[k], b[k])
    elif isinstance(a, list):
        assert len(a) == len(b)
        for x, y in zip(a, b, strict=True):
            _close(x, y)
    elif isinstance(a, float) and isinstance(b, float):
        assert a == pytest.approx(b, rel=1e-12, abs=1e-300)
    else:
        assert a == b


def test_columns_equal_single_evaluations_element_by_element() -> None:
    cols = random_columns(300, seed=41, ixz=True)
    res = drcore.evaluate_columns(cols, "imperial", METHODS)
    for i in range(0, 300, 3):
        rep = drcore.evaluate(row(cols, i), METHODS)
        for m in METHODS:
            got = res[m]
            mode = rep["methods"][m]
            for key in ("damping_ratio", "natural_frequency_rad_s", "period_s", "time_to_half_s"):
                if mode[key] is None:
                    assert np.ma.is_masked(got[key][i])
                else:
                    assert got[key][i] == pytest.approx(mode[key], rel=1e-12)
            if mode["eigenvector"] is not None:
                for s in STATES:
                    c = mode["eigenvector"][s]
                    assert complex(got[f"eigenvector_{s}"][i]) == pytest.approx(
                        complex(c["re"], c["im"]), abs=1e-13
                    )
            assert bool(got["within_validity"][i]) is mode["within_validity"]


CHUNK = 16384  # numba's parallel loop splits rows among threads: rows far apart


def test_batch_equals_singles_and_spans_chunks() -> None:
    n = CHUNK + 37
    cols = random_columns(n, seed=42)
    items = [row(cols, i) for i in range(n)]
    batch = drcore.evaluate_batch(items)
    for i in (0, 1, CHUNK - 1, CHUNK, n - 1):
        _close(batch[i], drcore.evaluate(items[i]))
    assert len(batch) == n


def test_batch_mixes_units_weight_mass_density_altitude() -> None:
    jet = drcore.examples()["jet-transport"]
    by_alt = {k: v for k, v in jet.items() if k != "density"} | {"altitude": 35000.0}
    by_mass = {k: v for k, v in jet.items() if k != "weight"} | {"mass": jet["weight"] / 32.174}
    light_si = drcore.examples()["light-airplane"] | {"units": "si"}
    reps = drcore.evaluate_batch([jet, by_alt, by_mass, light_si])
    for rep, single in zip(reps, [jet, by_alt, by_mass, light_si], strict=True):
        _close(rep, drcore.evaluate(single))
    assert reps[1]["methods"]["exact"]["eigenvalue"]["re"] == pytest.approx(
        reps[0]["methods"]["exact"]["eigenvalue"]["re"], rel=1e-3
    )
    assert reps[2]["methods"]["exact"] == reps[0]["methods"]["exact"]


def test_batch_collects_per_item_errors() -> None:
    jet = drcore.examples()["jet-transport"]
    items: list[Any] = [jet, {**jet, "span": -1.0}, "not an aircraft", {**jet, "units": "cubits"},
                        drcore.examples()["light-airplane"]]  # fmt: skip
    with pytest.raises(InputError) as info:
        drcore.evaluate_batch(items)
    assert info.value.index == 1
    out = drcore.evaluate_batch(items, errors="collect")
    assert isinstance(out[1], InputError) and out[1].param == "span" and out[1].index == 1
    assert isinstance(out[2], InputError) and out[2].index == 2
    assert isinstance(out[3], InputError) and out[3].param == "units"
    _close(out[0], drcore.evaluate(jet))
    _close(out[4], drcore.evaluate(items[4]))


def test_methods_are_checked() -> None:
    jet = drcore.examples()["jet-transport"]
    with pytest.raises(InputError, match="'methods' must be a list of 'exact'"):
        drcore.evaluate(jet, methods=["exact", "magic"])
    with pytest.raises(InputError, match="at least one method"):
        drcore.evaluate(jet, methods=[])
    rep = drcore.evaluate(jet, methods=["improved", "improved"])
    assert list(rep["methods"]) == ["improved"]
    assert rep["methods"]["improved"]["error_vs_exact"] is None
    assert rep["other_modes"] == {}


def test_sweep_follows_the_root() -> None:
    jet = drcore.examples()["jet-transport"]
    values = np.linspace(-0.1, -0.6, 11)
    s = drcore.sweep(jet, "Cl_pbar", values, ["exact", "improved"])
    assert s["parameter"] == "Cl_pbar" and len(s["values"]) == 11
    for k, v in enumerate(values):
        d = {**jet["derivatives"], "Cl_pbar": float(v)}
        single = drcore.evaluate({**jet, "derivatives": d}, ["exact", "improved"])
        assert s["methods"]["exact"]["eigenvalue"][k] == single["methods"]["exact"]["eigenvalue"]
    codes = {w["code"]: w for w in s["warnings"]}
    assert codes["improved_outside_validity"]["points"] >= 1
    s = drcore.sweep(jet, "altitude", [0.0, 35000.0], ["exact"])
    assert s["values"] == [0.0, 35000.0]
    with pytest.raises(InputError, match="'parameter'"):
        drcore.sweep(jet, "colour", [1.0])
    with pytest.raises(InputError, match="'values'"):
        drcore.sweep(jet, "span", [1.0, -1.0])


DEGENERATE = {
    "no roll damping": {"Cl_pbar": 0.0},
    "no weathercock stability": {"Cn_beta": 0.0},
    "directionally unstable": {"Cn_beta": -0.1},
    "all derivatives zero": dict.fromkeys(
        ("CY_beta", "CY_pbar", "CY_rbar", "Cl_beta", "Cl_pbar", "Cl_rbar", "Cn_beta", "Cn_pbar",
         "Cn_rbar"), 0.0),
    "roll unstable": {"Cl_pbar": 0.3},
}  # fmt: skip


@pytest.mark.parametrize("change", DEGENERATE.values(), ids=list(DEGENERATE))
def test_degenerate_aircraft_answer_with_warnings_not_nan(change: dict[str, float]) -> None:
    jet = drcore.examples()["jet-transport"]
    ac = {**jet, "derivatives": {**jet["derivatives"], **change}}
    rep = drcore.evaluate(ac, METHODS)
    assert_finite_report(rep)
    assert rep["warnings"], "a degenerate aircraft always says something"
    codes = {w["code"] for w in rep["warnings"]}
    for m, mode in rep["methods"].items():
        if not mode["evaluable"]:
            assert "not_evaluable" in codes and mode["eigenvalue"] is None
        elif not mode["oscillatory"]:
            assert mode["period_s"] is None and mode["damped_frequency_rad_s"] is None
            assert any(
                w["code"] == "non_oscillatory" and m in w["methods"] for w in rep["warnings"]
            )
    cols = {k: v for k, v in ac.items() if k not in ("name", "units", "derivatives")}
    res = drcore.evaluate_columns({**cols, **ac["derivatives"]}, "imperial", METHODS)
    for fields in res.values():
        for value in fields.values():
            assert np.isfinite(np.ma.getdata(value)).all()


def test_all_zero_derivatives_is_neutral_everywhere() -> None:
    jet = drcore.examples()["jet-transport"]
    ac = {**jet, "derivatives": dict.fromkeys(jet["derivatives"], 0.0)}
    ex = drcore.evaluate(ac)["methods"]["exact"]
    assert ex["evaluable"] and ex["oscillatory"] is False
    assert ex["eigenvalue"] == {"re": 0.0, "im": 0.0}
    assert ex["damping_ratio"] is None and ex["time_to_half_s"] is None


def test_overflowing_ratios_are_an_input_error() -> None:
    jet = drcore.examples()["jet-transport"]
    with pytest.raises(InputError, match="representable"):
        drcore.evaluate({**jet, "span": 1e120})
    out = drcore.evaluate_batch([jet, {**jet, "span": 1e120}], errors="collect")
    assert isinstance(out[1], InputError) and isinstance(out[0], dict)


def test_no_nan_in_columns_over_a_wide_fleet() -> None:
    cols = random_columns(20000, seed=43, ixz=True)
    res = drcore.evaluate_columns(cols, "imperial", METHODS)
    for m, fields in res.items():
        for key, value in fields.items():
            assert np.isfinite(np.ma.getdata(value)).all(), (m, key)
    assert_allclose(
        np.abs(np.stack([res["exact"][f"eigenvector_{s}"] for s in STATES], axis=-1)).sum(-1) > 0,
        True,
    )


def _mixed_rows() -> list[Any]:
    cols = random_columns(60, seed=43)
    items: list[Any] = [row(cols, i) for i in range(60)]
    jet = drcore.examples()["jet-transport"]
    g = 32.174
    items[5] = {k: v for k, v in items[5].items() if k != "density"} | {"altitude": 20000.0}
    items[9] = {k: v for k, v in items[9].items() if k != "weight"} | {"mass": jet["weight"] / g}
    items[11] = items[11] | {"name": "eleven", "units": "si"}
    items[12] = items[12] | {"ixz": 1500.0, "gravity": 9.81}
    return items


@pytest.mark.parametrize("entry", ["evaluate", "evaluate_batch", "from_dict"])
def test_an_inner_methods_key_is_refused_everywhere(entry: str) -> None:
    """``methods`` is an argument, not a field of the aircraft: every entry point says so."""
    jet = {**drcore.examples()["jet-transport"], "methods": ["exact"]}
    call = {
        "evaluate": lambda: drcore.evaluate(jet),
        "evaluate_batch": lambda: drcore.evaluate_batch([jet]),
        "from_dict": lambda: drcore.Aircraft.from_dict(jet),
    }[entry]
    with pytest.raises(InputError, match="Parameter 'methods' must be one of the aircraft's"):
        call()


def test_a_sweep_in_body_axes_rotates_every_point() -> None:
    """The sweep's points in body axes are the single evaluation's (SPEC section 7)."""
    jet = {**drcore.examples()["jet-transport"], "inertia_axes": "body", "alpha_deg": 10.0}
    s = drcore.sweep(jet, "Cn_beta", [0.129, 0.2], ["exact"])
    for k, value in enumerate((0.129, 0.2)):
        one = drcore.evaluate(
            {**jet, "derivatives": {**jet["derivatives"], "Cn_beta": value}}, ["exact"]
        )
        assert s["methods"]["exact"]["eigenvalue"][k] == one["methods"]["exact"]["eigenvalue"]
