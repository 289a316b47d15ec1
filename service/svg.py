"""The sweep chart: each method's Dutch-roll eigenvalue against the swept input, as SVG.

Like the paper's Figs. 2-7: two stacked panels, the real part above and the imaginary part below,
sharing the swept input as abscissa, one line per method, and a legend. The numbers plotted are
drcore's, unchanged; this module only places them.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any
from xml.sax.saxutils import escape

from drcore.input_table import by_name

__all__ = ["SVG_MEDIA_TYPE", "nice_ticks", "sweep_chart"]

SVG_MEDIA_TYPE = "image/svg+xml"

_WIDTH, _HEIGHT = 780, 660
_LEFT, _RIGHT = 90, 600  # plot area, x
_PANELS = ((70, 300), (350, 580))  # plot area, y: (top, bottom) of the Re and Im panels
_LEGEND_X = 625

# Exact solid black, the approximations in colour and dashed, as the paper tells them apart.
_STYLE = {
    "exact": ("#000000", ""),
    "traditional": ("#1f5fbf", "8 5"),
    "improved": ("#c8281e", "3 3"),
    "full": ("#2a8a3a", "10 4 2 4"),
}
_FALLBACK_STYLE = ("#7a4fa0", "")


def _unit(units: str, parameter: str) -> str:
    """The swept input's unit for the abscissa's label, from drcore's input table, with the
    exponents set as superscripts."""
    try:
        spec = by_name(parameter)
    except KeyError:
        return ""
    return spec.unit(units == "imperial").replace("^2", "²").replace("^3", "³")


def nice_ticks(lo: float, hi: float, target: int = 6) -> list[float]:
    """Round tick values covering ``[lo, hi]``, about ``target`` of them (1, 2 or 5 times 10^k),
    always at least two distinct finite ones: a range that is a point at double precision
    (``hi - lo`` within 1e-9 of their size: a flat series) is widened around it, and a range
    that cannot be divided into steps (not finite) gives its ends."""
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


def _label(value: float, ticks: Sequence[float]) -> str:
    step = abs(ticks[1] - ticks[0]) if len(ticks) > 1 else abs(value) or 1.0
    biggest = max(abs(t) for t in ticks)
    if biggest >= 1e5 or step < 1e-4:
        text = f"{value:.3g}"
        return text.replace("e+0", "e").replace("e-0", "e-").replace("e+", "e")
    decimals = max(0, -math.floor(math.log10(step) + 1e-9))
    scaled = step * 10**decimals
    if abs(scaled - round(scaled)) > 1e-6:  # steps of 2.5 need one digit more
        decimals += 1
    return f"{value:.{decimals}f}".replace("-", "−") if value else "0"


class _Scale:
    """Data ``lo .. hi`` onto ``start .. end``, in halves so that no difference overflows; a
    range of no width maps every value to the middle."""

    def __init__(self, lo: float, hi: float, start: float, end: float) -> None:
        self.lo, self.hi, self.start, self.end = lo, hi, start, end
        self.width = hi / 2 - lo / 2

    def __call__(self, v: float) -> float:
        if not self.width > 0.0:
            return (self.start + self.end) / 2
        return self.start + (v / 2 - self.lo / 2) / self.width * (self.end - self.start)


def _segments(xs: Sequence[float], ys: Sequence[float | None]) -> list[list[tuple[float, float]]]:
    """Runs of consecutive points with a value: a null breaks the line."""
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


def _text(x: float, y: float, text: str, anchor: str = "middle", **extra: Any) -> str:
    attrs = "".join(f' {k.replace("_", "-")}="{v}"' for k, v in extra.items())
    return f'<text x="{x:.1f}" y="{y:.1f}" text-anchor="{anchor}"{attrs}>{escape(text)}</text>'


def _panel(
    out: list[str],
    top: float,
    bottom: float,
    xscale: _Scale,
    xticks: Sequence[float],
    series: dict[str, list[float | None]],
    xs: Sequence[float],
    ylabel: str,
    show_xlabels: bool,
    markers: bool,
) -> None:
    values = [v for ys in series.values() for v in ys if v is not None]
    yticks = nice_ticks(min(values), max(values)) if values else [-1.0, 0.0, 1.0]
    yscale = _Scale(yticks[0], yticks[-1], bottom, top)
    left, right = xscale.start, xscale.end

    out.append(f'<g class="panel" data-quantity="{escape(ylabel)}">')
    for t in yticks:
        y = yscale(t)
        out.append(f'<line x1="{left}" y1="{y:.1f}" x2="{right}" y2="{y:.1f}" class="grid"/>')
        out.append(f'<line x1="{left - 5}" y1="{y:.1f}" x2="{left}" y2="{y:.1f}" class="axis"/>')
        out.append(_text(left - 8, y + 4, _label(t, yticks), anchor="end"))
    for t in xticks:
        x = xscale(t)
        out.append(f'<line x1="{x:.1f}" y1="{top}" x2="{x:.1f}" y2="{bottom}" class="grid"/>')
        out.append(
            f'<line x1="{x:.1f}" y1="{bottom}" x2="{x:.1f}" y2="{bottom + 5}" class="axis"/>'
        )
        if show_xlabels:
            out.append(_text(x, bottom + 20, _label(t, xticks)))
    if yticks[0] < 0.0 < yticks[-1]:
        y0 = yscale(0.0)
        out.append(f'<line x1="{left}" y1="{y0:.1f}" x2="{right}" y2="{y0:.1f}" class="zero"/>')
    out.append(
        f'<rect x="{left}" y="{top}" width="{right - left}" height="{bottom - top}" class="frame"/>'
    )
    mid = (top + bottom) / 2
    out.append(_text(28, mid, ylabel, transform=f"rotate(-90 28 {mid:.1f})", class_="label"))

    for method, ys in series.items():
        colour, dash = _STYLE.get(method, _FALLBACK_STYLE)
        dashing = f' stroke-dasharray="{dash}"' if dash else ""
        for run in _segments(xs, ys):
            points = " ".join(f"{xscale(x):.2f},{yscale(y):.2f}" for x, y in run)
            out.append(
                f'<polyline points="{points}" fill="none" stroke="{colour}" '
                f'stroke-width="2"{dashing} data-method="{escape(method)}"/>'
            )
            if markers or len(run) == 1:
                out.extend(
                    f'<circle cx="{xscale(x):.2f}" cy="{yscale(y):.2f}" r="3" fill="{colour}"/>'
                    for x, y in run
                )
    out.append("</g>")


def sweep_chart(result: dict[str, Any], units: str = "imperial") -> str:
    """The SVG document charting a ``drcore.sweep`` result.

    Parameters
    ----------
    result : dict
        As ``drcore.sweep`` returns it: ``parameter``, ``values``, and per method an
        ``eigenvalue`` series of ``{"re", "im"}`` or None.
    units : str
        The aircraft's units, for the abscissa's label.
    """
    xs = [float(v) for v in result["values"]]
    parameter = str(result["parameter"])
    methods: dict[str, Any] = result["methods"]
    xticks = nice_ticks(min(xs), max(xs))
    xscale = _Scale(xticks[0], xticks[-1], _LEFT, _RIGHT)
    markers = len(xs) <= 25

    def part(key: str) -> dict[str, list[float | None]]:
        return {
            m: [None if z is None else float(z[key]) for z in s["eigenvalue"]]
            for m, s in methods.items()
        }

    name = result.get("name")
    title = f"Dutch-roll eigenvalue against {parameter}"
    unit = _unit(units, parameter)
    xlabel = f"{parameter} ({unit})" if unit else parameter

    out = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{_WIDTH}" height="{_HEIGHT}" '
        f'viewBox="0 0 {_WIDTH} {_HEIGHT}" font-family="Helvetica, Arial, sans-serif" '
        'font-size="13">',
        f"<title>{escape(title)}</title>",
        "<style>.grid{stroke:#e2e2e2;stroke-width:1}.axis{stroke:#000;stroke-width:1}"
        ".frame{fill:none;stroke:#000;stroke-width:1}"
        ".zero{stroke:#888;stroke-width:1;stroke-dasharray:2 3}.label{font-size:14px}"
        ".title{font-size:16px;font-weight:bold}</style>",
        f'<rect x="0" y="0" width="{_WIDTH}" height="{_HEIGHT}" fill="#fff"/>',
        _text((_LEFT + _RIGHT) / 2, 28, title, class_="title"),
    ]
    if name:
        out.append(_text((_LEFT + _RIGHT) / 2, 48, str(name)))
    (top_re, bottom_re), (top_im, bottom_im) = _PANELS
    _panel(out, top_re, bottom_re, xscale, xticks, part("re"), xs, "Re(λ)", False, markers)
    _panel(out, top_im, bottom_im, xscale, xticks, part("im"), xs, "Im(λ)", True, markers)
    out.append(_text((_LEFT + _RIGHT) / 2, bottom_im + 48, xlabel, class_="label"))

    out.append('<g class="legend">')
    y = _PANELS[0][0] + 10
    for method in methods:
        colour, dash = _STYLE.get(method, _FALLBACK_STYLE)
        dashing = f' stroke-dasharray="{dash}"' if dash else ""
        out.append(
            f'<line x1="{_LEGEND_X}" y1="{y}" x2="{_LEGEND_X + 36}" y2="{y}" stroke="{colour}" '
            f'stroke-width="2"{dashing}/>'
        )
        out.append(_text(_LEGEND_X + 44, y + 4, method, anchor="start"))
        y += 24
    out.append("</g>")
    out.append(
        _text(
            _LEGEND_X,
            y + 12,
            "λ dimensionless: time in b/2V0",
            anchor="start",
            font_size="11",
            fill="#555",
        )
    )
    lo, hi = min(xs), max(xs)
    if not hi - lo > 1e-9 * max(abs(lo), abs(hi)):  # as nice_ticks widens a flat range
        note = f"the {len(xs)} values of {parameter} are one point at this precision"
        out.append(_text(_LEGEND_X, y + 30, note, anchor="start", font_size="11", fill="#555",
                         class_="note"))  # fmt: skip
    out.append("</svg>")
    return "\n".join(out) + "\n"
