"""What refusing duplicate JSON keys costs a 10,000-aircraft batch, as a ratio in one run.

A ``POST /v1/dutch-roll/batch`` of 10,000 aircraft (rows, then columns) through the whole ASGI
app in process (no socket), which checks its body for repeated keys
(:func:`service.unique_keys.refuse_duplicate_keys`), against the check alone on the same body:
the cost is ``request / (request - check)``. Beside it, the same for Python's reader with a
pairs hook (the check it would be without the counting, ``json.loads(object_pairs_hook=...)``).
Each time is the best of interleaved rounds. Prints one JSON line per form:

    python bench/duplicate_keys.py [--rounds 7]
"""

from __future__ import annotations

import argparse
import asyncio
import json
import sys
from pathlib import Path
from typing import Any

HERE = Path(__file__).resolve().parent
# This folder holds http.py, which must not shadow the standard library's for the service.
sys.path[:] = [p for p in sys.path if Path(p or ".").resolve() != HERE]
sys.path.insert(0, str(HERE.parent))

import drcore  # noqa: E402
import service.main  # noqa: E402
from service.unique_keys import refuse_duplicate_keys  # noqa: E402

sys.path.append(str(HERE))
from core import best  # noqa: E402


def _scope(path: str, body: bytes) -> dict[str, Any]:
    return {"type": "http", "asgi": {"version": "3.0"}, "http_version": "1.1", "method": "POST",
            "scheme": "http", "path": path, "raw_path": path.encode(), "query_string": b"",
            "root_path": "", "client": ("127.0.0.1", 5000), "server": ("127.0.0.1", 8000),
            "headers": [(b"host", b"127.0.0.1"), (b"content-type", b"application/json"),
                        (b"content-length", str(len(body)).encode())]}  # fmt: skip


async def _post(path: str, body: bytes) -> int:
    sent = False
    status = 0

    async def receive() -> dict[str, Any]:
        nonlocal sent
        if not sent:
            sent = True
            return {"type": "http.request", "body": body, "more_body": False}
        await asyncio.sleep(60)
        return {"type": "http.disconnect"}

    async def send(message: dict[str, Any]) -> None:
        nonlocal status
        if message["type"] == "http.response.start":
            status = message["status"]

    await service.main.app(_scope(path, body), receive, send)
    return status


def _pairs_hook(pairs: list[tuple[str, Any]]) -> dict[str, Any]:
    obj = dict(pairs)
    if len(obj) != len(pairs):
        raise ValueError("a key repeats")
    return obj


def measure(form: str, body: bytes, rounds: int) -> dict[str, Any]:
    loop = asyncio.new_event_loop()

    def request() -> None:
        assert loop.run_until_complete(_post("/v1/dutch-roll/batch", body)) == 200

    request()  # warm
    t_request, t_check, t_pairs = best(
        [
            request,
            lambda: refuse_duplicate_keys(body),
            lambda: json.loads(body, object_pairs_hook=_pairs_hook),
        ],
        rounds,
    )
    loop.close()
    without = t_request - t_check
    return {
        "benchmark": "duplicate keys refused, 10,000-aircraft batch in process",
        "form": form,
        "body_bytes": len(body),
        "request_ms": round(t_request * 1e3, 1),
        "check_ms": round(t_check * 1e3, 1),
        "cost_ratio": round(t_request / without, 3),
        "pairs_hook_ms": round(t_pairs * 1e3, 1),
        "pairs_hook_cost_ratio": round((without + t_pairs) / without, 3),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rounds", type=int, default=7)
    args = parser.parse_args()
    import bench.http as http_bench  # only now: it puts this folder on the path itself

    drcore.warmup()
    rows = json.dumps({"aircraft": http_bench.fleet_rows(10_000)}).encode()
    columns = json.dumps(http_bench.fleet_columns(10_000)).encode()
    for form, body in (("rows", rows), ("columns", columns)):
        print(json.dumps(measure(form, body, args.rounds)), flush=True)


if __name__ == "__main__":
    main()
