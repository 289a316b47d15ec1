"""The sweep chart: each method's Dutch-roll eigenvalue against the swept input, as SVG.

Like the paper's Figs. 2-7: two stacked panels, the real part above and the imaginary part below,
sharing the swept input as abscissa, one line per method, and a legend. The numbers plotted are
drcore's, unchanged; this module only places them.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any
from xml.sax.saxutils import escape

from drcore.charts import FALLBACK_STYLE as _FALLBACK_STYLE
from drcore.charts import METHOD_STYLE as _STYLE
from drcore.charts import Scale as _Scale
from drcore.charts import nice_ticks, svg_open, unit_label
from drcore.charts import segments as _segments
from drcore.charts import text as _text
from drcore.charts import tick_label as _label
from drcore.input_table import by_name

__all__ = ["SVG_MEDIA_TYPE", "SWEEP_Y", "nice_ticks", "sweep_chart"]

SVG_MEDIA_TYPE = "image/svg+xml"

_WIDTH, _HEIGHT = 780, 660
_LEFT, _RIGHT = 90, 600  # plot area, x
_PANELS = ((70, 300), (350, 580))  # plot area, y: (top, bottom) of the Re and Im panels
_LEGEND_X = 625


def _unit(units: str, parameter: str) -> str:
    """The swept input's unit for the abscissa's label, from drcore's input table, with the
    exponents set as superscripts."""
    try:
        spec = by_name(parameter)
    except KeyError:
        return ""
    return unit_label(spec.unit(units == "imperial"))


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


SWEEP_Y = (
    "eigenvalue",
    "eigenvalue_per_s",
    "damping_ratio",
    "natural_frequency_rad_s",
    "damping_rate_per_s",
)
"""What the sweep chart can plot against the swept input: the dimensionless eigenvalue (the
paper's figures; real part above, imaginary below), the eigenvalue in 1/s (the same panels),
the damping ratio, the natural frequency (rad/s) or the damping rate (1/s)."""
_Y_LABEL = {
    "damping_ratio": "damping ratio ζ",
    "natural_frequency_rad_s": "natural frequency ωn (rad/s)",
    "damping_rate_per_s": "damping rate σ (1/s)",
}


def sweep_chart(
    result: dict[str, Any],
    units: str = "imperial",
    y: str = "eigenvalue",
    condition: str | None = None,
) -> str:
    """The SVG document charting a ``drcore.sweep`` result.

    Parameters
    ----------
    result : dict
        As ``drcore.sweep`` returns it: ``parameter``, ``values``, and per method the series
        :data:`SWEEP_Y` names (``eigenvalue`` a series of ``{"re", "im"}`` or None).
    units : str
        The aircraft's units, for the abscissa's label.
    y : str
        One of :data:`SWEEP_Y`.
    condition : str, optional
        The flight condition the other inputs hold (``drcore.charts.condition``), stated.
    """
    xs = [float(v) for v in result["values"]]
    parameter = str(result["parameter"])
    methods: dict[str, Any] = result["methods"]
    xticks = nice_ticks(min(xs), max(xs))
    xscale = _Scale(xticks[0], xticks[-1], _LEFT, _RIGHT)
    markers = len(xs) <= 25

    def part(key: str) -> dict[str, list[float | None]]:
        return {m: [None if z is None else float(z[key]) for z in s[y]] for m, s in methods.items()}

    name = result.get("name")
    quantity = {"eigenvalue": "eigenvalue", "eigenvalue_per_s": "eigenvalue (1/s)"}.get(
        y, _Y_LABEL.get(y, y).split(" (")[0]
    )
    title = f"Dutch-roll {quantity} against {parameter}"
    unit = _unit(units, parameter)
    xlabel = f"{parameter} ({unit})" if unit else parameter

    out = [
        *svg_open(_WIDTH, _HEIGHT, title),
        _text((_LEFT + _RIGHT) / 2, 28, title, class_="title"),
    ]
    if name:
        out.append(_text((_LEFT + _RIGHT) / 2, 48, str(name)))
    (top_re, bottom_re), (top_im, bottom_im) = _PANELS
    if y in ("eigenvalue", "eigenvalue_per_s"):
        per = " (1/s)" if y == "eigenvalue_per_s" else ""
        _panel(out, top_re, bottom_re, xscale, xticks, part("re"), xs, f"Re(λ){per}", False,
               markers)  # fmt: skip
        _panel(out, top_im, bottom_im, xscale, xticks, part("im"), xs, f"Im(λ){per}", True,
               markers)  # fmt: skip
    else:
        series = {m: [None if v is None else float(v) for v in s[y]] for m, s in methods.items()}
        _panel(out, top_re, bottom_im, xscale, xticks, series, xs, _Y_LABEL[y], True, markers)
    out.append(_text((_LEFT + _RIGHT) / 2, bottom_im + 48, xlabel, class_="label"))

    out.append('<g class="legend">')
    ly = _PANELS[0][0] + 10
    for method in methods:
        colour, dash = _STYLE.get(method, _FALLBACK_STYLE)
        dashing = f' stroke-dasharray="{dash}"' if dash else ""
        out.append(
            f'<line x1="{_LEGEND_X}" y1="{ly}" x2="{_LEGEND_X + 36}" y2="{ly}" stroke="{colour}" '
            f'stroke-width="2"{dashing}/>'
        )
        out.append(_text(_LEGEND_X + 44, ly + 4, method, anchor="start"))
        ly += 24
    out.append("</g>")
    if y == "eigenvalue":
        out.append(_text(_LEGEND_X, ly + 12, "λ dimensionless: time in b/2V0", anchor="start",
                         class_="note"))  # fmt: skip
    lo, hi = min(xs), max(xs)
    if not hi - lo > 1e-9 * max(abs(lo), abs(hi)):  # as nice_ticks widens a flat range
        note = f"the {len(xs)} values of {parameter} are one point at this precision"
        out.append(_text(_LEGEND_X, ly + 30, note, anchor="start", class_="note"))
    shows = f"{parameter} varied, the rest as given" + (f"; {condition}" if condition else "")
    out.append(_text((_LEFT + _RIGHT) / 2, _HEIGHT - 8, shows, class_="note",
                     data_role="condition"))  # fmt: skip
    out.append("</svg>")
    return "\n".join(out) + "\n"
