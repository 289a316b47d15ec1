"""``python -m drcore``: a readable table, JSON on request, one clear line for a bad file."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path
from typing import ClassVar

import pytest

import drcore
from drcore.cli import main


def _write(tmp_path: Path, data: object, name: str = "ac.json") -> Path:
    p = tmp_path / name
    p.write_text(json.dumps(data) if not isinstance(data, str) else data)
    return p


def test_table(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = _write(tmp_path, drcore.examples()["jet-transport"])
    assert main([str(path)]) == 0
    out = capsys.readouterr().out
    assert "Jet transport" in out
    for label in ("natural frequency", "damping ratio", "period", "time to half", "error vs exact"):
        assert label in out
    assert "-0.00963 + 0.11127i" in out and "-0.01106 + 0.10052i" in out
    assert "traditional_outside_validity" in out


def test_numbers_show_four_significant_figures(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Trailing zeros kept: the jet's exact damping rate 0.12499... is 0.1250, the improved
    natural frequency 1.4500... is 1.450 (not 0.125 and 1.45)."""
    jet = drcore.examples()["jet-transport"]
    rep = drcore.evaluate(jet)
    assert main([str(_write(tmp_path, jet))]) == 0
    rows = {line[:33].strip(): line[33:].split() for line in capsys.readouterr().out.splitlines()}
    for label, key in (("damping rate (1/s)", "damping_rate_per_s"),
                       ("natural frequency (rad/s)", "natural_frequency_rad_s")):  # fmt: skip
        want = [f"{rep['methods'][m][key]:#.4g}" for m in ("exact", "traditional", "improved")]
        assert rows[label] == want
    assert rows["damping rate (1/s)"][0] == "0.1250"
    assert rows["natural frequency (rad/s)"][2] == "1.450"


def test_a_unit_mistake_is_shown(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = _write(tmp_path, {**drcore.examples()["jet-transport"], "density": 1.225})
    assert main([str(path)]) == 0
    out = capsys.readouterr().out
    assert "warning [density] implausible_input: density 1.225 slug/ft^3" in out
    assert "is it in kg/m^3?" in out


def test_json_and_methods(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = _write(tmp_path, drcore.examples()["light-airplane"])
    assert main([str(path), "--json", "--methods", "exact,full"]) == 0
    rep = json.loads(capsys.readouterr().out)
    assert list(rep["methods"]) == ["exact", "full"]
    assert rep["methods"]["exact"]["eigenvalue"]["im"] == pytest.approx(0.21791, abs=1e-4)


@pytest.mark.parametrize(
    ("content", "fragment"),
    [
        ("{not json", "is not valid JSON"),
        ('{"units": "si", "span": NaN}', "NaN is not a JSON number"),
        ("[1, 2]", "Parameter 'aircraft' must be an object"),
        (json.dumps({**drcore.examples()["jet-transport"], "span": -2}), "Parameter 'span'"),
    ],
)
def test_bad_files_get_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], content: str, fragment: str
) -> None:
    path = _write(tmp_path, content)
    assert main([str(path)]) == 2
    err = capsys.readouterr().err
    assert fragment in err
    assert err.count("\n") == 1 and "Traceback" not in err


def test_missing_file_as_a_process(tmp_path: Path) -> None:
    proc = subprocess.run(
        [sys.executable, "-m", "drcore", str(tmp_path / "nope.json")],
        capture_output=True,
        text=True,
        check=False,
    )
    assert proc.returncode == 2
    assert proc.stderr.startswith("drcore: cannot read") and "Traceback" not in proc.stderr


ST = """
 Sref =  2000.0       Cref =  15.000       Bref =  120.00
 Standard axis orientation,  X fwd, Z down
 Run case:  cruise
  Alpha =   2.50000     pb/2V =  -0.00000     p'b/2V =  -0.00000
 Stability-axis derivatives...
                             alpha                beta
                  ----------------    ----------------
 z' force CL |    CLa =   5.123456    CLb =   0.000000
 y  force CY |    CYa =   0.000000    CYb =  -0.812000
 x' mom.  Cl'|    Cla =   0.000000    Clb =  -0.177000
 y  mom.  Cm |    Cma =  -0.812000    Cmb =   0.000000
 z' mom.  Cn'|    Cna =   0.000000    Cnb =   0.129000
                     roll rate  p'      pitch rate  q'      yaw rate  r'
 z' force CL |    CLp =   0.000000    CLq =   7.512000    CLr =   0.000000
 y  force CY |    CYp =   0.000000    CYq =   0.000000    CYr =   0.000000
 x' mom.  Cl'|    Clp =  -0.312000    Clq =   0.000000    Clr =   0.153000
 y  mom.  Cm |    Cmp =   0.000000    Cmq = -11.230000    Cmr =   0.000000
 z' mom.  Cn'|    Cnp =  -0.011000    Cnq =   0.000000    Cnr =  -0.165000
 Neutral point  Xnp =   3.500000
"""


def test_avl_st_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    jet = drcore.examples()["jet-transport"]
    rest = {k: v for k, v in jet.items() if k not in ("derivatives", "wing_area", "span")}
    path = _write(tmp_path, rest)
    st = _write(tmp_path, ST, "jet.st")
    assert main([str(path), "--avl", str(st), "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    assert rep["methods"] == drcore.evaluate(jet)["methods"]
    body = _write(tmp_path, {**rest, "inertia_axes": "body"}, "body.json")
    assert main([str(body), "--avl", str(st), "--json"]) == 0
    rep = json.loads(capsys.readouterr().out)
    assert rep["inertia_stability_axes"]["ixz"] != 0.0  # rotated by AVL's Alpha = 2.5 deg


def test_avl_and_json_derivatives_clash(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = _write(tmp_path, drcore.examples()["jet-transport"])
    st = _write(tmp_path, ST, "jet.st")
    assert main([str(path), "--avl", str(st)]) == 2
    assert "alias" in capsys.readouterr().err
    bad = _write(tmp_path, "no derivatives here", "bad.st")
    assert main([str(path), "--avl", str(bad)]) == 2
    assert "Stability-axis derivatives" in capsys.readouterr().err


def test_aliases_axes_and_levels_in_a_file(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    jet = drcore.examples()["jet-transport"]
    renamed = {"CYb": -0.812, "CYr": 0.0, "Clb": -0.177, "Clp": -0.312, "Clr": 0.153,
               "Cnb": 0.129, "Cnp": -0.011, "Cnr": -0.165}  # fmt: skip
    data = {**jet, "derivatives": renamed, "inertia_axes": "body", "alpha_deg": 0.0,
            "handling_qualities": {"class": "III", "category": "B"}}  # fmt: skip
    assert main([str(_write(tmp_path, data))]) == 0
    out = capsys.readouterr().out
    assert "MIL-F-8785C level (III, B)" in out and "agrees with exact" in out


def test_flags_win_over_the_file(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = _write(tmp_path, {**drcore.examples()["jet-transport"], "methods": ["traditional"]})
    assert main([str(path), "--json", "--methods", "exact"]) == 0
    assert list(json.loads(capsys.readouterr().out)["methods"]) == ["exact"]
    assert main([str(path), "--json"]) == 0  # without the flag, the file's
    assert list(json.loads(capsys.readouterr().out)["methods"]) == ["traditional"]


@pytest.mark.parametrize("envelope", [False, True])
def test_a_list_of_aircraft(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], envelope: bool
) -> None:
    fleet = list(drcore.examples().values())
    path = _write(tmp_path, {"aircraft": fleet, "methods": ["exact"]} if envelope else fleet)
    assert main([str(path)]) == 0
    out = capsys.readouterr().out
    assert out.count("natural frequency") == 2
    assert "Jet transport" in out and "light" in out.lower()
    assert main([str(path), "--json"]) == 0
    reps = json.loads(capsys.readouterr().out)
    assert [r["name"] for r in reps] == [a["name"] for a in fleet]
    if envelope:
        assert all(list(r["methods"]) == ["exact"] for r in reps)


def test_unknown_field_suggests(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    jet = drcore.examples()["jet-transport"]
    derivs = dict(jet["derivatives"])
    derivs["Cn_rbr"] = derivs.pop("Cn_rbar")
    assert main([str(_write(tmp_path, {**jet, "derivatives": derivs}))]) == 2
    assert "did you mean 'Cn_rbar'?" in capsys.readouterr().err
    assert main([str(_write(tmp_path, {**jet, "airsped": 1.0}))]) == 2
    assert "did you mean 'airspeed'?" in capsys.readouterr().err


def test_a_closed_pipe_exits_quietly(tmp_path: Path) -> None:
    fleet = list(drcore.examples().values()) * 50
    path = _write(tmp_path, fleet)
    cmd = f"{sys.executable} -m drcore {path} | head -n 1"
    proc = subprocess.run(cmd, shell=True, capture_output=True, text=True, check=False)
    assert proc.stdout.count("\n") == 1
    assert proc.stderr == "", proc.stderr


class _Bar:
    """tqdm's interface as the CLI uses it: the steps it was given."""

    made: ClassVar[list[_Bar]] = []

    def __init__(self, total: int, unit: str, desc: str) -> None:
        self.total, self.unit, self.steps, self.closed = total, unit, [], False
        _Bar.made.append(self)

    def update(self, k: int) -> None:
        self.steps.append(k)

    def close(self) -> None:
        self.closed = True


def test_a_fleet_file_shows_its_progress(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    fleet = list(drcore.examples().values()) * 600  # 1200 aircraft: blocks of 500
    fake = type(sys)("tqdm")
    fake.tqdm = _Bar  # type: ignore[attr-defined]
    monkeypatch.setitem(sys.modules, "tqdm", fake)
    path = _write(tmp_path, fleet)
    assert main([str(path), "--json", "--progress"]) == 0
    with_bar = json.loads(capsys.readouterr().out)
    assert [(b.total, b.unit, b.steps, b.closed) for b in _Bar.made] == [
        (1200, "aircraft", [500, 500, 200], True)
    ]
    assert with_bar == drcore.evaluate_batch(fleet)  # the same reports, bar or not
    monkeypatch.setitem(sys.modules, "tqdm", None)  # not installed: one line, before any work
    assert main([str(path), "--progress"]) == 2
    captured = capsys.readouterr()
    assert captured.out == "" and "pip install tqdm" in captured.err
