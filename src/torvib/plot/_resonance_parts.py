"""What the resonance figures share: margin-band shading, titles, the legend of the lines.

Used by the frequency chart (:mod:`.resonance`), the tuning chart (:mod:`.tuning`) and the
Campbell diagram (:mod:`.campbell`).
"""

from __future__ import annotations

from ._common import KIND_COLORS, KIND_LABELS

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


def _legend_handles(result, *, speed_lines: bool, extra=(),
                    band_label: str = "mode's band over the parameter ranges",
                    min_band: float = 0.0):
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
    if any(c.high_hz > c.low_hz * (1 + min_band) for c in result.checks):
        handles.append(Patch(facecolor="0.3", alpha=0.22, label=band_label) if speed_lines
                       else Line2D([], [], color="0.3", lw=2.2, marker="_", ms=12,
                                   markeredgewidth=2.0, alpha=0.6, label=band_label))
    handles.extend(extra)
    return handles
