"""The columnar answer: a fixed set of columns per request whatever the data, ``fields=``
computing only what it names, scalars broadcast, bad rows collected."""

from __future__ import annotations

from typing import Any

import numpy as np
import pytest

import drcore
from drcore import InputError
from drcore.kernel import OUTPUTS
from drcore.physics.sensitivity import QUANTITIES
from drcore.report import columns as report_columns
from drcore.report.table import METHOD_COLUMNS, OTHER_MODE_COLUMNS, RATIO_COLUMNS

from .reference import degenerate_columns


def _columns(n: int, **changes: Any) -> dict[str, Any]:
    jet = drcore.examples()["jet-transport"]
    cols: dict[str, Any] = {
        k: np.full(n, float(v)) for k, v in jet.items() if k not in ("name", "units", "derivatives")
    }
    cols.update({k: np.full(n, float(v)) for k, v in jet["derivatives"].items()})
    cols.update(changes)
    return cols


def _names(answer: dict[str, Any]) -> dict[str, list[str]]:
    return {g: list(cols) for g, cols in answer.items() if g != "errors"}


def test_the_keys_do_not_depend_on_the_data() -> None:
    calm = drcore.evaluate_columns(_columns(3), "imperial")
    # Cn_beta < 0: some rows diverge or stop oscillating; the keys stay.
    wild = drcore.evaluate_columns(_columns(3, Cn_beta=np.array([0.1, -0.2, -2.0])), "imperial")
    assert _names(calm) == _names(wild)
    assert list(calm) == [*drcore.DEFAULT_METHODS, "other_modes", "ratios", "plausibility"]
    for m in drcore.DEFAULT_METHODS:
        assert list(calm[m]) == [c.name for c in METHOD_COLUMNS[m]]
        assert all(f"warn_{code}" in calm[m] for code in drcore.WARNING_CODES)
    assert list(calm["other_modes"]) == [c.name for c in OTHER_MODE_COLUMNS]
    assert list(calm["ratios"]) == [c.name for c in RATIO_COLUMNS]
    assert wild["exact"]["warn_divergent"].dtype == np.bool_


def test_columns_agree_with_the_row_reports() -> None:
    cols = _columns(2, Cl_pbar=np.array([-0.8, -0.1]))
    answer = drcore.evaluate_columns(cols, "imperial")
    rows = [
        {k: v for k, v in drcore.examples()["jet-transport"].items()}
        | {"derivatives": {**drcore.examples()["jet-transport"]["derivatives"], "Cl_pbar": lp}}
        for lp in (-0.8, -0.1)
    ]
    for i, rep in enumerate(drcore.evaluate_batch(rows)):
        for m in drcore.DEFAULT_METHODS:
            assert answer[m]["damping_ratio"][i] == rep["methods"][m]["damping_ratio"]
            z = rep["methods"][m]["eigenvalue"]
            assert answer[m]["eigenvalue"][i] == complex(z["re"], z["im"])
        assert answer["ratios"]["R_l_pbar"][i] == rep["ratios"]["R_l_pbar"]
        roll = rep["other_modes"]["roll"]
        assert answer["other_modes"]["roll_time_constant_s"][i] == roll["time_constant_s"]


def test_fields_compute_only_what_they_name() -> None:
    fields = ["damping_ratio", "natural_frequency_rad_s"]
    order = ["natural_frequency_rad_s", "damping_ratio"]  # the table's, whatever the request's
    answer = drcore.evaluate_columns(_columns(4), "imperial", fields=fields)
    assert _names(answer) == {m: order for m in drcore.DEFAULT_METHODS}
    lay = report_columns.layout(drcore.DEFAULT_METHODS, fields)
    assert report_columns.outputs(lay) == [
        f"{m}.{f}" for m in drcore.DEFAULT_METHODS for f in order
    ]
    assert set(report_columns.outputs(lay)) <= set(OUTPUTS)
    full = drcore.evaluate_columns(_columns(4), "imperial")
    for m in drcore.DEFAULT_METHODS:
        np.testing.assert_array_equal(answer[m]["damping_ratio"], full[m]["damping_ratio"])
    groups = drcore.evaluate_columns(
        _columns(2), "imperial", ["exact"], fields=["eigenvector", "roll", "R_l_pbar", "warnings"]
    )
    assert list(groups["exact"])[:6] == [
        f"eigenvector_{s}" for s in ["beta", "pbar", "rbar", "xi", "phi", "psi"]
    ]
    assert all(
        n.startswith("roll_") and not n.startswith("roll_spiral") for n in groups["other_modes"]
    )
    assert list(groups["ratios"]) == ["R_l_pbar"]


def test_an_unknown_field_names_the_nearest() -> None:
    with pytest.raises(InputError, match="did you mean 'damping_ratio'"):
        drcore.evaluate_columns(_columns(1), "imperial", fields=["damping_ration"])
    with pytest.raises(InputError, match="a list of field names"):
        drcore.evaluate_columns(_columns(1), "imperial", fields="damping_ratio")  # type: ignore[arg-type]


def test_scalars_broadcast() -> None:
    cols = {k: float(v[0]) for k, v in _columns(1).items()}
    cols["Cl_pbar"] = np.array([-0.8, -0.5, -0.2])
    answer = drcore.evaluate_columns(cols, "imperial", fields=["damping_ratio"])
    assert answer["exact"]["damping_ratio"].shape == (3,)


def test_bad_rows_are_collected() -> None:
    cols = _columns(3, span=np.array([120.0, -1.0, 120.0]))
    with pytest.raises(InputError, match="at index 1"):
        drcore.evaluate_columns(cols, "imperial")
    answer = drcore.evaluate_columns(cols, "imperial", errors="collect")
    assert list(answer["errors"]) == [1] and answer["errors"][1].param == "span"
    exact = answer["exact"]
    assert list(np.ma.getmaskarray(exact["damping_ratio"])) == [False, True, False]
    assert list(exact["evaluable"]) == [True, False, True]
    assert not exact["warn_divergent"][1]
    assert exact["damping_ratio"][0] == exact["damping_ratio"][2]


def test_a_column_without_gaps_has_no_mask_array() -> None:
    answer = drcore.evaluate_columns(_columns(3), "imperial", ["exact"])
    col = answer["exact"]["damping_ratio"]
    assert col.mask is np.ma.nomask and not np.ma.getmaskarray(col).any()
    assert np.ma.getmaskarray(answer["exact"]["time_to_double_s"]).all()


def test_batch_and_sweep_fields() -> None:
    jet = drcore.examples()["jet-transport"]
    [rep] = drcore.evaluate_batch([jet], fields=["damping_ratio", "eigenvector_beta"])
    assert set(rep) == {"name", "units", "methods"}
    assert all(set(r) == {"damping_ratio", "eigenvector"} for r in rep["methods"].values())
    s = drcore.sweep(jet, "ixx", [1.15e5, 2.3e5], ["exact", "improved"])
    for key in ("natural_frequency_rad_s", "damping_ratio", "period_s", "eigenvalue_per_s"):
        assert len(s["methods"]["exact"][key]) == 2
    assert "R_Ds" in s["methods"]["improved"] and "eigenvector_beta" not in s["methods"]["exact"]
    assert len(s["other_modes"]["roll_time_constant_s"]) == 2 and "ratios" in s
    small = drcore.sweep(jet, "ixx", [1.15e5], ["exact"], fields=["damping_ratio"])
    assert small["methods"] == {
        "exact": {"damping_ratio": small["methods"]["exact"]["damping_ratio"]}
    }
    assert "other_modes" not in small and "ratios" not in small


_OPTIONS = {"handling_qualities": {"class": "IV", "category": "A"}, "jacobian": ["Cn_beta", "ixx"]}
ALONE = [
    (("exact", "traditional", "improved", "full"), _OPTIONS, False),
    (("exact", "traditional", "improved", "full"), {}, False),
    (("exact", "traditional", "improved", "full"), {}, True),
    (("traditional",), {}, False),
    (("improved", "full"), {}, True),
    (("traditional", "full"), {}, True),
    (("full",), {}, True),
]


@pytest.mark.parametrize(
    ("methods", "options", "ixz"),
    ALONE,
    ids=[f"{'+'.join(m)}{'-hq' if o else ''}{'-ixz' if x else ''}" for m, o, x in ALONE],
)
def test_each_column_alone_is_the_column_of_the_whole_answer(
    methods: tuple[str, ...], options: dict[str, Any], ixz: bool
) -> None:
    """``fields`` computes only what a column needs (exact's roots only for what uses them, an
    eigenvector only where it, |phi/beta|, its handling qualities or the warnings are asked
    for): every column asked for alone is, bit for bit and mask for mask, the column of the
    whole answer, over a fleet that takes every path (LAPACK's rows, real roots, coupling, an
    eigenvector that cannot be formed; with ``ixz``, rows where exact and full differ in
    whether they need LAPACK, whose second pass takes both)."""
    # Rows where each method's eigenvector cannot be formed, by construction on any machine.
    cols = degenerate_columns(300, seed=0, ixz=ixz)
    whole = drcore.evaluate_columns(cols, "imperial", methods, **options)
    assert all(whole[m]["warn_eigenvector_unavailable"].any() for m in methods)
    # (a fields list naming no jacobian column keeps every one: they are compared in each)
    names = {n: None for group in whole.values() for n in group}
    assert len(names) > 40
    for name in names:
        alone = drcore.evaluate_columns(cols, "imperial", methods, fields=[name], **options)
        assert any(name in group for group in alone.values()), name
        if name.startswith("d_"):
            assert {k: list(g) for k, g in alone.items()} == {
                m: [name] if m in ("exact", "improved") else [] for m in methods
            }
        for group, columns in alone.items():
            for key, got in columns.items():
                want = whole[group][key]
                np.testing.assert_array_equal(np.ma.getmaskarray(got), np.ma.getmaskarray(want))
                np.testing.assert_array_equal(
                    np.ma.getdata(got), np.ma.getdata(want), err_msg=f"{group}.{key} of {name}"
                )


def _example_columns(*rows: dict[str, Any]) -> dict[str, list[Any]]:
    flat = [
        {k: v for k, v in r.items() if k not in ("name", "units", "derivatives")} | r["derivatives"]
        for r in rows
    ]
    return {k: [f[k] for f in flat] for k in flat[0]}


FD_PARAMETERS = ["Cn_beta", "Cl_pbar", "ixx", "airspeed", "span"]


@pytest.mark.parametrize("example", ["jet-transport", "light-airplane"])
@pytest.mark.parametrize("parameter", FD_PARAMETERS)
def test_a_jacobian_column_named_alone_is_the_derivative(example: str, parameter: str) -> None:
    """Each d_<quantity>_d_<input> named alone in ``fields`` is the column of the whole answer
    (one computation) and the derivative of the answer's own values: a central difference of
    three rows (x (1 -+ h), x), h = 1e-6, agrees to 2e-6 relative (the difference's error is
    O(h^2), its rounding some 1e-16 / 1e-6 of the quantity), or to 1e-9 of quantity / input
    where the quantity does not depend on the input (improved's omega_d on I_xx)."""
    row = drcore.examples()[example]
    cols = _example_columns(row, row, row)
    h = 1e-6
    x = row["derivatives"].get(parameter, row.get(parameter))
    cols[parameter] = [x * (1 - h), x * (1 + h), x]
    methods = ["exact", "improved"]
    whole = drcore.evaluate_columns(cols, "imperial", methods, jacobian=[parameter, "izz"])
    for q in QUANTITIES:
        name = f"d_{q}_d_{parameter}"
        alone = drcore.evaluate_columns(
            cols, "imperial", methods, jacobian=[parameter, "izz"], fields=[name]
        )
        assert {m: list(g) for m, g in alone.items()} == {m: [name] for m in methods}
        for m in methods:
            np.testing.assert_array_equal(alone[m][name], whole[m][name])
            values = np.ma.getdata(whole[m][q])
            difference = (values[1] - values[0]) / (2 * h * x)
            # (a quantity that does not depend on the input: both zero to rounding)
            small = 1e-9 * abs(values[2] / x)
            np.testing.assert_allclose(
                alone[m][name][2], difference, rtol=2e-6, atol=small, err_msg=f"{m}.{name}"
            )


def test_a_jacobian_column_is_refused_where_none_is_given() -> None:
    cols = _columns(2)
    name = "d_damping_ratio_d_ixx"
    for jacobian in (None, ["izz"]):
        with pytest.raises(InputError, match="column of an input 'jacobian' lists") as info:
            drcore.evaluate_columns(cols, "imperial", fields=[name], jacobian=jacobian)
        assert info.value.param == "fields" and name in str(info.value)
    jet = drcore.examples()["jet-transport"]
    with pytest.raises(InputError, match="column of an input 'jacobian' lists"):
        drcore.evaluate_batch([jet], fields=[name])
    with pytest.raises(InputError, match="column of an input 'jacobian' lists"):
        drcore.sweep(jet, "ixx", [1.0e5], fields=[name])
    with pytest.raises(InputError, match="did you mean 'd_damping_ratio_d_ixx'"):
        drcore.evaluate_columns(
            cols, "imperial", fields=["d_damping_ratio_d_ixxx"], jacobian=["ixx"]
        )
    with pytest.raises(InputError, match="Parameter 'jacobian'"):
        drcore.evaluate_columns(cols, "imperial", jacobian=["chord"])
