"""The frequency chart (paper's Fig. 4): mode number against frequency, every mode beside
the excitations and their margin bands; and the tuning chart, the same chart before and
after a tuning with each mode beside its tuned counterpart.

The Campbell diagram, the same check over the driver's speed, is :mod:`.campbell`.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ._common import FAIL, KIND_COLORS, PASS, figure, leaders, log_ticks, settle
from ._excitations import (
    BAND_ALPHA,
    MARGIN_ALPHA,
    left_out_text,
    legend_handles,
    margin_text,
    speed_title,
)

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from ..analysis import Resonance
    from ..tuning import Tuning


# ------------------------------------------------------------------------------ axes


def _y_scale(choice: str, low: float, high: float) -> str:
    if choice not in ("auto", "log", "linear"):
        raise ValueError(f"yscale must be 'auto', 'log' or 'linear', not {choice!r}")
    if choice != "auto":
        return choice
    return "log" if high / max(low, 1e-12) > 8.0 else "linear"


def _frequency_axes(result, others, yscale):
    """(figure, axes, every check) with a frequency axis that holds every mode's band."""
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


# ------------------------------------------------------------------------------ painting


def _bands(ax, result) -> None:
    """Every excitation: its line (or band over the speed range) inside its margin band."""
    m = result.separation_margin
    for line in result.excitations:
        color = KIND_COLORS[line.kind]
        ax.axhspan(line.low_hz * (1 - m), line.high_hz * (1 + m), color=color,
                   alpha=MARGIN_ALPHA, lw=0, zorder=0)
        if line.low_hz == line.high_hz:
            ax.axhline(line.high_hz, color=color, lw=1.0, zorder=1)
        else:
            ax.axhspan(line.low_hz, line.high_hz, color=color, alpha=BAND_ALPHA, lw=0,
                       zorder=0)


def _line_names(ax, result) -> list:
    """The excitations' names at the right edge, each remembering its true height."""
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


def _stars(ax, result, *, x_of, marker: str, filled: bool, min_band: float = 0.0,
           every_hit: bool = False) -> list:
    """Modes as markers at x_of(check); violations labelled with their margin (with
    ``every_hit``, also the further excitations whose margin they violate); a mode's band as
    a capped bar where it is wider than ``min_band`` (relative)."""
    texts = []
    for c in result.checks:
        x = x_of(c)
        color = PASS if c.ok else FAIL
        if c.high_hz > c.low_hz * (1 + min_band):  # the mode's band, capped
            ax.plot([x, x], [c.low_hz, c.high_hz], color=color, lw=2.2, alpha=0.6, zorder=4,
                    marker="_", ms=12, markeredgewidth=2.0)
        ax.plot(x, c.frequency_hz, marker, ms=11 if marker == "*" else 7.5,
                markerfacecolor=color if filled else "white", markeredgecolor=color,
                markeredgewidth=1.3, zorder=6 if filled else 7)
        others = result.violated_by(c.mode)[1:] if every_hit and not c.ok else ()
        if others:  # a mode within the margin of more lines says so, beside it (mill: mode 2)
            texts.append(ax.annotate(
                "\n".join(f"{name} {margin_text(margin)}" for name, margin in others),
                (x, c.frequency_hz), xytext=(7, -2), textcoords="offset points", ha="left",
                va="top", fontsize=6.0, color=FAIL, zorder=8,
                bbox={"boxstyle": "square,pad=0.1", "fc": "white", "ec": "none", "alpha": 0.8}))
        if not c.ok:
            texts.append(ax.annotate(margin_text(c.margin), (x, c.high_hz),
                                     xytext=(0, 8), textcoords="offset points", rotation=90,
                                     ha="center", va="bottom", fontsize=6.5, color=FAIL,
                                     zorder=8))
    return texts


def _cut_off(ax, result) -> None:
    ax.axhline(result.max_frequency_hz, color="0.4", lw=0.8, ls=":", zorder=2)


def _finish(fig, ax, result, handles, texts, numbers, title) -> None:
    """Mode-number axis, labels, legend and title; then the labels laid out apart."""
    ax.set_xticks(sorted(set(numbers)))
    ax.set_xlim(min(numbers) - 0.8, max(numbers) + 0.8)
    ax.tick_params(labelsize=7.5)
    note = left_out_text(result)
    ax.set_xlabel("mode" + (f"\n({note})" if note else ""), fontsize=8)
    ax.set_ylabel("frequency [Hz]", fontsize=8)
    fig.legend(handles=handles, loc="outside lower center", ncol=3, fontsize=7,
               frameon=False)
    fig.suptitle(title, fontsize=9.5)
    names = _line_names(ax, result)
    settle(fig, [(names, "updown", ()), (texts, "up", ())])
    leaders(fig, [(t, *t.true_y) for t in names])


# ------------------------------------------------------------------------------ legends


def _star(label: str, color: str):
    from matplotlib.lines import Line2D

    return Line2D([], [], marker="*", ls="none", ms=9, color=color, label=label)


def _circle(label: str):
    from matplotlib.lines import Line2D

    return Line2D([], [], marker="o", ls="none", ms=7, color="0.3", markerfacecolor="white",
                  label=label)


def _cut_off_key():
    from matplotlib.lines import Line2D

    return Line2D([], [], color="0.4", lw=0.8, ls=":", label="cut-off")


def _chart_keys(*, compared: bool) -> list:
    """Legend entries of the modes (original and modified where ``compared``), cut-off."""
    if not compared:
        return [_star("mode keeping the margin", PASS),
                _star("mode violating the margin (its margin)", FAIL), _cut_off_key()]
    return [_star("original", "0.3"), _circle("modified"), _star("mode keeping the margin", PASS),
            _star("violating the margin", FAIL), _cut_off_key()]


def _tuning_keys() -> list:
    """Legend entries of the modes before and after, their verdicts, and the cut-off."""
    from matplotlib.lines import Line2D

    return [_star("before (left of the mode number)", "0.3"),
            _circle("after, paired by shape (right)"),
            Line2D([], [], marker="s", ls="none", ms=6, color=PASS, label="keeps the margin"),
            Line2D([], [], marker="s", ls="none", ms=6, color=FAIL,
                   label="violates the margin (its margin)"),
            _cut_off_key()]


# ------------------------------------------------------------------------------ figures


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
    others = [tuned] if tuned is not None else []
    fig, ax, checks = _frequency_axes(result, others, yscale)
    _bands(ax, result)
    offset = 0.18 if tuned is not None else 0.0
    texts = _stars(ax, result, x_of=lambda c: c.mode - offset, marker="*", filled=True,
                   every_hit=tuned is None)
    if tuned is not None:
        texts += _stars(ax, tuned, x_of=lambda c: c.mode + offset, marker="o", filled=False)
    _cut_off(ax, result)
    m = result.separation_margin
    title = (f"{result.modes.system.model.name}: eigenfrequencies and excitations, "
             f"{speed_title(result)}, margin {100 * m:g} %")
    handles = legend_handles(result, speed_lines=False,
                             extra=_chart_keys(compared=tuned is not None))
    _finish(fig, ax, result, handles, texts, [c.mode for c in checks] or [1], title)
    return fig


MIN_BAND = 2e-3
"""A mode's band narrower than this (relative) is drawn as its marker alone."""


def _modes(numbers) -> str:
    return f"mode{'s' if len(numbers) > 1 else ''} {', '.join(map(str, numbers))}"


def _tuning_title(tuning: Tuning) -> str:
    """The verdict as the text says it, and every mode the tuned model leaves in a band."""
    before = tuning.before
    verdict = "feasible" if tuning.feasible else "NOT feasible (best compromise)"
    title = (f"{before.modes.system.model.name}: tuning {verdict}, modes "
             f"{', '.join(map(str, tuning.targets)) or 'none'} to clear, "
             f"margin {100 * before.separation_margin:g} %")
    left = tuning.still_violating
    others = [n for n in left if n not in tuning.targets]
    uncleared = [n for n in left if n in tuning.targets]
    notes = []
    if uncleared:
        notes.append(f"{_modes(uncleared)} not cleared")
    if others:
        notes.append(f"{_modes(others)} still violate{'s' if len(others) == 1 else ''} "
                     f"(not chosen)")
    if tuning.new_violations:
        notes.append(f"new violations: tuned {_modes(tuning.new_violations)}")
    return title + ("\n" + "; ".join(notes) if notes else "")


def tuning_chart(tuning: Tuning, *, yscale: str = "auto") -> Figure:
    """Before and after a tuning, side by side: each original mode (star, left) beside its
    tuned counterpart paired by shape (circle, right), joined by a thin line.

    Parameters
    ----------
    tuning : torvib.Tuning
        A tuning result (:func:`torvib.tune`): its checks before and after, and the pairing
        of the tuned modes to the original ones by shape.
    yscale : {"auto", "log", "linear"}
        Frequency axis; "auto" takes a log axis where the content spans more than a factor 8.

    Returns
    -------
    matplotlib.figure.Figure
        The frequency chart [Hz] of the original check with the tuned modes offset to the
        right of their originals; chosen modes are marked (bold) on the axis, margins
        labelled (each mode a bar from its frequency to its converged estimate: the verdict
        includes it). The title gives the verdict and names every mode the tuned model leaves
        in a band.
    """
    before, after = tuning.before, tuning.after
    fig, ax, _ = _frequency_axes(before, [after], yscale)
    _bands(ax, before)
    original_of = {int(j) + 1: i + 1 for i, j in enumerate(tuning.pairing)}
    offset = 0.2
    texts = _stars(ax, before, x_of=lambda c: c.mode - offset, marker="*", filled=True,
                   min_band=MIN_BAND)
    shown = [c for c in after.checks if c.mode in original_of]
    paired = type(after)(**{**after.__dict__, "checks": tuple(shown)})
    texts += _stars(ax, paired, x_of=lambda c: original_of[c.mode] + offset, marker="o",
                    filled=False, min_band=MIN_BAND)
    for c in before.checks:
        a = tuning.after_of(c.mode)
        if a is not None:
            ax.plot([c.mode - offset, c.mode + offset], [c.frequency_hz, a.frequency_hz],
                    color="0.55", lw=0.7, zorder=5)
    _cut_off(ax, before)
    band = ("mode's band over the parameter ranges and to its converged estimate"
            if before.bands.ranges else "mode's band to its converged estimate")
    handles = legend_handles(before, speed_lines=False, extra=_tuning_keys(), band_label=band,
                             min_band=MIN_BAND)
    _finish(fig, ax, before, handles, texts, [c.mode for c in before.checks] or [1],
            _tuning_title(tuning))
    for label in ax.get_xticklabels():
        if int(float(label.get_text() or 0)) in tuning.targets:
            label.set_fontweight("bold")
    return fig
