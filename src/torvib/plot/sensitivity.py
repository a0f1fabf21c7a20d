"""Relative sensitivities of eigenfrequencies as bar charts (the paper's Fig. 5 and 6)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from ._common import figure, page_title, settle

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from ..sensitivities import Sensitivity

_RAISE = "#1f77b4"
_LOWER = "#ff7f0e"
PER_PAGE = 4
"""Mode panels on one page by default."""


def _default_numbers(result) -> list[int]:
    flexible = [int(n) for i, n in enumerate(result.numbers) if not result.rigid[i]]
    return flexible or [int(n) for n in result.numbers]


def _bar_panel(ax, result, number: int, count: int, limit: float | None) -> list:
    row = result.row(number)
    title = f"mode {number}: {result.frequencies_hz[row]:.2f} Hz"
    cluster = result.cluster_of(number)
    if cluster is not None:
        title += " (cluster " + "-".join(str(n) for n in cluster.numbers) + ")"
    if result.rigid[row]:
        ax.set_title(f"mode {number}: rigid-body mode", fontsize=8.5, loc="left")
        ax.text(0.5, 0.5, "all sensitivities are 0 (f = 0 for any parameter)",
                transform=ax.transAxes, ha="center", va="center", fontsize=7.5)
        ax.set_xticks([])
        ax.set_yticks([])
        return []
    order = result.ranked(number, top=count)[::-1]
    values = result.relative[row, order]
    y = np.arange(len(order))
    ax.barh(y, values, color=[_RAISE if v >= 0 else _LOWER for v in values], height=0.7)
    ax.set_yticks(y, [result.names[j] for j in order], fontsize=7)
    ax.axvline(0.0, color="0.4", lw=0.6)
    biggest = float(np.max(np.abs(values))) if len(values) else 1.0
    reach = limit if limit is not None else biggest
    reach = reach or 1.0
    # Room either side for the value labels.
    ax.set_xlim(-1.35 * reach if np.any(values < 0) or limit else -0.05 * reach,
                1.35 * reach if np.any(values > 0) or limit else 0.05 * reach)
    texts = []
    for yi, v in zip(y, values, strict=True):
        texts.append(ax.text(v + (0.02 * reach if v >= 0 else -0.02 * reach), yi, f"{v:+.3f}",
                             va="center", ha="left" if v >= 0 else "right", fontsize=6.5))
    left = len(result.parameters) - len(order)
    if left:
        title += f"   largest {len(order)} of {len(result.parameters)} parameters"
    ax.set_title(title, fontsize=8.5, loc="left")
    ax.tick_params(axis="x", labelsize=7)
    ax.set_ylim(-0.6, len(order) - 0.4)
    return texts


def sensitivity_bars(result: Sensitivity, *, numbers: Sequence[int] | None = None,
                     top: int = 10, max_panels: int = 6,
                     shared_scale: bool = False, scale: float | None = None,
                     page: tuple[int, int] | None = None) -> Figure:
    """Relative sensitivities S = (p/f) df/dp of each mode, largest |S| first.

    Parameters
    ----------
    result : torvib.Sensitivity
    numbers : sequence of int, optional
        1-based mode numbers, all drawn; default the flexible modes of the result, at most
        ``max_panels`` (the title then names the modes left for further pages, see
        :func:`sensitivity_pages`).
    top
        Bars per panel (the title says when parameters were left out).
    shared_scale
        One S axis for every panel (compare modes), else each panel its own.
    scale : float, optional
        With ``shared_scale``: the axis reaches +/- 1.35 scale (default the largest |S|
        drawn).

    Returns
    -------
    matplotlib.figure.Figure
        One panel a mode: horizontal bars with their values, blue where increasing the
        parameter raises the frequency (S > 0), orange where it lowers it; the title flags a
        mode in a cluster; a rigid-body mode gets a panel that says its sensitivities are 0.
    """
    from matplotlib.patches import Patch

    all_numbers = _default_numbers(result) if numbers is None else [int(n) for n in numbers]
    if not all_numbers:
        raise ValueError("no mode to draw")
    drawn = all_numbers[:max_panels] if numbers is None else all_numbers
    rest = all_numbers[len(drawn):]
    count = min(top, len(result.parameters))
    limit = None
    if shared_scale:
        rows = [result.row(n) for n in drawn]
        limit = scale if scale is not None else float(np.max(np.abs(result.relative[rows])))
    heights = [0.55 + 0.2 * count for _ in drawn]
    fig = figure(8.5, sum(heights) + 1.1)
    grid = fig.add_gridspec(len(drawn), 1, height_ratios=heights)
    texts = []
    axes: list = []
    for k, number in enumerate(drawn):
        ax = fig.add_subplot(grid[k, 0], sharex=axes[0] if (shared_scale and axes) else None)
        ax.set_label(f"sensitivity panel {number}")
        texts += _bar_panel(ax, result, number, count, limit)
        axes.append(ax)
    axes[-1].set_xlabel("relative sensitivity S = (p / f) df/dp", fontsize=8)
    fig.legend(handles=[Patch(color=_RAISE, label="S > 0: increasing p raises f"),
                        Patch(color=_LOWER, label="S < 0: increasing p lowers f")],
               loc="outside lower center", ncol=2, fontsize=7, frameon=False)
    fig.suptitle(page_title(f"{result.modes.system.model.name}: sensitivities ({result.method})",
                            page, rest), fontsize=9.5)
    settle(fig, [(texts, "updown", ())])
    return fig


def sensitivity_pages(result: Sensitivity, *, numbers: Sequence[int] | None = None,
                      top: int = 10, per_page: int = PER_PAGE,
                      shared_scale: bool = False) -> tuple[Figure, ...]:
    """Every requested mode's sensitivity chart, ``per_page`` panels a figure.

    ``shared_scale`` shares one S axis over all pages. Returns a tuple of figures whose
    panels together are exactly the requested modes.
    """
    if per_page < 1:
        raise ValueError(f"per_page must be 1 or more, not {per_page}")
    numbers = _default_numbers(result) if numbers is None else [int(n) for n in numbers]
    chunks = [numbers[k:k + per_page] for k in range(0, len(numbers), per_page)]
    rows = [result.row(n) for n in numbers]
    scale = float(np.max(np.abs(result.relative[rows]))) if shared_scale else None
    return tuple(sensitivity_bars(result, numbers=chunk, top=top, shared_scale=shared_scale,
                                  scale=scale, page=(i + 1, len(chunks)))
                 for i, chunk in enumerate(chunks))
