"""Geometry checks of a matplotlib figure: texts that overlap, artists outside the figure.

Bounding boxes come from matplotlib's own renderer (``get_window_extent``), so a check
measures what is drawn, not the file size.
"""

from __future__ import annotations


def _axis_texts(axis):
    ticks = axis._update_ticks()  # the ticks drawn (inside the view interval)
    out = []
    for tick in ticks:
        for label in (tick.label1, tick.label2):
            if label.get_visible() and label.get_text():
                out.append(label)
    if axis.label.get_visible() and axis.label.get_text():
        out.append(axis.label)
    return out


def drawn_texts(fig) -> list:
    """Every visible, non-empty text the figure draws."""
    import matplotlib.text as mtext

    texts = []
    for ax in fig.axes:
        if not ax.get_visible():
            continue
        if ax.axison:
            texts += _axis_texts(ax.xaxis) + _axis_texts(ax.yaxis)
        texts += [t for t in (ax.title, ax._left_title, ax._right_title)
                  if t.get_visible() and t.get_text()]
        texts += [t for t in ax.texts if t.get_visible() and t.get_text()]
        legend = ax.get_legend()
        if legend is not None:
            texts += [t for t in legend.get_texts() if t.get_text()]
    for legend in fig.legends:
        texts += [t for t in legend.get_texts() if t.get_text()]
    texts += [t for t in fig.texts if isinstance(t, mtext.Text) and t.get_visible()
              and t.get_text()]
    for attr in ("_suptitle", "_supxlabel", "_supylabel"):
        t = getattr(fig, attr, None)
        if t is not None and t.get_visible() and t.get_text():
            texts.append(t)
    unique = {id(t): t for t in texts}  # suptitles are also among fig.texts
    return list(unique.values())


def overlaps(fig, *, tolerance_px: float = 0.5, draw: bool = True) -> list[tuple[str, str]]:
    """Pairs of drawn texts whose bounding boxes overlap (by more than the tolerance)."""
    if draw:
        fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    boxes = [(t.get_text(), t.get_window_extent(renderer)) for t in drawn_texts(fig)]
    bad = []
    for i, (a, box_a) in enumerate(boxes):
        for b, box_b in boxes[i + 1:]:
            if (min(box_a.x1, box_b.x1) - max(box_a.x0, box_b.x0) > tolerance_px
                    and min(box_a.y1, box_b.y1) - max(box_a.y0, box_b.y0) > tolerance_px):
                bad.append((a, b))
    return bad


def outside(fig, *, tolerance_px: float = 1.0, draw: bool = True) -> list[str]:
    """Texts, axes and legends that reach beyond the figure's edges."""
    if draw:
        fig.canvas.draw()
    renderer = fig.canvas.get_renderer()
    frame = fig.bbox
    items = [(t.get_text(), t.get_window_extent(renderer)) for t in drawn_texts(fig)]
    items += [(ax.get_label() or "axes", ax.get_tightbbox(renderer)) for ax in fig.axes
              if ax.get_visible()]
    items += [("legend", leg.get_window_extent(renderer)) for leg in fig.legends]
    bad = []
    for name, box in items:
        if box is None:
            continue
        if (box.x0 < frame.x0 - tolerance_px or box.y0 < frame.y0 - tolerance_px
                or box.x1 > frame.x1 + tolerance_px or box.y1 > frame.y1 + tolerance_px):
            bad.append(name)
    return bad


def assert_clean(fig) -> None:
    """No two texts overlap, and everything lies inside the figure."""
    bad = overlaps(fig)
    assert not bad, f"overlapping texts: {bad}"
    beyond = outside(fig, draw=False)
    assert not beyond, f"beyond the figure: {beyond}"
