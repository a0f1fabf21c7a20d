"""Relative sensitivities of eigenfrequencies as bar charts (the paper's Fig. 5 and 6)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from ._common import pyplot

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from ..sensitivities import Sensitivity


def sensitivity_bars(result: Sensitivity, *, numbers: Sequence[int] | None = None,
                     top: int = 10, max_panels: int = 6) -> Figure:
    """Relative sensitivities S = (p/f) df/dp of each mode, largest |S| first.

    Parameters
    ----------
    result : torvib.Sensitivity
    numbers : sequence of int, optional
        1-based mode numbers; default the first ``max_panels`` flexible modes of the result.
    top
        Bars per panel.

    Returns
    -------
    matplotlib.figure.Figure
        One panel a mode, horizontal bars (increase of the parameter raises f: positive);
        the title flags a mode in a cluster.
    """
    plt = pyplot()
    if numbers is None:
        numbers = [int(n) for i, n in enumerate(result.numbers) if not result.rigid[i]]
        numbers = (numbers or [int(n) for n in result.numbers])[:max_panels]
    count = min(top, len(result.parameters))
    fig, axes = plt.subplots(len(numbers), 1, squeeze=False,
                             figsize=(8, 0.9 + len(numbers) * (0.6 + 0.22 * count)))
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for ax, number in zip(axes[:, 0], numbers, strict=True):
        row = result.row(number)
        order = result.ranked(number, top=count)[::-1]
        values = result.relative[row, order]
        ax.barh(np.arange(len(order)), values,
                color=[colors[0] if v >= 0 else colors[1] for v in values])
        ax.set_yticks(np.arange(len(order)), [result.names[j] for j in order], fontsize=7)
        ax.axvline(0.0, color="0.4", lw=0.6)
        title = f"mode {number}: {result.frequencies_hz[row]:.2f} Hz"
        if result.rigid[row]:
            title = f"mode {number}: rigid-body mode (all sensitivities 0)"
        cluster = result.cluster_of(number)
        if cluster is not None:
            title += " (cluster " + "-".join(str(n) for n in cluster.numbers) + ")"
        ax.set_title(title, fontsize=9, loc="left")
        ax.tick_params(axis="x", labelsize=7)
    axes[-1, 0].set_xlabel("relative sensitivity (p / f) df/dp", fontsize=8)
    fig.suptitle(f"{result.modes.system.model.name}: sensitivities ({result.method})",
                 fontsize=10)
    fig.tight_layout(rect=(0.0, 0.0, 1.0, 0.98))  # room for the title
    return fig
