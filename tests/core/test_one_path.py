"""One path: every entry point answers the same numbers, bit for bit, and no module outside
``drcore/physics`` and the kernel's compiled modules (``drcore/kernel.py``, ``writers.py``,
``lapack.py``) computes a number of the report."""

from __future__ import annotations

import ast
import math
from pathlib import Path
from typing import Any

import numpy as np
import pytest

import drcore
from drcore import kernel
from drcore.evaluate import SENSITIVITY_PARAMETERS, jacobian_outputs
from drcore.inputs import normalize
from drcore.physics.modes import STATES

from .reference import random_columns, row

SRC = Path(drcore.__file__).resolve().parent
FLOATS = (
    "damping_rate_per_s",
    "damped_frequency_rad_s",
    "natural_frequency_rad_s",
    "damping_ratio",
    "period_s",
    "time_to_half_s",
    "time_to_double_s",
    "phi_beta_ratio",
)


def _same(a: Any, b: Any) -> bool:
    """Equal to the bit (NaN never appears; -0.0 and 0.0 told apart)."""
    if isinstance(a, float) and isinstance(b, float):
        return a == b and math.copysign(1.0, a) == math.copysign(1.0, b)
    if isinstance(a, dict) and isinstance(b, dict):
        return a.keys() == b.keys() and all(_same(a[k], b[k]) for k in a)
    if isinstance(a, list) and isinstance(b, list):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b, strict=True))
    return type(a) is type(b) and a == b


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_single_batch_item_and_column_row_are_the_same_numbers(seed: int) -> None:
    """Over a wide fleet (low roll damping, directional instability, coupled roll-spiral, the
    LAPACK rows among them): evaluate(a), evaluate_batch([a])[0], the batch's item and the
    columns' row are identical."""
    n = 300
    cols = random_columns(n, seed=seed, ixz=seed == 2)
    methods = ("exact", "traditional", "improved", "full")
    items = [row(cols, i) for i in range(n)]
    batch = drcore.evaluate_batch(items, methods)
    res = drcore.evaluate_columns(cols, "imperial", methods)
    for i in range(0, n, 7):
        single = drcore.evaluate(items[i], methods)
        assert _same(single, batch[i])
        assert _same(single, drcore.evaluate_batch([items[i]], methods)[0])
        for m in methods:
            mode = single["methods"][m]
            got = res[m]
            for key in FLOATS:
                if mode[key] is None:
                    assert np.ma.is_masked(got[key][i])
                else:
                    assert float(got[key][i]) == mode[key]
            z = got["eigenvalue"][i]
            if mode["eigenvalue"] is None:
                assert np.ma.is_masked(z)
            else:
                assert complex(z) == complex(mode["eigenvalue"]["re"], mode["eigenvalue"]["im"])
            for s in STATES:
                if mode["eigenvector"] is not None:
                    c = mode["eigenvector"][s]
                    assert complex(got[f"eigenvector_{s}"][i]) == complex(c["re"], c["im"])


@pytest.mark.parametrize("ixz", [False, True])
def test_the_parallel_loop_answers_as_the_serial_one(
    ixz: bool, monkeypatch: pytest.MonkeyPatch
) -> None:
    """The compiled loops' parallel branch (from SERIAL_ROWS aircraft on, here from one, on
    every thread) and their serial branch give each aircraft the same numbers and masks, bit
    for bit, from every entry point, LAPACK's rows (the second pass) among them."""
    fleet = random_columns(300, seed=4, ixz=ixz)
    methods = ("exact", "traditional", "improved", "full")
    items = [row(fleet, i) for i in range(300)]
    with kernel.parallel(300) as serial:
        assert serial
    want = drcore.evaluate_columns(fleet, "imperial", methods)
    want_rows = drcore.evaluate_batch(items, methods)
    monkeypatch.setattr(kernel, "SERIAL_ROWS", 1)
    monkeypatch.setattr(kernel, "ROWS_PER_THREAD", 1)
    with kernel.parallel(2) as serial:
        assert not serial
    got = drcore.evaluate_columns(fleet, "imperial", methods)
    got_rows = drcore.evaluate_batch(items, methods)
    assert got["exact"]["warn_roll_spiral_coupled"].any()  # LAPACK's rows were there
    for group, cols in want.items():
        for name, col in cols.items():
            part = got[group][name]
            np.testing.assert_array_equal(np.ma.getmaskarray(part), np.ma.getmaskarray(col))
            np.testing.assert_array_equal(np.ma.getdata(part), np.ma.getdata(col))
    assert all(_same(a, b) for a, b in zip(got_rows, want_rows, strict=True))


def test_the_fleet_takes_every_path() -> None:
    """The fleet above does reach LAPACK's rows, the coupled roll-spiral and the real roots."""
    cols = random_columns(300, seed=0)
    ex = drcore.evaluate_columns(cols, "imperial", ["exact"])["exact"]
    assert ex["warn_roll_spiral_coupled"].any()
    assert ex["warn_non_oscillatory"].any()


# Modules that lay out, route or check, and must not compute a number of the report. (The
# service's SVG charts, pictures and root locus compute pixel positions and labels of numbers drcore
# computed: drawing, not physics.)
ARRANGERS = [
    *sorted((SRC / "report").glob("*.py")),
    SRC / "evaluate.py",
    SRC / "inputs.py",
    SRC / "outputs.py",
    *sorted(
        p
        for p in (SRC.parent.parent / "service").rglob("*.py")
        if p.name not in ("svg.py", "pictures.py", "locus.py")
    ),
]
# Names whose use would be computing: maths, and numpy's elementwise arithmetic.
COMPUTING = {"sqrt", "exp", "log", "log2", "sin", "cos", "tan", "arctan2",
             "hypot", "angle", "degrees", "radians", "abs", "absolute", "real_if_close", "linalg",
             "eigvals", "eig", "pi"}  # fmt: skip


@pytest.mark.parametrize("path", ARRANGERS, ids=lambda p: p.name)
def test_no_numbers_are_computed_outside_the_physics(path: Path) -> None:
    tree = ast.parse(path.read_text())
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and (node.module or "").split(".")[0] in (
            "math", "cmath", "scipy"
        ):  # fmt: skip
            found.append(f"line {node.lineno}: from {node.module} import ...")
        elif isinstance(node, ast.Attribute) and node.attr in COMPUTING:
            if isinstance(node.value, ast.Name) and node.value.id in ("np", "numpy", "math"):
                found.append(f"line {node.lineno}: {node.value.id}.{node.attr}")
        elif (
            isinstance(node, ast.Call)
            and isinstance(node.func, ast.Name)
            and node.func.id in ("abs", "pow", "divmod")
            and path.name != "inputs.py"
        ):
            found.append(f"line {node.lineno}: {node.func.id}()")
    assert not found, f"{path}: {found}"


@pytest.mark.parametrize(
    "methods", [kernel.METHODS, ("traditional", "full"), ("improved",)], ids="+".join
)
def test_each_output_alone_is_the_output_of_the_whole_solution(methods: tuple[str, ...]) -> None:
    """The kernel computes only what the wanted outputs need: each output it writes (the
    sensitivities, handling qualities and eigenvector polar parts among them, which ``fields``
    cannot select alone) asked for alone is the same as with every output wanted, bit for bit,
    over a fleet where exact and full differ in which rows need LAPACK and only some aircraft
    ask for handling qualities."""
    cols = random_columns(200, seed=3, ixz=True)
    batch = normalize(cols, "imperial")
    hq = np.full((200, 3), -1, dtype=np.int64)
    hq[::3] = (3, 0, 0)  # class IV, category A, for every third aircraft
    # Every output the kernel writes for these methods: default_outputs, and the sensitivities.
    sensitive = tuple(m for m in kernel.SENSITIVE if m in methods)
    names = kernel.default_outputs(methods, with_hq=True) + jacobian_outputs(
        sensitive, SENSITIVITY_PARAMETERS
    )
    args = (batch.raw, batch.given, batch.imperial, methods)
    whole = kernel.solve(*args, names, hq)
    level = whole.column(f"{methods[0]}.hq.level")
    assert 0 < np.count_nonzero(np.isfinite(level)) < 200  # some aircraft asked, not all
    for name in names:
        alone = kernel.solve(*args, [name], hq)
        np.testing.assert_array_equal(alone.column(name), whole.column(name), err_msg=name)
