"""drcore.charts: the zeta-omega_n chart's markers, paths and clouds where drcore's numbers put
them (read back through the chart's own tick labels), its Level boundaries against Table VI's
values as MIL-F-8785C prints them, and the chart without handling qualities."""

from __future__ import annotations

import xml.etree.ElementTree as ET
from typing import Any

import numpy as np
import pytest
from numpy.testing import assert_allclose

import drcore
import drcore.charts

JET = drcore.examples()["jet-transport"]
LIGHT = drcore.examples()["light-airplane"]
HQ = {"class": "III", "category": "B"}
NS = {"s": "http://www.w3.org/2000/svg"}


def _axis(root: ET.Element, kind: str) -> tuple[float, float]:
    """The chart's linear map pixel = a + b value, read from its tick labels' positions."""
    ticks = root.findall(f".//s:text[@class='{kind}']", NS)
    values = np.array([float(t.get("data-value", "nan")) for t in ticks])
    where = np.array([float(t.get("x" if kind == "xtick" else "y", "nan")) for t in ticks])
    if kind == "ytick":
        where -= 4.0  # the labels sit 4 px below their grid line
    b, a = np.polyfit(values, where, 1)
    return float(a), float(b)


def _markers(svg: str) -> list[dict[str, Any]]:
    root = ET.fromstring(svg)
    (ax, bx), (ay, by) = _axis(root, "xtick"), _axis(root, "ytick")
    out = []
    for el in root.iter():
        if "marker" not in (el.get("class") or "").split():
            continue
        if el.tag.endswith("circle"):
            px, py = float(el.get("cx", "nan")), float(el.get("cy", "nan"))
        elif el.tag.endswith("rect"):
            px = float(el.get("x", "nan")) + float(el.get("width", "nan")) / 2
            py = float(el.get("y", "nan")) + float(el.get("height", "nan")) / 2
        else:  # a polygon: its points' mean across (diamond) or its apex's x (triangle)
            pts = np.array([[float(v) for v in p.split(",")]
                            for p in el.get("points", "").split()])  # fmt: skip
            px, py = float(pts[0, 0]), float(pts[[0, 2], 1].mean())
        out.append({"method": el.get("data-method"), "omega_n": (px - ax) / bx,
                    "zeta": (py - ay) / by, "level": el.get("data-level")})  # fmt: skip
    return out


# Table VI as MIL-F-8785C prints it (SPEC section 6): per Level the minimum zeta, zeta omega_n
# (rad/s) and omega_n (rad/s), typed from the table, not read from drcore.
TABLE_VI = {
    ("I", "A"): ((0.19, 0.35, 1.0), (0.02, 0.05, 0.4), (0.0, 0.0, 0.4)),
    ("III", "B"): ((0.08, 0.15, 0.4), (0.02, 0.05, 0.4), (0.0, 0.0, 0.4)),
    ("II-L", "C"): ((0.08, 0.10, 0.4), (0.02, 0.05, 0.4), (0.0, 0.0, 0.4)),
    ("IV", "C"): ((0.08, 0.15, 1.0), (0.02, 0.05, 0.4), (0.0, 0.0, 0.4)),
}


@pytest.mark.parametrize(("cls", "cat"), list(TABLE_VI))
def test_table_vi_is_the_standards(cls: str, cat: str) -> None:
    name, at = drcore.charts.table_vi({"class": cls, "category": cat})
    assert name == f"MIL-F-8785C Table VI, Class {cls}, Category {cat}"
    for w in (0.3, 0.5, 1.0, 1.7, 4.0):
        zeta, omega = at(w)
        for k, (zmin, zw, wmin) in enumerate(TABLE_VI[cls, cat]):
            want = max(zmin, zw / w)
            if cls == "III":
                want = min(want, 0.7)
            assert_allclose(zeta[k], want, rtol=1e-15)
            assert omega[k] == wmin


def test_markers_are_drcores_values() -> None:
    svg = drcore.charts.zeta_omega([JET, LIGHT], {"class": "I", "category": "A"})
    reps = drcore.evaluate_batch([JET, LIGHT], handling_qualities={"class": "I", "category": "A"})
    found = _markers(svg)
    assert len(found) == 6
    for m in ("exact", "traditional", "improved"):
        got = sorted((p["omega_n"], p["zeta"]) for p in found if p["method"] == m)
        want = sorted((r["methods"][m]["natural_frequency_rad_s"],
                       r["methods"][m]["damping_ratio"]) for r in reps)  # fmt: skip
        assert_allclose(got, want, atol=3e-4)


def test_columns_draw_as_rows_do() -> None:
    cols = {k: [JET[k], LIGHT[k]] for k in JET if k not in ("name", "units", "derivatives")}
    cols |= {k: [JET["derivatives"][k], LIGHT["derivatives"][k]] for k in JET["derivatives"]}
    rows = _markers(drcore.charts.zeta_omega([JET, LIGHT], HQ))
    columns = _markers(drcore.charts.zeta_omega(cols, HQ, units="imperial"))
    key = lambda p: (p["method"], round(p["zeta"], 4), round(p["omega_n"], 3))  # noqa: E731
    assert sorted(map(key, rows)) == sorted(map(key, columns))
    assert [p["level"] for p in sorted(rows, key=key)] == [
        p["level"] for p in sorted(columns, key=key)
    ]


def test_without_handling_qualities_the_chart_says_so() -> None:
    svg = drcore.charts.zeta_omega(JET)
    assert "no handling_qualities given: no Level boundaries" in svg
    assert 'class="boundary"' not in svg and len(_markers(svg)) == 3


def test_the_aircraft_s_own_handling_qualities_and_a_bad_one() -> None:
    svg = drcore.charts.zeta_omega({**JET, "handling_qualities": HQ})
    assert svg.count('class="marker"') == 3
    with pytest.raises(drcore.InputError, match=r"handling_qualities\.class"):
        drcore.charts.zeta_omega(JET, {"class": "V", "category": "A"})


def test_a_cloud_of_samples_is_drawn_under_the_markers() -> None:
    """The Monte Carlo hook: (zeta, omega_n) samples per method, non-finite ones dropped."""
    rng = np.random.default_rng(3)
    z = 0.09 + 0.01 * rng.standard_normal(500)
    w = 1.45 + 0.05 * rng.standard_normal(500)
    z[:5] = np.nan
    svg = drcore.charts.zeta_omega(JET, HQ, ["exact"], cloud={"exact": (z, w)})
    root = ET.fromstring(svg)
    [cloud] = root.findall(".//s:g[@class='cloud']", NS)
    assert len(cloud.findall("s:circle", NS)) == 495
    (ax, bx), (ay, by) = _axis(root, "xtick"), _axis(root, "ytick")
    first = cloud.findall("s:circle", NS)[0]
    assert_allclose((float(first.get("cx", "nan")) - ax) / bx, w[5], atol=5e-3)
    assert_allclose((float(first.get("cy", "nan")) - ay) / by, z[5], atol=5e-4)


# An aircraft whose Level the increment sets: the jet with half its I_xx, twice its C_l,beta
# and C_n,rbar -0.3 has omega_n^2 |phi/beta| = 23.2 (rad/s)^2 (exact), zeta 0.106 at omega_n
# 1.575 rad/s: over Table VI's Level 1 minimum there (max(0.08, 0.15 / 1.575) = 0.095) but
# under the raised one (0.124): Level 2.
RAISED = {
    **JET,
    "name": "raised",
    "ixx": JET["ixx"] * 0.5,
    "derivatives": {
        **JET["derivatives"],
        "Cn_rbar": -0.3,
        "Cl_beta": 2 * JET["derivatives"]["Cl_beta"],
    },
}


def _raised_zeta(cls: str, cat: str, level: int, omega_n: float, phi_beta: float) -> float:
    """SPEC section 6 by hand: the required zeta with the increment of the minimum zeta omega_n,
    0.014, 0.009, 0.005 (Levels 1-3) times (omega_n^2 |phi/beta| - 20), Class III capped."""
    zmin, zw, _ = TABLE_VI[cls, cat][level - 1]
    x = omega_n**2 * phi_beta
    zw += (0.014, 0.009, 0.005)[level - 1] * max(x - 20.0, 0.0)
    want = max(zmin, zw / omega_n)
    return min(want, 0.7) if cls == "III" else want


def test_an_aircraft_whose_level_the_increment_sets_is_drawn_with_its_raised_boundary() -> None:
    report = drcore.evaluate(RAISED, ["exact"], handling_qualities=HQ)
    res, dutch = report["methods"]["exact"], report["handling_qualities"]["dutch_roll"]["exact"]
    z, w, pb = res["damping_ratio"], res["natural_frequency_rad_s"], res["phi_beta_ratio"]
    assert w * w * pb > 20.0 and dutch["level"] == 2
    base, raised = _raised_zeta("III", "B", 1, w, 0.0), _raised_zeta("III", "B", 1, w, pb)
    assert base < z < raised  # Level 1 by the shaded boundary, Level 2 by the raised one

    svg = drcore.charts.zeta_omega(RAISED, HQ, ["exact"])
    root = ET.fromstring(svg)
    [marker] = _markers(svg)
    assert marker["level"] == "2"
    (ax, bx), (ay, by) = _axis(root, "xtick"), _axis(root, "ytick")
    # The shaded Level 1 boundary passes under the marker (it omits the increment) ...
    [shaded] = root.findall(".//s:polyline[@class='boundary'][@data-level='1']", NS)
    pts = np.array([[float(v) for v in p.split(",")] for p in shaded.get("points", "").split()])
    under = np.interp(marker["omega_n"], (pts[1:, 0] - ax) / bx, (pts[1:, 1] - ay) / by)
    assert_allclose(under, base, atol=5e-4)
    assert under < marker["zeta"]
    # ... the raised one over it: its curve through the raised minimum at the marker's omega_n,
    # the tick there stating it, both the exact method's and the SPEC's value.
    [curve] = root.findall(".//s:polyline[@class='raised-boundary']", NS)
    assert (curve.get("data-level"), curve.get("data-method")) == ("1", "exact")
    pts = np.array([[float(v) for v in p.split(",")] for p in curve.get("points", "").split()])
    over = np.interp(marker["omega_n"], (pts[:, 0] - ax) / bx, (pts[:, 1] - ay) / by)
    assert_allclose(over, raised, atol=5e-4)
    assert over > marker["zeta"]
    ticks = {t.get("data-level"): t for t in root.findall(".//s:line[@class='raised-minimum']", NS)}
    assert set(ticks) == {"1", "2", "3"}  # every Level's minimum rises
    for level, tick in ticks.items():
        want = _raised_zeta("III", "B", int(level), w, pb)
        assert_allclose(float(tick.get("data-zeta-min", "nan")), want, rtol=1e-12)
        assert_allclose((float(tick.get("y1", "nan")) - ay) / by, want, atol=5e-4)
    assert_allclose(
        float(ticks["1"].get("data-zeta-min", "nan")),
        dutch["requirements"][0]["minimum"][0],
        rtol=1e-14,
    )  # the report's, too
    notes = " ".join(t.text or "" for t in root.iter() if t.get("class") == "note")
    assert "L1 min ζ 0.124 (not 0.0952): Level 2" in notes


def test_below_the_threshold_nothing_is_raised() -> None:
    """The paper's jet: omega_n^2 |phi/beta| = 10.7, under 20: no raised boundary or tick."""
    svg = drcore.charts.zeta_omega(JET, HQ)
    assert "raised-boundary" not in svg and "raised-minimum" not in svg
    assert "Shaded: the minima without the" in svg  # the note, wrapped


def test_a_sweep_through_the_raised_boundary_ticks_it_at_each_point() -> None:
    values = np.linspace(-0.1, -0.5, 9)
    svg = drcore.charts.zeta_omega_sweep(RAISED, "Cn_rbar", values, HQ, ["exact"])
    root = ET.fromstring(svg)
    ticks = root.findall(".//s:line[@class='raised-minimum']", NS)
    swept = drcore.sweep(RAISED, "Cn_rbar", values, ["exact"], handling_qualities=HQ)["methods"]
    s = swept["exact"]
    pairs = zip(s["natural_frequency_rad_s"], s["phi_beta_ratio"], strict=True)
    want = [_raised_zeta("III", "B", 1, w, pb) for w, pb in pairs]
    assert len(ticks) == len(values) and {t.get("data-level") for t in ticks} == {"1"}
    assert_allclose([float(t.get("data-zeta-min", "nan")) for t in ticks], want, rtol=1e-12)
    # The markers' Levels are drcore's, with the increment: Level 1 only above the ticks.
    for m, tick in zip(_markers(svg), ticks, strict=True):
        assert (m["level"] == "1") == (m["zeta"] > float(tick.get("data-zeta-min", "nan")))


def test_collected_errors_leave_the_invalid_aircraft_out_and_say_so() -> None:
    bad = {**JET, "span": -1.0}
    svg = drcore.charts.zeta_omega([JET, bad, LIGHT], HQ, ["exact"], errors="collect")
    root = ET.fromstring(svg)
    assert len(_markers(svg)) == 2
    [left] = root.findall(".//s:g[@class='left-out']", NS)
    assert left.get("data-rows") == "1"
    notes = " ".join(t.text or "" for t in root.iter() if t.get("class") == "note")
    assert "aircraft 1: span must be a finite number > 0; got -1.0" in notes
    cols = {k: [JET[k], bad[k], LIGHT[k]] for k in ("wing_area", "span", "weight", "ixx", "izz",
                                                    "airspeed")}  # fmt: skip
    cols["density"] = [JET["density"], JET["density"], LIGHT["density"]]
    cols |= {k: [JET["derivatives"][k], JET["derivatives"][k], LIGHT["derivatives"][k]]
             for k in JET["derivatives"]}  # fmt: skip
    svg = drcore.charts.zeta_omega(cols, HQ, ["exact"], units="imperial", errors="collect")
    assert len(_markers(svg)) == 2 and 'data-rows="1"' in svg
    with pytest.raises(drcore.InputError, match="span"):  # raised by default, as before
        drcore.charts.zeta_omega([JET, bad], HQ)
    with pytest.raises(drcore.InputError, match="span"):  # nothing valid: nothing to draw
        drcore.charts.zeta_omega([bad, bad], HQ, errors="collect")
