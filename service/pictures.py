"""The mode-shape phasor diagram (like the paper's Fig. 1), the response chart and the Bode
plot of the transfer functions, as SVG.

The numbers drawn are drcore's, unchanged: this module only places them.
"""

from __future__ import annotations

import math
from typing import Any

from drcore.charts import svg_open as _open
from service.svg import _Scale, _segments, _text, nice_ticks

__all__ = ["bode_chart", "phasor_chart", "response_chart"]

_PHASOR_STATES = ("beta", "pbar", "rbar", "phi", "psi")
_SYMBOL = {"beta": "β", "pbar": "p̄", "rbar": "r̄", "phi": "φ", "psi": "ψ", "xi": "ξ"}
_COLOUR = {
    "beta": "#000000",
    "pbar": "#1f5fbf",
    "rbar": "#c8281e",
    "phi": "#2a8a3a",
    "psi": "#7a4fa0",
    "p": "#1f5fbf",
    "r": "#c8281e",
}


def phasor_chart(
    shape: dict[str, Any], name: str | None = None, condition: str | None = None
) -> str:
    """A phasor diagram of a mode shape: each state's eigenvector component as an arrow of its
    magnitude at its phase, labelled with both (``shape`` as the mode-shape route answers), at
    the flight ``condition`` stated (``drcore.charts.condition``)."""
    width, height = 760, 640
    cx, cy, radius = 330.0, 345.0, 250.0
    comps = shape["components"]
    title = f"Dutch-roll mode shape ({shape['method']})"
    out = _open(width, height, title)
    out.append(_text(width / 2, 28, title, class_="title"))
    if name:
        out.append(_text(width / 2, 48, name))
    ev = shape.get("eigenvalue")
    if ev is not None:
        sign = "+" if ev["im"] >= 0 else "−"
        lam = f"λ = {ev['re']:.5f} {sign} {abs(ev['im']):.5f}i"
        out.append(_text(width / 2, 68, lam.replace("-", "−")))
    top = max((comps[s]["magnitude"] or 0.0) for s in _PHASOR_STATES) or 1.0
    ticks = [t for t in nice_ticks(0.0, top, 4) if t > 0.0] or [top]
    scale = radius / ticks[-1]
    # The rings' values at 105 degrees, between two spokes and clear of their angle labels.
    tick_angle = math.radians(105.0)
    for t in ticks:
        out.append(f'<circle cx="{cx}" cy="{cy}" r="{t * scale:.1f}" fill="none" class="grid"/>')
        tx, ty = cx + t * scale * math.cos(tick_angle), cy - t * scale * math.sin(tick_angle)
        out.append(_text(tx, ty + 4, f"{t:g}", fill="#777", font_size="11", stroke="#fff",
                         stroke_width="3", paint_order="stroke", class_="ring-label"))  # fmt: skip
    for deg in range(0, 360, 30):
        a = math.radians(deg)
        x, y = cx + radius * math.cos(a), cy - radius * math.sin(a)
        out.append(f'<line x1="{cx}" y1="{cy}" x2="{x:.1f}" y2="{y:.1f}" class="grid"/>')
        lx, ly = cx + (radius + 16) * math.cos(a), cy - (radius + 16) * math.sin(a) + 4
        out.append(_text(lx, ly, f"{deg if deg <= 180 else deg - 360}°", fill="#777",
                         font_size="11"))  # fmt: skip
    out.append(f'<line x1="{cx - radius}" y1="{cy}" x2="{cx + radius}" y2="{cy}" class="axis"/>')
    out.append(f'<line x1="{cx}" y1="{cy - radius}" x2="{cx}" y2="{cy + radius}" class="axis"/>')
    out.append(
        "<defs>"
        + "".join(
            f'<marker id="head-{s}" viewBox="0 0 10 10" refX="9" refY="5" markerWidth="5" '
            f'markerHeight="5" orient="auto-start-reverse"><path d="M0,0 L10,5 L0,10 z" '
            f'fill="{_COLOUR[s]}"/></marker>'
            for s in _PHASOR_STATES
        )
        + "</defs>"
    )
    legend_y = 110
    # What a label must keep clear of: the angle labels, the ring values, every arrow's tip.
    placed: list[tuple[float, float]] = [
        (cx + (radius + 16) * math.cos(math.radians(d)), cy - (radius + 16) * math.sin(
            math.radians(d))) for d in range(0, 360, 30)
    ]  # fmt: skip
    placed += [(cx + t * scale * math.cos(tick_angle), cy - t * scale * math.sin(tick_angle))
               for t in ticks]  # fmt: skip
    tips = {
        s: (cx + comps[s]["magnitude"] * scale * math.cos(math.radians(comps[s]["phase_deg"])),
            cy - comps[s]["magnitude"] * scale * math.sin(math.radians(comps[s]["phase_deg"])))
        for s in _PHASOR_STATES
        if comps[s]["magnitude"] is not None and comps[s]["phase_deg"] is not None
    }  # fmt: skip
    placed += list(tips.values())
    for s in _PHASOR_STATES:
        mag, phase = comps[s]["magnitude"], comps[s]["phase_deg"]
        if mag is None or phase is None:
            continue
        a = math.radians(phase)
        length = mag * scale
        x, y = tips[s]
        if length > 24.0:  # long enough for its head
            out.append(
                f'<line x1="{cx}" y1="{cy}" x2="{x:.1f}" y2="{y:.1f}" stroke="{_COLOUR[s]}" '
                f'stroke-width="2.5" marker-end="url(#head-{s})" data-state="{s}"/>'
            )
        else:  # a head would hide it: a line and a dot at its tip
            out.append(
                f'<line x1="{cx}" y1="{cy}" x2="{x:.1f}" y2="{y:.1f}" stroke="{_COLOUR[s]}" '
                f'stroke-width="2.5" data-state="{s}"/>'
                f'<circle cx="{x:.1f}" cy="{y:.1f}" r="2.5" fill="{_COLOUR[s]}"/>'
            )
        # The label beyond the tip (at least 36 px from the origin, where short arrows meet),
        # else beside it, else further out: the first place clear of the others.
        r0 = max(length + 14.0, 36.0)
        ux, uy = math.cos(a), -math.sin(a)
        spots = [(cx + r0 * ux, cy + r0 * uy)]
        spots += [(x + 16.0 * side * uy + 10.0 * ux, y - 16.0 * side * ux + 10.0 * uy)
                  for side in (1, -1)]  # fmt: skip
        spots += [(cx + (r0 + 16.0 * k) * ux, cy + (r0 + 16.0 * k) * uy) for k in range(1, 12)]
        others = [p for p in placed if p != (x, y)]
        lx, ly = next(
            (p for p in spots if all(math.hypot(p[0] - q[0], p[1] - q[1]) >= 18.0
                                     for q in others)), spots[0])  # fmt: skip
        placed.append((lx, ly))
        if math.hypot(lx - x, ly - y) > 20.0:  # a leader from the tip to the moved label
            out.append(
                f'<line x1="{x:.1f}" y1="{y:.1f}" x2="{lx:.1f}" y2="{ly:.1f}" '
                f'stroke="{_COLOUR[s]}" stroke-width="1" stroke-dasharray="2 2" '
                'stroke-opacity="0.7"/>'
            )
        out.append(_text(lx, ly + 5, _SYMBOL[s], fill=_COLOUR[s], font_size="16",
                         font_weight="bold", stroke="#fff", stroke_width="3",
                         paint_order="stroke"))  # fmt: skip
        out.append(
            _text(615, legend_y, f"{_SYMBOL[s]}  {mag:.4f}  ∠ {phase:+.1f}°".replace("-", "−"),
                  anchor="start", fill=_COLOUR[s])
        )  # fmt: skip
        legend_y += 24
    out.append(_text(615, 92, "magnitude, phase", anchor="start", class_="label"))
    out.append(
        _text(615, legend_y + 16, "unit 2-norm; largest", anchor="start", fill="#555",
              font_size="11")
    )  # fmt: skip
    out.append(
        _text(615, legend_y + 30, "component real > 0", anchor="start", fill="#555",
              font_size="11")
    )  # fmt: skip
    shows = "the free Dutch-roll mode's shape" + (f" at {condition}" if condition else "")
    out.append(_text(width / 2, height - 10, shows, class_="note", data_role="condition"))
    out.append("</svg>")
    return "\n".join(out) + "\n"


def response_chart(
    resp: dict[str, Any], name: str | None = None, condition: str | None = None
) -> str:
    """The response: beta, phi, psi (deg) above, p and r (deg/s) below, against time; with a
    control input, its deflection (deg) in a third panel at the bottom; after the initial
    disturbance it states, at the flight ``condition`` stated."""
    control = (resp.get("input") or {}).get("control")
    width, height = 780, 660
    left, right = 90, 600
    panels: tuple[tuple[int, int], ...] = ((70, 300), (350, 580))
    groups: tuple[tuple[tuple[str, str], ...], ...] = (
        (("beta", "beta_deg"), ("phi", "phi_deg"), ("psi", "psi_deg")),
        (("p", "p_deg_s"), ("r", "r_deg_s")),
    )
    labels: tuple[str, ...] = ("angle (deg)", "rate (deg/s)")
    if control:
        height = 800
        panels = (*panels, (630, 720))
        groups = (*groups, ((control, f"{control}_deg"),))
        labels = (*labels, f"{control} (deg)")
    ts = [float(t) for t in resp["t_s"]]
    title = (
        f"Response to {control} {resp['input']['shape']} ({resp['model']} model)"
        if control
        else f"Free response after {_disturbance(resp.get('initial') or {})} "
        f"({resp['model']} model)"
    )
    out = _open(width, height, title)
    out.append(_text((left + right) / 2, 28, title, class_="title"))
    if name:
        out.append(_text((left + right) / 2, 48, name))
    xticks = nice_ticks(ts[0], ts[-1])
    xscale = _Scale(xticks[0], xticks[-1], left, right)
    legend_y = 80
    shows = [k == len(panels) - 1 for k in range(len(panels))]
    for (top, bottom), group, ylabel, show in zip(panels, groups, labels, shows, strict=True):
        values = [float(v) for _, key in group for v in resp[key] if v is not None]
        if group[0][0] == control:  # the shape drawn, whether or not a sample caught it
            values = [v for _, v in _input_shape(resp["input"], ts[0], ts[-1])]
        yticks = nice_ticks(min(values), max(values), 4 if bottom - top < 150 else 6) if (
            values) else [-1.0, 1.0]  # fmt: skip
        yscale = _Scale(yticks[0], yticks[-1], bottom, top)
        for t in yticks:
            y = yscale(t)
            out.append(f'<line x1="{left}" y1="{y:.1f}" x2="{right}" y2="{y:.1f}" class="grid"/>')
            out.append(_text(left - 8, y + 4, f"{t:g}".replace("-", "−"), anchor="end"))
        for t in xticks:
            x = xscale(t)
            out.append(f'<line x1="{x:.1f}" y1="{top}" x2="{x:.1f}" y2="{bottom}" class="grid"/>')
            if show:
                out.append(_text(x, bottom + 20, f"{t:g}"))
        if yticks[0] < 0.0 < yticks[-1]:
            y0 = yscale(0.0)
            out.append(f'<line x1="{left}" y1="{y0:.1f}" x2="{right}" y2="{y0:.1f}" '
                       'class="zero"/>')  # fmt: skip
        out.append(f'<rect x="{left}" y="{top}" width="{right - left}" '
                   f'height="{bottom - top}" class="frame"/>')  # fmt: skip
        mid = (top + bottom) / 2
        out.append(_text(28, mid, ylabel, transform=f"rotate(-90 28 {mid:.1f})", class_="label"))
        for state, key in group:
            colour = _COLOUR.get(state, "#b8860b")
            runs = [_input_shape(resp["input"], ts[0], ts[-1])] if state == control else (
                _segments(ts, resp[key]))  # fmt: skip
            for run in runs:
                points = " ".join(f"{xscale(x):.2f},{yscale(y):.2f}" for x, y in run)
                out.append(f'<polyline points="{points}" fill="none" stroke="{colour}" '
                           f'stroke-width="2" data-series="{key}"/>')  # fmt: skip
            unit = "deg" if key.endswith("_deg") else "deg/s"
            out.append(f'<line x1="625" y1="{legend_y}" x2="661" y2="{legend_y}" '
                       f'stroke="{colour}" stroke-width="2"/>')  # fmt: skip
            out.append(_text(669, legend_y + 4, f"{_SYMBOL.get(state, state)} ({unit})",
                             anchor="start"))  # fmt: skip
            legend_y += 24
        legend_y += 12
    out.append(_text((left + right) / 2, panels[-1][1] + 48, "time (s)", class_="label"))
    if condition:
        out.append(_text((left + right) / 2, height - 8, f"at {condition}", class_="note",
                         data_role="condition"))  # fmt: skip
    out.append("</svg>")
    return "\n".join(out) + "\n"


def _input_shape(spec: dict[str, Any], t0: float, t1: float) -> list[tuple[float, float]]:
    """The input's exact piecewise-constant shape over the record, as the corners of a line
    (the samples would slant its edges)."""
    amp, start, width = spec["amplitude_deg"], spec["start_s"], spec["width_s"] or 0.0
    if spec["shape"] == "step":
        pieces = [(start, amp)]
    elif spec["shape"] == "pulse":
        pieces = [(start, amp), (start + width, 0.0)]
    else:
        pieces = [(start, amp), (start + width, -amp), (start + 2 * width, 0.0)]
    corners = [(t0, 0.0)]
    level = 0.0
    for t, value in pieces:
        if t >= t1:
            break
        if t > t0:
            corners.append((t, level))
        corners.append((max(t, t0), value))
        level = value
    corners.append((t1, level))
    return corners


_BODE_COLOURS = ("#000000", "#1f5fbf", "#c8281e", "#2a8a3a", "#7a4fa0", "#b8860b", "#0f8b8d",
                 "#d4507a")  # fmt: skip
_OUTPUT_SYMBOL = {"beta": "β", "p": "p", "r": "r", "phi": "φ"}
_INPUT_SYMBOL = {"aileron": "δa", "rudder": "δr"}


def _frequency_label(decade: int) -> str:
    return f"{10.0**decade:g}" if -3 <= decade <= 4 else f"1e{decade}".replace("-", "−")


def bode_chart(tf: dict[str, Any], name: str | None = None) -> str:
    """The Bode plot of transfer functions (``tf`` as the transfer-functions route answers):
    magnitude (dB) above, unwrapped phase (deg) below, against log frequency (rad/s), a line
    per (output, input). A single frequency is drawn as points on a decade either side; a
    function with no magnitude anywhere (the zero function) is listed with a note, and a chart
    with nothing to draw is a flat frame with the note, never an error."""
    width, height = 780, 660
    left, right = 90, 600
    panels = ((70, 300), (350, 580))
    title = f"Bode plot ({tf['model']} model)"
    out = _open(width, height, title)
    out.append(_text((left + right) / 2, 28, title, class_="title"))
    if name:
        out.append(_text((left + right) / 2, 48, name))
    ws = [float(w) for w in tf["frequencies_rad_s"]]
    logs = [math.log10(w) for w in ws if w > 0.0 and math.isfinite(w)]
    lo, hi = (min(logs), max(logs)) if logs else (-1.0, 1.0)
    notes: list[str] = []
    if not hi > lo:
        lo, hi = lo - 1.0, hi + 1.0
        notes.append("one frequency: drawn as points")
    xscale = _Scale(lo, hi, left, right)
    decades = list(range(math.ceil(lo - 1e-9), math.floor(hi + 1e-9) + 1))
    xs = [math.log10(w) if w > 0.0 else None for w in ws]
    funcs = tf["functions"]
    keys = ("magnitude_db", "phase_deg")
    labels = ("magnitude (dB)", "phase (deg)")
    for f in funcs:
        if all(v is None for v in f["magnitude_db"]):
            notes.append(f"{_OUTPUT_SYMBOL[f['output']]}/{_INPUT_SYMBOL[f['input']]}: "
                         "zero (no magnitude)")  # fmt: skip
    if not funcs:
        notes.append("no transfer function asked")
    for (top, bottom), key, ylabel, show in zip(panels, keys, labels, (False, True),
                                                strict=True):  # fmt: skip
        values = [float(v) for f in funcs for v in f[key] if v is not None]
        yticks = nice_ticks(min(values), max(values)) if values else [-1.0, 1.0]
        yscale = _Scale(yticks[0], yticks[-1], bottom, top)
        for t in yticks:
            y = yscale(t)
            out.append(f'<line x1="{left}" y1="{y:.1f}" x2="{right}" y2="{y:.1f}" class="grid"/>')
            out.append(_text(left - 8, y + 4, f"{t:g}".replace("-", "−"), anchor="end"))
        for d in decades:
            x = xscale(float(d))
            out.append(f'<line x1="{x:.1f}" y1="{top}" x2="{x:.1f}" y2="{bottom}" class="grid"/>')
            if show:
                out.append(_text(x, bottom + 20, _frequency_label(d)))
        out.append(f'<rect x="{left}" y="{top}" width="{right - left}" '
                   f'height="{bottom - top}" class="frame"/>')  # fmt: skip
        mid = (top + bottom) / 2
        out.append(_text(28, mid, ylabel, transform=f"rotate(-90 28 {mid:.1f})", class_="label"))
        for k, f in enumerate(funcs):
            colour = _BODE_COLOURS[k % len(_BODE_COLOURS)]
            series = f"{f['output']}/{f['input']}"
            pts = [(x, y) for x, y in zip(xs, f[key], strict=True) if x is not None]
            for run in _segments([x for x, _ in pts], [y for _, y in pts]):
                coords = [(xscale(x), yscale(y)) for x, y in run]
                if len(coords) == 1:
                    cx, cy = coords[0]
                    out.append(f'<circle cx="{cx:.2f}" cy="{cy:.2f}" r="3" fill="{colour}" '
                               f'data-series="{series}"/>')  # fmt: skip
                    continue
                points = " ".join(f"{x:.2f},{y:.2f}" for x, y in coords)
                out.append(f'<polyline points="{points}" fill="none" stroke="{colour}" '
                           f'stroke-width="2" data-series="{series}"/>')  # fmt: skip
    legend_y = 80
    for k, f in enumerate(funcs):
        colour = _BODE_COLOURS[k % len(_BODE_COLOURS)]
        out.append(f'<line x1="625" y1="{legend_y}" x2="661" y2="{legend_y}" '
                   f'stroke="{colour}" stroke-width="2"/>')  # fmt: skip
        label = f"{_OUTPUT_SYMBOL[f['output']]} / {_INPUT_SYMBOL[f['input']]}"
        out.append(_text(669, legend_y + 4, label, anchor="start"))
        legend_y += 24
    for note in notes:
        legend_y += 8
        out.append(_text(625, legend_y + 4, note, anchor="start", fill="#555", font_size="11",
                         class_="note"))  # fmt: skip
        legend_y += 16
    out.append(_text((left + right) / 2, panels[1][1] + 48, "frequency (rad/s)", class_="label"))
    out.append("</svg>")
    return "\n".join(out) + "\n"


_INITIAL = {"beta_deg": ("β", "°"), "p_deg_s": ("p", "°/s"), "r_deg_s": ("r", "°/s"),
            "phi_deg": ("φ", "°")}  # fmt: skip


def _disturbance(initial: dict[str, float]) -> str:
    """The initial disturbance in words: its non-zero states (``β0 = 1°``)."""
    given = [f"{_INITIAL[k][0]}0 = {v:g}{_INITIAL[k][1]}".replace("-", "−")
             for k, v in initial.items() if v and k in _INITIAL]  # fmt: skip
    return ", ".join(given) if given else "no disturbance (all states 0)"
