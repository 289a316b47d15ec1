"""The approximation check (``agrees_with_exact``, ``approximation_disagrees``), AVL's names and
body-axis inertias (SPEC section 7)."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

import drcore
from tests.core.reference import random_columns


def _jet(**changes: Any) -> dict[str, Any]:
    jet = drcore.examples()["jet-transport"]
    return {**jet, "derivatives": {**jet["derivatives"], **changes}}


def test_the_issues_case_is_flagged() -> None:
    # C_n,beta = 0 on the jet: improved zeta -0.88 against exact +0.10, inside |R_l,pbar| 0.3.
    rep = drcore.evaluate(_jet(Cn_beta=0.0), ["improved"])
    imp = rep["methods"]["improved"]
    assert imp["within_validity"] and not imp["agrees_with_exact"]
    codes = {w["code"]: w["methods"] for w in rep["warnings"]}
    assert codes["approximation_disagrees"] == ["improved"]


def test_the_paper_aircraft_agree() -> None:
    for ac in drcore.examples().values():
        rep = drcore.evaluate(ac)
        assert rep["methods"]["improved"]["agrees_with_exact"] is True
        assert rep["methods"]["traditional"]["agrees_with_exact"] is True
        assert "approximation_disagrees" not in {w["code"] for w in rep["warnings"]}
        assert "agrees_with_exact" not in rep["methods"]["exact"]


def test_agreement_is_the_rule_over_a_fleet() -> None:
    cols = random_columns(3000, seed=3)
    res = drcore.evaluate_columns(cols, "imperial", ["exact", "traditional", "improved"])
    ex = res["exact"]["eigenvalue"]
    for m in ("traditional", "improved"):
        lam = res[m]["eigenvalue"]
        ok = ~(np.ma.getmaskarray(lam) | np.ma.getmaskarray(ex))
        e, a = np.ma.getdata(ex)[ok], np.ma.getdata(lam)[ok]
        expect = (np.abs(a - e) <= 0.1 * np.abs(e)) & (a.real * e.real >= 0)
        got = np.ma.getdata(res[m]["agrees_with_exact"])[ok]
        assert (got == expect).all()
        assert (res[m]["warn_approximation_disagrees"][ok] == ~expect).all()


def test_exact_is_solved_for_it_when_not_asked() -> None:
    cols = random_columns(500, seed=4)
    both = drcore.evaluate_columns(cols, "imperial", ["exact", "improved"])
    alone = drcore.evaluate_columns(cols, "imperial", ["improved"])
    a, b = both["improved"]["agrees_with_exact"], alone["improved"]["agrees_with_exact"]
    assert (np.ma.getdata(a) == np.ma.getdata(b)).all()


# AVL's names


AVL = {"CY_beta": "CYb", "CY_pbar": "CYp", "CY_rbar": "CYr", "Cl_beta": "Clb", "Cl_pbar": "Clp",
       "Cl_rbar": "Clr", "Cn_beta": "Cnb", "Cn_pbar": "Cnp", "Cn_rbar": "Cnr"}  # fmt: skip


def test_avl_names_are_aliases() -> None:
    jet = _jet()
    renamed = {**jet, "derivatives": {AVL[k]: v for k, v in jet["derivatives"].items()}}
    assert drcore.evaluate(renamed, drcore.METHODS) == drcore.evaluate(jet, drcore.METHODS)
    cols: dict[str, Any] = {
        k: v for k, v in jet.items() if k not in ("name", "units", "derivatives")
    }
    a = drcore.evaluate_columns({**cols, **jet["derivatives"]}, "imperial", ["exact"])
    b = drcore.evaluate_columns(
        {**cols, **{AVL[k]: v for k, v in jet["derivatives"].items()}}, "imperial", ["exact"]
    )
    assert a["exact"]["eigenvalue"][0] == b["exact"]["eigenvalue"][0]


def test_a_name_and_its_alias_is_an_error() -> None:
    with pytest.raises(drcore.InputError) as info:
        drcore.evaluate(_jet(Clp=-0.3))
    assert info.value.param == "derivatives.Clp"


# Body-axis inertias


def test_body_axes_rotate_into_stability_axes() -> None:
    jet = _jet()
    a = math.radians(6.0)
    ixx, izz, ixz = 1.15e5, 4.07e6, 2.0e4
    body = {**jet, "ixx": ixx, "izz": izz, "ixz": ixz, "inertia_axes": "body", "alpha_deg": 6.0}
    rep = drcore.evaluate(body, drcore.METHODS)
    s = rep["inertia_stability_axes"]
    # SPEC section 7, written out independently as a rotation of the inertia tensor.
    c, sn = math.cos(a), math.sin(a)
    rot = np.array([[c, 0.0, sn], [0.0, 1.0, 0.0], [-sn, 0.0, c]])
    tensor = np.array([[ixx, 0.0, -ixz], [0.0, 1.0, 0.0], [-ixz, 0.0, izz]])
    t = rot @ tensor @ rot.T
    assert s["ixx"] == pytest.approx(t[0, 0]) and s["izz"] == pytest.approx(t[2, 2])
    assert s["ixz"] == pytest.approx(-t[0, 2])
    assert s["ixx"] + s["izz"] == pytest.approx(ixx + izz)
    stab = {**jet, "ixx": s["ixx"], "izz": s["izz"], "ixz": s["ixz"]}
    assert rep["methods"] == drcore.evaluate(stab, drcore.METHODS)["methods"]


def test_zero_alpha_changes_nothing() -> None:
    jet = _jet()
    rep = drcore.evaluate({**jet, "inertia_axes": "body", "alpha_deg": 0.0})
    assert rep["inertia_stability_axes"] == {"ixx": jet["ixx"], "izz": jet["izz"], "ixz": 0.0}
    assert rep["methods"] == drcore.evaluate(jet)["methods"]


@pytest.mark.parametrize(
    ("changes", "param"),
    [
        ({"inertia_axes": "body"}, "alpha_deg"),
        ({"alpha_deg": 3.0}, "alpha_deg"),
        ({"inertia_axes": "wind", "alpha_deg": 3.0}, "inertia_axes"),
        ({"inertia_axes": "body", "alpha_deg": 120.0}, "alpha_deg"),
        ({"inertia_axes": "body", "alpha_deg": math.nan}, "alpha_deg"),
    ],
)
def test_bad_axes_name_the_field(changes: dict[str, Any], param: str) -> None:
    with pytest.raises(drcore.InputError) as info:
        drcore.evaluate({**_jet(), **changes})
    assert info.value.param == param


def test_the_unreliable_warning_predicts_failures() -> None:
    # docs/guide.md "Can I trust the approximation here?": >= 90% of failures caught, <= 10% false
    # alarms, here on a fleet of its own seed.
    cols = random_columns(20000, seed=21)
    res = drcore.evaluate_columns(cols, "imperial", ["improved"])["improved"]
    ok = np.asarray(res["evaluable"])
    fail = ~np.asarray(res["agrees_with_exact"])[ok]
    flag = res["warn_improved_unreliable"][ok]
    assert (flag & fail).sum() / fail.sum() >= 0.9
    assert (flag & ~fail).sum() / (~fail).sum() <= 0.1
    rep = drcore.evaluate(_jet(Cn_beta=0.0), ["improved"])
    assert "improved_unreliable" in {w["code"] for w in rep["warnings"]}
    assert "improved_unreliable" not in {w["code"] for w in drcore.evaluate(_jet())["warnings"]}
