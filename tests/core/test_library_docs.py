"""docs/library.md's and docs/guide.md's examples, executed: they run, and the figures they
print are what drcore says (to the digits printed)."""

from __future__ import annotations

import doctest
import re
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import drcore
from tests.service.live import LiveServer

DOCS = Path(__file__).resolve().parents[2] / "docs"


def _python_blocks(page: str) -> list[str]:
    text = (DOCS / page).read_text(encoding="utf-8")
    return re.findall(r"```python\n(.*?)```", text, flags=re.DOTALL)


def test_the_in_process_example_runs_on_fewer_rows() -> None:
    code = _python_blocks("library.md")[0]
    assert "1_000_000" in code
    scope: dict[str, Any] = {}
    # A thousand rows instead of a million: the same calls, without a 1.5 GB test.
    exec(compile(code.replace("1_000_000", "1_000"), "library.md", "exec"), scope)  # the page's
    jet = drcore.examples()["jet-transport"]
    assert scope["report"] == drcore.evaluate(jet)
    assert scope["reports"][1] == drcore.evaluate({**jet, "ixx": 2.3e5})
    zeta = scope["result"]["exact"]["damping_ratio"]
    assert zeta.shape == (1_000,)
    np.testing.assert_array_equal(scope["few"]["exact"]["damping_ratio"], zeta)
    assert set(scope["few"]["exact"]) == {"damping_ratio", "natural_frequency_rad_s"}


def test_the_guide_handling_qualities_example_prints_what_drcore_says() -> None:
    [code] = [b for b in _python_blocks("guide.md") if "handling_qualities=" in b]
    jet = drcore.examples()["jet-transport"]
    got = eval(code.splitlines()[0], {"drcore": drcore, "jet": jet})  # the page's one call
    assert (got["standard"], got["class"], got["category"]) == ("MIL-F-8785C", "III", "B")
    exact = got["dutch_roll"]["exact"]
    assert exact["level"] == 2
    zeta = exact["requirements"][0]
    assert zeta["quantity"] == "damping_ratio"
    assert round(zeta["value"], 4) == 0.0863
    assert [round(m, 4) for m in zeta["minimum"]] == [0.1035, 0.0345, 0.0]
    assert round(exact["phi_beta"], 2) == 5.10
    roll = got["roll"]
    assert (roll["level"], round(roll["time_constant_s"], 4)) == (1, 0.0888)
    assert roll["maximum_s"] == [1.4, 3.0, 10.0]


def test_the_guide_worked_example_runs_as_a_doctest() -> None:
    """docs/guide.md's SI and AVL example: every figure it prints is what drcore says."""
    result = doctest.testfile(str(DOCS / "guide.md"), module_relative=False)
    assert result.attempted >= 12 and result.failed == 0


def test_the_client_example_runs_against_a_live_server() -> None:
    """library.md's drcore.client example against ``python -m service``: the same answers."""
    code = _python_blocks("library.md")[1]
    assert 'Client("http://127.0.0.1:8000")' in code and "50_000" in code
    with LiveServer() as server:
        scope: dict[str, Any] = {}
        fewer = code.replace("http://127.0.0.1:8000", server.base).replace("50_000", "2_000")
        exec(compile(fewer, "library.md", "exec"), scope)  # the page's, on fewer rows
        try:
            jet = drcore.examples()["jet-transport"]
            assert scope["engine"].evaluate(jet) == drcore.evaluate(jet)
            zeta = scope["result"]["exact"]["damping_ratio"]
            assert zeta.shape == (2_000,)
            assert scope["svg"].lstrip().startswith(("<svg", "<?xml"))
        finally:
            scope["engine"].close()
            scope["remote"].close()


@pytest.mark.slow
def test_the_dask_example_runs_on_a_local_cluster() -> None:
    """library.md's dask example as a script (``__main__``), 20,000 rows for 20,000,000."""
    code = _python_blocks("library.md")[2]
    assert "20_000_000, chunks=1_000_000" in code and 'if __name__ == "__main__":' in code
    fewer = code.replace("20_000_000, chunks=1_000_000", "20_000, chunks=5_000")
    # No dashboard: its port may be another test's, and the warning that says so fails the run.
    cluster = "LocalCluster(n_workers=2, threads_per_worker=1"
    assert cluster in fewer
    fewer = fewer.replace(cluster, cluster + ", dashboard_address=None")
    fewer += "    client.close()\n    client.cluster.close()\n"
    scope: dict[str, Any] = {"__name__": "__main__"}
    exec(compile(fewer, "library.md", "exec"), scope)  # the page's, on fewer rows
    assert 0.0 < scope["mean"] < 1.0
    assert scope["worst"] >= 0.0
