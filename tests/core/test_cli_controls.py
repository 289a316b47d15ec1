"""``python -m drcore yaw-damper | transfer-functions | response``: each the library call on the
file's aircraft, its options from the file or the flags (which win), the same answer as JSON and
its numbers in the table to 4 significant figures; a bad file or flag one line and status 2."""

from __future__ import annotations

import json
import re
import subprocess
import sys
from pathlib import Path
from typing import Any

import pytest

import drcore
from drcore.cli import COMMANDS, main, sig4
from drcore.examples import CONTROL_DERIVATIVES

CLASS_III_B = {"class": "III", "category": "B"}


def _jet(controls: bool = True, **extra: Any) -> dict[str, Any]:
    jet = drcore.examples()["jet-transport"]
    if controls:
        jet["derivatives"] |= CONTROL_DERIVATIVES["jet-transport"]
    return {**jet, **extra}


def _write(tmp_path: Path, data: object, name: str = "ac.json") -> str:
    p = tmp_path / name
    p.write_text(json.dumps(data))
    return str(p)


def _run(capsys: pytest.CaptureFixture[str], *argv: str) -> str:
    assert main(list(argv)) == 0
    return capsys.readouterr().out


def _cells(out: str, label: str) -> list[str]:
    """The cells of the table's row ``label`` (separated by runs of spaces)."""
    [line] = [x for x in out.splitlines() if x.startswith(label + "  ")]
    return [c.strip() for c in line[len(label) :].split("  ") if c.strip()]


# --- yaw-damper -------------------------------------------------------------------------------


def test_yaw_damper_to_level_1_is_the_library_call(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = _write(tmp_path, _jet())
    flags = ("--level", "1", "--class", "III", "--category", "B", "--washout", "2")
    want = drcore.yaw_damper(_jet(), target={"level": 1}, washout_s=2.0,
                             handling_qualities=CLASS_III_B)  # fmt: skip
    assert json.loads(_run(capsys, "yaw-damper", path, *flags, "--json")) == want
    out = _run(capsys, "yaw-damper", path, *flags)
    assert f"gain K = {sig4(want['gain'])} s" in out
    assert sig4(want["gain"]) == "0.04955"
    assert _cells(out, "damping ratio") == [
        sig4(want["open_loop"]["dutch_roll"]["damping_ratio"]),
        sig4(want["dutch_roll"]["damping_ratio"]),
    ]
    assert _cells(out, "zeta omega_n, damping rate (1/s)") == ["0.1250", "0.1500"]
    assert _cells(out, "Dutch roll Level") == ["2", "1"]
    assert _cells(out, "washout root (1/s)") == [
        "-",
        sig4(want["washout"]["eigenvalue_per_s"]["re"]),
    ]


def test_yaw_damper_reads_the_http_request_and_the_flags_win(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    request = _jet(handling_qualities=CLASS_III_B, target={"level": 1}, washout_s=2.0,
                   gain_range=[0.0, 0.5])  # fmt: skip
    path = _write(tmp_path, request)
    want = drcore.yaw_damper(_jet(), target={"level": 1}, washout_s=2.0, gain_range=[0.0, 0.5],
                             handling_qualities=CLASS_III_B)  # fmt: skip
    assert json.loads(_run(capsys, "yaw-damper", path, "--json")) == want
    # A gain on the command line replaces the file's target; the rest of the file stays.
    got = json.loads(_run(capsys, "yaw-damper", path, "--gain", "0.25", "--json"))
    assert got == drcore.yaw_damper(_jet(), gain=0.25, washout_s=2.0, gain_range=[0.0, 0.5],
                                    handling_qualities=CLASS_III_B)  # fmt: skip


def test_yaw_damper_at_a_gain_with_its_locus(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = _write(tmp_path, _jet())
    want = drcore.yaw_damper(_jet(), gain=0.5, model="full", locus_points=5)
    flags = ("--gain", "0.5", "--model", "full", "--points", "5")
    assert json.loads(_run(capsys, "yaw-damper", path, *flags, "--json")) == want
    out = _run(capsys, "yaw-damper", path, *flags, "--locus")
    assert "yaw damper: closed at the gain given, no washout, full model" in out
    rows = out.split("root locus:\n")[1].splitlines()[1:6]
    locus = want["root_locus"]
    for row, k, zeta in zip(rows, locus["gain"], locus["damping_ratio"], strict=True):
        cells = row.split()
        assert cells[0] == sig4(k) and cells[-2] == sig4(zeta)


def test_an_unmet_target_says_why(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = _write(tmp_path, _jet())
    want = drcore.yaw_damper(_jet(), target={"damping_ratio": 0.99})
    out = _run(capsys, "yaw-damper", path, "--zeta", "0.99")
    assert want["gain"] is None
    assert f"no gain in 0.000 .. 5.000 s: {want['reason']}" in out


# --- transfer-functions -----------------------------------------------------------------------


def test_transfer_functions_are_the_library_call(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = _write(tmp_path, _jet())
    w = [0.1, 1.44, 10.0]
    want = drcore.transfer_functions(_jet(), ["r", "phi"], ["rudder"], frequencies_rad_s=w)
    flags = ("--outputs", "r,phi", "--inputs", "rudder", "--frequencies", "0.1,1.44,10")
    assert json.loads(_run(capsys, "transfer-functions", path, *flags, "--json")) == want
    out = _run(capsys, "transfer-functions", path, *flags)
    blocks = out.split("\n\n")[1:]
    assert len(blocks) == 2
    for block, f in zip(blocks, want["functions"], strict=True):
        lines = block.splitlines()
        assert lines[0].startswith(f"{f['output']} / rudder")
        assert _cells(block.replace("  numerator", "numerator"), "numerator") == [
            sig4(c) for c in f["numerator"]
        ]
        assert lines[2].split()[1:] == [sig4(c) for c in f["denominator"]]
        assert lines[5] == f"  gain          {sig4(f['gain'])}"
        rows = [line.split() for line in lines[7:10]]
        assert rows == [[sig4(x), sig4(m), sig4(p)] for x, m, p in
                        zip(w, f["magnitude_db"], f["phase_deg"], strict=True)]  # fmt: skip
    # The jet's yaw-rate poles in the stated order: spiral, Dutch roll (upper first), roll.
    assert "poles (1/s)   -0.007858, -0.1250 + 1.444i, -0.1250 - 1.444i, -11.25" in out


def test_transfer_functions_default_to_every_pair_and_the_file_options(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = _write(tmp_path, _jet(model="full", outputs=["beta"]))
    want = drcore.transfer_functions(_jet(), ["beta"], model="full")
    assert json.loads(_run(capsys, "transfer-functions", path, "--json")) == want
    out = _run(capsys, "transfer-functions", path)
    assert "beta / aileron" in out and "beta / rudder" in out and "w (rad/s)" not in out
    everything = drcore.transfer_functions(_jet(), model="exact")
    got = json.loads(_run(capsys, "transfer-functions", _write(tmp_path, _jet()), "--json"))
    assert got == everything and len(got["functions"]) == 8


# --- response ---------------------------------------------------------------------------------


def test_a_rudder_pulse_is_the_library_call_from_rest(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = _write(tmp_path, _jet())
    spec = {"control": "rudder", "shape": "pulse", "amplitude_deg": 2.0, "width_s": 1.5,
            "start_s": 0.5}  # fmt: skip
    want = drcore.response(_jet(), {}, duration_s=6.0, num=7, input=spec)
    flags = ("--control", "rudder", "--shape", "pulse", "--amplitude", "2", "--width", "1.5",
             "--start", "0.5", "--duration", "6", "--num", "7")  # fmt: skip
    assert json.loads(_run(capsys, "response", path, *flags, "--json")) == want
    out = _run(capsys, "response", path, *flags)
    assert "pulse of rudder, 2.000 deg, width 1.500 s, from 0.5000 s; initially rest" in out
    rows = [line.split() for line in out.splitlines()[4:]]
    keys = ("t_s", "beta_deg", "p_deg_s", "r_deg_s", "phi_deg", "psi_deg", "rudder_deg")
    assert rows == [[sig4(want[k][i]) for k in keys] for i in range(7)]


@pytest.mark.parametrize(
    ("flags", "kwargs"),
    [
        ((), {}),
        (("--initial", "phi_deg=2,r_deg_s=-1", "--model", "full", "--num", "5"),
         {"initial": {"phi_deg": 2.0, "r_deg_s": -1.0}, "model": "full", "num": 5}),
        (("--control", "aileron", "--shape", "doublet", "--initial", "beta_deg=1"),
         {"initial": {"beta_deg": 1.0},
          "input": {"control": "aileron", "shape": "doublet"}}),
        (("--control", "aileron", "--shape", "step", "--num", "4"),
         {"initial": {}, "num": 4, "input": {"control": "aileron", "shape": "step"}}),
    ],
)  # fmt: skip
def test_response_flags_are_the_library_arguments(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], flags: tuple[str, ...],
    kwargs: dict[str, Any],
) -> None:  # fmt: skip
    path = _write(tmp_path, _jet())
    assert json.loads(_run(capsys, "response", path, *flags, "--json")) == drcore.response(
        _jet(), **kwargs
    )


def test_response_reads_the_http_request(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    spec = {"control": "aileron", "shape": "doublet", "width_s": 0.5}
    path = _write(tmp_path, _jet(input=spec, duration_s=3.0, num=4))
    want = drcore.response(_jet(), duration_s=3.0, num=4, input=spec)  # 1 deg of sideslip too
    assert json.loads(_run(capsys, "response", path, "--json")) == want
    out = _run(capsys, "response", path, "--duration", "2")
    assert "initially beta_deg 1.000" in out and "aileron (deg)" in out


# --- what goes wrong --------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("argv", "fragment"),
    [
        (("yaw-damper", "NOCONTROLS", "--gain", "0.1"), "Parameter 'Cn_dr'"),
        (("transfer-functions", "NOCONTROLS"), "Parameter 'derivatives.Cl_da'"),
        (("response", "NOCONTROLS", "--control", "rudder", "--shape", "step"),
         "Parameter 'derivatives.Cn_dr'"),
        (("yaw-damper", "JET", "--gain", "0.1", "--level", "1"), "'--gain/--zeta/--level'"),
        (("yaw-damper", "JET"), "'gain/target'"),
        (("yaw-damper", "JET", "--level", "1"), "'handling_qualities'"),
        (("yaw-damper", "JET", "--zeta", "0.3", "--gain-range", "1"), "'--gain-range'"),
        (("transfer-functions", "JET", "--outputs", "psi"), "'outputs.0'"),
        (("transfer-functions", "JET", "--frequencies", "a,b"), "'--frequencies'"),
        (("response", "JET", "--shape", "step"), "'--control'"),
        (("response", "JET", "--control", "rudder"), "'--shape'"),
        (("response", "JET", "--initial", "beta_deg=x"), "'--initial'"),
        (("response", "JET", "--initial", "yaw=1"), "'initial.yaw'"),
        (("response", "FLEET"), "one aircraft (an object) for response"),
    ],
)  # fmt: skip
def test_bad_input_is_one_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], argv: tuple[str, ...], fragment: str
) -> None:
    files = {"JET": _write(tmp_path, _jet(), "jet.json"),
             "NOCONTROLS": _write(tmp_path, _jet(controls=False), "bare.json"),
             "FLEET": _write(tmp_path, [_jet(), _jet()], "fleet.json")}  # fmt: skip
    assert main([files.get(a, a) for a in argv]) == 2
    err = capsys.readouterr().err
    assert fragment in err, err
    assert err.count("\n") == 1 and "Traceback" not in err


def test_the_help_lists_the_commands(capsys: pytest.CaptureFixture[str]) -> None:
    with pytest.raises(SystemExit):
        main(["-h"])
    out = capsys.readouterr().out
    assert all(f"  {name}: " in out for name in COMMANDS)


def test_as_a_process(tmp_path: Path) -> None:
    path = _write(tmp_path, _jet())
    proc = subprocess.run(
        [sys.executable, "-m", "drcore", "yaw-damper", path, "--zeta", "0.3", "--washout", "2"],
        capture_output=True, text=True, check=False,
    )  # fmt: skip
    assert proc.returncode == 0, proc.stderr
    want = drcore.yaw_damper(_jet(), target={"damping_ratio": 0.3}, washout_s=2.0)["gain"]
    assert f"gain K = {sig4(want)} s" in proc.stdout


def test_the_documented_output_is_what_the_command_prints(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """docs/library.md's yaw-damper table, line for line (``...`` marks a cut)."""
    doc = (Path(__file__).resolve().parents[2] / "docs" / "library.md").read_text()
    [block] = re.findall(r"```text\n(gain K = .*?)```", doc, flags=re.DOTALL)
    [command] = re.findall(r"^python -m drcore (yaw-damper jet\.json --level 1 .*)$", doc,
                           flags=re.MULTILINE)  # fmt: skip
    out = _run(capsys, *[_write(tmp_path, _jet()) if a == "jet.json" else a
                         for a in command.split()])  # fmt: skip
    printed = out.splitlines()
    for line in block.splitlines():
        if line != "...":
            assert line in printed, line
