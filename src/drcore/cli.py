"""``python -m drcore aircraft.json``: the methods side by side, for an engineer at a terminal.

The JSON is the HTTP request shape (AVL's derivative names and body-axis inertias included);
``--avl case.st`` takes the derivatives (and Sref, Bref, Alpha where the JSON lacks them) from
AVL's stability-derivative output instead; ``--machupx derivatives.json`` takes them from
MachUpX's derivatives (its stability-axis keys, :mod:`drcore.machupx`), and says so.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from collections.abc import Mapping, Sequence
from typing import Any

from drcore import progress
from drcore.avl import merge_avl, read_avl_st
from drcore.errors import DrcoreError, InputError
from drcore.evaluate import evaluate, evaluate_batch, evaluate_batch_blocks
from drcore.input_table import INPUTS
from drcore.inputs import suggest
from drcore.machupx import MACHUPX_KEYS, merge_machupx, read_machupx
from drcore.outputs import DEFAULT_METHODS, METHODS
from drcore.report.types import DutchRollReport

__all__ = ["format_table", "main", "sig4"]


def sig4(x: float) -> str:
    """``x`` to 4 significant figures, shown as such: trailing zeros kept ("1.700", not "1.7";
    "0.0001000"), no bare point ("1234", not "1234.").

    Examples
    --------
    >>> [sig4(v) for v in (1.7, 1234.0, 0.0001, -2.5e-7, 0.0, 12345.0)]
    ['1.700', '1234', '0.0001000', '-2.500e-07', '0.000', '1.234e+04']
    """
    return format(x, "#.4g").removesuffix(".")


def _num(x: float | None) -> str:
    return "-" if x is None else sig4(x)


def _complex(z: Mapping[str, object] | None) -> str:
    if z is None:
        return "-"
    re, im = float(z["re"]), float(z["im"])  # type: ignore[arg-type]
    return f"{re:.5f} {'+' if im >= 0 else '-'} {abs(im):.5f}i"


def _pct(x: float | None) -> str:
    return "-" if x is None else f"{100.0 * x:+.2f}%"


def format_table(report: DutchRollReport) -> str:
    """The report as a plain-text table, one column per method.

    Examples
    --------
    >>> from drcore import evaluate, examples
    >>> print(format_table(evaluate(examples()["jet-transport"])).splitlines()[0])
    Jet transport at 35,000 ft, M 0.8 (Phillips 2000)
    """
    methods = list(report["methods"])
    rows: list[tuple[str, list[str]]] = []

    def row(label: str, key: str, fmt: Any) -> None:
        rows.append((label, [fmt(report["methods"][m].get(key)) for m in methods]))

    row("eigenvalue (dimensionless)", "eigenvalue", _complex)
    row("eigenvalue (1/s)", "eigenvalue_per_s", _complex)
    row("natural frequency (rad/s)", "natural_frequency_rad_s", _num)
    row("damped frequency (rad/s)", "damped_frequency_rad_s", _num)
    row("damping ratio", "damping_ratio", _num)
    row("damping rate (1/s)", "damping_rate_per_s", _num)
    row("period (s)", "period_s", _num)
    row("time to half (s)", "time_to_half_s", _num)
    row("time to double (s)", "time_to_double_s", _num)
    for label, key in (
        ("error vs exact: eigenvalue", "eigenvalue"),
        ("error vs exact: damping", "damping_rate"),
        ("error vs exact: frequency", "damped_frequency"),
    ):
        cells = []
        for m in methods:
            err = report["methods"][m].get("error_vs_exact")
            cells.append(_pct(err[key]) if err else "-")  # type: ignore[literal-required]
        rows.append((label, cells))
    rows.append(
        (
            "within validity",
            ["yes" if report["methods"][m]["within_validity"] else "NO" for m in methods],
        )
    )
    agree = [report["methods"][m].get("agrees_with_exact") for m in methods]
    rows.append(("agrees with exact", ["-" if a is None else "yes" if a else "NO" for a in agree]))
    hq = report.get("handling_qualities")
    if hq:
        levels = [hq["dutch_roll"][m]["level"] for m in methods]
        label = f"{hq['standard']} level ({hq['class']}, {hq['category']})"
        rows.append((label, ["none" if x is None else str(x) for x in levels]))
    width = max(len(label) for label, _ in rows)
    col = max(24, *(len(c) for _, cells in rows for c in cells)) + 2
    lines = [
        report["name"] or "aircraft",
        f"R_l,pbar = {sig4(report['roll_damping_ratio'])}   "
        f"b/2V0 = {sig4(report['time_scale_s'])} s",
        "",
        " " * width + "".join(m.rjust(col) for m in methods),
    ]
    lines += [label.ljust(width) + "".join(c.rjust(col) for c in cells) for label, cells in rows]
    om = report["other_modes"]
    if om:
        lines.append("")
        for mode, name in ((om.get("roll"), "roll"), (om.get("spiral"), "spiral")):
            if mode:
                lam = mode["eigenvalue_per_s"]["re"]
                tc = mode.get("time_constant_s")
                lines.append(
                    f"{name}: {sig4(lam)} 1/s" + (f", time constant {sig4(tc)} s" if tc else "")
                )
        rs = om.get("roll_spiral")
        if rs:
            lines.append(f"coupled roll-spiral: {_complex(rs['eigenvalue_per_s'])} 1/s")
    if report["warnings"]:
        lines.append("")
        lines += [
            f"warning [{', '.join(w['methods'] or w.get('inputs', []))}] {w['code']}: "
            f"{w['message']}"
            for w in report["warnings"]
        ]
    return "\n".join(lines)


def _aircraft_of(data: Any) -> tuple[list[Any], bool, Any]:
    """The aircraft of a file, whether it held a list of them, and its ``methods`` (or None).

    A file is one aircraft (the single request, ``methods`` optional), a JSON list of aircraft,
    or the batch request ``{"aircraft": [...], "methods": [...]}``.
    """
    if isinstance(data, list):
        return data, True, None
    if isinstance(data, dict) and "aircraft" in data and "derivatives" not in data:
        extra = sorted(set(data) - {"aircraft", "methods"})
        if extra:
            hint = suggest(extra[0], ("aircraft", "methods"))
            raise InputError(extra[0], "'aircraft' or 'methods' in a batch file",
                             "an unknown field" + hint)  # fmt: skip
        items = data["aircraft"]
        if not isinstance(items, list):
            raise InputError("aircraft", "a list of aircraft", type(items).__name__)
        return items, True, data.get("methods")
    if isinstance(data, dict):
        data = dict(data)
        return [data], False, data.pop("methods", None)
    return [data], False, None


def _control_numbers(text: str | None) -> dict[str, int] | None:
    """``aileron=1,rudder=3`` as AVL control numbers (None: found by name)."""
    if text is None:
        return None
    out: dict[str, int] = {}
    for part in filter(None, (p.strip() for p in text.split(","))):
        control, _, number = part.partition("=")
        if control.strip() not in ("aileron", "rudder") or not number.strip().isdigit():
            raise InputError("--avl-controls", "aileron=N and/or rudder=M, N and M AVL's "
                             "control numbers", repr(part))  # fmt: skip
        out[control.strip()] = int(number)
    return out


def _inputs_help() -> str:
    """The aircraft's inputs, from the input table: name (imperial | SI unit), meaning."""
    lines = ["the aircraft's inputs (derivatives under \"derivatives\"; AVL's names too):"]
    for spec in INPUTS:
        a, b = spec.units
        unit = (f" ({a} | {b})" if a != b else f" ({a})") if a else ""
        avl = f" [{spec.avl}]" if spec.avl else ""
        need = "" if spec.required else (f", or {spec.pair}" if spec.pair else ", optional")
        lines.append(f"  {spec.name}{avl}{unit}: {spec.meaning}{need}")
    return "\n".join(lines)


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status."""
    parser = argparse.ArgumentParser(
        prog="python -m drcore",
        description="Dutch-roll mode of an aircraft in a JSON file (the HTTP request shape): one "
        'aircraft, a JSON list of them, or a batch request {"aircraft": [...]}.',
        epilog=_inputs_help(),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    parser.add_argument("file", help="aircraft JSON file, or - for standard input")
    parser.add_argument(
        "--json", action="store_true", help="print the full report as JSON (a list for a list)"
    )
    parser.add_argument(
        "--avl",
        metavar="ST_FILE",
        help="AVL stability-derivative output (its ST command): the derivatives, and Sref, "
        "Bref and Alpha where the JSON lacks them; the JSON then gives no derivatives",
    )
    parser.add_argument(
        "--avl-controls",
        metavar="aileron=N,rudder=M",
        default=None,
        help="AVL's control numbers of the aileron and rudder (default: the controls named "
        "ail... and rud... in the ST file); their derivatives are read per degree and "
        "converted to per radian",
    )
    parser.add_argument(
        "--machupx",
        metavar="JSON_FILE",
        help="MachUpX's derivatives (Scene.derivatives' file, or the JSON of "
        "stability_derivatives and damping_derivatives): its stability-axis ones (Cy_s,b ... "
        "Cn_s,rbar, from a run with stab_frame=True); the JSON then gives no derivatives",
    )
    parser.add_argument(
        "--machupx-aircraft",
        metavar="NAME",
        help="the aircraft of the MachUpX file to read (default: its only one)",
    )
    parser.add_argument(
        "--methods",
        default=None,
        help=f"comma-separated, any of {', '.join(METHODS)}; wins over a 'methods' key in the "
        f"file (default: the file's, else {','.join(DEFAULT_METHODS)})",
    )
    parser.add_argument(
        "--progress",
        action="store_true",
        help="a progress bar on standard error while a fleet file's reports are made (needs "
        "tqdm: pip install tqdm)",
    )
    args = parser.parse_args(argv)
    if args.avl is not None and args.machupx is not None:
        parser.error("--avl and --machupx both give the derivatives: choose one")
    if args.machupx_aircraft is not None and args.machupx is None:
        parser.error("--machupx-aircraft names an aircraft of the --machupx file")
    try:
        if args.file == "-":
            text = sys.stdin.read()
        else:
            with open(args.file, encoding="utf-8") as fh:
                text = fh.read()
        data = json.loads(text, parse_constant=_reject_constant)
        items, many, methods = _aircraft_of(data)
        if args.avl is not None:
            with open(args.avl, encoding="utf-8") as fh:
                st = read_avl_st(fh.read(), _control_numbers(args.avl_controls))
            items = [merge_avl(a, st) if isinstance(a, dict) else a for a in items]
        if args.machupx is not None:
            with open(args.machupx, encoding="utf-8") as fh:
                mx = read_machupx(fh.read(), args.machupx_aircraft)
            items = [merge_machupx(a, mx) if isinstance(a, dict) else a for a in items]
            keys = ", ".join(MACHUPX_KEYS.values())
            print(f"drcore: from {args.machupx}, MachUpX's stability-axis derivatives: {keys}",
                  file=sys.stderr)  # fmt: skip
        if args.methods is not None:
            methods = [m.strip() for m in args.methods.split(",") if m.strip()]
        chosen = DEFAULT_METHODS if methods is None else methods
        reports = _reports(items, chosen, args.progress) if many else [evaluate(items[0], chosen)]
    except ImportError as exc:  # --progress without tqdm
        print(f"drcore: {exc}", file=sys.stderr)
        return 2
    except OSError as exc:
        print(f"drcore: cannot read {exc.filename or args.file}: {exc.strerror}", file=sys.stderr)
        return 2
    except json.JSONDecodeError as exc:
        print(
            f"drcore: {args.file} is not valid JSON: {exc.msg} at line {exc.lineno}",
            file=sys.stderr,
        )
        return 2
    except DrcoreError as exc:
        print(f"drcore: {args.file}: {exc}", file=sys.stderr)
        return 2
    if args.json:
        text = json.dumps(reports if many else reports[0], indent=2, allow_nan=False)
    else:
        text = "\n\n".join(format_table(r) for r in reports)
    try:
        print(text)
        sys.stdout.flush()
    except BrokenPipeError:
        # The reader went away (``| head``): nothing more to say, and no traceback at exit.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 1
    return 0


PROGRESS_BLOCK = 500
"""Reports made between two steps of the progress bar."""


def _reports(items: list[Any], methods: Any, show: bool) -> list[Any]:
    """A fleet's reports, :func:`drcore.evaluate_batch`'s; with ``show`` a block at a time
    under a progress bar (the solve of them all comes first, then the reports, most of the
    time of a large fleet)."""
    if not show:
        return evaluate_batch(items, methods=methods)
    shown = progress.bar(len(items), "aircraft")  # at once: tqdm missing fails before the work
    try:
        out: list[Any] = []
        for block in evaluate_batch_blocks(items, methods, block=PROGRESS_BLOCK):
            out += block
            shown.update(len(block))
        return out
    finally:
        shown.close()


def _reject_constant(name: str) -> float:
    raise json.JSONDecodeError(f"{name} is not a JSON number", name, 0)


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
