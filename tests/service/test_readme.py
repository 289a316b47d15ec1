"""README.md against the real service: its Endpoints table lists every operation of the committed
spec and nothing else, its first request is the example the service gives, every number of its
sample response is the service's to the digits printed, its Python runs, and its links resolve."""

from __future__ import annotations

import json
import re
from pathlib import Path
from typing import Any

import httpx
import numpy as np
import pytest
import scipy.optimize
from numpy.testing import assert_allclose

ROOT = Path(__file__).resolve().parents[2]
README = (ROOT / "README.md").read_text(encoding="utf-8")
SPEC = json.loads((ROOT / "openapi" / "openapi.json").read_text(encoding="utf-8"))
PREFIX = "/v1/dutch-roll"

pytestmark = pytest.mark.anyio


def _section(title: str) -> str:
    start = README.index(f"\n## {title}\n")
    end = README.find("\n## ", start + 1)
    return README[start : end if end >= 0 else None]


def _blocks(language: str) -> list[str]:
    return re.findall(rf"```{language}\n(.*?)```", README, flags=re.DOTALL)


def _table_operations() -> set[tuple[str, str]]:
    """(method, path) of every row of the Endpoints table; ``/x`` after the first path of a row
    is short for ``/v1/dutch-roll/x``."""
    rows = [line for line in _section("Endpoints").splitlines() if line.startswith("| `")]
    assert rows, "no Endpoints table"
    operations = set()
    for row in rows:
        cell = row.split("|")[1]
        for item in re.findall(r"`([^`]+)`", cell):
            method, _, path = item.rpartition(" ")
            if not method:  # the row's method, a short path
                first = re.match(r" `(\w+) ", cell)
                assert first, row
                method = first.group(1)
                path = path if path.startswith(("/v1/examples", "/healthz")) else PREFIX + path
            operations.add((method, path))
    return operations


def test_the_endpoints_table_is_every_operation_of_the_spec() -> None:
    spec = {(m.upper(), p) for p, item in SPEC["paths"].items() for m in item}
    served_outside_the_spec = {("GET", "/openapi.json"), ("GET", "/docs")}
    assert _table_operations() == spec | served_outside_the_spec


def test_the_endpoints_table_is_not_broken_by_a_paragraph() -> None:
    lines = _section("Endpoints").splitlines()
    table = [i for i, line in enumerate(lines) if line.startswith("|")]
    assert table == list(range(table[0], table[-1] + 1))


async def test_the_first_request_is_the_example_the_service_gives(
    client: httpx.AsyncClient,
) -> None:
    request = json.loads(_blocks("json")[0])
    example = (await client.get("/v1/examples/jet-transport")).json()
    assert request == example


def _printed(value: str) -> tuple[float, str]:
    return float(value), value


def _compare(printed: Any, got: Any, where: str) -> None:
    """Every printed number is the answer's to its printed digits; ``...`` keys mark cuts."""
    if isinstance(printed, dict):
        assert isinstance(got, dict), where
        for key, value in printed.items():
            if key != "...":
                assert key in got, f"{where}.{key}"
                _compare(value, got[key], f"{where}.{key}")
    elif isinstance(printed, list):
        assert isinstance(got, list) and len(got) == len(printed), where
        for i, (p, g) in enumerate(zip(printed, got, strict=True)):
            _compare(p, g, f"{where}[{i}]")
    elif isinstance(printed, tuple):
        number, text = printed
        decimals = len(text.split(".")[1]) if "." in text else 0
        assert isinstance(got, float), where
        # Printed in full (16-17 digits): the answer itself; rounded: to half its last digit.
        tolerance = 1e-12 * abs(number) if decimals >= 14 else 0.5 * 10.0**-decimals * 1.001
        assert abs(got - number) <= tolerance, f"{where}: README {text}, service {got!r}"
    else:
        assert printed == got, where


async def test_the_sample_response_is_what_the_service_answers(
    client: httpx.AsyncClient,
) -> None:
    body = _blocks("json")[0]
    sample = json.loads(_blocks("json")[1], parse_float=_printed)
    headers = {"content-type": "application/json"}
    answer = (await client.post("/v1/dutch-roll", content=body, headers=headers)).json()
    _compare(sample, answer, "response")


def test_the_python_example_runs_and_says_what_its_comments_say() -> None:
    code = _blocks("python")[0]
    scope: dict[str, Any] = {}
    exec(compile(code, "README.md", "exec"), scope)  # the README's own example
    assert round(scope["zeta"], 4) == 0.0863
    assert len(scope["reports"]) == 2


def _closed_loop(a: Any, b: Any, cn_dr: float, k: float, tau: float) -> Any:
    """SPEC section 10's closed loop over (beta, p, r, phi, w): dr = -sgn(C_n,dr) K (r - w),
    w' = (r - w) / tau, from the open loop's A_s and B_s."""
    br = -np.sign(cn_dr) * b[:, 1]
    m = np.zeros((5, 5))
    m[:4, :4] = a + k * np.outer(br, [0.0, 0.0, 1.0, 0.0])
    m[:4, 4] = -k * br
    m[4, 2], m[4, 4] = 1.0 / tau, -1.0 / tau
    return m


def _dutch_roll(m: Any) -> tuple[float, float, float]:
    """zeta, omega_n and |phi/beta| of the closed loop's upper oscillatory root, by numpy (the
    jet's other roots, roll, spiral and washout, are real)."""
    w, v = np.linalg.eig(m)
    j = int(np.argmax(w.imag))
    wn = abs(w[j])
    return -w[j].real / wn, wn, abs(v[3, j] / v[0, j])


def _level_1_class_iii_b(zeta: float, wn: float, phib: float) -> bool:
    """MIL-F-8785C Table VI, Level 1, Class III, Category B (SPEC section 6), read here."""
    zw = 0.15 + (0.014 * (wn * wn * phib - 20.0) if wn * wn * phib > 20.0 else 0.0)
    return zeta >= min(max(0.08, zw / wn), 0.7) and wn >= 0.4


def test_the_yaw_damper_example_is_numpys_closed_loop() -> None:
    """The README's yaw damper: its printed numbers are the library's to their digits, and the
    gain is numpy's: the closed loop built here from the open loop's A and B (an independent
    build from the raw inputs), Level 1 at the gain and not 1e-7 below it, and the root of
    zeta omega_n = 0.15 (the governing minimum) found by brentq on numpy's eigenvalues."""
    from tests.core.test_controls import reference_system

    code = _blocks("python")[1]
    scope: dict[str, Any] = {}
    exec(compile(code, "README.md", "exec"), scope)  # the README's own example
    printed = dict(re.findall(r"^(\w+) = .*# (?:zeta omega_n = )?([0-9.]+)", code, re.MULTILINE))
    opened = re.search(r"open loop ([0-9.]+)", code)
    assert opened and set(printed) == {"gain", "zeta", "rate"}
    damper = scope["damper"]
    for got, text in [(scope[k], v) for k, v in printed.items()] + [
        (damper["open_loop"]["dutch_roll"]["damping_ratio"], opened.group(1))
    ]:
        _compare(_printed(text), got, text)
    assert damper["levels"]["dutch_roll"] == 1 and damper["open_loop"]["levels"]["dutch_roll"] == 2
    jet = scope["jet"]
    a, b = reference_system(jet, full=False)
    cn_dr = jet["derivatives"]["Cn_dr"]
    k = scope["gain"]
    at = _dutch_roll(_closed_loop(a, b, cn_dr, k, 2.0))
    assert _level_1_class_iii_b(*at)
    assert not _level_1_class_iii_b(*_dutch_roll(_closed_loop(a, b, cn_dr, k * (1 - 1e-7), 2.0)))
    assert_allclose(at[0], scope["zeta"], rtol=1e-9)

    def margin(gain: float) -> float:
        zeta, wn, _ = _dutch_roll(_closed_loop(a, b, cn_dr, gain, 2.0))
        return zeta * wn - 0.15

    k_numpy = scipy.optimize.brentq(margin, 0.0, 0.5, xtol=1e-14, rtol=1e-13)
    assert_allclose(k, k_numpy, rtol=1e-8)


def test_every_relative_link_of_the_readme_and_docs_resolves() -> None:
    pages = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
    for page in pages:
        text = page.read_text(encoding="utf-8")
        for target in re.findall(r"\]\(([^)#\s]+)(?:#[^)]*)?\)", text):
            if "://" not in target:
                assert (page.parent / target).exists(), f"{page.name}: {target}"
