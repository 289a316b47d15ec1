"""The zeta-omega_n chart operations (SVG only) and the fixes to every chart: markers where
drcore's zeta and omega_n put them, degenerate input drawn with a note or refused as a problem
(never a 500), titles styled (no ``class-=``), each chart stating what it shows."""

from __future__ import annotations

import re
import xml.etree.ElementTree as ET
from typing import Any

import httpx
import numpy as np
import pytest
from numpy.testing import assert_allclose

import drcore
from tests.core.test_charts import NS, RAISED, TABLE_VI, _axis, _markers

pytestmark = pytest.mark.anyio

JET = drcore.examples()["jet-transport"]
LIGHT = drcore.examples()["light-airplane"]
HQ = {"class": "III", "category": "B"}
SINGLE = "/v1/dutch-roll/zeta-omega/svg"
BATCH = "/v1/dutch-roll/zeta-omega/batch/svg"
SWEEP = "/v1/dutch-roll/zeta-omega/sweep/svg"


async def test_one_aircraft_markers_are_drcores_values(client: httpx.AsyncClient) -> None:
    response = await client.post(SINGLE, json={**JET, "handling_qualities": HQ})
    assert response.status_code == 200, response.text
    assert response.headers["content-type"].startswith("image/svg+xml")
    rep = drcore.evaluate(JET, handling_qualities=HQ)
    found = {m["method"]: m for m in _markers(response.text)}
    assert set(found) == set(rep["methods"])
    for method, res in rep["methods"].items():
        # To the chart's rounding: coordinates are written to 0.01 px, a few 1e-5 of the axes.
        assert_allclose(found[method]["omega_n"], res["natural_frequency_rad_s"], atol=2e-4)
        assert_allclose(found[method]["zeta"], res["damping_ratio"], atol=5e-5)
        level = rep["handling_qualities"]["dutch_roll"][method]["level"]
        assert found[method]["level"] == str(level)
    assert 'data-role="condition"' in response.text
    assert "V0 = 778.5 ft/s" in response.text  # the flight condition it shows


async def test_the_boundaries_are_table_vi(client: httpx.AsyncClient) -> None:
    """Each Level's boundary polyline against Table VI's values as the standard prints them,
    point by point: the required zeta max(min zeta, min zeta omega_n / omega_n) at each
    omega_n right of the Level's minimum omega_n."""
    response = await client.post(SINGLE, json={**JET, "handling_qualities": HQ})
    root = ET.fromstring(response.text)
    (ax, bx), (ay, by) = _axis(root, "xtick"), _axis(root, "ytick")
    lines = root.findall(".//s:polyline[@class='boundary']", NS)
    assert sorted(el.get("data-level") for el in lines) == ["1", "2", "3"]
    for el in lines:
        k = int(el.get("data-level", "0")) - 1
        pts = np.array([[float(v) for v in p.split(",")] for p in el.get("points", "").split()])
        w, z = (pts[1:, 0] - ax) / bx, (pts[1:, 1] - ay) / by  # the first point: the top
        zmin, zw, _ = TABLE_VI["III", "B"][k]
        want = [min(max(zmin, zw / x), 0.7) for x in w]
        assert_allclose(z, want, atol=5e-5)
        assert_allclose(w[0], 0.4, atol=2e-4)  # Table VI's minimum omega_n, every Level


async def test_a_batch_and_columns_draw_every_aircraft(client: httpx.AsyncClient) -> None:
    hq = {"class": "I", "category": "A"}
    rows = await client.post(BATCH, json={"aircraft": [JET, LIGHT], "handling_qualities": hq})
    assert rows.status_code == 200, rows.text
    reps = drcore.evaluate_batch([JET, LIGHT], handling_qualities=hq)
    found = _markers(rows.text)
    for method in ("exact", "traditional", "improved"):
        got = sorted((m["omega_n"], m["zeta"]) for m in found if m["method"] == method)
        want = sorted((r["methods"][method]["natural_frequency_rad_s"],
                       r["methods"][method]["damping_ratio"]) for r in reps)  # fmt: skip
        assert_allclose(got, want, atol=3e-4)
    cols = {k: [a[k], b[k]] for a, b in [(JET, LIGHT)]
            for k in JET if k not in ("name", "units", "derivatives")}  # fmt: skip
    cols |= {k: [JET["derivatives"][k], LIGHT["derivatives"][k]] for k in JET["derivatives"]}
    columns = await client.post(
        BATCH, json={"columns": cols, "units": "imperial", "handling_qualities": hq}
    )
    assert columns.status_code == 200, columns.text
    assert sorted((m["method"], round(m["zeta"], 3)) for m in _markers(columns.text)) == sorted(
        (m["method"], round(m["zeta"], 3)) for m in found
    )


async def test_a_sweep_is_a_path(client: httpx.AsyncClient) -> None:
    values = np.linspace(-0.05, -0.5, 12)
    body = {"aircraft": JET, "parameter": "Cn_rbar", "values": values.tolist(),
            "handling_qualities": HQ, "methods": ["exact"]}  # fmt: skip
    response = await client.post(SWEEP, json=body)
    assert response.status_code == 200, response.text
    result = drcore.sweep(JET, "Cn_rbar", values, ["exact"])["methods"]["exact"]
    found = _markers(response.text)
    assert len(found) == len(values)
    assert_allclose([m["zeta"] for m in found], result["damping_ratio"], atol=5e-5)
    assert_allclose([m["omega_n"] for m in found], result["natural_frequency_rad_s"], atol=2e-4)
    assert response.text.count('class="path"') == 1
    assert "Cn_rbar −0.05 → −0.5" in response.text


async def test_without_handling_qualities_no_boundaries(client: httpx.AsyncClient) -> None:
    """A schema-valid request without handling_qualities is drawn, markers and no Levels, and
    the chart says so."""
    sweep = {"aircraft": JET, "parameter": "ixx", "values": [1e5, 2e5]}
    for path, body in ((SINGLE, JET), (BATCH, {"aircraft": [JET]}), (SWEEP, sweep)):
        response = await client.post(path, json=body)
        assert response.status_code == 200, (path, response.text)
        assert "no handling_qualities given: no Level boundaries" in response.text
        assert 'class="boundary"' not in response.text
        assert _markers(response.text), path


DEGENERATE = [
    (SINGLE, {**JET, "derivatives": {**JET["derivatives"], "Cn_beta": -0.5}}),  # no oscillation
    (SINGLE, {**JET, "derivatives": {**JET["derivatives"], "Cl_pbar": 0.0}}),  # improved fails
    (SINGLE, {**JET, "ixx": 1e300, "izz": 1e300}),
    (SINGLE, {**JET, "density": 5e-324}),
    (SWEEP, {"aircraft": JET, "parameter": "Cn_beta", "values": [-0.5, 0.0, 0.1, 0.2]}),
    (SWEEP, {"aircraft": JET, "parameter": "Cl_pbar", "values": [-0.3, -0.29999999999999]}),
    (BATCH, {"aircraft": [JET, {**JET, "derivatives": {**JET["derivatives"], "Cn_beta": -0.5}}]}),
]


@pytest.mark.parametrize(("path", "body"), DEGENERATE)
async def test_degenerate_input_draws_a_chart_or_is_a_problem(
    make_client: Any, path: str, body: dict[str, Any]
) -> None:
    async with make_client() as client:
        response = await client.post(path, json={**body, "handling_qualities": HQ})
    assert response.status_code in (200, 422), response.text
    if response.status_code == 200:
        ET.fromstring(response.text)  # well-formed
        assert "nan" not in response.text.lower().replace("name", "")
        assert "inf" not in re.sub(r"[a-z]inf|inf[a-z]", "", response.text.lower())
    else:
        assert response.headers["content-type"] == "application/problem+json"


async def test_no_oscillation_is_a_note(client: httpx.AsyncClient) -> None:
    ac = {**JET, "derivatives": {**JET["derivatives"], "Cn_beta": -0.5}}
    response = await client.post(SINGLE, json={**ac, "handling_qualities": HQ})
    assert response.status_code == 200
    notes = " ".join(t.text or "" for t in ET.fromstring(response.text).iter()
                     if t.get("class") == "note")  # fmt: skip
    assert "exact: 1 point with no oscillatory Dutch roll (not drawn)" in notes
    assert _markers(response.text) == []


CHARTS = [
    ("/v1/dutch-roll/sweep", {"aircraft": JET, "parameter": "ixx", "values": [1e5, 2e5]}),
    ("/v1/dutch-roll/sweep/svg", {"aircraft": JET, "parameter": "ixx", "values": [1e5, 2e5]}),
    ("/v1/dutch-roll/mode-shape", JET),
    ("/v1/dutch-roll/mode-shape/svg", JET),
    ("/v1/dutch-roll/response", JET),
    ("/v1/dutch-roll/response/svg", JET),
    (SINGLE, {**JET, "handling_qualities": HQ}),
    (SWEEP, {"aircraft": JET, "parameter": "ixx", "values": [1e5, 2e5], "handling_qualities": HQ}),
    (BATCH, {"aircraft": [JET, LIGHT], "handling_qualities": HQ}),
]


@pytest.mark.parametrize(("path", "body"), CHARTS)
async def test_every_chart_has_a_styled_title_and_states_its_condition(
    client: httpx.AsyncClient, path: str, body: dict[str, Any]
) -> None:
    params = None if path.endswith("/svg") else {"format": "svg"}
    response = await client.post(path, json=body, params=params)
    assert response.status_code == 200, response.text
    svg = response.text
    assert "class-=" not in svg
    root = ET.fromstring(svg)
    [title] = root.findall(".//s:text[@class='title']", NS)
    assert ".title{" in svg and title.text
    assert root.findall(".//s:text[@data-role='condition']", NS), path


async def test_the_response_chart_names_its_disturbance(client: httpx.AsyncClient) -> None:
    body = {**JET, "initial": {"beta_deg": 2.0, "p_deg_s": -1.0}}
    response = await client.post("/v1/dutch-roll/response", json=body, params={"format": "svg"})
    assert "Free response after β0 = 2°, p0 = −1°/s (exact model)" in response.text


@pytest.mark.parametrize(
    "y", ["eigenvalue", "eigenvalue_per_s", "damping_ratio", "natural_frequency_rad_s",
          "damping_rate_per_s"],
)  # fmt: skip
async def test_the_sweep_chart_plots_y(client: httpx.AsyncClient, y: str) -> None:
    values = [-0.1, -0.2, -0.3]
    body = {"aircraft": JET, "parameter": "Cn_rbar", "values": values, "methods": ["exact"]}
    response = await client.post("/v1/dutch-roll/sweep/svg", json=body, params={"y": y})
    assert response.status_code == 200, response.text
    root = ET.fromstring(response.text)
    panels = root.findall(".//s:g[@class='panel']", NS)
    assert len(panels) == (2 if y.startswith("eigenvalue") else 1)
    # The line's points against drcore's series, through the panel's own tick labels.
    series = drcore.sweep(JET, "Cn_rbar", values, ["exact"])["methods"]["exact"][y]
    want = [z["re"] for z in series] if y.startswith("eigenvalue") else series
    panel = panels[0]
    labels = [t for t in panel.findall("s:text", NS) if t.get("text-anchor") == "end"]
    ticks = np.array([float((t.text or "").replace("−", "-")) for t in labels])
    pix = np.array([float(t.get("y", "nan")) - 4.0 for t in labels])
    b, a = np.polyfit(ticks, pix, 1)
    [line] = panel.findall("s:polyline", NS)
    got = [(float(p.split(",")[1]) - a) / b for p in line.get("points", "").split()]
    span = abs(ticks[-1] - ticks[0])
    assert_allclose(got, want, atol=1e-4 * span)
    bad = await client.post("/v1/dutch-roll/sweep/svg", json=body, params={"y": "period"})
    assert bad.status_code == 422


async def test_the_mode_shape_labels_clear_each_other(client: httpx.AsyncClient) -> None:
    """The ring values sit at 105 degrees, apart from the 120-degree label; no two state labels
    closer than 18 px, and none within 30 px of the origin (the jet's p, r arrows are short)."""
    response = await client.post("/v1/dutch-roll/mode-shape", json=JET, params={"format": "svg"})
    root = ET.fromstring(response.text)
    symbols = [t for t in root.findall(".//s:text", NS) if t.get("font-size") == "16"]
    pos = np.array([[float(t.get("x", "nan")), float(t.get("y", "nan")) - 5] for t in symbols])
    assert len(pos) == 5
    d = np.hypot(*(pos[:, None, :] - pos[None, :, :]).transpose(2, 0, 1))
    assert d[np.triu_indices(len(pos), 1)].min() >= 18.0
    assert (np.hypot(pos[:, 0] - 330.0, pos[:, 1] - 345.0) >= 30.0).all()
    rings = root.findall(".//s:text[@class='ring-label']", NS)
    [deg120] = [t for t in root.findall(".//s:text", NS) if t.text == "120°"]
    for ring in rings:
        gap = np.hypot(float(ring.get("x", "0")) - float(deg120.get("x", "0")),
                       float(ring.get("y", "0")) - float(deg120.get("y", "0")))  # fmt: skip
        assert gap > 40.0


async def test_the_chart_operations_answer_only_svg(client: httpx.AsyncClient) -> None:
    document = (await client.get("/openapi.json")).json()
    for path in (SINGLE, BATCH, SWEEP):
        op = document["paths"][path]["post"]
        assert list(op["responses"]["200"]["content"]) == ["image/svg+xml"], path
        for name, example in op["requestBody"]["content"]["application/json"]["examples"].items():
            response = await client.post(path, json=example["value"])
            assert response.status_code == 200, (path, name, response.text)
    sweep = document["paths"]["/v1/dutch-roll/sweep/svg"]["post"]
    [y] = [p for p in sweep["parameters"] if p["name"] == "y"]
    assert y["schema"]["enum"] == ["eigenvalue", "eigenvalue_per_s", "damping_ratio",
                                   "natural_frequency_rad_s", "damping_rate_per_s"]  # fmt: skip


async def test_the_single_chart_body_is_bounded(client: httpx.AsyncClient) -> None:
    response = await client.post(SINGLE, json={**JET, "name": "x" * 70_000})
    assert response.status_code == 413
    assert response.headers["content-type"] == "application/problem+json"


async def test_the_increment_is_drawn_where_it_sets_the_level(client: httpx.AsyncClient) -> None:
    """The aircraft whose Level the increment sets (tests/core/test_charts.py's RAISED) over
    HTTP: its marker at the report's Level, its own raised Level 1 boundary above it."""
    response = await client.post(SINGLE, json={**RAISED, "handling_qualities": HQ,
                                               "methods": ["exact", "improved"]})  # fmt: skip
    assert response.status_code == 200, response.text
    report = drcore.evaluate(RAISED, ["exact", "improved"], handling_qualities=HQ)
    root = ET.fromstring(response.text)
    for m in ("exact", "improved"):
        level = report["handling_qualities"]["dutch_roll"][m]["level"]
        [marker] = [p for p in _markers(response.text) if p["method"] == m]
        assert marker["level"] == str(level) == "2"
        curves = root.findall(f".//s:polyline[@class='raised-boundary'][@data-method='{m}']", NS)
        assert [c.get("data-level") for c in curves] == ["1"]
        [tick] = root.findall(f".//s:line[@class='raised-minimum'][@data-method='{m}']"
                              "[@data-level='1']", NS)  # fmt: skip
        minimum = report["handling_qualities"]["dutch_roll"][m]["requirements"][0]["minimum"][0]
        assert_allclose(float(tick.get("data-zeta-min", "nan")), minimum, rtol=1e-14)
        assert marker["zeta"] < minimum


async def test_a_batch_chart_leaves_an_invalid_aircraft_out_and_says_so(
    client: httpx.AsyncClient,
) -> None:
    """As the batch answers an invalid aircraft with an error in its place, its chart draws
    the others and lists it; only when none is valid is it a 422 (nothing to draw)."""
    bad = {**JET, "span": -1.0}
    rows = await client.post(BATCH, json={"aircraft": [JET, bad, LIGHT], "handling_qualities": HQ,
                                          "methods": ["exact"]})  # fmt: skip
    assert rows.status_code == 200, rows.text
    root = ET.fromstring(rows.text)
    assert len(_markers(rows.text)) == 2
    assert root.findall(".//s:g[@class='left-out']", NS)[0].get("data-rows") == "1"
    notes = " ".join(t.text or "" for t in root.iter() if t.get("class") == "note")
    assert "aircraft 1: span: Input should be greater than 0; got -1.0" in notes  # the schema's
    # drcore's refusal (I_xz beyond sqrt(I_xx I_zz)) is left out as the schema's is.
    ixz = {**JET, "ixz": 2 * (JET["ixx"] * JET["izz"]) ** 0.5}
    unnamed = {k: v for k, v in JET.items() if k != "name"}
    body = {"aircraft": [bad, unnamed, ixz], "handling_qualities": HQ, "methods": ["exact"]}
    mixed = await client.post(BATCH, json=body)
    assert mixed.status_code == 200, mixed.text
    assert 'data-rows="0 2"' in mixed.text and len(_markers(mixed.text)) == 1
    assert ">3 aircraft<" in mixed.text and "aircraft 0, 2" in mixed.text
    assert "<title>aircraft 1: ζ" in mixed.text  # labelled by its place in the whole batch
    batch = await client.post("/v1/dutch-roll/batch", json={"aircraft": [JET, bad, LIGHT]})
    assert [("error" in r) for r in batch.json()["results"]] == [False, True, False]

    cols = {k: [JET[k], JET[k], LIGHT[k]] for k in ("wing_area", "weight", "ixx", "izz",
                                                    "airspeed", "density")}  # fmt: skip
    cols["span"] = [JET["span"], -1.0, LIGHT["span"]]
    cols |= {k: [JET["derivatives"][k]] * 2 + [LIGHT["derivatives"][k]]
             for k in JET["derivatives"]}  # fmt: skip
    columns = await client.post(BATCH, json={"columns": cols, "units": "imperial",
                                             "handling_qualities": HQ})  # fmt: skip
    assert columns.status_code == 200, columns.text
    assert 'data-rows="1"' in columns.text and len(_markers(columns.text)) == 6
    every = await client.post(BATCH, json={"aircraft": [bad, bad], "handling_qualities": HQ})
    assert every.status_code == 422
    assert every.json()["errors"][0]["loc"] == ["body", "aircraft", 0, "span"]
