"""Input checking: every bad input is an InputError naming the parameter, the expectation and
what was got."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import drcore
import drcore.inputs
from drcore import Aircraft, InputError


def normalize_columns(cols: dict[str, Any], units: Any, **kw: Any) -> drcore.inputs.Batch:
    return drcore.inputs.normalize(cols, units, **kw)


def check_columns(cols: dict[str, Any], units: Any) -> drcore.inputs.Batch:
    return drcore.inputs.normalize(cols, units, collect=True)


def _jet(**over: Any) -> dict[str, Any]:
    jet = drcore.examples()["jet-transport"]
    jet.update(over)
    return jet


@pytest.mark.parametrize(
    ("change", "param", "fragment"),
    [
        ({"span": 0.0}, "span", "> 0; got 0.0"),
        ({"wing_area": -3.0}, "wing_area", "> 0; got -3.0"),
        ({"ixx": float("nan")}, "ixx", "finite number; got nan"),
        ({"airspeed": float("inf")}, "airspeed", "finite number; got inf"),
        ({"izz": "big"}, "izz", "finite number; got 'big'"),
        ({"ixx": True}, "ixx", "finite number; got True"),
        ({"mass": 3900.0}, "weight/mass", "exactly one of 'weight' or 'mass'; got both"),
        ({"weight": None}, "weight/mass", "got neither"),
        ({"altitude": 1000.0}, "density/altitude", "got both"),
        ({"density": None}, "density/altitude", "got neither"),
        ({"density": None, "altitude": 400000.0}, "altitude", "standard atmosphere's range"),
        ({"units": "metric"}, "units", "'imperial' or 'si'; got 'metric'"),
        ({"ixz": 1e7}, "ixz", "smaller in magnitude than sqrt(ixx * izz)"),
        ({"gravity": -9.0}, "gravity", "> 0"),
        ({"colour": "red"}, "colour", "one of the aircraft's fields"),
        ({"name": 5}, "name", "a string"),
    ],
)
def test_bad_fields(change: dict[str, Any], param: str, fragment: str) -> None:
    ac = {k: v for k, v in _jet(**change).items() if v is not None}
    with pytest.raises(InputError) as info:
        Aircraft.from_dict(ac)
    assert info.value.param == param
    assert isinstance(info.value, ValueError)
    assert fragment in str(info.value)
    assert str(info.value).startswith(f"Parameter '{param}' must be ")


def test_missing_and_unknown_derivatives() -> None:
    jet = drcore.examples()["jet-transport"]
    del jet["derivatives"]["Cn_beta"]
    with pytest.raises(InputError, match="'Cn_beta' must be present"):
        Aircraft.from_dict(jet)
    jet = drcore.examples()["jet-transport"]
    jet["derivatives"]["Cn_gamma"] = 0.1
    with pytest.raises(InputError, match=r"derivatives\.Cn_gamma"):
        Aircraft.from_dict(jet)


def test_cy_pbar_ixz_gravity_default() -> None:
    jet = drcore.examples()["jet-transport"]
    del jet["derivatives"]["CY_pbar"]
    ac = Aircraft.from_dict(jet)
    assert ac.CY_pbar == 0.0 and ac.ixz == 0.0 and ac.gravity is None
    assert Aircraft.from_dict(ac.to_dict()) == ac


def test_weight_and_mass_are_equivalent_and_units_agree() -> None:
    """The same aircraft in SI, by mass, at a standard-atmosphere altitude, gives the same root."""
    jet = drcore.examples()["jet-transport"]
    ft, slug, lbf = 0.3048, 14.593903, 4.4482216
    si = {
        "units": "si",
        "wing_area": jet["wing_area"] * ft**2,
        "span": jet["span"] * ft,
        "mass": jet["weight"] / 32.174 * slug,
        "ixx": jet["ixx"] * slug * ft**2,
        "izz": jet["izz"] * slug * ft**2,
        "airspeed": jet["airspeed"] * ft,
        "altitude": 35000 * ft,
        "derivatives": jet["derivatives"],
    }
    a = drcore.evaluate(jet)["methods"]["exact"]
    b = drcore.evaluate(si)["methods"]["exact"]
    assert b["eigenvalue"]["re"] == pytest.approx(a["eigenvalue"]["re"], rel=2e-3)
    assert b["natural_frequency_rad_s"] == pytest.approx(a["natural_frequency_rad_s"], rel=1e-3)
    assert lbf > 0


def test_columns_errors_carry_the_row_index() -> None:
    jet = drcore.examples()["jet-transport"]
    cols = {k: v for k, v in jet.items() if k not in ("name", "units", "derivatives")}
    cols.update(jet["derivatives"])
    cols["span"] = np.array([120.0, 120.0, -1.0])
    with pytest.raises(InputError) as info:
        normalize_columns(cols, "imperial")
    assert info.value.index == 2 and "at index 2" in str(info.value)
    checked = check_columns(cols, "imperial")
    assert list(checked.errors) == [2]
    cols["span"] = np.array([120.0, 120.0])
    with pytest.raises(InputError, match="length 2 like the other columns; got length 3"):
        normalize_columns({**cols, "ixx": np.ones(3)}, "imperial")


@pytest.mark.parametrize("twice", [False, True])
def test_a_derivative_at_top_level_is_refused_everywhere(twice: bool) -> None:
    jet = drcore.examples()["jet-transport"]
    ac = {**jet, "CY_pbar": 0.1}
    if not twice:
        del ac["derivatives"]["CY_pbar"]
    with pytest.raises(InputError, match="'CY_pbar' must be inside 'derivatives'"):
        Aircraft.from_dict(ac)
    with pytest.raises(InputError, match="CY_pbar"):
        drcore.evaluate(ac)
    with pytest.raises(InputError, match="CY_pbar"):
        drcore.evaluate_batch([ac])


def _columns(n: int) -> dict[str, Any]:
    jet = drcore.examples()["jet-transport"]
    cols = {k: v for k, v in jet.items() if k not in ("name", "units", "derivatives")}
    cols.update(jet["derivatives"])
    return {k: [float(v) * (1.0 + 0.01 * i) for i in range(n)] for k, v in cols.items()}


@pytest.mark.parametrize(
    "value",
    [[[], 1.0], [[1.0], [2.0]], [1.0, [2.0, 3.0]], ([1.0], 2.0), [{}, 1.0], [1.0, 10**400]],
    ids=["ragged", "nested", "ragged-late", "tuple", "dict", "huge-int"],
)
@pytest.mark.parametrize("name", ["wing_area", "CY_pbar"])
def test_a_column_that_is_not_numbers_is_an_input_error(name: str, value: Any) -> None:
    """Not NumPy's ValueError: a ragged column once escaped it (a 500 in the service)."""
    cols = {**_columns(2), name: value}
    with pytest.raises(InputError, match=f"Parameter '{name}' must be a"):
        normalize_columns(cols, "imperial")


ITEMS = st.one_of(
    st.floats(width=64),
    st.integers(-(2**64), 2**64),
    st.sampled_from([True, False, None, "1.0", [], {}, [1.0], np.float64(3.0), np.int64(2)]),
)


@settings(max_examples=300, deadline=None)
@given(
    name=st.sampled_from(["span", "ixz", "CY_pbar", "Cl_pbar", "weight", "gravity"]),
    entries=st.dictionaries(st.integers(0, 2), ITEMS, max_size=2),
)
def test_columns_and_rows_read_any_list_alike(name: str, entries: dict[int, Any]) -> None:
    """Whatever a column holds, the columns and the rows of the same aircraft give the same
    inputs or an InputError (never another exception), the rows naming the same parameter."""
    cols = _columns(3)
    if name not in cols:  # the optional ones the jet leaves out
        cols[name] = [{"ixz": 0.0, "gravity": 32.2}[name]] * 3
    for i, v in entries.items():
        cols[name][i] = v
    try:
        outcome: Any = normalize_columns(cols, "imperial")
    except InputError as exc:
        outcome = exc
    rows = [
        {"units": "imperial", **{k: v[i] for k, v in cols.items() if not k.startswith("C")},
         "derivatives": {k: v[i] for k, v in cols.items() if k.startswith("C")}}
        for i in range(3)
    ]  # fmt: skip
    try:
        batch = drcore.inputs.normalize(rows)
    except InputError as exc:
        assert isinstance(outcome, InputError), outcome
        # Columns refuse a column of the wrong kind before any row's values are checked.
        if exc.index == outcome.index:
            assert exc.param == outcome.param
    else:
        assert not isinstance(outcome, InputError), outcome
        np.testing.assert_array_equal(batch.given, outcome.given)
        np.testing.assert_array_equal(batch.raw, outcome.raw)


@pytest.mark.parametrize("name", ["ixz", "CY_pbar", "gravity", "weight", "density"])
def test_nulls_false_refuses_none_in_an_optional_column(name: str) -> None:
    cols = _columns(2)
    if name == "weight":  # the other row gives its mass
        cols["mass"] = [None, 4000.0]
    if name == "density":
        cols["altitude"] = [None, 10000.0]
    given = cols[name][0] if name in cols else {"ixz": 0.0, "CY_pbar": 0.0, "gravity": 32.2}[name]
    cols[name] = [given, None]
    inp = normalize_columns(cols, "imperial")  # None: that row does not give it
    assert inp.n == 2
    with pytest.raises(InputError, match=f"Parameter '{name}' must be a finite number; got None"):
        normalize_columns(cols, "imperial", nulls=False)
    with pytest.raises(InputError, match=f"'{name}'"):
        drcore.evaluate_columns(cols, "imperial", nulls=False)
