"""The frequency chart (paper's Fig. 4): eigenfrequencies against the excitations with their
margin bands; the tuning chart (:mod:`.tuning`) and the Campbell diagram (:mod:`.campbell`)
have modules of their own."""

from __future__ import annotations

from typing import TYPE_CHECKING

import numpy as np

from ._common import FAIL, KIND_COLORS, PASS, figure, leaders, log_ticks, settle
from ._resonance_parts import (
    _BAND_ALPHA,
    _MARGIN_ALPHA,
    _left_out_text,
    _legend_handles,
    _margin_text,
    _speed_title,
)

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from ..analysis import Resonance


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
                "\n".join(f"{name} {_margin_text(margin)}" for name, margin in others),
                (x, c.frequency_hz), xytext=(7, -2), textcoords="offset points", ha="left",
                va="top", fontsize=6.0, color=FAIL, zorder=8,
                bbox={"boxstyle": "square,pad=0.1", "fc": "white", "ec": "none", "alpha": 0.8}))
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
    texts = _stars(ax, result, x_of=lambda c: c.mode - offset, marker="*", filled=True,
                   every_hit=tuned is None)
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
