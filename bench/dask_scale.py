"""Evaluate 20 million aircraft on a dask LocalCluster, against the same work in process.

The fleet is bench/core.py's (log-uniform scale factors around the paper's jet transport),
drawn chunk by chunk where it is evaluated, so no process ever holds more than a few chunks:
on the cluster each worker draws and evaluates its chunks (``drcore.evaluate_columns`` over
dask arrays); in process one loop draws and evaluates the same chunks one after another. Both
reduce every chunk to the same summary (oscillatory count, mean and minimum exact damping
ratio, the improved method's validity count and worst eigenvalue error), and both time the
whole: drawing, evaluating, reducing. Prints one JSON line: aircraft/s on the cluster and in
process, their ratio, and the peak resident memory of each worker and of the in-process run;
and, for the machine's own ceiling, aircraft/s of as many plain processes as workers evaluating
their shares at once without dask (on a machine whose cores share a memory bus, or are shared
with other tenants, that is well under workers x in-process).

    python bench/dask_scale.py [--n 20000000] [--chunk 1000000] [--workers 2]
                               [--inprocess-n 4000000] [--dask-malloc-trim]
"""

from __future__ import annotations

import sys
from pathlib import Path

if sys.path and Path(sys.path[0]).resolve() == Path(__file__).resolve().parent:
    del sys.path[0]  # bench/http.py would stand in for the standard library's http

import argparse
import json
import multiprocessing
import platform
import resource
import time
from typing import Any

import dask
import dask.array as da
import numpy as np
from dask.distributed import Client, LocalCluster

import drcore

METHODS = ("exact", "traditional", "improved")
SCALED = ("wing_area", "span", "weight", "ixx", "izz", "airspeed", "density")


def _fleet_numpy(rng: np.random.Generator, n: int) -> dict[str, Any]:
    base = drcore.examples()["jet-transport"]
    cols: dict[str, Any] = {k: base[k] * np.exp(rng.uniform(-0.4, 0.4, n)) for k in SCALED}
    for key, value in base["derivatives"].items():
        cols[key] = value * rng.uniform(0.6, 1.4, n) if value else 0.0
    return cols


def _fleet_dask(n: int, chunk: int, seed: int) -> dict[str, Any]:
    base = drcore.examples()["jet-transport"]
    rng = da.random.default_rng(seed)
    cols: dict[str, Any] = {
        k: base[k] * da.exp(rng.uniform(-0.4, 0.4, n, chunks=chunk)) for k in SCALED
    }
    for key, value in base["derivatives"].items():
        cols[key] = value * rng.uniform(0.6, 1.4, n, chunks=chunk) if value else 0.0
    return cols


def _summary_terms(result: dict[str, dict[str, Any]], xp: Any) -> dict[str, Any]:
    """Per-chunk (numpy) or whole (dask) reductions of one evaluation."""
    exact, improved = result["exact"], result["improved"]
    return {
        "oscillatory": exact["oscillatory"].sum(),
        "damping_ratio_sum": exact["damping_ratio"].sum(),
        "damping_ratio_min": exact["damping_ratio"].min(),
        "improved_within_validity": improved["within_validity"].sum(),
        "improved_worst_error": xp.abs(improved["error_eigenvalue"]).max(),
    }


def _in_process(n: int, chunk: int, seed: int, out: Any) -> None:
    rng = np.random.default_rng(seed)
    drcore.evaluate_columns(_fleet_numpy(rng, 1000), "imperial", METHODS)  # imports, caches
    t0 = time.perf_counter()
    terms = []
    for start in range(0, n, chunk):
        cols = _fleet_numpy(rng, min(chunk, n - start))
        terms.append(_summary_terms(drcore.evaluate_columns(cols, "imperial", METHODS), np.ma))
        del cols
    elapsed = time.perf_counter() - t0
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024
    out.put({"seconds": elapsed, "rate": n / elapsed, "peak_rss_mb": peak, "chunks": len(terms)})


def _in_processes(count: int, n: int, chunk: int) -> dict[str, float]:
    """``count`` fresh processes at once, each evaluating ``n / count`` aircraft in process."""
    context = multiprocessing.get_context("spawn")
    queue = context.Queue()
    share = n // count
    children = [
        context.Process(target=_in_process, args=(share, chunk, 1 + i, queue)) for i in range(count)
    ]
    for child in children:
        child.start()
    results = [queue.get() for _ in children]
    for child in children:
        child.join()
    seconds = max(r["seconds"] for r in results)
    peak = max(r["peak_rss_mb"] for r in results)
    return {"seconds": seconds, "rate": share * count / seconds, "peak_rss_mb": peak}


def _peak_rss_mb() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--n", type=int, default=20_000_000)
    parser.add_argument("--chunk", type=int, default=1_000_000)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--inprocess-n", type=int, default=4_000_000)
    parser.add_argument("--memory-limit", default="4GiB", help="per worker")
    parser.add_argument(
        "--dask-malloc-trim",
        action="store_true",
        help="keep distributed's MALLOC_TRIM_THRESHOLD_=65536 in the workers (4-5x slower)",
    )
    args = parser.parse_args()
    if not args.dask_malloc_trim:
        # distributed starts its workers with MALLOC_TRIM_THRESHOLD_=65536, which turns off
        # glibc's adaptive mmap threshold: every temporary of the kernel's 16,384-row chunks
        # (128 KiB and up) is then mapped and unmapped afresh, and the evaluation is 4-5 times
        # slower than in process. Unset, glibc behaves as in any Python process.
        dask.config.set({"distributed.nanny.pre-spawn-environ.MALLOC_TRIM_THRESHOLD_": None})

    # In process first, in a fresh process of its own (its peak memory is its alone).
    inproc = _in_processes(1, args.inprocess_n, args.chunk)
    # The machine's own ceiling for the cluster: as many plain processes as workers, at once,
    # each doing its share of the same work (no dask at all).
    ceiling = _in_processes(args.workers, args.inprocess_n, args.chunk)

    with (
        LocalCluster(
            n_workers=args.workers,
            processes=True,
            threads_per_worker=1,
            host="127.0.0.1",
            dashboard_address=None,
            memory_limit=args.memory_limit,
        ) as cluster,
        Client(cluster) as client,
    ):
        # Warm each worker: imports and the library's first call.
        warm = drcore.evaluate_columns(_fleet_dask(4000, 1000, 2), "imperial", METHODS)
        dask.compute(_summary_terms(warm, da))
        t0 = time.perf_counter()
        result = drcore.evaluate_columns(_fleet_dask(args.n, args.chunk, 0), "imperial", METHODS)
        (terms,) = dask.compute(_summary_terms(result, da))
        elapsed = time.perf_counter() - t0
        peaks = client.run(_peak_rss_mb)
    rate = args.n / elapsed
    print(
        json.dumps(
            {
                "benchmark": "dask_scale",
                "n": args.n,
                "chunk": args.chunk,
                "workers": args.workers,
                "threads_per_worker": 1,
                "memory_limit_per_worker": args.memory_limit,
                "worker_malloc_trim_threshold": "65536" if args.dask_malloc_trim else "unset",
                "cluster_seconds": round(elapsed, 2),
                "cluster_aircraft_per_s": round(rate),
                "inprocess_n": args.inprocess_n,
                "inprocess_seconds": round(inproc["seconds"], 2),
                "inprocess_aircraft_per_s": round(inproc["rate"]),
                "cluster_vs_inprocess": round(rate / inproc["rate"], 3),
                "plain_processes_aircraft_per_s": round(ceiling["rate"]),
                "plain_processes_vs_inprocess": round(ceiling["rate"] / inproc["rate"], 3),
                "cluster_vs_plain_processes": round(rate / ceiling["rate"], 3),
                "peak_rss_mb_per_worker": [round(p) for p in peaks.values()],
                "inprocess_peak_rss_mb": round(inproc["peak_rss_mb"]),
                "summary": {
                    "oscillatory": int(terms["oscillatory"]),
                    "mean_exact_damping_ratio": float(terms["damping_ratio_sum"]) / args.n,
                    "min_exact_damping_ratio": float(terms["damping_ratio_min"]),
                    "improved_within_validity": int(terms["improved_within_validity"]),
                    "improved_worst_eigenvalue_error": float(terms["improved_worst_error"]),
                },
                "cpu": platform.processor() or platform.machine(),
                "numpy": np.__version__,
                "dask": dask.__version__,
            }
        )
    )


if __name__ == "__main__":
    main()
