"""MachUpX's derivatives JSON (drcore.machupx): the stability-axis keys taken, in each of the
shapes MachUpX writes, and the refusals; the file built as MachUpX's Scene builds it
(machupX/scene.py: stability_derivatives, damping_derivatives, derivatives)."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path
from typing import Any

import pytest

import drcore
from drcore.cli import main
from drcore.errors import InputError
from drcore.machupx import MACHUPX_KEYS, merge_machupx, read_machupx

DOC = Path(__file__).resolve().parents[2] / "docs" / "machupx.md"
JET = drcore.examples()["jet-transport"]
REST = {k: v for k, v in JET.items() if k != "derivatives"}


def _scene_dicts(derivs: dict[str, float]) -> tuple[dict[str, float], dict[str, float]]:
    """What MachUpX's stability_derivatives and damping_derivatives return for one aircraft run
    with body_frame, stab_frame and wind_frame all True: the lateral keys, with ``derivs`` (by
    drcore's names) as the stability-axis values and other values in the other frames, so that
    a reader of the wrong frame gives other answers."""
    stability: dict[str, float] = {}
    damping: dict[str, float] = {}
    for name, key in MACHUPX_KEYS.items():
        value = derivs[name]
        coefficient, variable = key.split(",")
        body = coefficient.replace("_s", "")
        wind = {"Cy": "CS", "Cl": "Cl_w", "Cn": "Cn_w"}[body]
        group = stability if variable == "b" else damping
        group[f"{body},{variable}"] = 1.1 * value + 0.01  # body axes: not what is read
        group[key] = value
        group[f"{wind},{variable}"] = 0.9 * value - 0.02
    for coefficient in ("Cx", "Cz", "Cm", "Cx_s", "Cz_s", "Cm_s", "CL", "CD"):
        stability[f"{coefficient},a"] = 0.5  # longitudinal keys, read by nobody here
        damping[f"{coefficient},qbar"] = -3.0
    stability["%_static_margin"] = math.nan  # json.dump writes NaN where CL,a is zero
    return stability, damping


def _derivatives_file(derivs: dict[str, float], name: str = "jet") -> str:
    """``Scene.derivatives(filename=...)``'s file: json.dump(derivs, indent=4)."""
    stability, damping = _scene_dicts(derivs)
    return json.dumps({name: {"stability": stability, "damping": damping, "control": {}}}, indent=4)


def test_the_stability_axis_values_are_taken() -> None:
    got = read_machupx(_derivatives_file(JET["derivatives"]))
    assert got == JET["derivatives"]
    report = drcore.evaluate(merge_machupx(REST, got))
    assert report["methods"] == drcore.evaluate(JET)["methods"]


def test_the_two_dicts_merged_and_an_aircraft_named() -> None:
    stability, damping = _scene_dicts(JET["derivatives"])
    other = {k: 2.0 * v for k, v in stability.items()}
    text = json.dumps({"jet": {**stability, **damping}, "glider": other})
    assert read_machupx(text, "jet") == JET["derivatives"]


@pytest.mark.parametrize(
    ("text", "aircraft", "field", "got"),
    [
        ("[1, 2]", None, "machupx", "list"),
        ("{not json", None, "machupx", "not JSON"),
        ('{"a": {}, "b": {}}', None, "machupx", "2: 'a', 'b'"),
        ('{"a": {}}', "b", "machupx.aircraft", "'b'"),
        ('{"a": {"Cy,b": -0.8}}', None, "machupx.Cy_s,b", "stab_frame=True"),
        ('{"a": {"Cy_s,b": NaN}}', None, "machupx.Cy_s,b", "nan"),
        ('{"a": {"Cy_s,b": "1"}}', None, "machupx.Cy_s,b", "'1'"),
        ('{"a": {"Cy_s,b": true}}', None, "machupx.Cy_s,b", "True"),
    ],
)
def test_what_is_refused(text: str, aircraft: str | None, field: str, got: str) -> None:
    with pytest.raises(InputError) as exc:
        read_machupx(text, aircraft)
    assert exc.value.param == field
    assert got in exc.value.got


@pytest.mark.parametrize("given", ["Cn_beta", "Cnb"])
def test_a_derivative_in_both_is_refused(given: str) -> None:
    with pytest.raises(InputError) as exc:
        merge_machupx({**REST, "derivatives": {given: 0.1}}, JET["derivatives"])
    assert exc.value.param == "derivatives.Cn_beta"


def test_the_cli_reads_it_and_says_which(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    aircraft = tmp_path / "ac.json"
    aircraft.write_text(json.dumps(REST))
    mx = tmp_path / "derivatives.json"
    mx.write_text(_derivatives_file(JET["derivatives"]))
    assert main([str(aircraft), "--machupx", str(mx), "--json"]) == 0
    out, err = capsys.readouterr()
    assert json.loads(out)["methods"] == drcore.evaluate(JET)["methods"]
    assert "stability-axis" in err and "Cn_s,rbar" in err
    assert main([str(aircraft), "--machupx", str(mx), "--machupx-aircraft", "glider"]) == 2
    assert "machupx.aircraft" in capsys.readouterr().err
    with pytest.raises(SystemExit):
        main([str(aircraft), "--machupx", str(mx), "--avl", str(mx)])
    assert "choose one" in capsys.readouterr().err


def test_the_documented_example() -> None:
    """docs/machupx.md's file and the derivatives it says drcore takes from it."""
    text = DOC.read_text()
    blocks = re.findall(r"```json\n(.*?)```", text, re.S)
    file, taken = (json.loads(b) for b in blocks[:2])
    got: dict[str, Any] = read_machupx(json.dumps(file))
    assert got == taken
    for source in ("machupX/scene.py", "Scene.stability_derivatives", "Scene.damping_derivatives"):
        assert source in text
