"""Shared plotting helpers: lazy pyplot, label placement without overlap, tick formats."""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np

#: Colours of the excitation kinds and of the verdicts, shared by every figure.
KIND_COLORS = {"mesh": "#1f77b4", "running": "#2ca02c", "order": "#9467bd",
               "frequency": "#ff7f0e", "electrical": "#8c564b"}
KIND_LABELS = {"mesh": "gear-mesh frequency and harmonics", "running": "running-speed order",
               "order": "order of a part's speed", "frequency": "fixed frequency (line)",
               "electrical": "electrical: 1x and 2x line frequency"}
FAIL = "#d62728"
PASS = "#1f3b73"


def pyplot() -> Any:
    """matplotlib.pyplot, imported on first use only."""
    import matplotlib.pyplot as plt

    return plt


def figure(width_in: float, height_in: float) -> Any:
    """A new figure with constrained layout (titles, labels and legends kept inside)."""
    plt = pyplot()
    return plt.figure(figsize=(width_in, height_in), layout="constrained")


def spread(values: np.ndarray, gap: float) -> np.ndarray:
    """Label positions at least ``gap`` apart, each cluster centred on its values."""
    values = np.asarray(values, dtype=float)
    if values.size == 0:
        return values
    order = np.argsort(values)
    clusters: list[list[float]] = []  # [sum of values, count, first position]
    for x in values[order]:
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


def _overlap(a, b, pad: float) -> bool:
    return (a.x0 < b.x1 + pad and b.x0 < a.x1 + pad and a.y0 < b.y1 + pad
            and b.y0 < a.y1 + pad)


def declutter(fig: Any, texts: Iterable[Any], *, obstacles: Iterable[Any] = (),
              direction: str = "up", pad: float = 1.5, max_steps: int = 60) -> bool:
    """Move texts (in display space, along ``direction``) until no two overlap.

    Texts are taken in their order; each keeps its place when it is free, else it steps by a
    fraction of its own height in ``direction`` ("up", "down", "left", "right", or "updown":
    alternately above and below) until it clears every text placed before it and every
    bounding box in ``obstacles``. Positions are moved through an offset so that a text
    given in data coordinates stays attached to its axes. Returns whether any text moved.
    """
    import matplotlib.transforms as mtransforms

    renderer = fig.canvas.get_renderer()
    placed = list(obstacles)
    moved = False
    for text in texts:
        if not text.get_visible() or not text.get_text():
            continue
        box = text.get_window_extent(renderer)
        step = 0.35 * (box.height if direction in ("up", "down", "updown") else box.width)
        moves = [(0.0, 0.0)]
        for k in range(1, max_steps + 1):
            d = k * step
            if direction == "up":
                moves.append((0.0, d))
            elif direction == "down":
                moves.append((0.0, -d))
            elif direction == "right":
                moves.append((d, 0.0))
            elif direction == "left":
                moves.append((-d, 0.0))
            else:
                moves += [(0.0, d), (0.0, -d)]
        for dx, dy in moves:
            trial = box.translated(dx, dy)
            if not any(_overlap(trial, other, pad) for other in placed):
                break
        if dx or dy:
            moved = True
            shift = mtransforms.ScaledTranslation(dx / fig.dpi, dy / fig.dpi,
                                                  fig.dpi_scale_trans)
            text.set_transform(text.get_transform() + shift)
        placed.append(box.translated(dx, dy))
    return moved


def log_ticks(axis: Any) -> None:
    """Plain-number tick labels at 1, 2, 5 x 10^k on a log axis (no 10^k notation)."""
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

    axis.set_major_locator(LogLocator(base=10, subs=(1.0, 2.0, 5.0)))
    axis.set_major_formatter(FuncFormatter(lambda v, _: f"{v:g}"))
    axis.set_minor_formatter(NullFormatter())


def svg_text(fig: Any, *, salt: str) -> str:
    """The figure as an SVG element for inline HTML (no XML prologue, ids unique by salt)."""
    import io

    import matplotlib

    buffer = io.StringIO()
    with matplotlib.rc_context({"svg.hashsalt": salt, "svg.fonttype": "path"}):
        # The layout is settled (everything inside the figure): no tight box, one draw less.
        fig.savefig(buffer, format="svg", metadata={"Date": None})
    text = buffer.getvalue()
    return text[text.index("<svg"):]


def page_title(title: str, page: tuple[int, int] | None, rest: Sequence[int]) -> str:
    """A paged figure's title: ``title, page i of n (modes a..b on further pages)``."""
    if page is not None and page[1] > 1:
        title += f", page {page[0]} of {page[1]}"
    if rest:
        title += f" (modes {rest[0]}..{rest[-1]} on further pages)"
    return title


def close(fig: Any) -> None:
    """Release a figure drawn for a file (pyplot keeps a reference otherwise)."""
    pyplot().close(fig)


def settle(fig: Any, groups: Sequence[tuple[Sequence[Any], str, Sequence[Any]]]) -> None:
    """Lay the figure out, move overlapping texts apart, and freeze the layout.

    ``groups`` is a list of ``(texts, direction, obstacle_texts)``: each group's texts are
    moved (see :func:`declutter`) clear of each other and of the obstacle texts. Where a
    text moved, the layout runs again (it makes room for moved texts) and the texts are
    checked once more; then the layout engine is switched off so that saving does not move
    anything again.
    """
    for _ in range(2):
        fig.canvas.draw()
        renderer = fig.canvas.get_renderer()
        moved = False
        for texts, direction, obstacles in groups:
            boxes = [t.get_window_extent(renderer) for t in obstacles if t.get_visible()]
            moved |= declutter(fig, texts, direction=direction, obstacles=boxes)
        if not moved:
            break
    else:
        fig.canvas.draw()
    fig.set_layout_engine("none")


def leaders(fig: Any, items: Iterable[tuple[Any, Any, float]], *,
            min_px: float = 2.0) -> None:
    """Short leader lines from the right edge of an axes, at each label's true height, to the
    label where decluttering moved it; ``items`` are (text, axes, y in data units)."""
    from matplotlib.lines import Line2D

    renderer = fig.canvas.get_renderer()
    to_figure = fig.transFigure.inverted()
    for text, ax, y in items:
        edge = ax.get_yaxis_transform().transform((1.0, y))
        box = text.get_window_extent(renderer)
        middle = 0.5 * (box.y0 + box.y1)
        if abs(middle - edge[1]) < min_px:
            continue
        start = to_figure.transform((edge[0] + 1.0, edge[1]))
        end = to_figure.transform((box.x0 - 0.5, middle))
        fig.add_artist(Line2D([start[0], end[0]], [start[1], end[1]], lw=0.5,
                              color=text.get_color(), transform=fig.transFigure))
