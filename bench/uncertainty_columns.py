"""A fleet's P(Level) in one request against one request per design (docs/uncertainty.md): the
jet at ``--designs`` values of C_n,rbar, C_n,beta and C_n,rbar normal with sd 30%, ``--samples``
samples each, the exact Dutch roll; POST /v1/dutch-roll/uncertainty/columns over ASGI, the
library's drcore.uncertainty with units in process, and the single-aircraft operation once per
design, in one run (each answer checked equal, design by design, to the fleet's).

    PYTHONPATH=src python bench/uncertainty_columns.py --designs 100 --samples 10000
"""

from __future__ import annotations

import argparse
import asyncio
import os
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
if Path(sys.path[0]).resolve() == ROOT / "bench":
    sys.path[0] = str(ROOT)  # bench/http.py would stand in for the standard library's http

import httpx  # noqa: E402
import numpy as np  # noqa: E402

import drcore  # noqa: E402
from service.config import Settings  # noqa: E402
from service.main import create_app  # noqa: E402

HQ = {"class": "III", "category": "B"}
UNCERTAIN = {"Cn_beta": {"sd_rel": 0.3}, "Cn_rbar": {"sd_rel": 0.3}}


async def main(designs: int, samples: int, rounds: int) -> None:
    jet = drcore.examples()["jet-transport"]
    flat = {k: v for k, v in jet.items() if k not in ("name", "units", "derivatives")}
    cols = {k: [v] * designs for k, v in (flat | jet["derivatives"]).items()}
    cols["Cn_rbar"] = np.linspace(-0.15, -0.35, designs).tolist()
    options = {"handling_qualities": HQ, "uncertain": UNCERTAIN, "samples": samples, "seed": 1,
               "methods": ["exact"]}  # fmt: skip
    app = create_app(Settings(max_samples=designs * samples))
    transport = httpx.ASGITransport(app=app)
    async with httpx.AsyncClient(transport=transport, base_url="http://t", timeout=600) as c:
        body = {"columns": cols, "units": "imperial", **options}
        await c.post("/v1/dutch-roll/uncertainty/columns", json={**body, "samples": 10})
        for _ in range(rounds):
            t = time.perf_counter()
            fleet = await c.post("/v1/dutch-roll/uncertainty/columns", json=body)
            t_fleet = time.perf_counter() - t
            assert fleet.status_code == 200, fleet.text
            arrays = {k: np.array(v) for k, v in cols.items()}
            t = time.perf_counter()
            drcore.uncertainty(arrays, HQ, UNCERTAIN, samples, 1, methods=["exact"],
                               units="imperial")  # fmt: skip
            t_library = time.perf_counter() - t
            p1 = fleet.json()["methods"]["exact"]["dutch_roll"]["p_level"]["1"]
            t = time.perf_counter()
            for d in range(designs):
                derivs = jet["derivatives"] | {"Cn_rbar": cols["Cn_rbar"][d]}
                one = await c.post("/v1/dutch-roll/uncertainty",
                                   json={**jet, "derivatives": derivs, **options})  # fmt: skip
                assert one.json()["methods"]["exact"]["dutch_roll"]["p_level"]["1"] == p1[d]
            t_singles = time.perf_counter() - t
            print(f"{designs} designs x {samples} samples: /uncertainty/columns {t_fleet:.2f} s "
                  f"({len(fleet.content) / 1e3:.0f} kB), library {t_library:.2f} s, "
                  f"{designs} /uncertainty requests {t_singles:.2f} s; load average "
                  f"{os.getloadavg()[0]:.1f}")  # fmt: skip


if __name__ == "__main__":
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--designs", type=int, default=100)
    parser.add_argument("--samples", type=int, default=10_000)
    parser.add_argument("--rounds", type=int, default=2)
    args = parser.parse_args()
    asyncio.run(main(args.designs, args.samples, args.rounds))
