"""Input checking: every bad input is an InputError naming the parameter, the expectation and
what was got."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import drcore
from drcore import Aircraft, InputError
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
