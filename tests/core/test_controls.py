"""Control derivatives as inputs and the control matrix B (SPEC section 10), against B built
here from the raw inputs (tests/core/reference.py's way) and numpy's solve of the mass matrix."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest
from numpy.testing import assert_allclose

import drcore
from drcore.avl import merge_avl, read_avl_st
from drcore.examples import CONTROL_DERIVATIVES
from drcore.inputs import normalize
from drcore.physics import controls

from .reference import G, random_columns, reference_matrices, row

CONTROLS = ("CY_da", "CY_dr", "Cl_da", "Cl_dr", "Cn_da", "Cn_dr")


def reference_system(ac: dict[str, Any], full: bool) -> tuple[np.ndarray, np.ndarray]:
    """(A_s, B_s) over (beta, p, r, phi) in seconds, from the SPEC's equations: M x^ = A x + B u
    in tau, M^-1 by numpy, then t = tau b / 2V0 and p = pbar 2V0 / b."""
    d = ac["derivatives"]
    g = ac.get("gravity") or G[ac["units"]]
    m = ac["mass"] if "mass" in ac else ac["weight"] / g
    rho, s, b, v = ac["density"], ac["wing_area"], ac["span"], ac["airspeed"]
    a, mm = reference_matrices(ac)
    bb = np.zeros((6, 2))
    for j, c in enumerate(("a", "r")):
        bb[0, j] = rho * s * b / (4 * m) * d.get(f"CY_d{c}", 0.0)
        bb[1, j] = rho * s * b**3 / (8 * ac["ixx"]) * d.get(f"Cl_d{c}", 0.0)
        bb[2, j] = rho * s * b**3 / (8 * ac["izz"]) * d.get(f"Cn_d{c}", 0.0)
    if not full:
        a[0, 1] = 0.0
        mm = np.eye(6)
    a, bb = np.linalg.solve(mm, a), np.linalg.solve(mm, bb)
    keep = [0, 1, 2, 4]
    ts = b / (2 * v)
    t = np.diag([1.0, ts, ts, 1.0])
    a4 = np.linalg.inv(t) @ a[np.ix_(keep, keep)] @ t / ts
    b4 = np.linalg.inv(t) @ bb[keep] / ts
    return a4, b4


def drcore_system(ac: dict[str, Any], full: bool) -> tuple[int, np.ndarray, np.ndarray]:
    batch = normalize([ac])
    a, b = np.empty((4, 4)), np.empty((4, 2))
    code, _ = controls.system(batch.raw[0], batch.given[0], bool(batch.imperial[0]), full, a, b)
    return code, a, b


def with_controls(name: str) -> dict[str, Any]:
    ac = drcore.examples()[name]
    ac["derivatives"] |= CONTROL_DERIVATIVES[name]
    return ac


def fleet(n: int, seed: int) -> list[dict[str, Any]]:
    cols = random_columns(n, seed=seed, ixz=True)
    rng = np.random.default_rng(seed + 1)
    for k in CONTROLS:
        cols[k] = rng.uniform(-0.3, 0.3, n)
    return [row(cols, i) for i in range(n)]


@pytest.mark.parametrize("full", [False, True])
@pytest.mark.parametrize("name", ["light-airplane", "jet-transport"])
def test_the_system_in_seconds_is_the_reference(name: str, full: bool) -> None:
    ac = with_controls(name)
    code, a, b = drcore_system(ac, full)
    ra, rb = reference_system(ac, full)
    assert code == 0
    assert_allclose(a, ra, rtol=1e-12, atol=1e-15 * np.abs(ra).max())
    assert_allclose(b, rb, rtol=1e-12, atol=1e-15 * np.abs(rb).max())


@pytest.mark.parametrize("full", [False, True])
def test_a_random_fleet_with_ixz_matches(full: bool) -> None:
    for ac in fleet(300, seed=5):
        code, a, b = drcore_system(ac, full)
        ra, rb = reference_system(ac, full)
        assert code == 0
        assert_allclose(a, ra, rtol=1e-11, atol=1e-14 * np.abs(ra).max())
        assert_allclose(b, rb, rtol=1e-11, atol=1e-14 * np.abs(rb).max())


def test_the_full_model_folds_ixz_into_b() -> None:
    ac = with_controls("jet-transport")
    ac["ixz"] = 0.1 * np.sqrt(ac["ixx"] * ac["izz"])
    _, _, exact = drcore_system(ac, False)
    _, _, full = drcore_system(ac, True)
    # The side force row does not see I_xz; the roll and yaw rows do.
    assert_allclose(full[0], exact[0], rtol=1e-15)
    assert np.all(np.abs(full[1:3] - exact[1:3]) > 5e-3 * np.abs(exact[1:3]))


@pytest.mark.parametrize(
    ("given", "aileron", "rudder"),
    [
        ({}, False, False),
        ({"Cl_da": -0.1}, True, False),
        ({"CY_dr": 0.1}, False, True),
        ({"Cn_da": 0.0, "Cn_dr": -0.1}, True, True),
    ],
)
def test_a_control_exists_when_any_of_its_derivatives_is_given(
    given: dict[str, float], aileron: bool, rudder: bool
) -> None:
    ac = drcore.examples()["jet-transport"]
    ac["derivatives"] |= given
    batch = normalize([ac])
    assert controls.has_control(batch.given[0], controls.AILERON) is aileron
    assert controls.has_control(batch.given[0], controls.RUDDER) is rudder


def test_an_absent_derivative_of_a_present_control_is_zero() -> None:
    ac = drcore.examples()["light-airplane"]
    ac["derivatives"] |= {"Cn_dr": -0.072}
    _, _, b = drcore_system(ac, False)
    _, rb = reference_system(ac, False)
    assert b[0, 1] == 0.0 and b[1, 1] == 0.0 and b[2, 1] < 0.0
    assert_allclose(b, rb, rtol=1e-12, atol=1e-300)


def test_the_free_modes_do_not_read_the_controls() -> None:
    for name in ("light-airplane", "jet-transport"):
        plain = drcore.evaluate(drcore.examples()[name], drcore.METHODS)
        with_c = drcore.evaluate(with_controls(name), drcore.METHODS)
        assert with_c == plain


@pytest.mark.parametrize("name", CONTROLS)
def test_a_non_finite_control_derivative_is_refused_by_name(name: str) -> None:
    ac = drcore.examples()["jet-transport"]
    ac["derivatives"][name] = float("inf")
    with pytest.raises(drcore.InputError) as err:
        drcore.evaluate(ac)
    assert err.value.param == name
    cols = {k: v for k, v in ac.items() if k not in ("name", "units", "derivatives")}
    cols |= {**ac["derivatives"], name: [0.1, float("nan")]}
    res = drcore.evaluate_columns(cols, "imperial", errors="collect")
    (err1,) = res["errors"].values()
    assert list(res["errors"]) == [1] and err1.param == name


def test_both_batch_forms_take_control_derivatives() -> None:
    ac = with_controls("jet-transport")
    rows = drcore.evaluate_batch([ac, drcore.examples()["jet-transport"]])
    assert rows[0]["methods"] == rows[1]["methods"]
    cols = {k: v for k, v in ac.items() if k not in ("name", "units", "derivatives")}
    cols |= ac["derivatives"] | {"Cn_dr": [-0.1, None]}
    res = drcore.evaluate_columns(cols, "imperial")
    assert "errors" not in res or not res["errors"]


def test_an_implausible_control_derivative_is_warned_of() -> None:
    ac = with_controls("jet-transport")
    ac["derivatives"]["Cn_dr"] = -6.0  # per degree mistaken for a radian's 100-fold
    warnings = drcore.evaluate(ac)["warnings"]
    (w,) = [w for w in warnings if w["code"] == "implausible_input"]
    assert w["inputs"] == ["Cn_dr"] and "-6" in w["message"]


def test_the_aircraft_class_round_trips_control_derivatives() -> None:
    ac = with_controls("light-airplane")
    obj = drcore.Aircraft.from_dict(ac)
    assert obj.Cn_dr == -0.072 and obj.to_dict()["derivatives"] == ac["derivatives"]
    plain = drcore.Aircraft.from_dict(drcore.examples()["light-airplane"])
    assert plain.Cn_dr is None and "Cn_dr" not in plain.to_dict()["derivatives"]


ST = """
 Sref =  8.0000       Cref =  1.0000       Bref =  8.0000
 Alpha =   5.00000
 Stability-axis derivatives...
 y  force CY |    CYa =   0.000000    CYb =  -0.250000
 x' mom.  Cl'|    Cla =   0.000000    Clb =  -0.061000
 z' mom.  Cn'|    Cna =   0.000000    Cnb =   0.061000
 y  force CY |    CYp =   0.121000    CYq =   0.000000    CYr =   0.211000
 x' mom.  Cl'|    Clp =  -0.452000    Clq =   0.000000    Clr =   0.105000
 z' mom.  Cn'|    Cnp =  -0.051000    Cnq =   0.000000    Cnr =  -0.071000

                  elevator     d01     Aileron      d02     rudder       d03
 z' force CL |   CLd01 =   0.008000   CLd02 =   0.000000   CLd03 =   0.000000
 y  force CY |   CYd01 =   0.000000   CYd02 =   0.000200   CYd03 =   0.003000
 x' mom.  Cl'|   Cld01 =   0.000000   Cld02 =  -0.004000   Cld03 =   0.000300
 z' mom.  Cn'|   Cnd01 =   0.000000   Cnd02 =   0.000100   Cnd03 =  -0.001800
"""


def test_avl_control_derivatives_are_read_by_name_per_degree_into_per_radian() -> None:
    st = read_avl_st(ST)
    per_rad = 180.0 / np.pi
    expected = {"CY_da": 0.0002, "Cl_da": -0.004, "Cn_da": 0.0001, "CY_dr": 0.003,
                "Cl_dr": 0.0003, "Cn_dr": -0.0018}  # fmt: skip
    assert_allclose([st[k] for k in expected], [v * per_rad for v in expected.values()],
                    rtol=1e-15)  # fmt: skip
    merged = merge_avl({"units": "si"}, st)
    assert merged["derivatives"]["Cn_dr"] == st["Cn_dr"]


def test_avl_control_numbers_can_be_given_and_are_checked() -> None:
    st = read_avl_st(ST, {"aileron": 3, "rudder": 2})
    assert_allclose(st["Cl_da"], 0.0003 * 180 / np.pi, rtol=1e-15)
    assert_allclose(st["Cn_dr"], 0.0001 * 180 / np.pi, rtol=1e-15)
    with pytest.raises(drcore.InputError) as err:
        read_avl_st(ST, {"rudder": 7})
    assert err.value.param == "avl.rudder" and "1, 2, 3" in str(err.value)


def test_an_avl_file_without_controls_gives_none() -> None:
    st = read_avl_st(ST.split("\n\n                  elevator")[0])
    assert not set(CONTROLS) & set(st)
