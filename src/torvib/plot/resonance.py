"""Resonance figures: the frequency chart (paper's Fig. 4) and the interference diagram."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ._common import pyplot

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from ..analysis import Resonance

_KIND_COLORS = {"mesh": "C0", "running": "C2", "order": "C4", "frequency": "C1"}
_FAIL = "#d62728"
_PASS = "#1f3b73"


def _spread(values: np.ndarray, gap: float) -> np.ndarray:
    """Label positions at least ``gap`` apart, each cluster centred on its values."""
    order = np.argsort(values)
    clusters: list[list[float]] = []  # [sum of values, count, first position]
    for x in np.asarray(values, dtype=float)[order]:
        clusters.append([x, 1, x])
        while len(clusters) > 1 and clusters[-2][2] + clusters[-2][1] * gap > clusters[-1][2]:
            total, count, _ = clusters.pop()
            clusters[-1][0] += total
            clusters[-1][1] += count
            clusters[-1][2] = clusters[-1][0] / clusters[-1][1] - (clusters[-1][1] - 1) * gap / 2
    placed = np.concatenate([start + gap * np.arange(count) for _, count, start in clusters])
    out = np.empty_like(placed)
    out[order] = placed
    return out


def _excitation_bands(ax, result, *, labels: bool) -> None:
    m = result.separation_margin
    lines = result.excitations.lines
    for line in lines:
        color = _KIND_COLORS[line.kind]
        ax.axhspan(line.low_hz * (1 - m), line.high_hz * (1 + m), color=color, alpha=0.10,
                   lw=0)
        if line.low_hz == line.high_hz:
            ax.axhline(line.high_hz, color=color, lw=1.0)
        else:
            ax.axhspan(line.low_hz, line.high_hz, color=color, alpha=0.30, lw=0)
    if not labels or not lines:
        return
    low, high = ax.get_ylim()
    centres = np.log10([np.sqrt(line.low_hz * line.high_hz) if line.low_hz > 0
                        else line.high_hz for line in lines])
    placed = _spread(centres, 0.028 * np.log10(high / low))
    transform = ax.get_yaxis_transform()
    for line, y in zip(lines, placed, strict=True):
        if low <= 10**y <= high:
            ax.text(1.01, 10**y, line.name, transform=transform, fontsize=6.5, va="center",
                    color=_KIND_COLORS[line.kind])


def _modes(ax, result, *, marker: str, filled: bool, annotate: bool, label: str) -> None:
    last = max((c.mode for c in result.checks), default=0)
    for c in result.checks:
        color = _PASS if c.ok else _FAIL
        face = color if filled else "none"
        if c.low_hz != c.high_hz:
            ax.plot([c.mode, c.mode], [c.low_hz, c.high_hz], color=color, lw=2.0, alpha=0.6)
        ax.plot(c.mode, c.frequency_hz, marker, ms=11 if marker == "*" else 7,
                markerfacecolor=face, markeredgecolor=color, zorder=5)
        if annotate and not c.ok:
            # The margin only: the excitation's name is on its line at the right edge.
            side = -1 if c.mode == last else 1  # keep the last mode's text inside the axes
            ax.annotate(f"{100 * c.margin:+.1f} %", (c.mode, c.frequency_hz),
                        xytext=(6 * side, -3), textcoords="offset points", fontsize=7,
                        color=_FAIL, va="top", ha="left" if side > 0 else "right")
    ax.plot([], [], marker, color=_PASS, markerfacecolor=_PASS if filled else "none",
            label=f"{label}: keeps the margin")
    ax.plot([], [], marker, color=_FAIL, markerfacecolor=_FAIL if filled else "none",
            label=f"{label}: violates the margin")


def _speed_title(result) -> str:
    low, high = result.excitations.speed_range_rpm
    speed = f"{low:g} rpm" if low == high else f"{low:g}..{high:g} rpm"
    return f"{result.excitations.driver} at {speed}"


def _left_out_note(fig, result) -> None:
    above = [x.mode for x in result.left_out if x.reason == "above the cut-off"]
    if above:
        fig.text(0.01, 0.005, f"modes {above[0]}..{above[-1]} above the cut-off "
                 f"{result.max_frequency_hz:.0f} Hz left out; rigid-body modes never checked",
                 fontsize=7, color="0.35")


def frequency_chart(result: Resonance, *, tuned: Resonance | None = None) -> Figure:
    """Eigenfrequencies against the excitations with their margin bands (paper's Fig. 4).

    Parameters
    ----------
    result : torvib.Resonance
        A check (at a fixed speed, or over a range: excitation lines then become bands).
    tuned : torvib.Resonance, optional
        A second check of a modified model (same excitations), drawn as circles beside the
        original stars.

    Returns
    -------
    matplotlib.figure.Figure
        Mode number against frequency [Hz] on a log scale: each excitation is a line (a band
        over a speed range) inside its shaded band [f_lo (1 - m), f_hi (1 + m)]; checked modes
        are stars (bars where parameter ranges make them bands), red where they violate the
        margin, annotated with their margin from the nearest excitation.
    """
    plt = pyplot()
    fig, ax = plt.subplots(figsize=(9.5, 6.0))
    checks = [*result.checks, *(tuned.checks if tuned is not None else ())]
    floor = [c.low_hz for c in checks] + [x.low_hz for x in result.excitations if x.low_hz > 0]
    top = max([result.max_frequency_hz, 1.0] + [c.high_hz for c in checks])
    ax.set_yscale("log")
    ax.set_ylim(min(floor, default=top / 100) / 1.4, top * 1.15)
    numbers = [c.mode for c in checks] or [1]
    ax.set_xlim(min(numbers) - 0.7, max(numbers) + 0.7)
    _excitation_bands(ax, result, labels=True)
    _modes(ax, result, marker="*", filled=True, annotate=tuned is None,
           label="original" if tuned is not None else "eigenfrequency")
    if tuned is not None:
        _modes(ax, tuned, marker="o", filled=False, annotate=True, label="tuned")
    ax.axhline(result.max_frequency_hz, color="0.5", lw=0.8, ls=":", label="cut-off")
    ax.set_xticks(sorted(set(numbers)))
    ax.set_xlabel("mode")
    ax.set_ylabel("frequency [Hz]")
    ax.legend(loc="lower right", fontsize=7)
    m = result.separation_margin
    ax.set_title(f"{result.modes.system.model.name}: eigenfrequencies and excitations, "
                 f"{_speed_title(result)}, margin {100 * m:g} %", fontsize=9)
    _left_out_note(fig, result)
    fig.tight_layout()
    return fig


def _speed_lines(ax, result, x_max: float, y_max: float) -> None:
    low, high = result.excitations.speed_range_rpm
    m = result.separation_margin
    speeds = np.linspace(low, high, 2)
    right, top = [], []
    for line in result.excitations:
        color = _KIND_COLORS[line.kind]
        if not line.moves_with_speed:
            ax.axhline(line.fixed_hz, color=color, lw=1.0, ls="--")
            ax.axhspan(line.fixed_hz * (1 - m), line.fixed_hz * (1 + m), color=color,
                       alpha=0.08, lw=0)
            right.append((line, line.fixed_hz))
            continue
        ax.plot([0, x_max], [0, line.frequency_hz(x_max)], color=color, lw=0.9)
        f = line.frequency_hz(speeds)
        ax.fill_between(speeds, f * (1 - m), f * (1 + m), color=color, alpha=0.10, lw=0)
        if line.frequency_hz(x_max) <= y_max:
            right.append((line, float(line.frequency_hz(x_max))))
        else:
            top.append((line, (y_max - line.fixed_hz) / line.hz_per_rpm))
    # Names outside the axes where each line leaves them, spread so that they stay legible.
    if right:
        placed = _spread(np.array([y for _, y in right]), 0.025 * y_max)
        for (line, _), y in zip(right, placed, strict=True):
            ax.text(1.01, y, line.name, transform=ax.get_yaxis_transform(), fontsize=6.5,
                    va="center", color=_KIND_COLORS[line.kind])
    if top:
        placed = _spread(np.array([x for _, x in top]), 0.018 * x_max)
        for (line, _), x in zip(top, placed, strict=True):
            ax.text(x, 1.01, line.name, transform=ax.get_xaxis_transform(), fontsize=6.5,
                    rotation=90, ha="center", va="bottom", color=_KIND_COLORS[line.kind])


def campbell_diagram(result: Resonance, *, max_speed_rpm: float | None = None) -> Figure:
    """Interference (Campbell) diagram: natural frequencies against the excitation lines.

    Parameters
    ----------
    result : torvib.Resonance
        A check over a speed range (a fixed speed shows as one vertical line).
    max_speed_rpm : float, optional
        Right end of the speed axis; default 1.15 x the top of the operating range.

    Returns
    -------
    matplotlib.figure.Figure
        Driver speed [rpm] against frequency [Hz]: speed-proportional excitations are rays
        from the origin with their margin wedges over the operating range, fixed frequencies
        dashed lines; checked modes are horizontal lines (bands with parameter ranges), red
        where they violate the margin; crossings inside the operating range are red dots,
        those outside it grey circles.
    """
    from ..analysis._resonance import crossings

    plt = pyplot()
    fig, ax = plt.subplots(figsize=(9.5, 6.0))
    low, high = result.excitations.speed_range_rpm
    x_max = 1.15 * high if max_speed_rpm is None else max_speed_rpm
    y_max = 1.05 * max([result.max_frequency_hz, 1.0] + [c.high_hz for c in result.checks])
    ax.set_xlim(0, x_max)
    ax.set_ylim(0, y_max)
    if low < high:
        ax.axvspan(low, high, color="0.85", alpha=0.6, lw=0, label="operating range")
    else:
        ax.axvline(low, color="0.5", lw=1.0, label="operating speed")
    _speed_lines(ax, result, x_max, y_max)
    for c in result.checks:
        color = _PASS if c.ok else _FAIL
        if c.low_hz != c.high_hz:
            ax.axhspan(c.low_hz, c.high_hz, color=color, alpha=0.25, lw=0)
        ax.axhline(c.frequency_hz, color=color, lw=1.2 if not c.ok else 0.7)
        ax.text(0.005 * x_max, c.frequency_hz, f"{c.mode}", fontsize=6.5, color=color,
                va="bottom")
    hits = crossings(result, max_speed_rpm=x_max)
    inside = [h for h in hits if h.in_range]
    outside = [h for h in hits if not h.in_range]
    ax.plot([h.speed_rpm for h in outside], [h.frequency_hz for h in outside], "o", ms=3.5,
            markerfacecolor="none", markeredgecolor="0.55", label="crossing outside the range")
    ax.plot([h.speed_rpm for h in inside], [h.frequency_hz for h in inside], "o", ms=6,
            color=_FAIL, label="crossing in the operating range")
    ax.plot([], [], color=_FAIL, label="mode violating the margin")
    ax.plot([], [], color=_PASS, lw=0.7, label="mode keeping the margin")
    ax.set_xlabel(f"driver ({result.excitations.driver}) speed [rpm]")
    ax.set_ylabel("frequency [Hz]")
    ax.legend(loc="upper left", fontsize=7)
    ax.set_title(f"{result.modes.system.model.name}: interference diagram, "
                 f"{_speed_title(result)}, margin {100 * result.separation_margin:g} %",
                 fontsize=9)
    _left_out_note(fig, result)
    fig.tight_layout()
    return fig
