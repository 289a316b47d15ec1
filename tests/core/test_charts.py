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
