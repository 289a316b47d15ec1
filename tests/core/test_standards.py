"""Requirement sets as data (drcore.standards): the default is SPEC section 6's reading of
MIL-F-8785C cell for cell (tests/core/test_handling.py holds every cell), a caller's own set is
checked and used, and the report names the set it was judged by."""

from __future__ import annotations

import copy
import math
from typing import Any

import numpy as np
import pytest

import drcore
from drcore.physics import handling as hq
from drcore.standards import NAMED, requirement_set

HQ = {"class": "III", "category": "A"}


def _jet(**derivatives: float) -> dict[str, Any]:
    jet = drcore.examples()["jet-transport"]
    jet["derivatives"] |= derivatives
    return jet


def _with(requirements: Any, **hq_fields: Any) -> dict[str, Any]:
    return {**HQ, **hq_fields, "requirements": requirements}


def test_the_default_is_named_and_echoed() -> None:
    rep = drcore.evaluate(_jet(), handling_qualities=HQ)
    assert rep["handling_qualities"]["standard"] == "MIL-F-8785C"
    same = drcore.evaluate(_jet(), handling_qualities=_with("MIL-F-8785C"))
    assert same == rep


def test_an_inline_copy_judges_alike_under_its_own_name() -> None:
    own = copy.deepcopy(NAMED["MIL-F-8785C"]) | {"name": "Company DR-1"}
    rep = drcore.evaluate(_jet(), handling_qualities=HQ)
    mine = drcore.evaluate(_jet(), handling_qualities=_with(own))
    assert mine["handling_qualities"].pop("standard") == "Company DR-1"
    rep["handling_qualities"].pop("standard")
    assert mine == rep


def test_the_textbook_reading_differs_where_the_copies_disagree() -> None:
    # A divergent spiral doubling in 11.5 s: Level 2 by category (8 s), Level 3 by the
    # textbook's Level 2 of 12 s for Class III.
    jet = _jet(Cl_rbar=0.8)
    default = drcore.evaluate(jet, handling_qualities=HQ)["handling_qualities"]["spiral"]
    textbook = drcore.evaluate(jet, handling_qualities=_with("MIL-F-8785C (textbook)"))[
        "handling_qualities"
    ]["spiral"]
    assert 8.0 < default["time_to_double_s"] < 12.0
    assert default["time_to_double_s"] == textbook["time_to_double_s"]
    assert (default["level"], default["minimum_s"]) == (2, [12.0, 8.0, 4.0])
    assert (textbook["level"], textbook["minimum_s"]) == (3, [20.0, 12.0, 4.0])


def test_the_textbook_reading_of_table_vi_category_c() -> None:
    for cls in ("II-L", "III"):
        row = hq.combination(hq.CLASSES.index(cls), hq.CAT_C, 0)
        assert requirement_set().table[row, hq.RQ_ZETA_OMEGA_N] == 0.10
        assert requirement_set("MIL-F-8785C (textbook)").table[row, hq.RQ_ZETA_OMEGA_N] == 0.15


def test_a_stricter_set_changes_the_level_by_its_values() -> None:
    own = copy.deepcopy(NAMED["MIL-F-8785C"]) | {"name": "Strict"}
    for rule in own["dutch_roll"]["rules"]:
        rule["zeta"] = [0.5, 0.3, 0.2]
    base = drcore.evaluate(_jet(), ["exact"], handling_qualities=HQ)
    strict = drcore.evaluate(_jet(), ["exact"], handling_qualities=_with(own))
    zeta = base["methods"]["exact"]["damping_ratio"]
    assert zeta < 0.2  # the jet's Dutch roll: no Level at all by the strict set
    assert base["handling_qualities"]["dutch_roll"]["exact"]["level"] is not None
    dr = strict["handling_qualities"]["dutch_roll"]["exact"]
    assert dr["level"] is None
    (z,) = [r for r in dr["requirements"] if r["quantity"] == "damping_ratio"]
    wn = base["methods"]["exact"]["natural_frequency_rad_s"]
    # The required zeta is the larger of the set's minimum and zeta omega_n over omega_n.
    zw = own["dutch_roll"]["rules"][2]["zeta_omega_n"]
    expected = [max(a, b / wn) for a, b in zip([0.5, 0.3, 0.2], zw, strict=True)]
    np.testing.assert_allclose(z["minimum"], [min(x, 0.7) for x in expected], rtol=1e-15)


def test_a_batch_mixes_sets_per_aircraft() -> None:
    own = copy.deepcopy(NAMED["MIL-F-8785C"]) | {"name": "Company DR-1"}
    items = [
        {**_jet(), "handling_qualities": HQ},
        {**_jet(), "handling_qualities": _with(own)},
        _jet(),
        {**_jet(Cl_rbar=0.8), "handling_qualities": _with("MIL-F-8785C (textbook)")},
    ]
    reps = drcore.evaluate_batch(items)
    names = [None if r["handling_qualities"] is None else r["handling_qualities"]["standard"]
             for r in reps]  # fmt: skip
    assert names == ["MIL-F-8785C", "Company DR-1", None, "MIL-F-8785C (textbook)"]
    assert reps[3]["handling_qualities"]["spiral"]["level"] == 3
    alone = drcore.evaluate(items[3])
    assert alone == reps[3]


def test_columns_take_a_set_for_every_row() -> None:
    jet = _jet(Cl_rbar=0.8)
    cols = {k: v for k, v in jet.items() if k not in ("name", "units", "derivatives")}
    cols |= {**jet["derivatives"], "Cl_rbar": [0.8, 0.8]}
    default = drcore.evaluate_columns(cols, "imperial", ["exact"], handling_qualities=HQ)
    other = _with("MIL-F-8785C (textbook)")
    textbook = drcore.evaluate_columns(cols, "imperial", ["exact"], handling_qualities=other)
    assert list(default["handling_qualities"]["spiral_level"]) == [2, 2]
    assert list(textbook["handling_qualities"]["spiral_level"]) == [3, 3]


def _broken(change: Any) -> dict[str, Any]:
    own = copy.deepcopy(NAMED["MIL-F-8785C"])
    change(own)
    return own


@pytest.mark.parametrize(
    ("requirements", "param", "fragment"),
    [
        ("MIL-STD-1797A", "handling_qualities.requirements", "'MIL-F-8785C'"),
        (_broken(lambda s: s["dutch_roll"]["rules"].pop()),
         "handling_qualities.requirements.dutch_roll.rules",
         "none for Class II-L, Category C"),
        (_broken(lambda s: s["dutch_roll"]["rules"][1].update(zeta=[0.1, 0.2, 0.0])),
         "handling_qualities.requirements.dutch_roll.rules[1].zeta", "Level 1 >= 2 >= 3"),
        (_broken(lambda s: s["roll"][0].update(max_time_constant_s=[1.4, 1.0, 10.0])),
         "handling_qualities.requirements.roll[0].max_time_constant_s", "Level 1 <= 2 <= 3"),
        (_broken(lambda s: s["spiral"][0].update(min_time_to_double_s=[12.0, "8", 4.0])),
         "handling_qualities.requirements.spiral[0].min_time_to_double_s[1]", "finite number"),
        (_broken(lambda s: s["roll_spiral"].update(min_zeta_omega_n=[0.5, 0.3])),
         "handling_qualities.requirements.roll_spiral.min_zeta_omega_n", "a list of 3"),
        (_broken(lambda s: s["dutch_roll"]["rules"][3].update(flight_phases=["CO"])),
         "handling_qualities.requirements.dutch_roll.rules[3].flight_phases", "Category 'A'"),
        (_broken(lambda s: s["dutch_roll"]["rules"][3].update(classes=["V"])),
         "handling_qualities.requirements.dutch_roll.rules[3].classes[0]", "'II-C'"),
        (_broken(lambda s: s.update(colour="red")),
         "handling_qualities.requirements.colour", "an unknown field"),
        (_broken(lambda s: s.pop("spiral")),
         "handling_qualities.requirements.spiral", "present"),
        (_broken(lambda s: s.update(name="")),
         "handling_qualities.requirements.name", "1 to 200 characters"),
        (_broken(lambda s: s["dutch_roll"]["zeta_cap"][0].update(value=math.inf)),
         "handling_qualities.requirements.dutch_roll.zeta_cap[0].value", "finite number"),
    ],
)  # fmt: skip
def test_a_bad_set_is_refused_by_the_part_that_is_wrong(
    requirements: Any, param: str, fragment: str
) -> None:
    with pytest.raises(drcore.InputError) as err:
        drcore.evaluate(_jet(), handling_qualities=_with(requirements))
    assert err.value.param == param
    assert fragment in str(err.value)


def test_a_bad_set_in_a_batch_names_its_aircraft_and_the_others_are_answered() -> None:
    bad = {**_jet(), "handling_qualities": _with("nonsense")}
    reps = drcore.evaluate_batch([_jet(), bad], errors="collect")
    assert isinstance(reps[1], drcore.InputError) and reps[1].index == 1
    assert reps[1].param == "handling_qualities.requirements"
    assert not isinstance(reps[0], Exception)


def _excused(classes: list[str]) -> dict[str, Any]:
    own = copy.deepcopy(NAMED["MIL-F-8785C"]) | {"name": "Class III excused"}
    own["dutch_roll"]["omega_n_excused"] = classes
    return own


@pytest.mark.parametrize(("cls", "level"), [("III", 2), ("II-L", None)])
def test_class_iii_may_be_excused_the_omega_n_minimum(cls: str, level: int | None) -> None:
    # C_n,beta and C_l,beta at 5%: omega_n 0.35 rad/s, under every Level's 0.4; zeta 0.40.
    jet = _jet(Cn_beta=0.05 * 0.129, Cl_beta=0.05 * -0.177)
    hq_b = {"class": cls, "category": "B"}
    exact = drcore.evaluate(jet, handling_qualities=hq_b)["methods"]["exact"]
    zeta, wn = exact["damping_ratio"], exact["natural_frequency_rad_s"]
    assert wn < 0.4
    # Table VI, Category B, by hand: Level 1 needs zeta >= max(0.08, 0.15 / omega_n) (fails
    # here), Level 2 zeta >= max(0.02, 0.05 / omega_n); omega_n >= 0.4 unless excused.
    assert zeta < 0.15 / wn and zeta >= max(0.02, 0.05 / wn)
    default = drcore.evaluate(jet, handling_qualities=hq_b)["handling_qualities"]
    excused = drcore.evaluate(jet, handling_qualities={**hq_b, "requirements": _excused(["III"])})
    assert default["dutch_roll"]["exact"]["level"] is None
    assert excused["handling_qualities"]["dutch_roll"]["exact"]["level"] == level
    assert excused["handling_qualities"]["standard"] == "Class III excused"


def test_an_excused_class_must_be_a_class() -> None:
    with pytest.raises(drcore.InputError, match=r"omega_n_excused\[0\].*one of 'I'"):
        drcore.evaluate(_jet(), handling_qualities=_with(_excused(["V"])))
