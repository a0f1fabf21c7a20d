"""A drawing of the train: the first figure of every torsional report.

Shafts are bars with their sections' diameters to scale across the axis (one scale for the
whole train), lengths to scale along it; disks are blocks sized by inertia; springs and
couplings coupling symbols; gear meshes join the shafts they connect, each new shaft on its
own lane with the meshing gears one above the other (internal meshes and gears on the frame
shown as such); the frame is hatched. Every element carries its name.

The geometry (where each DOF and part goes) is :mod:`._lanes`, the painting of each kind of
element :mod:`._painting`; this module composes them into the figure.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..fe._assembly import System
from ..model._types import GROUND, Model
from ..plot._common import figure, settle
from . import _painting as paint
from ._lanes import LANE, Lanes, lay_out


def _frame(ax, lay: Lanes) -> None:
    """Axis limits around the drawing (room for the names at the right), the axial scale."""
    x, span = lay.x, lay.span
    ax.set_aspect("auto")
    ax.set_xlim(float(np.min(x)) - 0.05 * span, float(np.max(x)) + 0.22 * span)
    top = -LANE * min(lay.lane_of) + 0.75 * LANE
    bottom = -LANE * max(lay.lane_of) - 0.75 * LANE
    ax.set_ylim(bottom, top)
    ax.set_yticks([])
    ax.spines[["left", "right", "top"]].set_visible(False)
    ax.set_xlabel("axial position [m] (shafts to scale; each shaft geared to another on its "
                  "own lane)", fontsize=7.5)
    ax.tick_params(labelsize=7)


def _grounded(model: Model) -> bool:
    """Whether anything of the model is held by the frame."""
    return any(GROUND in s.between for s in model.springs.values()) or any(
        GROUND in d.between for d in getattr(model, "dampers", {}).values()) or any(
        m.pinion.ground or m.wheel.ground for m in model.gear_meshes.values())


def _legend_handles(model: Model) -> list:
    """An entry for every kind of element the model has."""
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch

    handles: list = [Patch(facecolor="#c9d3e0", edgecolor=paint.SHAFT,
                           label="shaft section (diameter to scale across)"),
                     Patch(facecolor="#6c8ebf", edgecolor=paint.DISK, label="disk on a shaft"),
                     Patch(facecolor="#3d5a80", edgecolor=paint.DISK,
                           label="rigid body (own node); block size ~ J^(1/4)"),
                     Line2D([], [], color=paint.SPRING, lw=1.1, label="spring or coupling"),
                     Patch(facecolor="#f4c7c3", edgecolor=paint.MESH,
                           label="gears of a mesh (pinion:wheel teeth)")]
    if getattr(model, "dampers", None):
        handles.append(Line2D([], [], color=paint.DAMPER, lw=0.9, marker="s", ms=5,
                              markerfacecolor="white", label="damper (dashpot)"))
    if _grounded(model):
        handles.append(Patch(facecolor="white", edgecolor="0.2", hatch="////", label="frame"))
    if not model.gear_meshes:
        handles = [h for h in handles if not str(h.get_label()).startswith("gears")]
    return handles


def _boxed(texts: list) -> None:
    """Names readable over the bars and blocks they name: on top, on a white box."""
    for text in texts:
        text.set_zorder(9)
        text.set_bbox({"boxstyle": "square,pad=0.08", "fc": "white", "ec": "none",
                       "alpha": 0.85})


def train_drawing(model_or_system: Model | System, *, title: str | None = None) -> Any:
    """Draw a model's topology: shafts, disks, couplings, dampers, gear meshes, the frame.

    Parameters
    ----------
    model_or_system : torvib.Model or torvib.System
        The train; a model is assembled first.
    title : str, optional
        The figure's title; default "<model name>: the train".

    Returns
    -------
    matplotlib.figure.Figure
        One axes (label "train drawing"), axial position [m] along it: shafts as bars with
        their sections' diameters to scale across (each section labelled "index: outer
        diameter [mm]"), disks and rigid bodies as blocks of size ~ J^(1/4), springs and
        couplings as zigzags, dampers as dashpots, gear meshes as gears one above the other
        (each shaft reached through a mesh on its own lane), the frame hatched; every
        element named, a legend of the kinds drawn. Parts the driver does not reach are
        listed in red above the axes. The layout is settled: saving does not move it.

    Examples
    --------
    >>> import matplotlib.pyplot as plt
    >>> fig = torvib.train_drawing(torvib.load("examples/compressor-train.toml"))
    >>> fig.axes[0].get_label()
    'train drawing'
    >>> fig.get_suptitle()
    '...: the train'
    >>> plt.close(fig)
    """
    from ..fe._assembly import assemble

    system = model_or_system if isinstance(model_or_system, System) else \
        assemble(model_or_system)
    model = system.model
    lay = lay_out(system)
    n_lanes = max(lay.lane_of) - min(lay.lane_of) + 1
    fig = figure(11.0, 1.6 + 1.55 * n_lanes)
    ax = fig.add_subplot()
    ax.set_label("train drawing")
    below = paint.shafts(ax, system, lay)
    above = paint.disks(ax, system, lay)
    above += paint.springs(ax, system, lay)
    below += paint.dampers(ax, system, lay)
    above += paint.meshes(ax, system, lay)
    _frame(ax, lay)
    fig.legend(handles=_legend_handles(model), loc="outside lower center", ncol=3,
               fontsize=7, frameon=False)
    fig.suptitle(title or f"{model.name}: the train", fontsize=9.5)
    unreached = [p.name for p in lay.train.parts if not p.reached]
    if unreached:
        ax.set_title("not connected to the driver: " + ", ".join(unreached), fontsize=7.5,
                     color="#d62728", loc="left")
    _boxed(above + below)
    settle(fig, [(above, "up", ()), (below, "down", above)])
    return fig
