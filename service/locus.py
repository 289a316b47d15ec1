"""The yaw damper's root locus as SVG: the closed loop's roots in the complex plane (per s) as
the gain rises, the open-loop roots marked, the roots at the gain found (or asked) marked, and
the Level boundaries of MIL-F-8785C Table VI for the asked class and category (the damping-ratio
rays, the zeta omega_n lines, the omega_n arcs).

The numbers drawn are drcore's (``drcore.yaw_damper``), unchanged: this module only places them
(and the boundaries' geometry: a ray of damping ratio zeta is at the angle arccos zeta from the
negative real axis).
"""

from __future__ import annotations

import math
from typing import Any
from xml.sax.saxutils import escape

from service.svg import _Scale, nice_ticks
from service.svg import _text as _svg_text

__all__ = ["locus_chart"]

_W, _H = 780, 640
_LEFT, _RIGHT, _TOP, _BOTTOM = 80, 560, 70, 570
_LEGEND_X = 585
_COLOUR = {
    "dutch_roll": "#c8281e",
    "dutch_roll_partner": "#c8281e",
    "roll": "#1f5fbf",
    "spiral": "#2a8a3a",
    "washout": "#7a4fa0",
}
_LABEL = {
    "dutch_roll": "Dutch roll",
    "roll": "roll",
    "spiral": "spiral",
    "washout": "washout",
}
_LEVEL_STYLE = {1: ("#2a8a3a", "6 4"), 2: ("#d08a00", "3 3")}
_HEAD = (
    "<style>.grid{stroke:#e2e2e2;stroke-width:1}.axis{stroke:#000;stroke-width:1}"
    ".frame{fill:none;stroke:#000;stroke-width:1}.zero{stroke:#888;stroke-width:1}"
    ".label{font-size:14px}.title{font-size:16px;font-weight:bold}"
    ".note{font-size:12px;fill:#555}</style>"
)


def _text(x: float, y: float, text: str, anchor: str = "middle", **extra: Any) -> str:
    """service.svg's text, a ``class_`` keyword written as the ``class`` attribute."""
    cls = extra.pop("class_", None)
    out = _svg_text(x, y, text, anchor, **extra)
    return out if cls is None else out.replace("<text ", f'<text class="{cls}" ', 1)


def _points(series: list[Any] | None) -> list[tuple[float, float]]:
    return [(z["re"], z["im"]) for z in series or [] if z is not None]


def _runs(series: list[Any] | None) -> list[list[tuple[float, float]]]:
    runs: list[list[tuple[float, float]]] = []
    run: list[tuple[float, float]] = []
    for z in series or []:
        if z is None:
            if run:
                runs.append(run)
            run = []
        else:
            run.append((z["re"], z["im"]))
    if run:
        runs.append(run)
    return runs


def _roots_of(modes: dict[str, Any]) -> list[tuple[float, float]]:
    out: list[tuple[float, float]] = []
    dr = modes.get("dutch_roll")
    if dr is not None:
        out += _points(dr["roots_per_s"])
    for name in ("roll", "spiral", "roll_spiral", "washout"):
        mode = modes.get(name)
        if mode is not None and mode.get("eigenvalue_per_s") is not None:
            z = mode["eigenvalue_per_s"]
            out.append((z["re"], z["im"]))
            if name == "roll_spiral":
                out.append((z["re"], -z["im"]))
    return out


def locus_chart(result: dict[str, Any], name: str | None = None) -> str:
    """The SVG root locus of a ``drcore.yaw_damper`` answer; a note where there is nothing
    (or not everything) to draw."""
    locus = result["root_locus"]
    notes: list[str] = []
    lines = {k: locus.get(k) for k in _COLOUR}
    opened = _roots_of(result["open_loop"])
    closed = _roots_of(result)
    every = [p for s in lines.values() for p in _points(s)] + opened + closed
    if not every:
        notes.append("no root could be computed for this aircraft: nothing to draw")
    # The view: the slow roots (the Dutch roll's open and closed, spiral, washout) with room
    # around them, where the Level boundaries are; the locus runs on beyond it, clipped, and a
    # fast roll root outside it is said so.
    slow = _slow(result) or every or [(-1.0, 1.0)]
    top = 1.3 * max(abs(b) for _, b in slow)
    left = 1.4 * min(min(a for a, _ in slow), 0.0)
    size = max(top, -left) or 1.0
    top, left = max(top, 0.2 * size), min(left, -0.2 * size)
    right = max(0.15 * -left, 1.2 * max(a for a, _ in slow))
    if any(a < left or a > right or abs(b) > top for a, b in every):
        notes.append("the locus and roots beyond the view (the fast roll root) are not drawn")
    xticks = nice_ticks(left, right)
    yticks = nice_ticks(-top, top)
    xs = _Scale(xticks[0], xticks[-1], _LEFT, _RIGHT)
    ys = _Scale(yticks[0], yticks[-1], _BOTTOM, _TOP)
    title = "Yaw-damper root locus"
    out = [
        '<?xml version="1.0" encoding="UTF-8"?>',
        f'<svg xmlns="http://www.w3.org/2000/svg" width="{_W}" height="{_H}" '
        f'viewBox="0 0 {_W} {_H}" font-family="Helvetica, Arial, sans-serif" font-size="13">',
        f"<title>{escape(title)}</title>",
        _HEAD,
        f'<rect x="0" y="0" width="{_W}" height="{_H}" fill="#fff"/>',
        _text((_LEFT + _RIGHT) / 2, 28, title, class_="title"),
    ]
    sub = name or result.get("name")
    if sub:
        out.append(_text((_LEFT + _RIGHT) / 2, 48, str(sub)))
    out.append(f'<clipPath id="plane"><rect x="{_LEFT}" y="{_TOP}" width="{_RIGHT - _LEFT}" '
               f'height="{_BOTTOM - _TOP}"/></clipPath>')  # fmt: skip
    for t in xticks:
        x = xs(t)
        out.append(f'<line x1="{x:.1f}" y1="{_TOP}" x2="{x:.1f}" y2="{_BOTTOM}" class="grid"/>')
        out.append(_text(x, _BOTTOM + 18, f"{t:g}".replace("-", "−")))
    for t in yticks:
        y = ys(t)
        out.append(f'<line x1="{_LEFT}" y1="{y:.1f}" x2="{_RIGHT}" y2="{y:.1f}" class="grid"/>')
        out.append(_text(_LEFT - 8, y + 4, f"{t:g}".replace("-", "−"), anchor="end"))
    if xticks[0] < 0.0 < xticks[-1]:
        out.append(f'<line x1="{xs(0.0):.1f}" y1="{_TOP}" x2="{xs(0.0):.1f}" y2="{_BOTTOM}" '
                   'class="zero"/>')  # fmt: skip
    if yticks[0] < 0.0 < yticks[-1]:
        out.append(f'<line x1="{_LEFT}" y1="{ys(0.0):.1f}" x2="{_RIGHT}" y2="{ys(0.0):.1f}" '
                   'class="zero"/>')  # fmt: skip
    out.append('<g clip-path="url(#plane)">')
    legend: list[tuple[str, str, str]] = []
    out += _boundaries(result, xs, ys, xticks, yticks, legend)
    for key, series in lines.items():
        for run in _runs(series):
            pts = " ".join(f"{xs(a):.2f},{ys(b):.2f}" for a, b in run)
            out.append(f'<polyline points="{pts}" fill="none" stroke="{_COLOUR[key]}" '
                       f'stroke-width="2" data-series="{key}"/>')  # fmt: skip
    for a, b in opened:
        x, y = xs(a), ys(b)
        out.append(f'<path d="M{x - 5:.1f},{y - 5:.1f} L{x + 5:.1f},{y + 5:.1f} M{x - 5:.1f},'
                   f'{y + 5:.1f} L{x + 5:.1f},{y - 5:.1f}" stroke="#000" stroke-width="2" '
                   'data-marker="open-loop"/>')  # fmt: skip
    for a, b in closed:
        out.append(f'<rect x="{xs(a) - 5:.1f}" y="{ys(b) - 5:.1f}" width="10" height="10" '
                   'fill="#fff" stroke="#000" stroke-width="2" data-marker="gain"/>')  # fmt: skip
    out.append("</g>")
    out.append(f'<rect x="{_LEFT}" y="{_TOP}" width="{_RIGHT - _LEFT}" '
               f'height="{_BOTTOM - _TOP}" class="frame"/>')  # fmt: skip
    out.append(_text((_LEFT + _RIGHT) / 2, _BOTTOM + 42, "Re λ (1/s)", class_="label"))
    mid = (_TOP + _BOTTOM) / 2
    out.append(_text(24, mid, "Im λ (rad/s)", transform=f"rotate(-90 24 {mid:.1f})",
                     class_="label"))  # fmt: skip
    y = _TOP + 10
    for key in ("dutch_roll", "roll", "spiral", "washout"):
        if _points(lines[key]):
            out.append(f'<line x1="{_LEGEND_X}" y1="{y}" x2="{_LEGEND_X + 30}" y2="{y}" '
                       f'stroke="{_COLOUR[key]}" stroke-width="2"/>')  # fmt: skip
            out.append(_text(_LEGEND_X + 38, y + 4, _LABEL[key], anchor="start"))
            y += 22
    out.append(_text(_LEGEND_X + 15, y + 4, "×", font_size="16"))
    out.append(_text(_LEGEND_X + 38, y + 4, "open loop (K = 0)", anchor="start"))
    y += 22
    gain = result.get("gain")
    if gain is not None:
        out.append(f'<rect x="{_LEGEND_X + 10}" y="{y - 5}" width="10" height="10" fill="#fff" '
                   'stroke="#000" stroke-width="2"/>')  # fmt: skip
        out.append(_text(_LEGEND_X + 38, y + 4, f"K = {gain:.4g} s", anchor="start"))
        y += 22
    for label, colour, dash in legend:
        out.append(f'<line x1="{_LEGEND_X}" y1="{y}" x2="{_LEGEND_X + 30}" y2="{y}" '
                   f'stroke="{colour}" stroke-width="1.5" stroke-dasharray="{dash}"/>')  # fmt: skip
        out.append(_text(_LEGEND_X + 38, y + 4, label, anchor="start"))
        y += 22
    gains = locus.get("gain") or []
    if gains:
        out.append(_text(_LEGEND_X, y + 10, f"K from {gains[0]:g} to {gains[-1]:g} s",
                         anchor="start", class_="note"))  # fmt: skip
        y += 18
    reason = result.get("reason")
    if reason:
        notes.append(reason)
    for note in notes:
        for part in _wrap(note, 30):
            out.append(_text(_LEGEND_X, y + 14, part, anchor="start", class_="note"))
            y += 16
        y += 6
    out.append("</svg>")
    return "\n".join(out) + "\n"


def _slow(result: dict[str, Any]) -> list[tuple[float, float]]:
    """The roots the view is made for: the Dutch roll's, the spiral's and the washout's, open
    and at the gain (roll's time constant is a tenth of the Dutch roll's period or less)."""
    out: list[tuple[float, float]] = []
    washout: list[tuple[float, float]] = []
    for modes in (result["open_loop"], result):
        dr = modes.get("dutch_roll")
        if dr is not None:
            out += _points(dr["roots_per_s"])
        for name, into in (("spiral", out), ("washout", washout)):
            mode = modes.get(name)
            if mode is not None and mode.get("eigenvalue_per_s") is not None:
                into.append((mode["eigenvalue_per_s"]["re"], mode["eigenvalue_per_s"]["im"]))
    # A fast washout's root (-1/tau) is left out of the view as the roll root is.
    size = max((math.hypot(a, b) for a, b in out), default=0.0)
    out += [p for p in washout if math.hypot(*p) <= 3.0 * size]
    return out


def _boundaries(
    result: dict[str, Any], xs: _Scale, ys: _Scale, xticks: list[float], yticks: list[float],
    legend: list[tuple[str, str, str]],
) -> list[str]:  # fmt: skip
    """Table VI's Level 1 and 2 boundaries for the asked class and category (or the target's
    damping ratio alone): the ray of the minimum damping ratio, the line of the minimum zeta
    omega_n, the arc of the minimum omega_n."""
    out: list[str] = []
    far = 4.0 * max(abs(xticks[0]), abs(xticks[-1]), abs(yticks[0]), abs(yticks[-1]))
    hq = result.get("handling_qualities")
    rows: list[tuple[str, float, float | None, float | None, str, str]] = []
    if hq is not None:
        m = hq["dutch_roll_minima"]
        for level in (1, 2):
            colour, dash = _LEVEL_STYLE[level]
            rows.append((f"Level {level} ({hq['class']}, {hq['category']})",
                         m["damping_ratio"][level - 1] or 0.0, m["zeta_omega_n_rad_s"][level - 1],
                         m["natural_frequency_rad_s"][level - 1], colour, dash))  # fmt: skip
    target = result.get("target") or {}
    if "damping_ratio" in target:
        rows.append((f"ζ = {target['damping_ratio']:g} (target)", target["damping_ratio"], None,
                     None, "#000", "2 4"))  # fmt: skip
    for label, zeta, zw, wn, colour, dash in rows:
        style = f'stroke="{colour}" stroke-width="1.5" stroke-dasharray="{dash}" fill="none"'
        legend.append((label, colour, dash))
        z = min(max(zeta, 0.0), 1.0)
        s = math.sqrt(1.0 - z * z)
        for sign in (1.0, -1.0):
            out.append(f'<line x1="{xs(0.0):.1f}" y1="{ys(0.0):.1f}" x2="{xs(-far * z):.1f}" '
                       f'y2="{ys(sign * far * s):.1f}" {style} data-boundary="zeta"/>')  # fmt: skip
        if zw:
            x = xs(-zw)
            out.append(f'<line x1="{x:.1f}" y1="{_TOP}" x2="{x:.1f}" y2="{_BOTTOM}" {style} '
                       'data-boundary="zeta-omega-n"/>')  # fmt: skip
        if wn:
            rx, ry = abs(xs(wn) - xs(0.0)), abs(ys(wn) - ys(0.0))
            x0 = xs(0.0)
            arc = f"M{x0:.1f},{ys(wn):.1f} A{rx:.1f},{ry:.1f} 0 0 0 {x0:.1f},{ys(-wn):.1f}"
            out.append(f'<path d="{arc}" {style} data-boundary="omega-n"/>')
    return out


def _wrap(text: str, width: int) -> list[str]:
    words, lines, line = text.split(), [], ""
    for w in words:
        if line and len(line) + 1 + len(w) > width:
            lines.append(line)
            line = w
        else:
            line = f"{line} {w}".strip()
    if line:
        lines.append(line)
    return lines
