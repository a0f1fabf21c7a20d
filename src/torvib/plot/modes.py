"""Mode shapes along the power path, as a torsional report draws them."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from ..model._refs import ElementRef
from ._common import figure, page_title, settle, spread
from ._train import marks, power_path, referred, shape_nodes

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from ..analysis import Modes
    from ..fe import Kinematics

PANEL_HEIGHT_IN = 1.45
"""Height of one mode panel [in]."""

PER_PAGE = 6
"""Mode panels on one page (figure) by default."""

_BRANCH_COLORS = ["#1f3b73", "#d95f02", "#1b9e77", "#7570b3", "#e7298a", "#66a61e",
                  "#a6761d", "#666666"]


def _default_numbers(modes) -> list[int]:
    flexible = [i + 1 for i in range(len(modes.eigenvalues)) if not modes.rigid[i]]
    return flexible or [int(n) for n in modes.numbers]


def _check_numbers(modes, numbers) -> list[int]:
    numbers = [int(n) for n in numbers]
    bad = [n for n in numbers if not 1 <= n <= len(modes.eigenvalues)]
    if bad:
        raise ValueError(f"mode numbers {bad} do not exist: modes 1..{len(modes.eigenvalues)} "
                         "were computed")
    if not numbers:
        raise ValueError("no mode to draw")
    return numbers


def _element_span(system, train, name: str) -> tuple[float, float] | None:
    """Axis stretch [m] of an element (shaft section, spring or mesh) for shading."""
    x = train.x_of()
    model = system.model
    ref = ElementRef.parse(name)
    if ref.section is not None:
        first = system.nodes.shaft_offsets[ref.name]
        sections = model.shafts[ref.name].sections
        start = first + sum(s.elements for s in sections[: ref.section])
        stop = start + sections[ref.section].elements
        return float(min(x[start], x[stop])), float(max(x[start], x[stop]))
    for link in train.links:
        if link.name == name:
            if link.b is None:
                return float(x[link.a]) - 0.4 * train.gap, float(x[link.a]) + 0.4 * train.gap
            lo, hi = sorted((float(x[link.a]), float(x[link.b])))
            if hi - lo < 0.2 * train.gap:
                lo, hi = lo - 0.2 * train.gap, hi + 0.2 * train.gap
            return lo, hi
    return None


def _title(modes, number: int) -> str:
    i = number - 1
    if modes.rigid[i]:
        return f"mode {number}: rigid-body rotation (0 Hz)"
    strain = modes.dominant(number, energy="strain", count=1)
    kinetic = modes.dominant(number, energy="kinetic", count=1)
    text = f"mode {number}: {modes.frequencies_hz[i]:.2f} Hz"
    if strain:
        text += f"   strain energy: {strain[0][0]} {100 * strain[0][1]:.0f} %"
    if kinetic:
        text += f"   kinetic energy: {kinetic[0][0]} {100 * kinetic[0][1]:.0f} %"
    return text


def _panel(ax, modes, train, number: int, ratio, colors) -> None:
    system = modes.system
    shape = modes.shapes[:, number - 1]
    y_ref = referred(shape, ratio) if ratio is not None else shape
    y = y_ref / (np.max(np.abs(y_ref)) or 1.0)
    x = train.x_of()
    if not modes.rigid[number - 1]:
        dominant = modes.dominant(number, energy="strain", count=1)
        span = _element_span(system, train, dominant[0][0]) if dominant else None
        if span is not None:
            ax.axvspan(*span, color="#f2c14e", alpha=0.45, lw=0, zorder=0)
    for link in train.links:
        if link.b is not None:
            ax.plot([x[link.a], x[link.b]], [y[link.a], y[link.b]], ls=(0, (2, 2)), lw=0.8,
                    color="0.45", zorder=2)
    for part in train.parts:
        color = colors[part.branch % len(colors)]
        order = np.argsort(part.x)
        # Branches of a power split share a stretch of the axis: thinner lines on top of
        # the main path's, so that both stay visible where their shapes coincide.
        lw, ms = (2.4, 2.6) if part.branch == 0 else (1.1, 2.0)
        if part.kind == "shaft":
            ax.plot(part.x[order], y[part.dofs][order], "-", lw=lw, color=color,
                    zorder=3 + part.branch)
            ax.plot(part.x[order], y[part.dofs][order], "o", ms=ms, color=color,
                    zorder=3 + part.branch)
        else:
            ax.plot(part.x, y[part.dofs], "s", ms=5.5, color=color, zorder=4)
    # Raw angles change sign across an external mesh without a node: meshes count only
    # on referred angles.
    zeros = shape_nodes(train, y, meshes=ratio is not None)
    ax.plot(zeros, np.zeros(len(zeros)), "o", ms=5, markerfacecolor="white",
            markeredgecolor="black", zorder=5)
    ax.axhline(0.0, color="0.55", lw=0.6, zorder=1)
    ax.set_ylim(-1.3, 1.3)
    ax.set_yticks([-1, 0, 1])
    ax.tick_params(labelsize=7, labelbottom=False)
    ax.set_title(_title(modes, number), fontsize=8, loc="left", pad=3)


def _label_strip(ax, train, system, width_in: float) -> list:
    """Names of stations, disks, springs and meshes, spread so that none overlap."""
    items = marks(train, system)
    ax.set_ylim(0, 1)
    ax.axis("off")
    if not items:
        return []
    span = max(train.length, 1e-9)
    gap = 0.125 / width_in * 1.25 * span  # one rotated 7 pt label per ~0.12 in
    where = spread(np.array([m[0] for m in items]), gap)
    kind_color = {"station": "0.25", "disk": "#1f3b73", "spring": "#2a7f62", "mesh": "#a33",
                  "internal mesh": "#a33"}
    texts = []
    for (x_true, name, kind), x_text in zip(items, where, strict=True):
        ax.plot([x_true, x_true, x_text], [1.0, 0.93, 0.82], lw=0.5, color="0.6",
                clip_on=False)
        suffix = {"mesh": " (mesh)", "internal mesh": " (internal mesh)",
                  "spring": " (spring)"}.get(kind, "")
        texts.append(ax.text(x_text, 0.80, name + suffix, rotation=90, ha="center", va="top",
                             fontsize=6.5, color=kind_color[kind]))
    return texts


def mode_shapes(modes: Modes, *, numbers: Sequence[int] | None = None,
                speeds: Kinematics | None = None, max_panels: int = 12,
                page: tuple[int, int] | None = None) -> Figure:
    """Mode shapes along the power path from the driver, one panel a mode.

    Parameters
    ----------
    modes : torvib.Modes
    numbers : sequence of int, optional
        1-based mode numbers, all drawn; default the flexible modes, at most
        ``max_panels`` (the figure then says which it left for further pages, see
        :func:`mode_shape_pages`).
    speeds : torvib.Kinematics, optional
        The train's speeds: angles are then referred to the driver's speed,
        phi_ref = phi_i n_ref / n_i, so that a geared train reads as one line (raw angles
        without).
    page : (int, int), optional
        (this page, pages) for the title.

    Returns
    -------
    matplotlib.figure.Figure
        x: the axial position [m] along each shaft, shafts in the order of the power path
        from the driver and branches of a power split stacked over one stretch; y: the
        angle scaled to a peak of 1. Open circles mark the nodes of the shape (on the
        referred angles), the shaded stretch the element with the largest share of strain
        energy (named with its share in the title, with the largest kinetic share); dashed
        segments join the ends of each spring and mesh. A strip below names every station,
        disk, spring and mesh.
    """
    system = modes.system
    all_numbers = _default_numbers(modes) if numbers is None else _check_numbers(modes, numbers)
    drawn = all_numbers[:max_panels] if numbers is None else all_numbers
    left = all_numbers[len(drawn):]
    train = power_path(system)
    ratio = None if speeds is None else np.asarray(speeds.ratio, dtype=float)
    width_in = 10.0
    strip_in = 1.5
    fig = figure(width_in, PANEL_HEIGHT_IN * len(drawn) + strip_in + 1.0)
    grid = fig.add_gridspec(len(drawn) + 1, 1,
                            height_ratios=[PANEL_HEIGHT_IN] * len(drawn) + [strip_in])
    axes: list = []
    for k, number in enumerate(drawn):
        ax = fig.add_subplot(grid[k, 0], sharex=axes[0] if axes else None)
        ax.set_label(f"mode panel {number}")
        _panel(ax, modes, train, number, ratio, _BRANCH_COLORS)
        axes.append(ax)
    strip = fig.add_subplot(grid[len(drawn), 0], sharex=axes[0])
    strip.set_label("names")
    pad = 0.03 * train.length + 1e-9
    axes[0].set_xlim(-pad, train.length + pad)
    axes[-1].tick_params(labelbottom=True)
    axes[-1].set_xlabel("position along the power path [m]", fontsize=7.5)
    texts = _label_strip(strip, train, system, width_in)
    _legend(fig, train)
    what = ("angle referred to the driver's speed, phi n_ref / n_i" if ratio is not None
            else "raw angle (not referred to one speed)")
    fig.supylabel(f"{what}, peak 1", fontsize=7.5)
    fig.suptitle(page_title(f"{system.model.name}: mode shapes", page, left), fontsize=9.5)
    settle(fig, [(texts, "right", ())])
    return fig


def _legend(fig, train) -> None:
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    handles: list = []
    branches = sorted({p.branch for p in train.parts})
    for b in branches:
        members = [p.name for p in train.parts if p.branch == b]
        first = next(p for p in train.parts if p.branch == b)
        color = _BRANCH_COLORS[b % len(_BRANCH_COLORS)]
        if b == 0:
            label = f"from the driver ({train.start})"
        elif not first.reached:
            label = f"not driven: {', '.join(members[:2])}"
        else:
            label = f"branch via {first.via}: {', '.join(members[:2])}"
            if len(members) > 2:
                label += ", ..."
        handles.append(Line2D([], [], color=color, marker="o", ms=3,
                              lw=2.4 if b == 0 else 1.1, label=label))
    handles.append(Line2D([], [], color="0.45", ls=(0, (2, 2)), lw=0.8,
                          label="spring or mesh (its two ends)"))
    handles.append(Line2D([], [], color="black", marker="s", ls="none", ms=5,
                          markerfacecolor="0.5", label="rigid body"))
    handles.append(Line2D([], [], color="black", marker="o", ls="none", ms=5,
                          markerfacecolor="white", label="node of the shape"))
    handles.append(Patch(color="#f2c14e", alpha=0.45,
                         label="element with the largest strain energy"))
    fig.legend(handles=handles, loc="outside lower center", ncol=3, fontsize=7,
               frameon=False)


def mode_shape_pages(modes: Modes, *, numbers: Sequence[int] | None = None,
                     speeds: Kinematics | None = None,
                     per_page: int = PER_PAGE) -> tuple[Figure, ...]:
    """Every requested mode shape, ``per_page`` panels a figure.

    Parameters are those of :func:`mode_shapes`; ``numbers`` defaults to every flexible
    mode computed (the rigid-body modes of a free train where there are none).

    Returns
    -------
    tuple of matplotlib.figure.Figure
        As many pages as the modes need; ``sum(panels) == len(numbers)``.
    """
    if per_page < 1:
        raise ValueError(f"per_page must be 1 or more, not {per_page}")
    numbers = _default_numbers(modes) if numbers is None else _check_numbers(modes, numbers)
    chunks = [numbers[k:k + per_page] for k in range(0, len(numbers), per_page)]
    return tuple(mode_shapes(modes, numbers=chunk, speeds=speeds, page=(i + 1, len(chunks)))
                 for i, chunk in enumerate(chunks))
