"""A drawing of the train: the first figure of every torsional report.

Shafts are bars with their sections' diameters to scale across the axis (one scale for the
whole train), lengths to scale along it; disks are blocks sized by inertia; springs and
couplings coupling symbols; gear meshes join the shafts they connect, each new shaft on its
own lane with the meshing gears one above the other (internal meshes and gears on the frame
shown as such); the frame is hatched. Every element carries its name.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..fe._assembly import System
from ..model._types import GROUND, Model
from ..plot._common import figure, settle
from ..plot._train import power_path

LANE = 1.0
"""Distance between lanes (drawing units)."""


def _place(system: System, train):
    """(x of every DOF, lane of every part) for the drawing."""
    n = system.n_dof
    x = np.zeros(n)
    lanes: dict[int, list[tuple[float, float]]] = {}
    lane_of: list[int] = []
    part_index = {p.name: k for k, p in enumerate(train.parts)}
    links = {link.name: link for link in train.links}
    part_of = train.part_of()
    pad = 0.5 * train.gap

    def free(lane, lo, hi):
        return all(hi + pad <= a or lo - pad >= b for a, b in lanes.get(lane, []))

    for k, part in enumerate(train.parts):
        local = part.x - float(np.min(part.x))
        if part.parent is None or part.via is None:
            x0 = 0.0 if k == 0 else max(b for spans in lanes.values() for _, b in spans) \
                + 2 * train.gap
            lane = 0 if k == 0 else max(lanes) + 1
        else:
            link = links[part.via]
            here, there = (link.a, link.b) if part_of[link.a] == part.parent else \
                (link.b, link.a)
            parent_lane = lane_of[part.parent]
            entry = local[list(part.dofs).index(there)]
            if link.kind == "spring":  # room for the coupling symbol between the blocks
                x0 = max(x[train.parts[part.parent].dofs]) + 2.5 * train.gap
                if free(parent_lane, x0, x0 + local.max()):
                    lane = parent_lane
                else:
                    x0 = x[here] + 2.5 * train.gap - entry
                    lane = next(parent_lane + d for d in _offsets()
                                if free(parent_lane + d, x0, x0 + local.max()))
            else:
                x0 = x[here] - entry
                lane = next(parent_lane + d for d in _offsets()
                            if free(parent_lane + d, x0, x0 + local.max()))
        x[part.dofs] = x0 + local
        lanes.setdefault(lane, []).append((x0, x0 + float(local.max())))
        lane_of.append(lane)
    del part_index
    return x, lane_of


def _offsets():
    k = 1
    while True:
        yield k
        yield -k
        k += 1


def _zigzag(ax, x0, x1, y, h, color="#2a7f62"):
    xs = np.linspace(x0, x1, 9)
    ys = y + h * np.array([0, 1, -1, 1, -1, 1, -1, 1, 0]) * 0.5
    ax.plot(xs, ys, color=color, lw=1.1, zorder=4)


def _hatched(ax, x0, y0, w, h, label=None):
    from matplotlib.patches import Rectangle

    ax.add_patch(Rectangle((x0, y0), w, h, facecolor="white", edgecolor="0.2", hatch="////",
                           lw=0.8, zorder=2, label=label))


def train_drawing(model_or_system: Model | System, *, title: str | None = None) -> Any:
    """Draw a model's topology.

    Parameters
    ----------
    model_or_system : torvib.Model or torvib.System

    Returns
    -------
    matplotlib.figure.Figure
    """
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch, Rectangle

    from ..fe._assembly import assemble
    from ..model._geometry import gear_radii as mesh_radii

    system = model_or_system if isinstance(model_or_system, System) else \
        assemble(model_or_system)
    model = system.model
    train = power_path(system)
    x, lane_of = _place(system, train)
    part_of = train.part_of()
    y_of = np.array([-LANE * lane_of[part_of[i]] for i in range(system.n_dof)])
    diameters = [s.outer_diameter for sh in model.shafts.values() for s in sh.sections]
    across = 0.32 * LANE / max(diameters) if diameters else 1.0
    span = max(float(np.ptp(x)), 1e-3)
    n_lanes = max(lane_of) - min(lane_of) + 1
    fig = figure(11.0, 1.6 + 1.55 * n_lanes)
    ax = fig.add_subplot()
    ax.set_label("train drawing")
    above, below = [], []
    nodes = system.nodes
    # shafts
    for name, shaft in model.shafts.items():
        first = nodes.shaft_offsets[name]
        k = first
        for index, section in enumerate(shaft.sections):
            a, b = x[k], x[k + section.elements]
            y = y_of[k]
            lo, hi = min(a, b), max(a, b)
            h = section.outer_diameter * across
            ax.add_patch(Rectangle((lo, y - h / 2), hi - lo, h, facecolor="#c9d3e0",
                                   edgecolor="#34495e", lw=0.8, zorder=3))
            if section.inner_diameter > 0:
                hi_d = section.inner_diameter * across
                ax.add_patch(Rectangle((lo, y - hi_d / 2), hi - lo, hi_d, facecolor="white",
                                       edgecolor="#34495e", lw=0.5, ls="--", zorder=3))
            below.append(ax.text(0.5 * (lo + hi), y - 0.2 * LANE,
                                 f"{index}: Ø{1e3 * section.outer_diameter:g}"
                                 + (f"/{1e3 * section.inner_diameter:g}"
                                    if section.inner_diameter else ""),
                                 ha="center", va="top", fontsize=6.5, color="#34495e"))
            k += section.elements
        ends = x[first:k + 1]
        below.append(ax.text(float(np.min(ends)), y_of[first] - 0.34 * LANE,
                             f"shaft {name}", ha="left", va="top", fontsize=7.5,
                             fontweight="bold", color="#34495e"))
    # disks and rigid bodies
    inertias = [d.inertia for d in model.disks.values()]
    size = 0.75 * LANE / max(inertias) ** 0.25 if inertias else 1.0
    width = 0.018 * span
    for name, disk in model.disks.items():
        refs = [name] if disk.at is None else list(disk.at)
        dofs = [nodes.resolve(r, path=f"disks.{name}") for r in refs]
        lo, hi = float(np.min(x[dofs])) - width / 2, float(np.max(x[dofs])) + width / 2
        y = float(y_of[dofs[0]])
        h = max(disk.inertia ** 0.25 * size, 0.08 * LANE)
        ax.add_patch(Rectangle((lo, y - h / 2), hi - lo, h, facecolor="#6c8ebf" if disk.at
                               else "#3d5a80", edgecolor="#1f3b73", lw=0.8, zorder=5))
        above.append(ax.text(0.5 * (lo + hi), y + h / 2 + 0.04 * LANE, name, ha="center",
                             va="bottom", fontsize=6.5, color="#1f3b73", zorder=9))
    # springs
    for name, spring in model.springs.items():
        ends = [None if r == GROUND else nodes.resolve(r, path=f"springs.{name}")
                for r in spring.between]
        if None in ends:
            dof = ends[0] if ends[0] is not None else ends[1]
            y = y_of[dof]
            _zigzag(ax, x[dof] - 0.012 * span, x[dof] + 0.012 * span, y - 0.3 * LANE,
                    0.06 * LANE)
            ax.plot([x[dof], x[dof]], [y, y - 0.3 * LANE], color="#2a7f62", lw=1.0)
            _hatched(ax, x[dof] - 0.02 * span, y - 0.45 * LANE, 0.04 * span, 0.1 * LANE)
        else:
            a, b = ends
            if y_of[a] == y_of[b]:
                lo, hi = sorted((x[a], x[b]))
                if hi - lo < 0.01 * span:
                    lo, hi = lo - 0.006 * span, hi + 0.006 * span
                _zigzag(ax, lo, hi, y_of[a], 0.12 * LANE)
                y = y_of[a]
            else:
                ax.plot([x[a], x[b]], [y_of[a], y_of[b]], color="#2a7f62", lw=1.1)
                lo, hi = sorted((x[a], x[b]))
                y = 0.5 * (y_of[a] + y_of[b])
            above.append(ax.text(0.5 * (lo + hi), y + 0.12 * LANE, name, ha="center",
                                 va="bottom", fontsize=6.5, color="#2a7f62", zorder=9))
    # dampers (issue 9): a dashpot below the lane, to the frame where one end is the frame
    for name, damper in getattr(model, "dampers", {}).items():
        ends = [None if r == GROUND else nodes.resolve(r, path=f"dampers.{name}")
                for r in damper.between]
        a = ends[0] if ends[0] is not None else ends[1]
        b = ends[1] if ends[0] is not None else None
        y = y_of[a] - 0.22 * LANE
        x_a = float(x[a])
        x_b = float(x[b]) if b is not None and y_of[b] == y_of[a] else x_a + 0.03 * span
        lo, hi = sorted((x_a, x_b))
        ax.plot([x_a, x_a], [y_of[a], y], color="#8c564b", lw=0.8, zorder=4)
        ax.plot([lo, hi], [y, y], color="#8c564b", lw=0.9, zorder=4)
        ax.add_patch(Rectangle((0.5 * (lo + hi) - 0.006 * span, y - 0.04 * LANE),
                               0.012 * span, 0.08 * LANE, facecolor="white",
                               edgecolor="#8c564b", lw=0.9, zorder=5))
        if b is None or y_of[b] != y_of[a]:
            _hatched(ax, hi, y - 0.06 * LANE, 0.015 * span, 0.12 * LANE)
        else:
            ax.plot([x_b, x_b], [y_of[b], y], color="#8c564b", lw=0.8, zorder=4)
        below.append(ax.text(0.5 * (lo + hi), y - 0.07 * LANE, name, ha="center", va="top",
                             fontsize=6.5, color="#8c564b"))
    # gear meshes
    for name, mesh in model.gear_meshes.items():
        p, w = system.layout.mesh_dofs[name]
        r_p, r_w = mesh_radii(mesh)
        internal = mesh.kind == "internal"
        color = "#a33"
        gear_w = 0.012 * span
        if p is not None and w is not None:
            y_p, y_w = y_of[p], y_of[w]
            sign = -1.0 if y_w < y_p else 1.0
            reach = abs(y_w - y_p) if y_w != y_p else LANE
            far = reach > 1.5 * LANE  # another lane lies between: gears short, joined dashed
            if far:
                reach = 0.7 * LANE
            pitch = y_p + sign * reach * r_p / (r_p + r_w) if y_w != y_p else y_p + 0.4
            ends = ((p, y_p, pitch), (w, y_w, pitch)) if not far else (
                (p, y_p, pitch), (w, y_w, y_w - sign * reach * r_w / (r_p + r_w)))
            for dof, y0, y1 in ends:
                lo, hi = sorted((y0, y1))
                ax.add_patch(Rectangle((x[dof] - gear_w / 2, lo), gear_w, hi - lo,
                                       facecolor="#f4c7c3", edgecolor=color, lw=0.8, zorder=4,
                                       hatch="..." if internal and dof == w else None))
            if far:  # the mesh passes behind the lanes between its shafts
                ax.plot([x[p], x[w]], [pitch, ends[1][2]], color=color, lw=0.9,
                        ls=(0, (3, 2)), zorder=1)
            if x[p] != x[w]:
                ax.plot([x[p], x[w]], [pitch, pitch], color=color, lw=1.0, zorder=4)
            kind = " (internal)" if internal else ""
            above.append(ax.text(max(x[p], x[w]) + gear_w, pitch,
                                 f"{name}{kind} {mesh.pinion.teeth}:{mesh.wheel.teeth}",
                                 ha="left", va="center", fontsize=6.5, color=color, zorder=9))
        else:
            dof = p if p is not None else w
            y0 = y_of[dof]
            ax.add_patch(Rectangle((float(x[dof]) - gear_w / 2, float(y0) - 0.3 * LANE), gear_w,
                                   0.3 * LANE,
                                   facecolor="#f4c7c3", edgecolor=color, lw=0.8, zorder=4))
            _hatched(ax, x[dof] - 0.05 * span, y0 - 0.42 * LANE, 0.1 * span, 0.12 * LANE)
            above.append(ax.text(x[dof] + 0.055 * span, y0 - 0.36 * LANE,
                                 f"{name}: {mesh.pinion.teeth}:{mesh.wheel.teeth}, "
                                 "wheel on the frame", ha="left", va="center", fontsize=6.5,
                                 color=color, zorder=9))
    ax.set_aspect("auto")
    ax.set_xlim(float(np.min(x)) - 0.05 * span, float(np.max(x)) + 0.22 * span)
    top = -LANE * min(lane_of) + 0.75 * LANE
    bottom = -LANE * max(lane_of) - 0.75 * LANE
    ax.set_ylim(bottom, top)
    ax.set_yticks([])
    ax.spines[["left", "right", "top"]].set_visible(False)
    ax.set_xlabel("axial position [m] (shafts to scale; each shaft geared to another on its "
                  "own lane)", fontsize=7.5)
    ax.tick_params(labelsize=7)
    handles: list = [Patch(facecolor="#c9d3e0", edgecolor="#34495e",
                     label="shaft section (diameter to scale across)"),
               Patch(facecolor="#6c8ebf", edgecolor="#1f3b73", label="disk on a shaft"),
               Patch(facecolor="#3d5a80", edgecolor="#1f3b73",
                     label="rigid body (own node); block size ~ J^(1/4)"),
               Line2D([], [], color="#2a7f62", lw=1.1, label="spring or coupling"),
               Patch(facecolor="#f4c7c3", edgecolor="#a33",
                     label="gears of a mesh (pinion:wheel teeth)"),
               ]
    if getattr(model, "dampers", None):
        handles.append(Line2D([], [], color="#8c564b", lw=0.9, marker="s", ms=5,
                              markerfacecolor="white", label="damper (dashpot)"))
    grounded = any(GROUND in s.between for s in model.springs.values()) or any(
        GROUND in d.between for d in getattr(model, "dampers", {}).values()) or any(
        m.pinion.ground or m.wheel.ground for m in model.gear_meshes.values())
    if grounded:
        handles.append(Patch(facecolor="white", edgecolor="0.2", hatch="////", label="frame"))
    if not model.gear_meshes:
        handles = [h for h in handles if not str(h.get_label()).startswith("gears")]
    fig.legend(handles=handles, loc="outside lower center", ncol=3, fontsize=7,
               frameon=False)
    fig.suptitle(title or f"{model.name}: the train", fontsize=9.5)
    unreached = [p.name for p in train.parts if not p.reached]
    if unreached:
        ax.set_title("not connected to the driver: " + ", ".join(unreached), fontsize=7.5,
                     color="#d62728", loc="left")
    for text in above + below:  # readable over the bars and blocks they name
        text.set_zorder(9)
        text.set_bbox({"boxstyle": "square,pad=0.08", "fc": "white", "ec": "none",
                       "alpha": 0.85})
    settle(fig, [(above, "up", ()), (below, "down", above)])
    return fig
