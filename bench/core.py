"""The core's figures, each a ratio against a baseline timed in the same run (best of several
repeats, interleaved, so that the machine's drift cancels). Prints one JSON line.

- ``columns_vs_eigvals``: ``evaluate_columns`` on 100,000 aircraft (exact, traditional, improved,
  eigenvectors included) on one thread, against ``numpy.linalg.eigvals`` on the same
  (100000, 6, 6) stack. Target <= 0.15.
- ``roots_vectors_vs_eigvals``: the same with ``fields=["eigenvalue", "eigenvector"]``, the
  scope of the prototype the first target came from (the roots and eigenvectors, no dimensional
  quantities, errors, components or warnings).
- ``narrow_vs_eigvals``: the same with ``fields=["damping_ratio", "natural_frequency_rad_s"]``
  (:data:`NARROW`): what a column needs is all that is computed (no eigenvectors here, and
  exact's roots because exact is asked for).
- ``batch_one_vs_evaluate``: ``evaluate_batch([a])`` against ``evaluate(a)``. Target <= 1.2.
- ``threads_2_vs_1``: ``evaluate_columns`` on 1,000,000 aircraft on two threads against one.
  Target <= 0.65.
- ``arithmetic_2_vs_1``: a parallel compiled loop of arithmetic alone (no memory written but
  its result), two threads against one, timed beside ``threads_2_vs_1``: what two threads can
  gain on the machine at that moment.
- ``peak_vs_result``: peak memory (tracemalloc: NumPy's allocations are traced) of
  ``evaluate_columns`` on 1,000,000 aircraft against the bytes of the arrays it returns.
  Target <= 1.5.
- ``write_floor_vs_eigvals``: a compiled loop that does nothing but write the columns'
  buffers (one float row per real output, one complex row per complex output, as the kernel
  lays them out for ``evaluate_columns``) for the same 100,000 aircraft, against the same
  ``eigvals``: what writing the answer costs by itself.
- ``structs_vs_dicts``: 10,000 reports made, written as JSON and let go, twenty at a time (as
  the service's batch does), as the Structs of ``drcore.report.encoded`` written by msgspec,
  against the same reports as dicts written by orjson. It decided the service's writer.

    python bench/core.py [--n 100000] [--big 1000000] [--repeat 7]
"""

from __future__ import annotations

import argparse
import json
import platform
import time
import tracemalloc
from collections.abc import Callable
from typing import Any

import numba
import numpy as np

import drcore
from drcore.inputs import normalize
from drcore.physics.checks import resolve
from drcore.physics.ratios import eq1, state4

NARROW = ["damping_ratio", "natural_frequency_rad_s"]
"""What an optimiser of the Dutch roll's handling qualities asks of each method."""


def random_fleet(n: int, seed: int = 0) -> dict[str, np.ndarray]:
    """Realistic aircraft around the paper's jet transport: log-uniform scale factors."""
    rng = np.random.default_rng(seed)
    base = drcore.examples()["jet-transport"]
    cols: dict[str, np.ndarray] = {}
    for key in ("wing_area", "span", "weight", "ixx", "izz", "airspeed", "density"):
        cols[key] = base[key] * np.exp(rng.uniform(-0.4, 0.4, n))
    for key, value in base["derivatives"].items():
        cols[key] = value * rng.uniform(0.6, 1.4, n) if value else np.zeros(n)
    return cols


def matrices(cols: dict[str, np.ndarray]) -> np.ndarray:
    """The (n, 6, 6) matrices of Eq. 1 of the fleet, for LAPACK."""
    batch = normalize(cols, "imperial")
    a = np.zeros((batch.n, 6, 6))
    block = np.empty((4, 4))
    for i in range(batch.n):
        _, r = resolve(batch.raw[i], batch.given[i], bool(batch.imperial[i]))
        state4(eq1(r), block)
        a[i, :3, :3] = block[:3, :3]
        a[i, :3, 4] = block[:3, 3]
    a[:, 3, 0] = a[:, 3, 5] = a[:, 4, 1] = a[:, 5, 2] = 1.0
    return a


def best(calls: list[Callable[[], Any]], repeat: int) -> list[float]:
    """The best time of each call over ``repeat`` interleaved rounds."""
    times = [[] for _ in calls]  # type: list[list[float]]
    for _ in range(repeat):
        for t, call in zip(times, calls, strict=True):
            t0 = time.perf_counter()
            call()
            t.append(time.perf_counter() - t0)
    return [min(t) for t in times]


def result_bytes(res: dict[str, dict[str, Any]]) -> int:
    """The bytes of the distinct buffers behind the answer's arrays (data and masks)."""
    seen: dict[int, int] = {}
    for cols in res.values():
        for col in cols.values():
            for arr in (np.ma.getdata(col), np.ma.getmaskarray(col)):
                base = arr
                while base.base is not None and isinstance(base.base, np.ndarray):
                    base = base.base
                seen[id(base)] = base.nbytes
    return sum(seen.values())


@numba.njit(parallel=True)
def _write_only(out: np.ndarray, zout: np.ndarray, x: np.ndarray) -> None:
    for i in numba.prange(out.shape[1]):
        v = x[i]
        for k in range(out.shape[0]):
            out[k, i] = v + k
        for k in range(zout.shape[0]):
            zout[k, i] = complex(v, k)


@numba.njit(parallel=True)
def _arithmetic(x: np.ndarray, out: np.ndarray) -> None:
    for i in numba.prange(x.shape[0]):
        v = x[i]
        for _ in range(200):
            v = np.sqrt(v + 1.0)
        out[i] = v


def arithmetic(n: int) -> Callable[[], None]:
    """A parallel compiled loop of arithmetic alone over ``n`` numbers, into a buffer written
    before: what two threads gain on this machine where memory is not the limit."""
    x = np.random.default_rng(0).random(n)
    out = np.empty(n)

    def call() -> None:
        _arithmetic(x, out)

    call()  # compiled
    return call


def write_floor(n: int) -> Callable[[], None]:
    """A call that allocates and writes the columns' buffers for ``n`` aircraft."""
    from drcore.kernel import plan
    from drcore.report import columns as report_columns

    methods = ("exact", "traditional", "improved")
    p = plan(methods, tuple(report_columns.outputs(report_columns.layout(methods))))
    x = np.random.default_rng(0).random(n)

    def call() -> None:
        _write_only(np.empty((p.n_real, n)), np.empty((p.n_complex, n), dtype=complex), x)

    call()  # compiled
    return call


def report_writers(n: int, repeat: int) -> tuple[float, float]:
    """Seconds to make, write and let go ``n`` reports twenty at a time, as Structs written by
    msgspec and as dicts written by orjson (the best of ``repeat`` interleaved rounds)."""
    import gc

    import orjson

    from drcore.evaluate import _solve
    from drcore.report.dicts import reports
    from drcore.report.encoded import encode

    cols = random_fleet(n, seed=2)
    rows = [
        {"units": "imperial", "derivatives": {k: float(v[i]) for k, v in cols.items() if
         k.startswith("C")}, **{k: float(v[i]) for k, v in cols.items() if not k.startswith("C")}}
        for i in range(n)
    ]  # fmt: skip
    batch = normalize(rows)
    sol = _solve(batch, ("exact", "traditional", "improved"))

    def write(structs: bool) -> int:
        dump = encode if structs else orjson.dumps
        size = 0
        for a in range(0, n, 20):
            block = reports(sol, batch.names, batch.units, range(a, min(a + 20, n)), structs)
            size += len(dump(block))
            del block
        return size

    enabled = gc.isenabled()
    gc.disable()
    try:
        t_structs, t_dicts = best([lambda: write(True), lambda: write(False)], repeat)
    finally:
        if enabled:
            gc.enable()
    return t_structs, t_dicts


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--n", type=int, default=100_000)
    parser.add_argument("--big", type=int, default=1_000_000)
    parser.add_argument("--repeat", type=int, default=7)
    args = parser.parse_args()
    methods = ("exact", "traditional", "improved")
    threads = numba.get_num_threads()
    cols = random_fleet(args.n)
    a = matrices(cols)
    drcore.evaluate_columns(cols, "imperial", methods)  # compile or load, warm caches

    floor = write_floor(args.n)
    numba.set_num_threads(1)
    fields = ["eigenvalue", "eigenvector"]
    t_core, t_lapack, t_roots, t_narrow, t_floor = best(
        [
            lambda: drcore.evaluate_columns(cols, "imperial", methods),
            lambda: np.linalg.eigvals(a),
            lambda: drcore.evaluate_columns(cols, "imperial", methods, fields=fields),
            lambda: drcore.evaluate_columns(cols, "imperial", methods, fields=NARROW),
            floor,
        ],
        args.repeat,
    )
    res = drcore.evaluate_columns(cols, "imperial", methods)
    lam = np.ma.getdata(res["exact"]["eigenvalue"])[:10_000]
    w = np.linalg.eigvals(a[:10_000])
    worst = float(np.max(np.min(np.abs(w - lam[:, None]), axis=1) / np.abs(lam)))

    jet = drcore.examples()["jet-transport"]
    one = [jet]
    t_batch, t_single = best(
        [
            lambda: [drcore.evaluate_batch(one) for _ in range(200)],
            lambda: [drcore.evaluate(jet) for _ in range(200)],
        ],
        args.repeat,
    )
    numba.set_num_threads(threads)

    big = random_fleet(args.big, seed=1)
    spin = arithmetic(2_000_000)
    if threads >= 2:
        numba.set_num_threads(2)
        t2, s2 = best([lambda: drcore.evaluate_columns(big, "imperial", methods), spin], 3)
        numba.set_num_threads(1)
        t1, s1 = best([lambda: drcore.evaluate_columns(big, "imperial", methods), spin], 3)
        numba.set_num_threads(threads)
    else:
        t1 = t2 = s1 = s2 = float("nan")

    t_structs, t_dicts = report_writers(10_000, args.repeat)

    tracemalloc.start()
    tracemalloc.reset_peak()
    before = tracemalloc.get_traced_memory()[0]
    res = drcore.evaluate_columns(big, "imperial", methods)
    peak = tracemalloc.get_traced_memory()[1] - before
    tracemalloc.stop()
    kept = result_bytes(res)

    print(
        json.dumps(
            {
                "benchmark": "drcore core",
                "columns_vs_eigvals": round(t_core / t_lapack, 3),
                "columns_s": round(t_core, 4),
                "roots_vectors_vs_eigvals": round(t_roots / t_lapack, 3),
                "narrow_vs_eigvals": round(t_narrow / t_lapack, 3),
                "eigvals_s": round(t_lapack, 4),
                "write_floor_vs_eigvals": round(t_floor / t_lapack, 3),
                "n": args.n,
                "exact_vs_lapack_max_rel": float(f"{worst:.2g}"),
                "batch_one_vs_evaluate": round(t_batch / t_single, 3),
                "evaluate_us": round(t_single / 200 * 1e6, 1),
                "threads_2_vs_1": round(t2 / t1, 3),
                "arithmetic_2_vs_1": round(s2 / s1, 3),
                "big_n": args.big,
                "big_1_thread_s": round(t1, 3),
                "structs_vs_dicts": round(t_structs / t_dicts, 3),
                "structs_s": round(t_structs, 3),
                "dicts_s": round(t_dicts, 3),
                "peak_vs_result": round(peak / kept, 3),
                "peak_mb": round(peak / 1e6, 1),
                "result_mb": round(kept / 1e6, 1),
                "machine": f"{platform.machine()}, {numba.config.NUMBA_NUM_THREADS} threads",
                "numpy": np.__version__,
                "numba": numba.__version__,
            }
        )
    )


if __name__ == "__main__":
    main()
