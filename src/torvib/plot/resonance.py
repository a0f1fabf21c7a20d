"""Resonance figures: the frequency chart (paper's Fig. 4), the Campbell (interference)
diagram, and the tuning chart (before and after, side by side)."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ._common import FAIL, KIND_COLORS, KIND_LABELS, PASS, figure, leaders, log_ticks, settle

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from ..analysis import Resonance
    from ..tuning import Tuning

_MARGIN_ALPHA = 0.10
_BAND_ALPHA = 0.30


def _speed_title(result) -> str:
    low, high = result.excitations.speed_range_rpm
    speed = f"{low:g} rpm" if low == high else f"{low:g}..{high:g} rpm"
    return f"{result.excitations.driver} at {speed}"


def _left_out_text(result) -> str:
    above = [x.mode for x in result.left_out if x.reason == "above the cut-off"]
    rigid = [x.mode for x in result.left_out if x.reason == "rigid-body mode"]
    parts = []
    if above:
        parts.append(f"modes {above[0]}..{above[-1]} above the cut-off "
                     f"{result.max_frequency_hz:.0f} Hz left out")
    if rigid:
        parts.append("rigid-body mode" + ("s " if len(rigid) > 1 else " ")
                     + ", ".join(map(str, rigid)) + " not checked")
    return "; ".join(parts)


def _margin_text(margin: float) -> str:
    return "inside" if margin == 0 else f"{100 * margin:+.1f} %"


def _legend_handles(result, *, speed_lines: bool, extra=()):
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    handles: list = []
    kinds = [k for k in KIND_COLORS if any(line.kind == k for line in result.excitations)]
    for kind in kinds:
        fixed = all(not line.moves_with_speed for line in result.excitations
                    if line.kind == kind)
        handles.append(Line2D([], [], color=KIND_COLORS[kind], lw=1.2,
                              ls="--" if (speed_lines and fixed) else "-",
                              label=KIND_LABELS[kind]))
    m = result.separation_margin
    # A Campbell diagram at one speed draws margin bands only around fixed frequencies.
    fixed_lines = any(not line.moves_with_speed for line in result.excitations)
    if not speed_lines or not result.excitations.fixed_speed or fixed_lines:
        handles.append(Patch(facecolor="0.5", alpha=_MARGIN_ALPHA + 0.08,
                             label=f"margin band (+/- {100 * m:g} %, coloured by kind)"))
    if not result.excitations.fixed_speed and not speed_lines:
        handles.append(Patch(facecolor="0.5", alpha=_BAND_ALPHA,
                             label="excitation over the speed range"))
    if any(c.low_hz != c.high_hz for c in result.checks):
        label = "mode's band over the parameter ranges"
        handles.append(Patch(facecolor="0.3", alpha=0.22, label=label) if speed_lines else
                       Line2D([], [], color="0.3", lw=2.2, marker="_", ms=12,
                              markeredgewidth=2.0, alpha=0.6, label=label))
    handles.extend(extra)
    return handles


# --------------------------------------------------------------------------- frequency chart


def _y_scale(choice: str, low: float, high: float) -> str:
    if choice not in ("auto", "log", "linear"):
        raise ValueError(f"yscale must be 'auto', 'log' or 'linear', not {choice!r}")
    if choice != "auto":
        return choice
    return "log" if high / max(low, 1e-12) > 8.0 else "linear"


def _bands(ax, result) -> None:
    m = result.separation_margin
    for line in result.excitations:
        color = KIND_COLORS[line.kind]
        ax.axhspan(line.low_hz * (1 - m), line.high_hz * (1 + m), color=color,
                   alpha=_MARGIN_ALPHA, lw=0, zorder=0)
        if line.low_hz == line.high_hz:
            ax.axhline(line.high_hz, color=color, lw=1.0, zorder=1)
        else:
            ax.axhspan(line.low_hz, line.high_hz, color=color, alpha=_BAND_ALPHA, lw=0,
                       zorder=0)


def _line_names(ax, result) -> list:
    low, high = ax.get_ylim()
    texts = []
    transform = ax.get_yaxis_transform()
    for line in sorted(result.excitations, key=lambda x: x.low_hz):
        y = np.sqrt(line.low_hz * line.high_hz) if line.low_hz > 0 else line.high_hz
        if low <= y <= high:
            texts.append(ax.text(1.01, y, line.name, transform=transform, fontsize=6.5,
                                 va="center", ha="left", color=KIND_COLORS[line.kind]))
            texts[-1].true_y = (ax, y)
    return texts


def _stars(ax, result, *, x_of, marker: str, filled: bool) -> list:
    """Modes as markers at x_of(check); violations labelled with their margin."""
    texts = []
    for c in result.checks:
        x = x_of(c)
        color = PASS if c.ok else FAIL
        if c.low_hz != c.high_hz:  # the mode's band over parameter ranges, capped
            ax.plot([x, x], [c.low_hz, c.high_hz], color=color, lw=2.2, alpha=0.6, zorder=4,
                    marker="_", ms=12, markeredgewidth=2.0)
        ax.plot(x, c.frequency_hz, marker, ms=11 if marker == "*" else 7.5,
                markerfacecolor=color if filled else "white", markeredgecolor=color,
                markeredgewidth=1.3, zorder=6 if filled else 7)
        if not c.ok:
            texts.append(ax.annotate(_margin_text(c.margin), (x, c.high_hz),
                                     xytext=(0, 8), textcoords="offset points", rotation=90,
                                     ha="center", va="bottom", fontsize=6.5, color=FAIL,
                                     zorder=8))
    return texts


def _frequency_axes(result, others, yscale):
    checks = [*result.checks, *(c for o in others for c in o.checks)]
    floor = [c.low_hz for c in checks] + [x.low_hz for x in result.excitations
                                          if x.low_hz > 0]
    top = max([result.max_frequency_hz, 1.0] + [c.high_hz for c in checks])
    bottom = min(floor, default=top / 100)
    scale = _y_scale(yscale, bottom, top)
    fig = figure(10.0, 6.4)
    ax = fig.add_subplot()
    ax.set_yscale(scale)
    if scale == "log":
        ax.set_ylim(bottom / 1.6, top * 1.5)
        log_ticks(ax.yaxis)
    else:
        ax.set_ylim(0.0, top * 1.12)
    return fig, ax, checks


def _finish_frequency_chart(fig, ax, result, handles, texts, numbers, title) -> None:
    ax.set_xticks(sorted(set(numbers)))
    ax.set_xlim(min(numbers) - 0.8, max(numbers) + 0.8)
    ax.tick_params(labelsize=7.5)
    note = _left_out_text(result)
    ax.set_xlabel("mode" + (f"\n({note})" if note else ""), fontsize=8)
    ax.set_ylabel("frequency [Hz]", fontsize=8)
    fig.legend(handles=handles, loc="outside lower center", ncol=3, fontsize=7,
               frameon=False)
    fig.suptitle(title, fontsize=9.5)
    names = _line_names(ax, result)
    settle(fig, [(names, "updown", ()), (texts, "up", ())])
    leaders(fig, [(t, *t.true_y) for t in names])


def frequency_chart(result: Resonance, *, tuned: Resonance | None = None,
                    yscale: str = "auto") -> Figure:
    """Eigenfrequencies against the excitations with their margin bands (paper's Fig. 4).

    Parameters
    ----------
    result : torvib.Resonance
        A check (at a fixed speed, or over a range: excitation lines then become bands).
    tuned : torvib.Resonance, optional
        A second check of a modified model (same excitations), its modes drawn as circles
        beside the stars of the same mode number (see :func:`tuning_chart` for modes paired
        by shape).
    yscale : {"auto", "log", "linear"}
        Frequency axis; "auto" takes a log axis where the content spans more than a factor 8.

    Returns
    -------
    matplotlib.figure.Figure
        Mode number against frequency [Hz]: each excitation is a line (a band over a speed
        range) inside its shaded margin band [f_lo (1 - m), f_hi (1 + m)], named at the
        right; checked modes are stars (bars where parameter ranges make them bands), red
        where they violate the margin, labelled with their margin from the nearest
        excitation. The legend explains every kind of line and band.
    """
    from matplotlib.lines import Line2D

    others = [tuned] if tuned is not None else []
    fig, ax, checks = _frequency_axes(result, others, yscale)
    _bands(ax, result)
    offset = 0.18 if tuned is not None else 0.0
    texts = _stars(ax, result, x_of=lambda c: c.mode - offset, marker="*", filled=True)
    extra = [Line2D([], [], marker="*", ls="none", ms=9, color=PASS,
                    label="mode keeping the margin"),
             Line2D([], [], marker="*", ls="none", ms=9, color=FAIL,
                    label="mode violating the margin (its margin)")]
    if tuned is not None:
        texts += _stars(ax, tuned, x_of=lambda c: c.mode + offset, marker="o", filled=False)
        extra = [Line2D([], [], marker="*", ls="none", ms=9, color="0.3", label="original"),
                 Line2D([], [], marker="o", ls="none", ms=7, color="0.3",
                        markerfacecolor="white", label="modified"),
                 *extra[:1],
                 Line2D([], [], marker="*", ls="none", ms=9, color=FAIL,
                        label="violating the margin")]
    ax.axhline(result.max_frequency_hz, color="0.4", lw=0.8, ls=":", zorder=2)
    extra.append(Line2D([], [], color="0.4", lw=0.8, ls=":", label="cut-off"))
    m = result.separation_margin
    title = (f"{result.modes.system.model.name}: eigenfrequencies and excitations, "
             f"{_speed_title(result)}, margin {100 * m:g} %")
    _finish_frequency_chart(fig, ax, result, _legend_handles(result, speed_lines=False,
                                                             extra=extra),
                            texts, [c.mode for c in checks] or [1], title)
    return fig


def tuning_chart(tuning: Tuning, *, yscale: str = "auto") -> Figure:
    """Before and after a tuning, side by side: each original mode (star, left) beside its
    tuned counterpart paired by shape (circle, right), joined by a thin line.

    Parameters
    ----------
    tuning : torvib.Tuning
    yscale : {"auto", "log", "linear"}

    Returns
    -------
    matplotlib.figure.Figure
        The frequency chart of the original check with the tuned modes offset to the right
        of their originals; chosen modes are marked on the axis, margins labelled.
    """
    from matplotlib.lines import Line2D

    before, after = tuning.before, tuning.after
    fig, ax, _ = _frequency_axes(before, [after], yscale)
    _bands(ax, before)
    original_of = {int(j) + 1: i + 1 for i, j in enumerate(tuning.pairing)}
    offset = 0.2
    texts = _stars(ax, before, x_of=lambda c: c.mode - offset, marker="*", filled=True)
    shown = [c for c in after.checks if c.mode in original_of]
    paired = type(after)(**{**after.__dict__, "checks": tuple(shown)})
    texts += _stars(ax, paired, x_of=lambda c: original_of[c.mode] + offset, marker="o",
                    filled=False)
    for c in before.checks:
        a = tuning.after_of(c.mode)
        if a is not None:
            ax.plot([c.mode - offset, c.mode + offset], [c.frequency_hz, a.frequency_hz],
                    color="0.55", lw=0.7, zorder=5)
    numbers = [c.mode for c in before.checks] or [1]
    ax.axhline(before.max_frequency_hz, color="0.4", lw=0.8, ls=":", zorder=2)
    extra = [Line2D([], [], marker="*", ls="none", ms=9, color="0.3",
                    label="before (left of the mode number)"),
             Line2D([], [], marker="o", ls="none", ms=7, color="0.3", markerfacecolor="white",
                    label="after, paired by shape (right)"),
             Line2D([], [], marker="s", ls="none", ms=6, color=PASS,
                    label="keeps the margin"),
             Line2D([], [], marker="s", ls="none", ms=6, color=FAIL,
                    label="violates the margin (its margin)"),
             Line2D([], [], color="0.4", lw=0.8, ls=":", label="cut-off")]
    verdict = "feasible" if tuning.feasible else "NOT feasible (best compromise)"
    title = (f"{before.modes.system.model.name}: tuning {verdict}, modes "
             f"{', '.join(map(str, tuning.targets)) or 'none'} to clear, "
             f"margin {100 * before.separation_margin:g} %")
    _finish_frequency_chart(fig, ax, before, _legend_handles(before, speed_lines=False,
                                                             extra=extra),
                            texts, numbers, title)
    for label in ax.get_xticklabels():
        if int(float(label.get_text() or 0)) in tuning.targets:
            label.set_fontweight("bold")
    return fig


# --------------------------------------------------------------------------- Campbell diagram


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
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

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
    extra: list = []
    if low < high:
        extra.append(Patch(facecolor="0.82", alpha=0.55, label="operating speed range"))
    else:
        extra.append(Line2D([], [], color="0.35", lw=1.0, label="operating speed"))
    extra += [Line2D([], [], color=FAIL, lw=1.3, label="mode violating the margin"),
              Line2D([], [], color=PASS, lw=0.7, label="mode keeping the margin"),
              Line2D([], [], marker="o", ls="none", ms=6, color=FAIL,
                     label="crossing in the operating range (mode: margin)"),
              Line2D([], [], marker="o", ls="none", ms=5.5, markerfacecolor="white",
                     markeredgecolor=FAIL, label="crossing, mode within the margin"),
              Line2D([], [], marker="o", ls="none", ms=3.5, markerfacecolor="none",
                     markeredgecolor="0.55", label="other crossing")]
    fig.legend(handles=_legend_handles(result, speed_lines=True, extra=extra),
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
