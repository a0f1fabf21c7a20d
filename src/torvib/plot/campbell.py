"""The interference (Campbell) diagram: natural frequencies against the excitation lines over
the driver speed."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ._common import FAIL, KIND_COLORS, PASS, figure, leaders, log_ticks, settle
from ._resonance_parts import (
    _MARGIN_ALPHA,
    _left_out_text,
    _legend_handles,
    _margin_text,
    _speed_title,
)

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from ..analysis import Resonance


def _low_content(result, y_max: float, x_max: float) -> list[float]:
    """Frequencies [Hz] below 6 % of the top: modes, fixed lines, slow rays at x_max."""
    values = [c.high_hz for c in result.checks]
    for line in result.excitations:
        values.append(float(line.frequency_hz(x_max)) if line.moves_with_speed
                      else line.fixed_hz)
    return [v for v in values if 0 < v < 0.06 * y_max]


def _campbell_mode(choice: str, result, y_max: float, x_max: float) -> str:
    if choice not in ("auto", "linear", "log", "split"):
        raise ValueError(f"yaxis must be 'auto', 'linear', 'log' or 'split', not {choice!r}")
    if choice != "auto":
        return choice
    low = _low_content(result, y_max, x_max)
    return "split" if low else "linear"


def _draw_campbell(ax, result, x_max: float, y_low: float, y_high: float, *, log: bool):
    low, high = result.excitations.speed_range_rpm
    m = result.separation_margin
    if low < high:
        ax.axvspan(low, high, color="0.82", alpha=0.55, lw=0, zorder=0)
    else:
        ax.axvline(low, color="0.35", lw=1.0, zorder=1)
    speeds = np.linspace(low, high, 50)
    x = np.linspace(x_max * 1e-3 if log else 0.0, x_max, 200)
    for line in result.excitations:
        color = KIND_COLORS[line.kind]
        if not line.moves_with_speed:
            ax.axhline(line.fixed_hz, color=color, lw=1.0, ls="--", zorder=2)
            ax.axhspan(line.fixed_hz * (1 - m), line.fixed_hz * (1 + m), color=color,
                       alpha=_MARGIN_ALPHA, lw=0, zorder=0)
            continue
        ax.plot(x, line.frequency_hz(x), color=color, lw=0.9, zorder=2)
        f = line.frequency_hz(speeds)
        ax.fill_between(speeds, f * (1 - m), f * (1 + m), color=color, alpha=_MARGIN_ALPHA,
                        lw=0, zorder=0)
    for c in result.checks:
        color = PASS if c.ok else FAIL
        if c.low_hz != c.high_hz:
            ax.axhspan(c.low_hz, c.high_hz, color=color, alpha=0.22, lw=0, zorder=1)
        ax.axhline(c.frequency_hz, color=color, lw=1.3 if not c.ok else 0.7, zorder=3)
    ax.set_xlim(0, x_max)
    ax.set_ylim(y_low, y_high)
    if log:
        ax.set_yscale("log")
        log_ticks(ax.yaxis)
    ax.tick_params(labelsize=7.5)


def _campbell_labels(fig, axes, result, x_max: float):
    """Line names where each line leaves the diagram, mode names at the left."""
    texts_right, texts_top, mode_texts = [], [], []
    top_ax = axes[0]
    for line in result.excitations:
        color = KIND_COLORS[line.kind]
        if line.moves_with_speed:
            f_end = float(line.frequency_hz(x_max))
            home = next((ax for ax in axes[::-1] if ax.get_ylim()[0] <= f_end
                         <= ax.get_ylim()[1]), None)
            if home is not None:
                texts_right.append(home.text(1.01, f_end, line.name,
                                             transform=home.get_yaxis_transform(),
                                             fontsize=6.5, va="center", color=color))
                texts_right[-1].true_y = (home, f_end)
            elif f_end < axes[-1].get_ylim()[0]:  # below the whole diagram: not drawn
                continue
            else:
                y_top = top_ax.get_ylim()[1]
                x_leave = (y_top - line.fixed_hz) / line.hz_per_rpm
                texts_top.append(top_ax.text(x_leave, 1.01, line.name,
                                             transform=top_ax.get_xaxis_transform(),
                                             rotation=90, fontsize=6.5, ha="center",
                                             va="bottom", color=color))
        else:
            home = next((ax for ax in axes if ax.get_ylim()[0] <= line.fixed_hz
                         <= ax.get_ylim()[1]), None)
            if home is not None:
                texts_right.append(home.text(1.01, line.fixed_hz, line.name,
                                             transform=home.get_yaxis_transform(),
                                             fontsize=6.5, va="center", color=color))
                texts_right[-1].true_y = (home, line.fixed_hz)
    for c in result.checks:
        home = next((ax for ax in axes if ax.get_ylim()[0] <= c.frequency_hz
                     <= ax.get_ylim()[1]), None)
        if home is None:
            continue
        color = PASS if c.ok else FAIL
        label = f"mode {c.mode}: {c.frequency_hz:.1f} Hz"
        if not c.ok:
            label += f", {_margin_text(c.margin)} from {c.nearest_excitation}"
        mode_texts.append(home.text(0.006 * x_max, c.frequency_hz, label, fontsize=6.5,
                                    color=color, va="bottom", ha="left", zorder=9,
                                    bbox={"boxstyle": "square,pad=0.1", "fc": "white",
                                          "ec": "none", "alpha": 0.8}))
    return texts_right, texts_top, mode_texts


def _crossing_marks(axes, result, x_max):
    from ..analysis._campbell import crossings

    hits = crossings(result, max_speed_rpm=x_max)
    index = {c.mode: k for k, c in enumerate(result.checks)}
    names = result.excitations.names
    texts = []
    m = result.separation_margin
    for h in hits:
        home = next((ax for ax in axes if ax.get_ylim()[0] <= h.frequency_hz
                     <= ax.get_ylim()[1]), None)
        if home is None:
            continue
        margin = float(result.margins[index[h.mode], names.index(h.excitation)])
        near = abs(margin) <= m
        if h.in_range:
            home.plot(h.speed_rpm, h.frequency_hz, "o", ms=6, color=FAIL, zorder=7)
        elif near:
            home.plot(h.speed_rpm, h.frequency_hz, "o", ms=5.5, markerfacecolor="white",
                      markeredgecolor=FAIL, zorder=7)
        else:
            home.plot(h.speed_rpm, h.frequency_hz, "o", ms=3.5, markerfacecolor="none",
                      markeredgecolor="0.55", zorder=6)
        if h.in_range or near:
            texts.append(home.annotate(f"{h.mode}: {_margin_text(margin)}",
                                       (h.speed_rpm, h.frequency_hz), xytext=(4, 4),
                                       textcoords="offset points", fontsize=6.5, color=FAIL,
                                       zorder=9, bbox={"boxstyle": "square,pad=0.1",
                                                       "fc": "white", "ec": "none",
                                                       "alpha": 0.8}))
    return texts


def _campbell_legend(speed_range: bool) -> list:
    """The legend entries of the speeds, the modes and the crossings."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    extra: list = [Patch(facecolor="0.82", alpha=0.55, label="operating speed range")
                   if speed_range else
                   Line2D([], [], color="0.35", lw=1.0, label="operating speed")]
    return extra + [Line2D([], [], color=FAIL, lw=1.3, label="mode violating the margin"),
                    Line2D([], [], color=PASS, lw=0.7, label="mode keeping the margin"),
                    Line2D([], [], marker="o", ls="none", ms=6, color=FAIL,
                           label="crossing in the operating range (mode: margin)"),
                    Line2D([], [], marker="o", ls="none", ms=5.5, markerfacecolor="white",
                           markeredgecolor=FAIL, label="crossing, mode within the margin"),
                    Line2D([], [], marker="o", ls="none", ms=3.5, markerfacecolor="none",
                           markeredgecolor="0.55", label="other crossing")]


def campbell_diagram(result: Resonance, *, max_speed_rpm: float | None = None,
                     yaxis: str = "auto") -> Figure:
    """Interference (Campbell) diagram: natural frequencies against the excitation lines.

    Parameters
    ----------
    result : torvib.Resonance
        A check over a speed range (a fixed speed shows as one vertical line).
    max_speed_rpm : float, optional
        Right end of the speed axis; default 1.15 x the top of the operating range.
    yaxis : {"auto", "linear", "log", "split"}
        The frequency axis. "split" stacks a panel for the low frequencies (running orders,
        line frequency, low modes) under the full range; "auto" splits where content lies
        below 6 % of the top frequency (modes, fixed lines, running orders).

    Returns
    -------
    matplotlib.figure.Figure
        Driver speed [rpm] against frequency [Hz]: speed-proportional excitations are rays
        from the origin with their margin wedges over the operating range (shaded grey),
        fixed frequencies dashed lines with their margin bands; checked modes are
        horizontal lines named at the left (bands with parameter ranges), red where they
        violate the margin. Crossings: filled red in the operating range, open red where the
        mode violates the margin against that line outside it (both labelled "mode: margin
        against that line"), small grey circles elsewhere.
    """
    low, high = result.excitations.speed_range_rpm
    x_max = 1.15 * high if max_speed_rpm is None else float(max_speed_rpm)
    if not x_max > 0:
        raise ValueError(f"max_speed_rpm must be positive, not {x_max:g}")
    y_max = 1.06 * max([result.max_frequency_hz, 1.0] + [c.high_hz for c in result.checks])
    kind = _campbell_mode(yaxis, result, y_max, x_max)
    fig = figure(10.0, 7.0)
    if kind == "split":
        low_content = _low_content(result, y_max, x_max) or [0.05 * y_max]
        split = min(1.3 * max(low_content), 0.35 * y_max)
        grid = fig.add_gridspec(2, 1, height_ratios=[2.2, 1.0], hspace=0.02)
        upper = fig.add_subplot(grid[0, 0])
        lower = fig.add_subplot(grid[1, 0], sharex=upper)
        _draw_campbell(upper, result, x_max, split, y_max, log=False)
        _draw_campbell(lower, result, x_max, 0.0, split, log=False)
        upper.tick_params(labelbottom=False)
        upper.spines["bottom"].set_linestyle((0, (4, 3)))
        lower.spines["top"].set_linestyle((0, (4, 3)))
        axes = [upper, lower]
    else:
        ax = fig.add_subplot()
        # a log axis down to the lowest mode, fixed line, or line at the lowest speed
        lowest = [c.low_hz for c in result.checks] + [y_max / 100]
        lowest += [float(line.frequency_hz(low)) if line.moves_with_speed else line.fixed_hz
                   for line in result.excitations]
        floor = min(v for v in lowest if v > 0) / 1.5
        _draw_campbell(ax, result, x_max, floor if kind == "log" else 0.0, y_max,
                       log=kind == "log")
        axes = [ax]
    bottom = axes[-1]
    note = _left_out_text(result)
    bottom.set_xlabel(f"driver ({result.excitations.driver}) speed [rpm]"
                      + (f"\n({note})" if note else ""), fontsize=8)
    axes[0].set_ylabel("frequency [Hz]", fontsize=8)
    if kind == "split":
        axes[1].set_ylabel("frequency [Hz]\n(low, split axis)", fontsize=8)
    fig.legend(handles=_legend_handles(result, speed_lines=True,
                                       extra=_campbell_legend(low < high)),
               loc="outside lower center", ncol=3, fontsize=7, frameon=False)
    fig.suptitle(f"{result.modes.system.model.name}: interference diagram, "
                 f"{_speed_title(result)}, margin {100 * result.separation_margin:g} %",
                 fontsize=9.5)
    right, top, mode_texts = _campbell_labels(fig, axes, result, x_max)
    crossing_texts = _crossing_marks(axes, result, x_max)
    settle(fig, [(right, "updown", ()), (top, "right", ()), (mode_texts, "up", ()),
                 (crossing_texts, "updown", mode_texts)])
    leaders(fig, [(t, *t.true_y) for t in right])
    return fig
