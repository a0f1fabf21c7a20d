"""What the resonance figures share: their titles and notes, the margin as text, and the
legend of excitation kinds, margin bands and parameter-range bands.

The frequency chart and the tuning chart (:mod:`.resonance`) and the Campbell diagram
(:mod:`.campbell`) draw the same excitations with the same colours and shading; these
helpers keep their words and legends one.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from ._common import KIND_COLORS, KIND_LABELS

if TYPE_CHECKING:
    from ..analysis import Resonance

#: Shading of a margin band [f (1 - m), f (1 + m)] and of an excitation's band over the
#: speed range.
MARGIN_ALPHA = 0.10
BAND_ALPHA = 0.30


def speed_title(result: Resonance) -> str:
    """The driver and its speed (or speed range) for a figure's title."""
    low, high = result.excitations.speed_range_rpm
    speed = f"{low:g} rpm" if low == high else f"{low:g}..{high:g} rpm"
    return f"{result.excitations.driver} at {speed}"


def left_out_text(result: Resonance) -> str:
    """A note of the modes the check left out (above the cut-off, rigid-body), or ''."""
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


def margin_text(margin: float) -> str:
    """A separation margin as a label: 'inside' a band, else a signed percentage."""
    return "inside" if margin == 0 else f"{100 * margin:+.1f} %"


def legend_handles(result: Resonance, *, speed_lines: bool, extra: Sequence[Any] = (),
                   band_label: str = "mode's band over the parameter ranges",
                   min_band: float = 0.0) -> list[Any]:
    """Legend entries for the excitation kinds drawn, their bands, and ``extra``.

    A mode's band (``band_label``) is explained where some mode's band is wider than
    ``min_band`` (relative), as the figure draws it.

    ``speed_lines``: the figure draws excitations over the speed (Campbell diagram), where
    fixed frequencies are dashed and a mode's parameter band is a shaded stripe; else
    (frequency chart) excitations are lines or bands over the speed range and a mode's
    parameter band is a capped bar.
    """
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
        handles.append(Patch(facecolor="0.5", alpha=MARGIN_ALPHA + 0.08,
                             label=f"margin band (+/- {100 * m:g} %, coloured by kind)"))
    if not result.excitations.fixed_speed and not speed_lines:
        handles.append(Patch(facecolor="0.5", alpha=BAND_ALPHA,
                             label="excitation over the speed range"))
    if any(c.high_hz > c.low_hz * (1 + min_band) for c in result.checks):
        handles.append(Patch(facecolor="0.3", alpha=0.22, label=band_label) if speed_lines
                       else Line2D([], [], color="0.3", lw=2.2, marker="_", ms=12,
                                   markeredgewidth=2.0, alpha=0.6, label=band_label))
    handles.extend(extra)
    return handles
