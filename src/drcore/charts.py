"""Charts as SVG text: the zeta-omega_n flying-qualities chart, and the drawing helpers the
service's charts share (axis ticks and labels, scales, text, the styles).

The zeta-omega_n chart is the classic one: the Dutch roll's damping ratio against its natural
frequency, the Level 1, 2 and 3 regions of MIL-F-8785C Table VI for a class and category
shaded, each method's Dutch roll a marker (one aircraft, or each of a batch), a path (a sweep)
or a cloud of points (samples). The numbers drawn are drcore's (:func:`drcore.evaluate_batch`,
:func:`drcore.evaluate_columns`, :func:`drcore.sweep`); this module only places them.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any
from xml.sax.saxutils import escape

import numpy as np
from numpy.typing import ArrayLike

from drcore.errors import InputError
from drcore.input_table import by_name
from drcore.inputs import Aircraft, requirement_row
from drcore.outputs import DEFAULT_METHODS
from drcore.physics.handling import (
    CATEGORIES,
    CLASSES,
    PHASES,
    RQ_INC_FROM,
    dutch_roll_minima,
)

__all__ = [
    "METHOD_STYLE",
    "STYLE",
    "Scale",
    "condition",
    "draw_zeta_omega",
    "increment_from",
    "nice_ticks",
    "segments",
    "svg_open",
    "table_vi",
    "text",
    "tick_label",
    "unit_label",
    "zeta_omega",
    "zeta_omega_sweep",
]

STYLE = (
    "<style>.grid{stroke:#e2e2e2;stroke-width:1}.axis{stroke:#000;stroke-width:1}"
    ".frame{fill:none;stroke:#000;stroke-width:1}"
    ".zero{stroke:#888;stroke-width:1;stroke-dasharray:2 3}.label{font-size:14px}"
    ".title{font-size:16px;font-weight:bold}.note{font-size:11px;fill:#555}</style>"
)
"""Every chart's style sheet (its classes: grid, axis, frame, zero, label, title, note)."""

METHOD_STYLE = {
    "exact": ("#000000", ""),
    "traditional": ("#1f5fbf", "8 5"),
    "improved": ("#c8281e", "3 3"),
    "full": ("#2a8a3a", "10 4 2 4"),
}
"""Each method's colour and dash: exact solid black, the approximations in colour and dashed,
as the paper tells them apart."""
FALLBACK_STYLE = ("#7a4fa0", "")


def svg_open(width: int, height: int, title: str) -> list[str]:
    """The opening lines of a chart: the SVG element, its title, the style sheet, a white
    background."""
    return [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{width}" height="{height}" '
        f'viewBox="0 0 {width} {height}" font-family="Helvetica, Arial, sans-serif" '
        'font-size="13">',
        f"<title>{escape(title)}</title>",
        STYLE,
        f'<rect x="0" y="0" width="{width}" height="{height}" fill="#fff"/>',
    ]


def text(x: float, y: float, content: str, anchor: str = "middle", **extra: Any) -> str:
    """A ``<text>`` element; keyword attributes as SVG's (``font_size`` is ``font-size``,
    ``class_`` is ``class``).

    Examples
    --------
    >>> text(10, 20, "a < b", class_="title")
    '<text x="10.0" y="20.0" text-anchor="middle" class="title">a &lt; b</text>'
    """
    attrs = "".join(f' {k.rstrip("_").replace("_", "-")}="{v}"' for k, v in extra.items())
    return f'<text x="{x:.1f}" y="{y:.1f}" text-anchor="{anchor}"{attrs}>{escape(content)}</text>'


def unit_label(unit: str) -> str:
    """An input table unit with its exponents as superscripts (``ft^2`` as ``ft²``)."""
    return unit.replace("^2", "²").replace("^3", "³")


def nice_ticks(lo: float, hi: float, target: int = 6) -> list[float]:
    """Round tick values covering ``[lo, hi]``, about ``target`` of them (1, 2 or 5 times 10^k),
    always at least two distinct finite ones: a range that is a point at double precision
    (``hi - lo`` within 1e-9 of their size: a flat series) is widened around it, and a range
    that cannot be divided into steps (not finite) gives its ends.

    Examples
    --------
    >>> nice_ticks(0.0, 1.0)
    [0.0, 0.2, 0.4, 0.6, 0.8, 1.0]
    """
    if not (math.isfinite(lo) and math.isfinite(hi)):
        return [0.0, 1.0]
    if hi < lo:
        lo, hi = hi, lo
    size = max(abs(lo), abs(hi))
    if not hi - lo > 1e-9 * size:
        pad = size * 0.1 or 1.0
        lo, hi = lo - pad, hi + pad
    raw = (hi - lo) / max(target - 1, 1)
    if not (math.isfinite(raw) and raw > 0.0 and math.isfinite(lo) and math.isfinite(hi)):
        return [lo, hi] if lo < hi else [0.0, 1.0]
    power = 10.0 ** math.floor(math.log10(raw))
    step = next(m * power for m in (1.0, 2.0, 2.5, 5.0, 10.0) if m * power >= raw)
    first = math.floor(lo / step + 1e-9)
    last = math.ceil(hi / step - 1e-9)
    # Snap to the step grid, so 0.30000000000000004 prints as 0.3 and zero as 0 (to the step's
    # own decimals: a fixed number of them would round a small step's ticks all to zero).
    digits = 3 - math.floor(math.log10(step))
    ticks = [round(k * step, digits) + 0.0 for k in range(first, last + 1)]
    if len(set(ticks)) < 2 or not all(map(math.isfinite, ticks)):
        return [lo, hi]
    return ticks


def tick_label(value: float, ticks: Sequence[float]) -> str:
    """A tick's label, with as many decimals as the step needs (a minus sign as U+2212).

    Examples
    --------
    >>> tick_label(-0.25, [-0.5, -0.25, 0.0])
    '−0.25'
    """
    step = abs(ticks[1] - ticks[0]) if len(ticks) > 1 else abs(value) or 1.0
    biggest = max(abs(t) for t in ticks)
    if biggest >= 1e5 or step < 1e-4:
        label = f"{value:.3g}"
        return label.replace("e+0", "e").replace("e-0", "e-").replace("e+", "e")
    decimals = max(0, -math.floor(math.log10(step) + 1e-9))
    scaled = step * 10**decimals
    if abs(scaled - round(scaled)) > 1e-6:  # steps of 2.5 need one digit more
        decimals += 1
    return f"{value:.{decimals}f}".replace("-", "−") if value else "0"


class Scale:
    """Data ``lo .. hi`` onto ``start .. end``, in halves so that no difference overflows; a
    range of no width maps every value to the middle.

    Examples
    --------
    >>> Scale(0.0, 2.0, 100.0, 300.0)(0.5)
    150.0
    """

    def __init__(self, lo: float, hi: float, start: float, end: float) -> None:
        self.lo, self.hi, self.start, self.end = lo, hi, start, end
        self.width = hi / 2 - lo / 2

    def __call__(self, v: float) -> float:
        if not self.width > 0.0:
            return (self.start + self.end) / 2
        return self.start + (v / 2 - self.lo / 2) / self.width * (self.end - self.start)


def segments(xs: Sequence[float], ys: Sequence[float | None]) -> list[list[tuple[float, float]]]:
    """Runs of consecutive points with a value: a null breaks the line.

    Examples
    --------
    >>> segments([0, 1, 2, 3], [1.0, None, 2.0, 3.0])
    [[(0, 1.0)], [(2, 2.0), (3, 3.0)]]
    """
    runs: list[list[tuple[float, float]]] = []
    run: list[tuple[float, float]] = []
    for x, y in zip(xs, ys, strict=True):
        if y is None:
            if run:
                runs.append(run)
            run = []
        else:
            run.append((x, y))
    if run:
        runs.append(run)
    return runs


def _number(v: float) -> str:
    if 1e4 <= abs(v) < 1e9:  # an altitude, a weight: whole units, not 3.5e4
        return f"{v:.0f}".replace("-", "−")
    return f"{v:.4g}".replace("e+0", "e").replace("e-0", "e-").replace("-", "−")


def condition(aircraft: Aircraft | Mapping[str, Any], omit: Iterable[str] = ()) -> str:
    """The flight condition a chart shows: airspeed and density or altitude, in the
    aircraft's units (but those ``omit`` names, a sweep's varied input and its pair).

    Examples
    --------
    >>> from drcore import examples
    >>> condition(examples()["jet-transport"])
    'V0 = 778.5 ft/s, ρ = 0.0007382 slug/ft³'
    >>> condition(examples()["jet-transport"], omit=["airspeed"])
    'ρ = 0.0007382 slug/ft³'
    """
    ac = aircraft if isinstance(aircraft, Aircraft) else Aircraft.from_dict(aircraft)
    imperial = ac.units == "imperial"
    skip = set(omit)
    if skip & {"density", "altitude"}:
        skip |= {"density", "altitude"}

    def part(name: str, value: float | None) -> str | None:
        if value is None or name in skip:
            return None
        spec = by_name(name)
        symbol = spec.symbol.replace("rho", "ρ")
        return f"{symbol} = {_number(value)} {unit_label(spec.unit(imperial))}"

    air = part("density", ac.density) or part("altitude", ac.altitude)
    return ", ".join(p for p in (part("airspeed", ac.airspeed), air) if p)


# The one reading of the requirement set the chart makes (drcore.standards' table, the row of
# the class, category and phase).
Minima = tuple[tuple[float, float, float], tuple[float, float, float]]
"""Per Level 1-3, the damping ratio needed and the minimum natural frequency."""


def table_vi(handling_qualities: Mapping[str, Any]) -> tuple[str, Callable[..., Minima]]:
    """The requirement set's Dutch-roll table for the chart: a name (the set's, class and
    category) and ``at(omega_n, phi_beta=0.0)``: at a natural frequency, the damping ratio each
    Level needs and its minimum natural frequency (Levels 1-3). With ``phi_beta`` 0 (the shaded
    boundaries) without the increment a set adds above omega_n^2 |phi/beta| = 20 (rad/s)^2;
    with an aircraft's |phi/beta|, its own raised boundary, as its Level is judged
    (:func:`drcore.physics.handling.dutch_roll_minima`, the kernel's function).

    Examples
    --------
    >>> name, at = table_vi({"class": "III", "category": "B"})
    >>> name
    'MIL-F-8785C Table VI, Class III, Category B'
    >>> [round(z, 4) for z in at(1.0)[0]], at(1.0)[1]
    ([0.15, 0.05, 0.0], (0.4, 0.4, 0.4))
    >>> [round(z, 4) for z in at(1.0, 30.0)[0]]  # 1^2 * 30 = 10 over 20: +0.14, +0.09, +0.05
    [0.29, 0.14, 0.05]
    """
    found = requirement_row(handling_qualities)
    if found is None:
        raise InputError("handling_qualities", "MIL-F-8785C class and category (the chart's "
                         "boundaries)", "none")  # fmt: skip
    chosen, (cls, cat, phase), row = found
    table = " Table VI" if chosen.name.startswith("MIL-F-8785C") else ""
    name = f"{chosen.name}{table}, Class {CLASSES[cls]}, Category {CATEGORIES[cat]}"
    if phase:
        name += f" ({PHASES[phase]})"

    def at(omega_n: float, phi_beta: float = 0.0) -> Minima:
        m = dutch_roll_minima(row, omega_n, phi_beta)
        return m.zeta, m.omega_n

    return name, at


def increment_from(handling_qualities: Mapping[str, Any] | None) -> float:
    """The omega_n^2 |phi/beta| ((rad/s)^2) above which the set raises its minimum zeta
    omega_n (MIL-F-8785C: 20)."""
    found = requirement_row(handling_qualities)
    return math.nan if found is None else float(found[2][RQ_INC_FROM])


_W, _H = 800, 640
_LEFT, _RIGHT, _TOP, _BOTTOM = 80, 560, 96, 530
_LEGEND_X = 585
_REGION = ("#cfe8c8", "#fbeeb8", "#f9d7bd")
"""The Level 1, 2 and 3 regions' fills: green, yellow, orange."""
_MARKER = {"exact": "ring", "traditional": "square", "improved": "diamond", "full": "triangle"}
Points = dict[str, list[dict[str, Any]]]
"""Per method, one dict per point: ``zeta``, ``omega_n`` (None where it does not exist),
``level``, ``label`` and optionally ``phi_beta`` (the Dutch roll's |phi/beta|, for the
increment)."""
_MAX_RAISED_CURVES = 8
"""At most this many points get their own raised boundary drawn whole (more: their raised
minima as ticks at their omega_n only), so that a fleet's chart stays readable."""
_MAX_NOTES = 6


@dataclass(frozen=True, slots=True)
class _Raised:
    """A point whose omega_n^2 |phi/beta| passes the set's threshold: its raised minimum zeta
    per Level at its omega_n, the table's without the increment, and the Levels (0-based) it
    meets without the increment but not with it (those the increment decides)."""

    method: str
    index: int
    point: dict[str, Any]
    x: float
    minima: tuple[float, float, float]
    base: tuple[float, float, float]
    decided: tuple[int, ...]


def _raised(drawn: Points, at: Callable[..., Minima], inc: float) -> list[_Raised]:
    out = []
    for m, ps in drawn.items():
        for i, p in enumerate(ps):
            pb, z, w = p.get("phi_beta"), p["zeta"], p["omega_n"]
            if pb is None or not math.isfinite(pb) or not w * w * pb > inc:
                continue
            (minima, w_min), base = at(w, pb), at(w)[0]
            decided = tuple(k for k in range(3)
                            if w >= w_min[k] and base[k] <= z < minima[k])  # fmt: skip
            out.append(_Raised(m, i, p, w * w * pb, minima, base, decided))
    return out


def _marker(shape: str, x: float, y: float, colour: str, attrs: str, r: float = 5.0) -> str:
    if shape == "square":
        return (f'<rect x="{x - r:.2f}" y="{y - r:.2f}" width="{2 * r:.2f}" height="{2 * r:.2f}" '
                f'fill="{colour}" stroke="#fff" stroke-width="1"{attrs}/>')  # fmt: skip
    if shape == "diamond":
        d = r * 1.3
        pts = f"{x:.2f},{y - d:.2f} {x + d:.2f},{y:.2f} {x:.2f},{y + d:.2f} {x - d:.2f},{y:.2f}"
        return f'<polygon points="{pts}" fill="{colour}" stroke="#fff" stroke-width="1"{attrs}/>'
    if shape == "triangle":
        d = r * 1.25
        pts = f"{x:.2f},{y - d:.2f} {x + d:.2f},{y + d * 0.8:.2f} {x - d:.2f},{y + d * 0.8:.2f}"
        return f'<polygon points="{pts}" fill="{colour}" stroke="#fff" stroke-width="1"{attrs}/>'
    if shape == "ring":  # exact: open, so that an approximation at the same point shows inside
        return (f'<circle cx="{x:.2f}" cy="{y:.2f}" r="{r + 2}" fill="none" stroke="{colour}" '
                f'stroke-width="2"{attrs}/>')  # fmt: skip
    return (f'<circle cx="{x:.2f}" cy="{y:.2f}" r="{r}" fill="{colour}" stroke="#fff" '
            f'stroke-width="1"{attrs}/>')  # fmt: skip


def draw_zeta_omega(
    points: Points,
    handling_qualities: Mapping[str, Any] | None,
    *,
    paths: bool = False,
    cloud: Mapping[str, tuple[ArrayLike, ArrayLike]] | None = None,
    title: str = "Dutch roll: damping ratio against natural frequency",
    subtitle: str | None = None,
    shows: str = "",
    notes: Iterable[str] = (),
    left_out: Sequence[int] = (),
) -> str:
    """The zeta-omega_n chart of given points, as SVG text.

    Parameters
    ----------
    points : dict
        Per method, a list of points ``{"zeta", "omega_n", "level", "label"}`` (zeta and
        omega_n None where the Dutch roll has none: listed in a note, not drawn).
    handling_qualities : mapping or None
        MIL-F-8785C class and category: the Level boundaries drawn (:func:`table_vi`); None,
        none drawn (the chart says so).
    paths : bool
        Join each method's points in order (a sweep), its first point hollow.
    cloud : mapping, optional
        Per method, (zeta, omega_n) arrays of samples, drawn as faint dots under the markers
        (the hook for a Monte Carlo's samples).
    title, subtitle, shows : str
        The chart's title, a second line (the aircraft's name) and the condition it shows.
    notes : iterable of str
        Lines printed under the legend.
    left_out : sequence of int
        The places of aircraft not drawn (not valid), for a reader of the SVG:
        ``<g class="left-out" data-rows="1 3">``.

    Examples
    --------
    >>> svg = draw_zeta_omega({"exact": [{"zeta": 0.1, "omega_n": 1.0, "level": 2}]},
    ...                       {"class": "III", "category": "B"})
    >>> svg.count('class="marker"')
    1
    """
    name, at = table_vi(handling_qualities) if handling_qualities is not None else (None, None)
    drawn = {m: [p for p in ps if p["zeta"] is not None and p["omega_n"] is not None]
             for m, ps in points.items()}  # fmt: skip
    missing = {m: len(ps) - len(drawn[m]) for m, ps in points.items()}
    samples = {m: (np.asarray(z, dtype=np.float64).ravel(), np.asarray(w, dtype=np.float64).ravel())
               for m, (z, w) in (cloud or {}).items()}  # fmt: skip
    samples = {m: (z[np.isfinite(z) & np.isfinite(w)], w[np.isfinite(z) & np.isfinite(w)])
               for m, (z, w) in samples.items()}  # fmt: skip
    zs = [p["zeta"] for ps in drawn.values() for p in ps]
    ws = [p["omega_n"] for ps in drawn.values() for p in ps]
    for z, w in samples.values():
        if z.size:
            zs += [float(z.min()), float(z.max())]
            ws += [float(w.max())]
    w_floor = max(at(1.0)[1]) if at is not None else 0.4  # the axes reach beyond the Levels'
    xticks = nice_ticks(0.0, max([3.0 * w_floor, *(1.1 * w for w in ws)]))
    top_req = at(1.6 * w_floor)[0][0] if at is not None else 0.4
    yticks = nice_ticks(min([0.0, *(1.1 * z for z in zs)]),
                        max([0.4, min(1.0, 1.2 * top_req), *(1.1 * z for z in zs)]))  # fmt: skip
    x = Scale(xticks[0], xticks[-1], _LEFT, _RIGHT)
    y = Scale(yticks[0], yticks[-1], _BOTTOM, _TOP)
    inc = increment_from(handling_qualities) if at is not None else math.nan
    raised = _raised(drawn, at, inc) if at is not None else []

    out = svg_open(_W, _H, title)
    out.append(text((_LEFT + _RIGHT) / 2, 26, title, class_="title"))
    if subtitle:
        out.append(text((_LEFT + _RIGHT) / 2, 46, subtitle))
    if shows:
        out.append(text((_LEFT + _RIGHT) / 2, 64, shows, class_="note", data_role="condition"))
    levels = f"Levels: {name}" if name else "no handling_qualities given: no Level boundaries"
    out.append(text((_LEFT + _RIGHT) / 2, 82, levels, class_="note"))
    out.append(f'<clipPath id="plot"><rect x="{_LEFT}" y="{_TOP}" width="{_RIGHT - _LEFT}" '
               f'height="{_BOTTOM - _TOP}"/></clipPath>')  # fmt: skip
    # The regions, worst first, each drawn over the last: a Level's region is omega_n at least
    # its minimum and zeta at least the zeta it needs there.
    out.append('<g clip-path="url(#plot)">')
    grid = np.linspace(xticks[0], xticks[-1], 241)
    edges: list[list[tuple[float, float]]] = []
    levels_drawn = (2, 1, 0) if at is not None else ()
    for k in levels_drawn:
        assert at is not None
        w_min = at(1.0)[1][k]
        ws_k = [w_min, *(float(g) for g in grid if g > w_min)]
        edge = [(w, at(w)[0][k]) for w in ws_k]
        edges.append(edge)
        outline = [(w_min, yticks[-1]), *edge, (xticks[-1], yticks[-1])]
        pts = " ".join(f"{x(a):.2f},{y(b):.2f}" for a, b in outline)
        out.append(f'<polygon points="{pts}" fill="{_REGION[k]}" stroke="none" '
                   f'data-level="{k + 1}"/>')  # fmt: skip
    for k, edge in zip(levels_drawn, edges, strict=True):
        outline = [(edge[0][0], yticks[-1]), *edge]
        pts = " ".join(f"{x(a):.2f},{y(b):.2f}" for a, b in outline)
        out.append(f'<polyline points="{pts}" fill="none" stroke="#666" stroke-width="1.2" '
                   f'class="boundary" data-level="{k + 1}"/>')  # fmt: skip
    out.append("</g>")
    for t in yticks:
        out.append(f'<line x1="{_LEFT}" y1="{y(t):.2f}" x2="{_RIGHT}" y2="{y(t):.2f}" '
                   f'class="grid" stroke-opacity="0.6"/>')  # fmt: skip
        out.append(text(_LEFT - 8, y(t) + 4, tick_label(t, yticks), anchor="end",
                        class_="ytick", data_value=repr(t)))  # fmt: skip
    for t in xticks:
        out.append(f'<line x1="{x(t):.2f}" y1="{_TOP}" x2="{x(t):.2f}" y2="{_BOTTOM}" '
                   f'class="grid" stroke-opacity="0.6"/>')  # fmt: skip
        out.append(text(x(t), _BOTTOM + 18, tick_label(t, xticks), class_="xtick",
                        data_value=repr(t)))  # fmt: skip
    if yticks[0] < 0.0 < yticks[-1]:
        out.append(f'<line x1="{_LEFT}" y1="{y(0.0):.2f}" x2="{_RIGHT}" y2="{y(0.0):.2f}" '
                   'class="zero"/>')  # fmt: skip
    out.append(f'<rect x="{_LEFT}" y="{_TOP}" width="{_RIGHT - _LEFT}" '
               f'height="{_BOTTOM - _TOP}" class="frame"/>')  # fmt: skip
    # Each Level's name at the right, just inside its region.
    for k, edge in zip(levels_drawn, edges, strict=True):
        ly = min(y(edge[-1][1]) - 5, _BOTTOM - 5)
        if ly > _TOP + 12:
            out.append(text(_RIGHT - 6, ly, f"Level {k + 1}", anchor="end", fill="#444",
                            font_size="11"))  # fmt: skip
    mid = (_TOP + _BOTTOM) / 2
    out.append(text(26, mid, "damping ratio ζ", transform=f"rotate(-90 26 {mid:.1f})",
                    class_="label"))  # fmt: skip
    out.append(text((_LEFT + _RIGHT) / 2, _BOTTOM + 42, "natural frequency ωn (rad/s)",
                    class_="label"))  # fmt: skip

    out.append('<g clip-path="url(#plot)">')
    for m, (z, w) in samples.items():
        colour = METHOD_STYLE.get(m, FALLBACK_STYLE)[0]
        out.append(f'<g class="cloud" data-method="{escape(m)}" fill="{colour}" '
                   'fill-opacity="0.18">')  # fmt: skip
        out.extend(f'<circle cx="{x(b):.1f}" cy="{y(a):.1f}" r="1.6"/>'
                   for a, b in zip(z.tolist(), w.tolist(), strict=True))  # fmt: skip
        out.append("</g>")
    if at is not None:
        out += _draw_raised(raised, at, inc, paths, x, y, grid)
    for m, ps in drawn.items():
        colour, dash = METHOD_STYLE.get(m, FALLBACK_STYLE)
        if paths and len(ps) > 1:
            dashing = f' stroke-dasharray="{dash}"' if dash else ""
            for run in _runs(points[m]):
                pts = " ".join(f"{x(p['omega_n']):.2f},{y(p['zeta']):.2f}" for p in run)
                out.append(f'<polyline points="{pts}" fill="none" stroke="{colour}" '
                           f'stroke-width="2"{dashing} class="path" '
                           f'data-method="{escape(m)}"/>')  # fmt: skip
        shape = _MARKER.get(m, "circle")
        if paths and len(ps) > 1 and m == next(iter(drawn)):  # the ends' values, once
            for p, dy in ((ps[0], 16), (ps[-1], -10)):
                out.append(text(x(p["omega_n"]) + 9, y(p["zeta"]) + dy, p.get("label") or "",
                                anchor="start", class_="note", data_role="end"))  # fmt: skip
        for i, p in enumerate(ps):
            level = "none" if p.get("level") is None else str(p["level"])
            attrs = (f' class="marker" data-method="{escape(m)}" data-zeta="{p["zeta"]!r}" '
                     f'data-omega-n="{p["omega_n"]!r}" data-level="{level}"')  # fmt: skip
            if paths and len(ps) > 1 and 0 < i < len(ps) - 1:  # a sweep's steps: small dots
                attrs = attrs.replace('class="marker"', 'class="marker step"')
                out.append(_marker("circle", x(p["omega_n"]), y(p["zeta"]), colour, attrs, 1.8)
                           .replace('stroke="#fff"', 'stroke="none"'))  # fmt: skip
                continue
            hollow = paths and i == 0 and len(ps) > 1 and shape != "ring"
            mark = _marker(shape, x(p["omega_n"]), y(p["zeta"]), "#fff" if hollow else colour,
                           attrs)  # fmt: skip
            if hollow:
                mark = mark.replace('stroke="#fff"', f'stroke="{colour}"')
            tip = (f"{p.get('label') or m}: ζ {p['zeta']:.4g}, ωn {p['omega_n']:.4g} rad/s, "
                   f"Level {level}")  # fmt: skip
            out.append(mark.replace("/>", f"><title>{escape(tip)}</title></{mark[1:].split()[0]}>"))
    out.append("</g>")

    # The legend: each method's marker, then the notes.
    ly = _TOP + 10
    out.append('<g class="legend">')
    for m in points:
        colour = METHOD_STYLE.get(m, FALLBACK_STYLE)[0]
        out.append(_marker(_MARKER.get(m, "circle"), _LEGEND_X + 8, ly, colour, ""))
        out.append(text(_LEGEND_X + 22, ly + 4, m, anchor="start"))
        ly += 22
    for k in range(3) if at is not None else ():
        out.append(f'<rect x="{_LEGEND_X + 1}" y="{ly - 7}" width="14" height="14" '
                   f'fill="{_REGION[k]}" stroke="#666" stroke-width="0.8"/>')  # fmt: skip
        out.append(text(_LEGEND_X + 22, ly + 4, f"Level {k + 1}", anchor="start"))
        ly += 22
    out.append("</g>")
    lines = [
        *(f"{m}: {n} point{'s' if n > 1 else ''} with no oscillatory Dutch roll (not drawn)"
          for m, n in missing.items() if n),
        *notes,
        *(_raised_notes(raised, inc, paths) if at is not None else []),
    ]  # fmt: skip
    ly += 8
    for line in lines:
        for part in _wrap(line, 30):
            out.append(text(_LEGEND_X, ly, part, anchor="start", class_="note"))
            ly += 14
        ly += 4
    if left_out:
        out.append(f'<g class="left-out" data-rows="{" ".join(map(str, left_out))}"/>')
    out.append("</svg>")
    return "\n".join(out) + "\n"


def _draw_raised(
    raised: list[_Raised], at: Callable[..., Minima], inc: float, paths: bool, x: Scale,
    y: Scale, grid: Any,
) -> list[str]:  # fmt: skip
    """Each raised point's own minima, dashed or as ticks in its method's colour: whole curves
    (its |phi/beta| held, omega_n along the axis) for the Levels the increment decides, and at
    its omega_n a tick at each Level's raised minimum zeta; along a sweep's path, at each point
    a tick at the raised minimum of the Levels the increment decides somewhere on the path
    (none where it decides none), joined where the points are consecutive."""
    out: list[str] = []
    labelled: list[tuple[float, float]] = []  # one label where two methods' would overlap
    curves = not paths and len(raised) <= _MAX_RAISED_CURVES
    wanted = {r.method: sorted({k for q in raised if q.method == r.method for k in q.decided})
              for r in raised}  # fmt: skip
    for r in raised:
        colour = METHOD_STYLE.get(r.method, FALLBACK_STYLE)[0]
        w, pb = r.point["omega_n"], r.point["phi_beta"]
        who = escape(r.point.get("label") or r.method)
        common = (f'data-method="{escape(r.method)}" data-for="{who}" '
                  f'data-omega-n2-phi-beta="{r.x!r}"')  # fmt: skip
        for k in r.decided if curves else ():
            # From where the increment starts (omega_n^2 |phi/beta| = the threshold) on.
            w0 = max(at(1.0)[1][k], math.sqrt(max(inc, 0.0) / pb))
            ws = [w0, *(float(g) for g in grid if g > w0)]
            pts = " ".join(f"{x(a):.2f},{y(at(a, pb)[0][k]):.2f}" for a in ws)
            out.append(f'<polyline points="{pts}" fill="none" stroke="{colour}" '
                       f'stroke-width="1.4" stroke-dasharray="6 3" class="raised-boundary" '
                       f'data-level="{k + 1}" {common}/>')  # fmt: skip
        levels = wanted[r.method] if paths else range(3)
        half = 7 if paths else 11
        for k in levels:
            if not r.minima[k] > r.base[k]:
                continue
            xk, yk = x(w), y(r.minima[k])
            tip = (f"{r.point.get('label') or r.method}, {r.method}: ωn²|φ/β| = {r.x:.4g} > "
                   f"{inc:g}, Level {k + 1} needs ζ ≥ {r.minima[k]:.4g} at ωn {w:.4g} "
                   f"({r.base[k]:.4g} without the increment)")  # fmt: skip
            along = ' data-along="path"' if paths else ""
            out.append(f'<line x1="{xk - half:.2f}" y1="{yk:.2f}" x2="{xk + half:.2f}" '
                       f'y2="{yk:.2f}" stroke="{colour}" stroke-width="2" '
                       f'class="raised-minimum" data-level="{k + 1}" '
                       f'data-zeta-min="{r.minima[k]!r}" data-omega-n="{w!r}" {common}{along}>'
                       f"<title>{escape(tip)}</title></line>")  # fmt: skip
            if k in r.decided and all(abs(xk - a) > 40 or abs(yk - b) > 12
                                      for a, b in labelled):  # fmt: skip
                labelled.append((xk, yk))
                out.append(text(xk + half + 3, yk + 4, f"L{k + 1} ≥ {r.minima[k]:.3g}",
                                anchor="start", class_="note", fill=colour))  # fmt: skip
    for m in dict.fromkeys(r.method for r in raised) if paths else ():
        colour = METHOD_STYLE.get(m, FALLBACK_STYLE)[0]
        runs: list[list[_Raised]] = []
        for r in (r for r in raised if r.method == m):  # consecutive raised points of the path
            if runs and runs[-1][-1].index == r.index - 1:
                runs[-1].append(r)
            else:
                runs.append([r])
        for k in wanted[m]:
            for run in (run for run in runs if len(run) > 1):
                pts = " ".join(f"{x(r.point['omega_n']):.2f},{y(r.minima[k]):.2f}"
                               for r in run)  # fmt: skip
                out.append(f'<polyline points="{pts}" fill="none" stroke="{colour}" '
                           f'stroke-width="1.4" stroke-dasharray="6 3" '
                           f'class="raised-boundary" data-level="{k + 1}" '
                           f'data-method="{escape(m)}" data-along="path"/>')  # fmt: skip
    return out


def _raised_notes(raised: list[_Raised], inc: float, paths: bool) -> list[str]:
    """What the chart says of the increment: that the shading omits it, and where it decides
    a Level (or, on a path, where it applies)."""
    lines = [f"Shaded: the minima without the increment of ζωn for ωn²|φ/β| > {inc:g}; "
             "each marker's Level is drcore's, with it."]  # fmt: skip
    if not raised:
        return lines
    if paths:
        methods = list(dict.fromkeys(r.method for r in raised))
        if any(r.decided for r in raised):
            lines.append("Ticks and dashes in a method's colour: the raised minimum ζ of a "
                         "Level the increment decides, at each point.")  # fmt: skip
        for m in methods:
            mine = [r for r in raised if r.method == m]
            n, decides = len(mine), sorted({k + 1 for r in mine for k in r.decided})
            what = ("Level " + ", ".join(map(str, decides)) + " raised there" if decides
                    else "it decides no Level there")  # fmt: skip
            lines.append(f"{m}: ωn²|φ/β| > {inc:g} at {n} point{'s' if n > 1 else ''} of the "
                         f"path; {what}")  # fmt: skip
        return lines
    lines.append("Dashed and ticks in a method's colour: that Dutch roll's own raised minima.")
    decided = [r for r in raised if r.decided]
    one = len({r.point.get("label") for r in raised}) == 1  # one aircraft: its methods alone
    for r in decided[:_MAX_NOTES]:
        needs = "; ".join(f"L{k + 1} min ζ {r.minima[k]:.3g} (not {r.base[k]:.3g})"
                          for k in r.decided)  # fmt: skip
        level = "none" if r.point.get("level") is None else r.point["level"]
        who = r.method if one else f"{r.point.get('label') or r.method}, {r.method}"
        lines.append(f"{who}: ωn²|φ/β| {r.x:.3g}, {needs}: Level {level}")
    if len(decided) > _MAX_NOTES:
        lines.append(f"and {len(decided) - _MAX_NOTES} more whose Level the increment sets")
    if len(raised) > _MAX_RAISED_CURVES:
        lines.append(f"{len(raised)} points above the threshold: their raised minima as ticks")
    return lines


def _runs(ps: list[dict[str, Any]]) -> list[list[dict[str, Any]]]:
    """Runs of consecutive points with a zeta and omega_n: a point without breaks the path."""
    runs: list[list[dict[str, Any]]] = [[]]
    for p in ps:
        if p["zeta"] is None or p["omega_n"] is None:
            runs.append([])
        else:
            runs[-1].append(p)
    return [r for r in runs if r]


def _wrap(line: str, width: int) -> list[str]:
    words, out, cur = line.split(), [], ""
    for word in words:
        if cur and len(cur) + 1 + len(word) > width:
            out.append(cur)
            cur = word
        else:
            cur = f"{cur} {word}" if cur else word
    return [*out, cur] if cur else out


def _hq_of(
    handling_qualities: Mapping[str, Any] | None, first: Aircraft | Mapping[str, Any] | None
) -> Mapping[str, Any] | None:
    if handling_qualities is not None:
        return handling_qualities
    own = None
    if isinstance(first, Aircraft):
        own = first.handling_qualities
    elif isinstance(first, Mapping):
        own = first.get("handling_qualities")
    return own


def _point(res: Mapping[str, Any], level: Any, label: str | None) -> dict[str, Any]:
    return {"zeta": res.get("damping_ratio"), "omega_n": res.get("natural_frequency_rad_s"),
            "level": level, "label": label, "phi_beta": res.get("phi_beta_ratio")}  # fmt: skip


def zeta_omega(
    aircraft: Aircraft | Mapping[str, Any] | Sequence[Aircraft | Mapping[str, Any]],
    handling_qualities: Mapping[str, Any] | None = None,
    methods: Iterable[str] | str = DEFAULT_METHODS,
    *,
    units: str | None = None,
    cloud: Mapping[str, tuple[ArrayLike, ArrayLike]] | None = None,
    errors: str = "raise",
    excluded: Mapping[int, str] | None = None,
) -> str:
    """The zeta-omega_n chart of one aircraft or of a batch: each method's Dutch roll a marker
    on the Level regions of MIL-F-8785C Table VI, and for an aircraft whose omega_n^2
    |phi/beta| passes the set's threshold its own raised minima (dashed, in the method's
    colour), so that the chart shows why drcore gives the Level it gives.

    Parameters
    ----------
    aircraft : Aircraft or mapping, a sequence of them, or columns
        One aircraft, a batch (a marker each), or columns (with ``units``) as
        :func:`drcore.evaluate_columns` takes them.
    handling_qualities : mapping, optional
        MIL-F-8785C ``{"class", "category", "flight_phase"}``; default the (first) aircraft's;
        with neither the chart has no Level boundaries, and says so.
    methods : iterable of str
    units : str, optional
        Given: ``aircraft`` is columns.
    cloud : mapping, optional
        Per method, (zeta, omega_n) samples drawn as a cloud (:func:`draw_zeta_omega`).
    errors : {"raise", "collect"}
        ``"raise"``: the first invalid aircraft raises. ``"collect"``: the valid ones are
        drawn and the chart lists the ones left out, with why (as a batch answers row
        errors); when none is valid the first's error raises (nothing to draw).
    excluded : mapping, optional
        Of a batch (rows), the aircraft the caller already left out, by their place in its
        whole batch, with why (a service's schema refusing them): ``aircraft`` is the rest,
        in order, and the chart labels and lists every aircraft by its place in the whole.

    Returns
    -------
    str
        The SVG document.

    Raises
    ------
    InputError
        As :func:`drcore.evaluate_batch` (or :func:`drcore.evaluate_columns`) raises it.

    Examples
    --------
    >>> from drcore import examples
    >>> from drcore.charts import zeta_omega
    >>> svg = zeta_omega(examples()["jet-transport"], {"class": "III", "category": "B"})
    >>> svg.count('class="marker"')
    3
    >>> bad = {**examples()["jet-transport"], "span": -1.0}
    >>> svg = zeta_omega([examples()["jet-transport"], bad], {"class": "III", "category": "B"},
    ...                  errors="collect")
    >>> 'data-rows="1"' in svg
    True
    """
    from drcore.evaluate import evaluate_batch, evaluate_columns

    if errors not in ("raise", "collect"):
        raise InputError("errors", "'raise' or 'collect'", repr(errors)[:60])
    left_out: dict[int, InputError] = {}
    if units is not None and excluded:
        raise InputError("excluded", "None with columns (their rows are drcore's to check)",
                         repr(excluded)[:60])  # fmt: skip
    if units is not None:
        if not isinstance(aircraft, Mapping):
            raise InputError("aircraft", "columns (a mapping of field to values)",
                             type(aircraft).__name__)  # fmt: skip
        hq = _hq_of(handling_qualities, None)
        wanted = ["damping_ratio", "natural_frequency_rad_s", "phi_beta_ratio",
                  *(["hq_level"] if hq else [])]  # fmt: skip
        cols = evaluate_columns(aircraft, units, methods, masked=False, handling_qualities=hq,
                                fields=wanted, errors=errors)  # fmt: skip
        left_out = dict(cols.pop("errors", {}))
        points: Points = {}
        for m, group in cols.items():
            if m in ("handling_qualities", "other_modes", "ratios", "plausibility"):
                continue
            z, w = group["damping_ratio"].tolist(), group["natural_frequency_rad_s"].tolist()
            pb = group["phi_beta_ratio"].tolist()
            lv = group["hq_level"].tolist() if "hq_level" in group else [math.nan] * len(z)
            points[m] = [{"zeta": _finite(a), "omega_n": _finite(b), "phi_beta": _finite(c),
                          "level": None if not math.isfinite(d) else int(d), "label": f"row {i}"}
                         for i, (a, b, c, d) in enumerate(zip(z, w, pb, lv, strict=True))
                         if i not in left_out]  # fmt: skip
        n = len(next(iter(cols.values()))["damping_ratio"]) if cols else 0
        _all_left_out(left_out, n)
        notes = _left_out_notes({i: _why(e) for i, e in left_out.items()}, "row")
        return draw_zeta_omega(points, hq, cloud=cloud, subtitle=f"{n} aircraft (columns)",
                               shows="each aircraft at its own flight condition; the Dutch "
                               "roll's free mode", notes=notes,
                               left_out=sorted(left_out))  # fmt: skip
    single = isinstance(aircraft, Aircraft | Mapping)
    many: list[Any] = [aircraft] if single else list(aircraft)  # type: ignore[arg-type]
    if not many:
        raise InputError("aircraft", "at least one aircraft", "an empty list")
    hq = _hq_of(handling_qualities, many[0])
    reasons = dict(excluded or {})
    places = [p for p in range(len(many) + len(reasons)) if p not in reasons]
    if len(places) != len(many):
        raise InputError("excluded", "places in a batch of the aircraft given and those left "
                         "out", f"places {sorted(reasons)[:5]}")  # fmt: skip
    reports = evaluate_batch(many, methods, handling_qualities=hq, errors=errors)
    left_out = {places[i]: InputError(rep.param, rep.expected, rep.got, index=places[i])
                for i, rep in enumerate(reports) if isinstance(rep, InputError)}  # fmt: skip
    _all_left_out(left_out, len(many))
    reasons |= {i: _why(e) for i, e in left_out.items()}
    points = {}
    for i, rep in enumerate(reports):
        if isinstance(rep, InputError):
            continue
        dutch = (rep.get("handling_qualities") or {}).get("dutch_roll", {})
        label = rep.get("name") or (None if single and not reasons else f"aircraft {places[i]}")
        for m, res in rep["methods"].items():
            level = (dutch.get(m) or {}).get("level")
            points.setdefault(m, []).append(_point(res, level, label))
    if single and not reasons:
        subtitle = reports[0].get("name")
        shows = "the Dutch roll's free mode at " + condition(many[0])
    else:
        subtitle = f"{len(many) + len(excluded or {})} aircraft"
        shows = "each aircraft at its own flight condition; the Dutch roll's free mode"
    return draw_zeta_omega(points, hq, cloud=cloud, subtitle=subtitle, shows=shows,
                           notes=_left_out_notes(reasons, "aircraft"),
                           left_out=sorted(reasons))  # fmt: skip


def _all_left_out(left_out: Mapping[int, InputError], n: int) -> None:
    """Nothing to draw: every aircraft invalid raises the first one's error."""
    if n and len(left_out) == n:
        raise left_out[min(left_out)]


def _why(e: InputError) -> str:
    return f"{e.param} must be {e.expected}; got {e.got}"


def _left_out_notes(reasons: Mapping[int, str], noun: str) -> list[str]:
    if not reasons:
        return []
    rows = sorted(reasons)
    plural = "s" if len(rows) > 1 and noun != "aircraft" else ""
    lines = [f"Left out, not valid aircraft: {noun}{plural} "
             + ", ".join(map(str, rows[:12])) + (" ..." if len(rows) > 12 else "")]  # fmt: skip
    for i in rows[:3]:
        lines.append(f"{noun} {i}: {reasons[i]}")
    if len(rows) > 3:
        lines.append(f"and {len(rows) - 3} more (the batch operation names each)")
    return lines


def _finite(v: Any) -> float | None:
    return float(v) if v is not None and math.isfinite(v) else None


def zeta_omega_sweep(
    aircraft: Aircraft | Mapping[str, Any],
    parameter: str,
    values: ArrayLike,
    handling_qualities: Mapping[str, Any] | None = None,
    methods: Iterable[str] | str = DEFAULT_METHODS,
) -> str:
    """The zeta-omega_n chart of a sweep (:func:`drcore.sweep`): each method's Dutch roll a
    path through the Level regions as ``parameter`` takes ``values``, from a hollow marker at
    the first value to a filled one at the last.

    Examples
    --------
    >>> from drcore import examples
    >>> from drcore.charts import zeta_omega_sweep
    >>> svg = zeta_omega_sweep(examples()["jet-transport"], "Cn_rbar", [-0.1, -0.2, -0.3],
    ...                        {"class": "III", "category": "B"}, ["exact"])
    >>> svg.count('class="path"')
    1
    """
    from drcore.evaluate import sweep

    ac = aircraft if isinstance(aircraft, Aircraft) else Aircraft.from_dict(aircraft)
    hq = _hq_of(handling_qualities, ac)
    result = sweep(ac, parameter, values, methods, handling_qualities=hq,
                   fields=["damping_ratio", "natural_frequency_rad_s", "phi_beta_ratio",
                           *(["hq_level"] if hq is not None else [])])  # fmt: skip
    xs = result["values"]
    points: Points = {}
    for m, s in result["methods"].items():
        points[m] = [
            {"zeta": z, "omega_n": w, "level": lv, "label": f"{parameter} = {_number(v)}",
             "phi_beta": pb}
            for v, z, w, lv, pb in zip(xs, s["damping_ratio"], s["natural_frequency_rad_s"],
                                       s.get("handling_level", [None] * len(xs)),
                                       s.get("phi_beta_ratio", [None] * len(xs)), strict=True)
        ]  # fmt: skip
    unit = unit_label(by_name(parameter).unit(ac.units == "imperial"))
    unit = f" {unit}" if unit else ""
    shows = (f"{parameter} {_number(xs[0])} → {_number(xs[-1])}{unit} in {len(xs)} points, the "
             f"rest as given; {condition(ac, [parameter])}")  # fmt: skip
    return draw_zeta_omega(points, hq, paths=True, subtitle=ac.name, shows=shows)
