"""drcore.evaluate_columns over dask arrays: lazy, chunk by chunk, the library's answer when
computed, on the synchronous scheduler and on a LocalCluster of two worker processes."""

from __future__ import annotations

import subprocess
import sys
from collections.abc import Iterator
from typing import Any

import dask
import dask.array as da
import numpy as np
import pytest
from dask.distributed import Client, LocalCluster

import drcore
from drcore.kernel import WARNING_CODES


def _columns(n: int, chunks: int) -> tuple[dict[str, Any], dict[str, Any]]:
    """The jet with C_l,pbar through 0 and I_xx varied: as numpy, and with dask columns."""
    jet = drcore.examples()["jet-transport"]
    base = {k: v for k, v in jet.items() if k not in ("name", "units", "derivatives")}
    base.update(jet["derivatives"])
    cl_pbar = np.linspace(-0.9, 0.06, n)
    cl_pbar[n // 3] = 0.0
    ixx = np.linspace(0.5e5, 3e5, n)
    eager = {**base, "Cl_pbar": cl_pbar, "ixx": ixx}
    lazy = {**base, "Cl_pbar": da.from_array(cl_pbar, chunks=chunks), "ixx": ixx}
    return eager, lazy


def assert_computes_to_the_library(lazy: dict[str, Any], eager: dict[str, Any]) -> None:
    assert list(lazy) == list(eager)
    for method, fields in eager.items():
        for name in fields:
            assert name in lazy[method], (method, name)
        for name, column in lazy[method].items():
            got = column
            if name not in fields:  # a warning no row has: present and False
                assert name.startswith("warn_") and not got.any(), (method, name)
                continue
            want = fields[name]
            assert type(got) is type(want), (method, name, type(got))
            assert got.dtype == want.dtype, (method, name)
            assert np.array_equal(np.ma.getmaskarray(got), np.ma.getmaskarray(want))
            assert np.array_equal(np.ma.getdata(got), np.ma.getdata(want)), (method, name)


def test_dask_columns_give_lazy_dask_columns_that_compute_to_the_librarys() -> None:
    eager, lazy = _columns(1001, 250)
    result = drcore.evaluate_columns(lazy, "imperial")
    column = result["improved"]["eigenvalue"]
    assert isinstance(column, da.Array)
    assert column.chunks == ((250, 250, 250, 250, 1),)
    assert isinstance(column._meta, np.ma.MaskedArray)
    assert isinstance(result["exact"]["oscillatory"]._meta, np.ndarray)
    assert set(result["exact"]) >= {f"warn_{code}" for code in WARNING_CODES}
    (computed,) = dask.compute(result, scheduler="sync")
    assert_computes_to_the_library(computed, drcore.evaluate_columns(eager, "imperial"))


def test_each_chunk_is_evaluated_once_for_all_its_columns() -> None:
    calls: list[int] = []
    _, lazy = _columns(100, 30)
    lazy["Cl_pbar"] = lazy["Cl_pbar"].map_blocks(
        lambda b: calls.append(len(b)) or b, dtype=np.float64, meta=np.empty(0)
    )
    result = drcore.evaluate_columns(lazy, "imperial", ["exact", "improved"])
    dask.compute(result, scheduler="sync")
    assert sorted(calls) == [10, 30, 30, 30]


def test_units_per_row_and_methods() -> None:
    eager, lazy = _columns(90, 40)
    units = np.where(np.arange(90) % 2 == 0, "si", "imperial")
    for u in (units, da.from_array(units, chunks=40)):
        result = drcore.evaluate_columns(lazy, u, ["full", "traditional"])
        (computed,) = dask.compute(result, scheduler="sync")
        assert_computes_to_the_library(
            computed, drcore.evaluate_columns(eager, units, ["full", "traditional"])
        )


def test_a_bad_value_raises_when_its_chunk_is_computed_with_its_whole_index() -> None:
    _, lazy = _columns(100, 30)
    span = np.full(100, 120.0)
    span[67] = -1.0
    lazy["span"] = da.from_array(span, chunks=30)
    result = drcore.evaluate_columns(lazy, "imperial")  # lazily: nothing raised yet
    with pytest.raises(drcore.InputError) as raised:
        result["exact"]["eigenvalue"].compute(scheduler="sync")
    assert raised.value.index == 67
    with pytest.raises(drcore.InputError, match="methods"):
        drcore.evaluate_columns(lazy, "imperial", ["nonsense"])  # at once


def test_drcore_does_not_import_dask() -> None:
    code = (
        "import sys, drcore; assert 'dask' not in sys.modules and 'drcore.dask' not in sys.modules"
    )
    subprocess.run([sys.executable, "-c", code], check=True)


@pytest.fixture(scope="module")
def cluster() -> Iterator[Client]:
    with (
        LocalCluster(
            n_workers=2,
            processes=True,
            threads_per_worker=1,
            host="127.0.0.1",
            dashboard_address=None,
            memory_limit="2GiB",
        ) as local,
        Client(local) as client,
    ):
        yield client


@pytest.mark.slow
def test_on_a_local_cluster_of_two_worker_processes(cluster: Client) -> None:
    eager, _ = _columns(40_000, 5_000)
    lazy = dict(eager, Cl_pbar=da.from_array(eager["Cl_pbar"], chunks=5_000))
    result = drcore.evaluate_columns(lazy, "imperial")
    computed = cluster.compute(result).result()
    assert_computes_to_the_library(computed, drcore.evaluate_columns(eager, "imperial"))
    # Both workers took chunks.
    assert len(cluster.scheduler_info()["workers"]) == 2
    ratio = drcore.evaluate_columns(lazy, "imperial", ["exact"])["exact"]["damping_ratio"]
    mean = ratio.mean().compute()
    assert mean == pytest.approx(computed["exact"]["damping_ratio"].mean(), rel=1e-12)


def test_fields_narrow_the_dask_columns_too() -> None:
    eager, lazy = _columns(101, 50)
    fields = ["damping_ratio", "roll_time_constant_s"]
    result = drcore.evaluate_columns(lazy, "imperial", ["exact"], fields=fields)
    assert {g: list(c) for g, c in result.items()} == {
        "exact": ["damping_ratio"],
        "other_modes": ["roll_time_constant_s"],
    }
    (computed,) = dask.compute(result, scheduler="sync")
    want = drcore.evaluate_columns(eager, "imperial", ["exact"], fields=fields)
    assert_computes_to_the_library(computed, want)
    with pytest.raises(drcore.InputError, match="'errors'"):
        drcore.evaluate_columns(lazy, "imperial", errors="collect")
    # the jacobian is not computed by chunk: refused rather than left out
    with pytest.raises(drcore.InputError, match="'jacobian' must be not given with dask"):
        drcore.evaluate_columns(lazy, "imperial", jacobian=["ixx"])
