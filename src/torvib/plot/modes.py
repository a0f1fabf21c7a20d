"""Mode shapes along the shafts."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from ._common import pyplot

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from ..analysis import Modes


def _layout(system):
    """Horizontal slots: each shaft spans its length, each rigid body a narrow slot."""
    lengths = [float(p[-1]) for p in system.positions.values()]
    slot = 0.15 * (max(lengths) if lengths else 1.0)
    gap = 0.5 * slot
    x = 0.0
    placed = []
    for name, pos in system.positions.items():
        first = system.nodes.shaft_offsets[name]
        dofs = np.arange(first, first + len(pos))
        placed.append((name, x + pos, dofs, True))
        x += float(pos[-1]) + gap
    for i, label in enumerate(system.dof_labels):
        if "." not in label:
            placed.append((label, np.array([x + 0.5 * slot]), np.array([i]), False))
            x += slot + gap
    return placed


def mode_shapes(modes: Modes, *, numbers: Sequence[int] | None = None,
                max_panels: int = 12) -> Figure:
    """Mode shapes along each shaft, one panel a mode.

    Parameters
    ----------
    modes : torvib.Modes
    numbers : sequence of int, optional
        1-based mode numbers; default the first ``max_panels`` flexible modes.

    Returns
    -------
    matplotlib.figure.Figure
        Each shaft is drawn over its axial length, each rigid body as a marker beside;
        shapes are scaled to a peak of 1.
    """
    plt = pyplot()
    if numbers is None:
        flexible = [i + 1 for i in range(len(modes.eigenvalues)) if not modes.rigid[i]]
        numbers = (flexible or list(modes.numbers))[:max_panels]
    placed = _layout(modes.system)
    columns = 2 if len(numbers) > 3 else 1
    rows = int(np.ceil(len(numbers) / columns))
    fig, axes = plt.subplots(rows, columns, figsize=(7 * columns, 1.9 * rows + 0.8),
                             sharex=True, squeeze=False)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, number in zip(axes.flat, numbers, strict=False):
        shape = modes.shapes[:, number - 1]
        scale = np.max(np.abs(shape)) or 1.0
        for k, (_, x, dofs, is_shaft) in enumerate(placed):
            y = shape[dofs] / scale
            color = colors[k % len(colors)]
            if is_shaft:
                ax.plot(x, y, "-o", ms=2.5, lw=1.4, color=color)
            else:
                ax.plot(x, y, "s", ms=6, color=color)
        ax.axhline(0.0, color="0.6", lw=0.6)
        ax.set_ylim(-1.15, 1.15)
        f = modes.frequencies_hz[number - 1]
        label = "rigid body" if modes.rigid[number - 1] else f"{f:.2f} Hz"
        ax.set_title(f"mode {number}: {label}", fontsize=9, loc="left")
        ax.tick_params(labelsize=7)
    for ax in axes.flat[len(numbers):]:
        ax.set_visible(False)
    centres = [float(np.mean(x)) for _, x, _, _ in placed]
    for ax in axes[-1]:
        ax.set_xticks(centres, [name for name, *_ in placed], rotation=45, ha="right",
                      fontsize=7)
    fig.suptitle(f"{modes.system.model.name}: mode shapes (angle, peak = 1)", fontsize=10)
    fig.tight_layout()
    return fig
