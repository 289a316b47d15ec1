"""``python -m drcore aircraft.json``: the methods side by side, for an engineer at a terminal;
``python -m drcore yaw-damper | transfer-functions | response aircraft.json``: the controls'
commands (:data:`COMMANDS`), each a thin adapter on the library function of its name.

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
from drcore.controls import transfer_functions
from drcore.errors import DrcoreError, InputError
from drcore.evaluate import evaluate, evaluate_batch, evaluate_batch_blocks, response
from drcore.input_table import INPUTS
from drcore.inputs import suggest
from drcore.machupx import MACHUPX_KEYS, merge_machupx, read_machupx
from drcore.outputs import DEFAULT_METHODS, METHODS
from drcore.report.types import DutchRollReport
from drcore.yaw_damper import yaw_damper

__all__ = [
    "COMMANDS",
    "format_response",
    "format_table",
    "format_transfer_functions",
    "format_yaw_damper",
    "main",
    "sig4",
]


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
    given = list(sys.argv[1:] if argv is None else argv)
    if given and given[0] in COMMANDS:
        return _command(given[0], given[1:])
    commands = "\n".join(f"  {name}: {what}" for name, what in COMMANDS.items())
    parser = argparse.ArgumentParser(
        prog="python -m drcore",
        description="Dutch-roll mode of an aircraft in a JSON file (the HTTP request shape): one "
        'aircraft, a JSON list of them, or a batch request {"aircraft": [...]}.\n\nThe '
        "commands on one aircraft's controls (python -m drcore COMMAND FILE; COMMAND -h for "
        f"its options):\n{commands}",
        epilog=_inputs_help(),
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    _source_options(parser)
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
    args = parser.parse_args(given)
    _checked_sources(parser, args)
    try:
        items, many, methods = _read(args)
        if args.methods is not None:
            methods = [m.strip() for m in args.methods.split(",") if m.strip()]
        chosen = DEFAULT_METHODS if methods is None else methods
        reports = _reports(items, chosen, args.progress) if many else [evaluate(items[0], chosen)]
    except Exception as exc:
        status = _failed(exc, args.file)
        if status is None:
            raise
        return status
    if args.json:
        return _emit(json.dumps(reports if many else reports[0], indent=2, allow_nan=False))
    return _emit("\n\n".join(format_table(r) for r in reports))


# --- the commands on one aircraft's controls: thin adapters on drcore's functions -------------

COMMANDS = {
    "yaw-damper": "the yaw damper: the gain for a target damping ratio or Level, or the closed "
    "loop at a gain (drcore.yaw_damper)",
    "transfer-functions": "transfer functions from aileron and rudder: coefficients, poles, "
    "zeros, gain (drcore.transfer_functions)",
    "response": "the response to a step, pulse or doublet of aileron or rudder, or to an "
    "initial disturbance (drcore.response)",
}
"""The commands beside the default one (``python -m drcore FILE``), each the library function
of the same name on one aircraft, the file in the HTTP request shape of its operation."""


def _source_options(parser: argparse.ArgumentParser) -> None:
    """The file and where its derivatives come from, as every command reads an aircraft."""
    parser.add_argument("file", help="aircraft JSON file, or - for standard input")
    parser.add_argument(
        "--json", action="store_true", help="print the full answer as JSON (a list for a list)"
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


def _checked_sources(parser: argparse.ArgumentParser, args: argparse.Namespace) -> None:
    if args.avl is not None and args.machupx is not None:
        parser.error("--avl and --machupx both give the derivatives: choose one")
    if args.machupx_aircraft is not None and args.machupx is None:
        parser.error("--machupx-aircraft names an aircraft of the --machupx file")


def _read(args: argparse.Namespace) -> tuple[list[Any], bool, Any]:
    """The file's aircraft (:func:`_aircraft_of`), their derivatives from ``--avl`` or
    ``--machupx`` where asked."""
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
    return items, many, methods


def _failed(exc: Exception, file: str) -> int | None:
    """The one line on standard error for a failure of reading or of the input, and the exit
    status 2; None for anything else."""
    if isinstance(exc, ImportError):  # --progress without tqdm
        print(f"drcore: {exc}", file=sys.stderr)
    elif isinstance(exc, OSError):
        print(f"drcore: cannot read {exc.filename or file}: {exc.strerror}", file=sys.stderr)
    elif isinstance(exc, json.JSONDecodeError):
        print(f"drcore: {file} is not valid JSON: {exc.msg} at line {exc.lineno}",
              file=sys.stderr)  # fmt: skip
    elif isinstance(exc, DrcoreError):
        print(f"drcore: {file}: {exc}", file=sys.stderr)
    else:
        return None
    return 2


def _emit(text: str) -> int:
    try:
        print(text)
        sys.stdout.flush()
    except BrokenPipeError:
        # The reader went away (``| head``): nothing more to say, and no traceback at exit.
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        return 1
    return 0


def _numbers(text: str, flag: str, count: int | None = None) -> list[float]:
    """``a,b,...`` as numbers; anything else an InputError naming ``flag``."""
    try:
        values = [float(v) for v in text.split(",") if v.strip()]
    except ValueError:
        values = []
    if not values or (count is not None and len(values) != count):
        what = f"{count} comma-separated numbers" if count else "comma-separated numbers"
        raise InputError(flag, what, repr(text)[:60])
    return values


def _names_list(text: str) -> list[str]:
    return [v.strip() for v in text.split(",") if v.strip()]


def _one_aircraft(items: list[Any], many: bool, command: str) -> dict[str, Any]:
    if many or not isinstance(items[0], dict):
        got = f"a list of {len(items)}" if many else type(items[0]).__name__
        raise InputError("aircraft", f"one aircraft (an object) for {command}", got)
    return dict(items[0])


def _command(name: str, argv: Sequence[str]) -> int:
    parser = argparse.ArgumentParser(
        prog=f"python -m drcore {name}",
        description=COMMANDS[name] + ". The file is one aircraft in the HTTP request shape of "
        f"POST /v1/dutch-roll/{name} (its options beside it, which the flags win over), with "
        "the control derivatives it needs (CY_da ... Cn_dr, per radian).",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )
    _source_options(parser)
    parser.add_argument("--model", choices=("exact", "full"), default=None,
                        help="Eq. 1 (exact, the default) or the full model with I_xz and "
                        "C_Y,pbar")  # fmt: skip
    _OPTIONS_OF[name](parser)
    args = parser.parse_args(argv)
    _checked_sources(parser, args)
    try:
        items, many, _ = _read(args)
        aircraft = _one_aircraft(items, many, name)
        answer, table = _RUN[name](aircraft, args)
    except Exception as exc:
        status = _failed(exc, args.file)
        if status is None:
            raise
        return status
    return _emit(json.dumps(answer, indent=2, allow_nan=False) if args.json else table)


def _options_from(aircraft: dict[str, Any], keys: Sequence[str]) -> dict[str, Any]:
    """The operation's options in the file, taken out of the aircraft."""
    return {k: aircraft.pop(k) for k in keys if k in aircraft}


def _yaw_damper_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--gain", type=float, metavar="K",
                        help="close the loop at K >= 0 (s: rad of rudder per rad/s of yaw "
                        "rate)")  # fmt: skip
    parser.add_argument("--zeta", type=float, metavar="Z",
                        help="target: the smallest gain whose Dutch roll has this damping "
                        "ratio")  # fmt: skip
    parser.add_argument("--level", type=int, choices=(1, 2, 3),
                        help="target: the smallest gain whose Dutch roll is this Level (needs "
                        "--class and --category, or the file's handling_qualities)")  # fmt: skip
    parser.add_argument(
        "--washout",
        type=float,
        metavar="TAU_S",
        help="the washout's time constant (s); default none",
    )
    parser.add_argument(
        "--gain-range", metavar="LOW,HIGH", help="the gains scanned (s); default 0,5"
    )
    parser.add_argument(
        "--points", type=int, metavar="N", help="gains of the scan and the root locus (default 51)"
    )
    parser.add_argument(
        "--class",
        dest="hq_class",
        metavar="CLASS",
        help="MIL-F-8785C airplane class (I, II-C, II-L, III, IV): the Levels",
    )
    parser.add_argument("--category", metavar="CAT", help="flight-phase category (A, B, C)")
    parser.add_argument("--phase", metavar="PHASE", help="flight phase (optional)")
    parser.add_argument(
        "--locus", action="store_true", help="the table also shows the root locus, a row per gain"
    )


def _yaw_damper(aircraft: dict[str, Any], args: argparse.Namespace) -> tuple[Any, str]:
    opts = _options_from(aircraft, ("gain", "target", "washout_s", "gain_range", "model",
                                    "locus_points", "handling_qualities"))  # fmt: skip
    targets = [t for t in (args.gain, args.zeta, args.level) if t is not None]
    if len(targets) > 1:
        raise InputError("--gain/--zeta/--level", "one of them", "more than one")
    if args.gain is not None:
        opts["gain"], _ = args.gain, opts.pop("target", None)
    elif args.zeta is not None or args.level is not None:
        opts.pop("gain", None)
        opts["target"] = ({"damping_ratio": args.zeta} if args.zeta is not None
                          else {"level": args.level})  # fmt: skip
    if args.washout is not None:
        opts["washout_s"] = args.washout
    if args.gain_range is not None:
        opts["gain_range"] = _numbers(args.gain_range, "--gain-range", 2)
    if args.points is not None:
        opts["locus_points"] = args.points
    if args.model is not None:
        opts["model"] = args.model
    hq = dict(opts.pop("handling_qualities", None) or {})
    for key, value in (("class", args.hq_class), ("category", args.category),
                       ("flight_phase", args.phase)):  # fmt: skip
        if value is not None:
            hq[key] = value
    answer = yaw_damper(aircraft, handling_qualities=hq or None, **opts)
    return answer, format_yaw_damper(answer, args.locus)


def _modes_rows(closed: Mapping[str, Any], opened: Mapping[str, Any]) -> list[tuple[str, ...]]:
    def get(loop: Mapping[str, Any], mode: str, key: str) -> Any:
        part = loop.get(mode)
        return None if part is None else part.get(key)

    rows: list[tuple[str, ...]] = []
    for label, mode, key, fmt in (
        ("Dutch roll eigenvalue (1/s)", "dutch_roll", "eigenvalue_per_s", _complex4),
        ("damping ratio", "dutch_roll", "damping_ratio", _num),
        ("natural frequency (rad/s)", "dutch_roll", "natural_frequency_rad_s", _num),
        ("zeta omega_n, damping rate (1/s)", "dutch_roll", "damping_rate_per_s", _num),
        ("period (s)", "dutch_roll", "period_s", _num),
        ("|phi/beta|", "dutch_roll", "phi_beta_ratio", _num),
        ("roll time constant (s)", "roll", "time_constant_s", _num),
        ("spiral time to double (s)", "spiral", "time_to_double_s", _num),
        ("spiral time to half (s)", "spiral", "time_to_half_s", _num),
        ("roll-spiral eigenvalue (1/s)", "roll_spiral", "eigenvalue_per_s", _complex4),
    ):
        rows.append((label, fmt(get(opened, mode, key)), fmt(get(closed, mode, key))))
    levels = closed.get("levels")
    if levels is not None or opened.get("levels") is not None:
        for mode in ("dutch_roll", "roll", "spiral", "roll_spiral"):
            cells = [(loop.get("levels") or {}).get(mode) for loop in (opened, closed)]
            if any(c is not None for c in cells):
                label = mode.replace("_", " ").replace("dutch", "Dutch") + " Level"
                rows.append((label, *("-" if c is None else str(c) for c in cells)))
    return rows


def format_yaw_damper(answer: Mapping[str, Any], locus: bool = False) -> str:
    """:func:`drcore.yaw_damper`'s answer as a plain-text table: the open and the closed loop
    side by side, 4 significant figures (the root locus too with ``locus``).

    Examples
    --------
    >>> import drcore
    >>> from drcore.examples import CONTROL_DERIVATIVES
    >>> jet = drcore.examples()["jet-transport"]
    >>> jet["derivatives"] |= CONTROL_DERIVATIVES["jet-transport"]
    >>> print(format_yaw_damper(drcore.yaw_damper(jet, gain=0.5)).splitlines()[2])
    gain K = 0.5000 s (rad of rudder per rad/s of yaw rate)
    """
    hq = answer.get("handling_qualities")
    target = answer.get("target")
    washout = answer.get("washout_s")
    if target is None:
        asked = "closed at the gain given"
    elif "level" in target:
        asked = f"the smallest gain for Level {target['level']}"
    else:
        asked = f"the smallest gain for a damping ratio of {sig4(target['damping_ratio'])}"
    where = f" ({hq['standard']}, Class {hq['class']}, Category {hq['category']})" if hq else ""
    wash = f"washout {sig4(washout)} s" if washout is not None else "no washout"
    lines = [
        answer["name"] or "aircraft",
        f"yaw damper: {asked}{where}, {wash}, {answer['model']} model",
    ]
    gain = answer["gain"]
    if gain is None:
        lines.append(f"no gain in {sig4(answer['gain_range'][0])} .. "
                     f"{sig4(answer['gain_range'][1])} s: {answer['reason']}")  # fmt: skip
    else:
        lines.append(f"gain K = {sig4(gain)} s (rad of rudder per rad/s of yaw rate)")
    rows = [("", "open loop", "closed loop"), *_modes_rows(answer, answer["open_loop"])]
    if answer.get("washout"):
        rows.append(("washout root (1/s)", "-", _complex4(answer["washout"]["eigenvalue_per_s"])))
    lines += ["", *_columns(rows)]
    if locus:
        rl = answer["root_locus"]
        table = [("gain K (s)", "Dutch roll (1/s)", "damping ratio", "natural freq. (rad/s)")]
        table += [(sig4(k), _complex4(z), _num(zeta), _num(wn)) for k, z, zeta, wn in zip(
            rl["gain"], rl["dutch_roll"], rl["damping_ratio"], rl["natural_frequency_rad_s"],
            strict=True)]  # fmt: skip
        lines += ["", "root locus:", *_columns(table)]
    lines += _warning_lines(answer.get("warnings", []))
    return "\n".join(lines)


def _transfer_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument("--outputs", metavar="beta,p,r,phi", help="the outputs (default all four)")
    parser.add_argument(
        "--inputs",
        metavar="aileron,rudder",
        help="the inputs (default the controls the aircraft has)",
    )
    parser.add_argument("--frequencies", metavar="W1,W2,...",
                        help="rad/s: the table also shows |G| (dB) and its phase (deg) at "
                        "these; default the JSON's 200 points, not in the table")  # fmt: skip


def _transfer(aircraft: dict[str, Any], args: argparse.Namespace) -> tuple[Any, str]:
    opts = _options_from(aircraft, ("outputs", "inputs", "model", "frequencies_rad_s"))
    if args.outputs is not None:
        opts["outputs"] = _names_list(args.outputs)
    if args.inputs is not None:
        opts["inputs"] = _names_list(args.inputs)
    if args.frequencies is not None:
        opts["frequencies_rad_s"] = _numbers(args.frequencies, "--frequencies")
    if args.model is not None:
        opts["model"] = args.model
    answer = transfer_functions(aircraft, **opts)
    shown = "frequencies_rad_s" in opts
    return answer, format_transfer_functions(answer, aircraft.get("name"), shown)


_PER = {"beta": "rad", "p": "rad/s", "r": "rad/s", "phi": "rad"}


def format_transfer_functions(
    answer: Mapping[str, Any], name: str | None = None, frequencies: bool = False
) -> str:
    """:func:`drcore.transfer_functions`' answer as plain text, 4 significant figures: per
    function its coefficients (highest power of s first), poles, zeros and gain; with
    ``frequencies`` its frequency response too.

    Examples
    --------
    >>> import drcore
    >>> from drcore.examples import CONTROL_DERIVATIVES
    >>> jet = drcore.examples()["jet-transport"]
    >>> jet["derivatives"] |= CONTROL_DERIVATIVES["jet-transport"]
    >>> tf = drcore.transfer_functions(jet, outputs=["r"], inputs=["rudder"])
    >>> print(format_transfer_functions(tf).splitlines()[4])
      numerator     -1.319  -14.95  -1.327  -4.341
    """
    lines = [name or "aircraft", f"transfer functions G(s), s in 1/s, {answer['model']} model"]
    for f in answer["functions"]:
        lines += [
            "",
            f"{f['output']} / {f['input']} ({_PER[f['output']]} per rad)",
            "  numerator     " + "  ".join(_num(c) for c in f["numerator"]),
            "  denominator   " + "  ".join(_num(c) for c in f["denominator"]),
            "  poles (1/s)   " + (", ".join(_complex4(z) for z in f["poles"]) or "none"),
            "  zeros (1/s)   " + (", ".join(_complex4(z) for z in f["zeros"]) or "none"),
            "  gain          " + _num(f["gain"]),
        ]
        if frequencies:
            table = [("  w (rad/s)", "|G| (dB)", "phase (deg)")]
            table += [
                (f"  {sig4(w)}", _num(m), _num(p))
                for w, m, p in zip(
                    answer["frequencies_rad_s"], f["magnitude_db"], f["phase_deg"], strict=True
                )
            ]
            lines += _columns(table)  # fmt: skip
    return "\n".join(lines)


def _response_options(parser: argparse.ArgumentParser) -> None:
    parser.add_argument(
        "--control",
        choices=("aileron", "rudder"),
        help="the control moved (default none: the free response)",
    )
    parser.add_argument(
        "--shape", choices=("step", "pulse", "doublet"), help="its input's shape (with --control)"
    )
    parser.add_argument(
        "--amplitude", type=float, metavar="DEG", help="the deflection (deg; default 1)"
    )
    parser.add_argument(
        "--width", type=float, metavar="S", help="a pulse's width, a doublet's half (s; default 1)"
    )
    parser.add_argument("--start", type=float, metavar="S", help="when it starts (s; default 0)")
    parser.add_argument("--initial", metavar="beta_deg=X,...",
                        help="the initial state (any of beta_deg, p_deg_s, r_deg_s, phi_deg), "
                        "or 'rest'; default: at rest with --control, else the file's, else 1 "
                        "degree of sideslip")  # fmt: skip
    parser.add_argument(
        "--duration", type=float, metavar="S", help="the record's length (s; default 30)"
    )
    parser.add_argument(
        "--num", type=int, metavar="N", help="samples from 0 to the duration (default 301)"
    )


def _initial(text: str) -> dict[str, float]:
    if text.strip() == "rest":
        return {}
    out: dict[str, float] = {}
    for part in _names_list(text):
        key, _, value = part.partition("=")
        try:
            out[key.strip()] = float(value)
        except ValueError:
            raise InputError("--initial", "beta_deg=X,... (numbers) or 'rest'",
                             repr(part)[:60]) from None  # fmt: skip
    return out


def _response(aircraft: dict[str, Any], args: argparse.Namespace) -> tuple[Any, str]:
    opts = _options_from(aircraft, ("initial", "duration_s", "num", "model", "input"))
    if args.control is not None:
        if args.shape is None:
            raise InputError("--shape", "step, pulse or doublet (with --control)", "nothing")
        spec: dict[str, Any] = {"control": args.control, "shape": args.shape}
        for key, value in (("amplitude_deg", args.amplitude), ("width_s", args.width),
                           ("start_s", args.start)):  # fmt: skip
            if value is not None:
                spec[key] = value
        opts["input"] = spec
        opts.setdefault("initial", {})
    elif any(v is not None for v in (args.shape, args.amplitude, args.width, args.start)):
        raise InputError("--control", "aileron or rudder (with --shape, --amplitude, --width "
                         "or --start)", "nothing")  # fmt: skip
    if args.initial is not None:
        opts["initial"] = _initial(args.initial)
    for key, value in (("duration_s", args.duration), ("num", args.num), ("model", args.model)):
        if value is not None:
            opts[key] = value
    answer = response(aircraft, **opts)
    return answer, format_response(answer, aircraft.get("name"))


def format_response(answer: Mapping[str, Any], name: str | None = None) -> str:
    """:func:`drcore.response`'s answer as a plain-text table, a row per sample, 4 significant
    figures.

    Examples
    --------
    >>> import drcore
    >>> r = drcore.response(drcore.examples()["jet-transport"], num=2, duration_s=1.0)
    >>> print(format_response(r).splitlines()[4])
      0.000        1.000       0.000       0.000       0.000       0.000
    """
    spec = answer.get("input")
    if spec is None:
        what = "free response"
    else:
        width = "" if spec["width_s"] is None else f", width {sig4(spec['width_s'])} s"
        what = (f"{spec['shape']} of {spec['control']}, {sig4(spec['amplitude_deg'])} deg"
                f"{width}, from {sig4(spec['start_s'])} s")  # fmt: skip
    start = ", ".join(f"{k} {sig4(v)}" for k, v in answer["initial"].items() if v) or "rest"
    keys = ["t_s", "beta_deg", "p_deg_s", "r_deg_s", "phi_deg", "psi_deg"]
    if spec is not None:
        keys.append(f"{spec['control']}_deg")
    heads = {"t_s": "t (s)", "beta_deg": "beta (deg)", "p_deg_s": "p (deg/s)",
             "r_deg_s": "r (deg/s)", "phi_deg": "phi (deg)", "psi_deg": "psi (deg)",
             "aileron_deg": "aileron (deg)", "rudder_deg": "rudder (deg)"}  # fmt: skip
    table = [tuple(heads[k] for k in keys)]
    table += [tuple(sig4(v) for v in row) for row in zip(*(answer[k] for k in keys), strict=True)]
    lines = [name or "aircraft", f"{what}; initially {start}; {answer['model']} model", ""]
    return "\n".join(lines + _columns(table, right=True))


def _columns(rows: Sequence[Sequence[str]], right: bool = False) -> list[str]:
    """Rows of cells as aligned text: the first column left-aligned (or all right-aligned)."""
    widths = [max(len(r[j]) for r in rows) for j in range(len(rows[0]))]
    if right:
        return [" ".join(c.rjust(w + 2) for c, w in zip(r, widths, strict=True)) for r in rows]
    return [r[0].ljust(widths[0]) + "".join(c.rjust(w + 3) for c, w in
            zip(r[1:], widths[1:], strict=True)) for r in rows]  # fmt: skip


def _warning_lines(warnings: Sequence[Mapping[str, Any]]) -> list[str]:
    return ["", *(f"warning {w['code']}: {w['message']}" for w in warnings)] if warnings else []


def _complex4(z: Mapping[str, object] | None) -> str:
    """A complex number to 4 significant figures in each part; a real one as a real."""
    if z is None:
        return "-"
    re, im = float(z["re"]), float(z["im"])  # type: ignore[arg-type]
    if im == 0.0:
        return sig4(re)
    return f"{sig4(re)} {'+' if im >= 0 else '-'} {sig4(abs(im))}i"


_OPTIONS_OF = {"yaw-damper": _yaw_damper_options, "transfer-functions": _transfer_options,
               "response": _response_options}  # fmt: skip
_RUN = {"yaw-damper": _yaw_damper, "transfer-functions": _transfer, "response": _response}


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
