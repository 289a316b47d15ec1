"""drcore.openmdao.DutchRollComp: its outputs are drcore's, its analytic partials agree with
OpenMDAO's central differences, and the docs' optimisation runs and lands on the Level 1
boundary that scipy finds on drcore.evaluate's own report."""

from __future__ import annotations

import contextlib
import io
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest
from numpy.testing import assert_allclose
from scipy.optimize import brentq

import drcore
from drcore.atmosphere import density, density_gradient

om = pytest.importorskip("openmdao.api")
from drcore.openmdao import DutchRollComp  # noqa: E402

JET = drcore.examples()["jet-transport"]
LIGHT = drcore.examples()["light-airplane"]
HQ = {"class": "III", "category": "B"}
DOCS = Path(__file__).resolve().parents[2] / "docs" / "openmdao.md"

SI = {
    "wing_area": 510.0, "span": 59.6, "mass": 2.9e5, "ixx": 2.5e7, "izz": 6.7e7,
    "airspeed": 230.0, "altitude": [3000.0, 8000.0, 11500.0],
}  # fmt: skip


def _problem(values: dict[str, Any] | None = None, **options: Any) -> tuple[Any, Any]:
    prob = om.Problem(reports=False)
    comp = DutchRollComp(**options)
    prob.model.add_subsystem("dr", comp, promotes=["*"])
    prob.setup()
    for name, value in (values or {}).items():
        prob.set_val(name, value)
    prob.run_model()
    return prob, comp


CASES = [
    pytest.param({"Cn_rbar": [-0.1, -0.165, -0.3]}, {"aircraft": JET}, id="jet-weight-density"),
    pytest.param({"altitude": [10000.0, 20000.0, 36089.24]},
                 {"aircraft": JET, "air_input": "altitude"}, id="jet-altitude"),
    pytest.param({"mass": [4000.0, 5000.0, 6000.0]}, {"aircraft": JET, "mass_input": "mass"},
                 id="jet-mass"),
    pytest.param({**SI, **{k: v for k, v in JET["derivatives"].items() if k != "CY_pbar"}},
                 {"units": "si", "air_input": "altitude"}, id="si-mass-altitude"),
    pytest.param({"Cl_pbar": [-0.3, -0.45, -0.6]}, {"aircraft": LIGHT, "level": 2},
                 id="light-level-2"),
]  # fmt: skip


@pytest.mark.parametrize(("values", "options"), CASES)
def test_partials_agree_with_central_differences(values: dict[str, Any], options: Any) -> None:
    """Each partial as an elasticity (dy/y)/(dx/x): relative 1e-6 against OpenMDAO's central
    differences with a relative step of 1e-6 (their truncation is ~1e-12, their rounding ~1e-10,
    the absolute tolerance 1e-9 of an elasticity that is zero in exact arithmetic)."""
    prob, comp = _problem(values, num_nodes=3, methods=["exact", "improved"],
                          handling_qualities=HQ, **options)  # fmt: skip
    data = prob.check_partials(method="fd", form="central", step=1e-6, step_calc="rel_avg",
                               out_stream=None)["dr"]  # fmt: skip
    assert len(data) == len(comp._outputs_named()) * len(comp._names)
    for (of, wrt), d in data.items():
        y = np.abs(prob.get_val(of.replace("_margin", "")))  # a margin scaled by its quantity
        x = np.abs(prob.get_val(wrt))
        analytic, fd = np.diag(d["J_fwd"]) * x / y, np.diag(d["J_fd"]) * x / y
        assert_allclose(analytic, fd, rtol=1e-6, atol=1e-9, err_msg=f"d {of} / d {wrt}")
        off = d["J_fd"] - np.diag(np.diag(d["J_fd"]))  # each node its own inputs only
        assert_allclose(off, 0.0, atol=0.0)


def _columns(ac: dict[str, Any], **override: Any) -> dict[str, Any]:
    top = {k: v for k, v in ac.items() if k not in ("name", "units", "derivatives")}
    return {**top, **ac["derivatives"], **override}


def test_outputs_are_evaluate_columns() -> None:
    cn = [-0.1, -0.165, -0.3]
    prob, comp = _problem({"Cn_rbar": cn}, num_nodes=3, methods=["exact", "improved"],
                          handling_qualities=HQ, aircraft=JET)  # fmt: skip
    names = [n for n in comp._names if n != "Cn_rbar"]
    cols = drcore.evaluate_columns(
        _columns(JET, Cn_rbar=np.array(cn)), "imperial", ["exact", "improved"],
        handling_qualities=HQ, jacobian=comp._names,
    )  # fmt: skip
    for m in ("exact", "improved"):
        for q in ("damping_ratio", "natural_frequency_rad_s", "damping_rate_per_s",
                  "damped_frequency_rad_s"):  # fmt: skip
            assert_allclose(prob.get_val(f"{m}:{q}"), cols[m][q], rtol=1e-15)
    totals = prob.compute_totals(of=["exact:damping_ratio"], wrt=["Cn_rbar", *names[:2]])
    for wrt in ("Cn_rbar", *names[:2]):
        expect = cols["exact"][f"d_damping_ratio_d_{wrt}"]
        assert_allclose(np.diag(totals["exact:damping_ratio", wrt]), expect, rtol=1e-15)
    # The margins: the report's value minus its Level 1 minimum, for each requirement.
    for i, c in enumerate(cn):
        rep = drcore.evaluate({**JET, "derivatives": {**JET["derivatives"], "Cn_rbar": c}},
                              ["exact"], handling_qualities=HQ)  # fmt: skip
        req = {r["quantity"]: r for r in rep["handling_qualities"]["dutch_roll"]["exact"]
               ["requirements"]}  # fmt: skip
        for out, q in (("damping_ratio_margin", "damping_ratio"),
                       ("natural_frequency_margin_rad_s", "natural_frequency_rad_s")):  # fmt: skip
            want = req[q]["value"] - req[q]["minimum"][0]
            assert_allclose(prob.get_val(f"exact:{out}")[i], want, rtol=1e-12, atol=1e-15)


def test_inputs_and_units() -> None:
    _, comp = _problem(aircraft=JET)
    assert comp._names == ("wing_area", "span", "weight", "ixx", "izz", "airspeed", "density",
                           "CY_beta", "CY_rbar", "Cl_beta", "Cl_pbar", "Cl_rbar", "Cn_beta",
                           "Cn_pbar", "Cn_rbar")  # fmt: skip
    meta = {m["prom_name"]: m for m in comp.get_io_metadata(("input",)).values()}
    assert [meta[k]["units"] for k in ("wing_area", "weight", "ixx", "airspeed", "density",
                                       "CY_beta", "Cn_rbar")] == [
        "ft**2", "lbf", "slug*ft**2", "ft/s", "slug/ft**3", "1/rad", None
    ]  # fmt: skip
    _, si = _problem(units="si", air_input="altitude")
    meta = {m["prom_name"]: m for m in si.get_io_metadata(("input",)).values()}
    assert [meta[k]["units"] for k in ("span", "mass", "ixx", "airspeed", "altitude")] == [
        "m", "kg", "kg*m**2", "m/s", "m"
    ]  # fmt: skip
    out = {m["prom_name"]: m["units"] for m in si.get_io_metadata(("output",)).values()}
    assert out == {
        "exact:damping_rate_per_s": "1/s",
        "exact:damped_frequency_rad_s": "rad/s",
        "exact:natural_frequency_rad_s": "rad/s",
        "exact:damping_ratio": None,
    }
    # OpenMDAO converts: the jet given in SI through a unit-aware connection is the same jet.
    prob = om.Problem(reports=False)
    ivc = prob.model.add_subsystem("ivc", om.IndepVarComp(), promotes=["*"])
    ivc.add_output("span", JET["span"] * 0.3048, units="m")
    prob.model.add_subsystem("dr", DutchRollComp(aircraft=JET), promotes=["*"])
    prob.setup()
    prob.run_model()
    assert_allclose(prob.get_val("exact:damping_ratio"), _problem(aircraft=JET)[0].get_val(
        "exact:damping_ratio"), rtol=1e-12)  # fmt: skip


def test_bad_input_is_an_analysis_error_naming_the_node() -> None:
    with pytest.raises(om.AnalysisError, match=r"node 1: .*span"):
        _problem({"span": [100.0, -1.0]}, num_nodes=2, aircraft=JET)
    with pytest.raises(om.AnalysisError, match=r"node 0: the exact Dutch roll is not an osc"):
        _problem({"Cn_beta": -0.5}, aircraft=JET)
    with pytest.raises(drcore.InputError, match="methods"):
        _problem(methods=["traditional"])


def test_density_gradient_is_the_slope_of_density() -> None:
    """Against a central difference of drcore.atmosphere.density, inside every layer."""
    z = np.array([-4000.0, 0.0, 5000.0, 15000.0, 25000.0, 40000.0, 49000.0, 60000.0, 80000.0])
    h = 1e-2
    fd = (density(z + h) - density(z - h)) / (2 * h)
    assert_allclose(density_gradient(z), fd, rtol=1e-7)
    ft = np.array([0.0, 36089.24 + 100.0, 60000.0])
    fd = (density(ft + 0.1, "imperial") - density(ft - 0.1, "imperial")) / 0.2
    assert_allclose(density_gradient(ft, "imperial"), fd, rtol=1e-7)


def _docs_example() -> tuple[str, str]:
    text = DOCS.read_text(encoding="utf-8")
    code = re.search(r"```python\n(.*?)```", text, re.S)
    shown = re.search(r"```python\n.*?```\n\n```text\n(.*?)```", text, re.S)
    assert code is not None and shown is not None
    return code.group(1), shown.group(1)


def test_the_docs_optimisation_runs_as_shown(tmp_path: Path, monkeypatch: Any) -> None:
    code, shown = _docs_example()
    monkeypatch.chdir(tmp_path)  # whatever OpenMDAO writes, it writes here
    out = io.StringIO()
    scope: dict[str, Any] = {}
    with contextlib.redirect_stdout(out):
        exec(compile(code, str(DOCS), "exec"), scope)
    printed = out.getvalue().splitlines()
    expected = shown.splitlines()
    assert printed[:2] == expected[:2]
    # The counts: SLSQP's path may differ by a step where a CPU's last bits differ.
    got = [int(x) for x in re.findall(r"\d+", printed[2])]
    want = [int(x) for x in re.findall(r"\d+", expected[2])]
    assert all(abs(g - w) <= 2 for g, w in zip(got, want, strict=True)), (printed, expected)

    # The boundary, independently: zeta minus Table VI's required zeta from drcore's report,
    # its root by scipy's brentq.
    def margin(c: float) -> float:
        ac = {**JET, "derivatives": {**JET["derivatives"], "Cn_rbar": c}}
        r = drcore.evaluate(ac, ["exact"], handling_qualities=HQ)
        [z] = [q for q in r["handling_qualities"]["dutch_roll"]["exact"]["requirements"]
               if q["quantity"] == "damping_ratio"]  # fmt: skip
        return float(z["value"] - z["minimum"][0])

    root = brentq(margin, -0.4, -0.165, xtol=1e-12)
    prob = scope["prob"]
    assert_allclose(prob.get_val("Cn_rbar")[0], root, rtol=1e-7)
    assert margin(root - 1e-6) > 0 > margin(root + 1e-6)
