"""Input checking: every bad input is an InputError naming the parameter, the expectation and
what was got."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import drcore
from drcore import Aircraft, InputError, aircraft
from drcore.aircraft import check_columns, normalize_columns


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
    assert list(checked.rows) == [0, 1] and list(checked.errors) == [2]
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
    [[[], 1.0], [[1.0], [2.0]], [1.0, [2.0, 3.0]], ([1.0], 2.0), [{}, 1.0], [1.0, 2**70]],
    ids=["ragged", "nested", "ragged-late", "tuple", "dict", "big-int"],
)
@pytest.mark.parametrize("name", ["wing_area", "CY_pbar"])
def test_a_column_that_is_not_numbers_is_an_input_error(name: str, value: Any) -> None:
    """Not NumPy's ValueError: a ragged column once escaped it (a 500 in the service)."""
    cols = {**_columns(2), name: value}
    with pytest.raises(InputError, match=f"Parameter '{name}' must be a"):
        normalize_columns(cols, "imperial")


def test_c_reader_is_built() -> None:
    """The test environment must have the compiled column reader, or the suite would only
    check NumPy's path (and the columnar benchmark would measure it)."""
    from drcore import _splice

    assert aircraft._FLOATS is _splice.floats


@pytest.mark.parametrize(
    ("items", "plain"),
    [
        ([], True),
        ([1.5, -0.0, 5e-324, 1.7976931348623157e308], True),
        ([1, -(2**63), 2**63 - 1, 2**53 + 1, 0.5], True),
        ([1.0, True], False),
        ([1.0, None], False),
        ([1.0, "1.0"], False),
        ([1.0, np.float64(2.0)], False),
        ([1.0, 2**63], False),
        ([1.0, -(2**63) - 1], False),
        ([1.0, [2.0]], False),
    ],
)
def test_c_reader_reads_plain_numbers_only(items: list[Any], plain: bool) -> None:
    from drcore import _splice

    out = np.full(len(items), np.nan)
    assert _splice.floats(items, out) is plain
    if plain:  # as NumPy converts them, ints by way of int64
        want = np.asarray(items, dtype=np.int64 if all(type(x) is int for x in items) else None)
        np.testing.assert_array_equal(out, want.astype(np.float64), strict=True)


@pytest.mark.parametrize(
    "out",
    [np.empty(3), np.empty(2, dtype=np.int64), np.empty(2, dtype=np.float32), bytearray(16),
     np.empty(4)[::2], np.empty(2).astype(">f8")],
    ids=["length", "int64", "float32", "bytes", "strided", "big-endian"],
)  # fmt: skip
def test_c_reader_refuses_a_buffer_that_is_not_the_doubles(out: Any) -> None:
    from drcore import _splice

    with pytest.raises(ValueError, match="contiguous"):  # NumPy's words for the strided one
        _splice.floats([1.0, 2.0], out)


def test_c_reader_refuses_what_is_not_a_list_or_not_writable() -> None:
    from drcore import _splice

    with pytest.raises(TypeError, match="must be list"):
        _splice.floats((1.0, 2.0), np.empty(2))
    frozen = np.empty(2)
    frozen.flags.writeable = False
    with pytest.raises(ValueError, match="read-only"):
        _splice.floats([1.0, 2.0], frozen)


ITEMS = st.one_of(
    st.floats(width=64),
    st.integers(-(2**64), 2**64),
    st.sampled_from([True, False, None, "1.0", [], {}, [1.0], np.float64(3.0), np.int64(2)]),
)


def _outcome(cols: dict[str, Any]) -> Any:
    try:
        inp = normalize_columns(cols, "imperial")
    except InputError as exc:
        return str(exc)
    return {f: getattr(inp, f).tolist() for f in inp.__slots__}


@settings(max_examples=300, deadline=None)
@given(
    name=st.sampled_from(["span", "ixz", "CY_pbar", "Cl_pbar", "weight", "gravity"]),
    entries=st.dictionaries(st.integers(0, 2), ITEMS, max_size=2),
)
def test_c_reader_and_numpy_read_columns_alike(name: str, entries: dict[int, Any]) -> None:
    """With and without the C reader, the same inputs or the same error, whatever the list."""
    cols = _columns(3)
    if name not in cols:  # the optional ones the jet leaves out
        cols[name] = [{"ixz": 0.0, "gravity": 32.2}[name]] * 3
    for i, v in entries.items():
        cols[name][i] = v
    fast = _outcome(cols)
    with pytest.MonkeyPatch.context() as m:
        m.setattr(aircraft, "_FLOATS", None)
        slow = _outcome(cols)
    assert fast == slow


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
