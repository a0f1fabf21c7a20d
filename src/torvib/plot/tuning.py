"""The tuning chart: each original mode beside its tuned counterpart, paired by shape."""

from __future__ import annotations

from typing import TYPE_CHECKING

from ._common import FAIL, PASS
from ._resonance_parts import _legend_handles
from .resonance import _bands, _finish_frequency_chart, _frequency_axes, _stars

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from ..tuning import Tuning


MIN_BAND = 2e-3
"""Narrowest band (relative) a mode's bar is drawn for: the distance to a converged estimate
is mostly far below what the chart resolves, and a bar of no length draws as its two caps."""


def _modes(numbers) -> str:
    return f"mode{'s' if len(numbers) > 1 else ''} {', '.join(map(str, numbers))}"


def _title(tuning: Tuning) -> str:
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
    yscale : {"auto", "log", "linear"}

    Returns
    -------
    matplotlib.figure.Figure
        The frequency chart of the original check with the tuned modes offset to the right
        of their originals; chosen modes are marked on the axis, margins labelled (each mode
        a bar from its frequency to its converged estimate: the verdict includes it). The
        title gives the verdict and names every mode the tuned model leaves in a band.
    """
    from matplotlib.lines import Line2D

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
    band = ("mode's band over the parameter ranges and to its converged estimate"
            if before.bands.ranges else "mode's band to its converged estimate")
    handles = _legend_handles(before, speed_lines=False, extra=extra, band_label=band,
                              min_band=MIN_BAND)
    _finish_frequency_chart(fig, ax, before, handles, texts, numbers, _title(tuning))
    for label in ax.get_xticklabels():
        if int(float(label.get_text() or 0)) in tuning.targets:
            label.set_fontweight("bold")
    return fig
