"""The train drawing's painters: one function per kind of element, each drawing its
elements on the lanes of :mod:`._lanes` and returning the name labels it placed.

Shafts are bars with their sections' diameters to scale across the axis; disks blocks sized
by J^(1/4); springs and couplings zigzags; dampers dashpots below the lane; gear meshes
gears one above the other joined at the pitch point; the frame hatched.
"""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

from ..model._geometry import gear_radii
from ..model._types import GROUND
from ._lanes import LANE, Lanes

if TYPE_CHECKING:
    from matplotlib.axes import Axes

    from ..fe import System

SHAFT = "#34495e"
DISK = "#1f3b73"
SPRING = "#2a7f62"
DAMPER = "#8c564b"
MESH = "#a33"


def _zigzag(ax, x0, x1, y, h, color=SPRING):
    xs = np.linspace(x0, x1, 9)
    ys = y + h * np.array([0, 1, -1, 1, -1, 1, -1, 1, 0]) * 0.5
    ax.plot(xs, ys, color=color, lw=1.1, zorder=4)


def _hatched(ax, x0, y0, w, h, label=None):
    from matplotlib.patches import Rectangle

    ax.add_patch(Rectangle((x0, y0), w, h, facecolor="white", edgecolor="0.2", hatch="////",
                           lw=0.8, zorder=2, label=label))


def _ends(system: System, between, kind: str, name: str) -> list:
    """The DOFs of a spring's or damper's two ends (None for the frame)."""
    return [None if r == GROUND else system.nodes.resolve(r, path=f"{kind}.{name}")
            for r in between]


def shafts(ax: Axes, system: System, lay: Lanes) -> list[Any]:
    """Every shaft section as a bar (bored ones with the bore dashed), diameters below."""
    from matplotlib.patches import Rectangle

    x, y_of, across = lay.x, lay.y, lay.across
    below = []
    for name, shaft in system.model.shafts.items():
        first = system.nodes.shaft_offsets[name]
        k = first
        for index, section in enumerate(shaft.sections):
            a, b = x[k], x[k + section.elements]
            y = y_of[k]
            lo, hi = min(a, b), max(a, b)
            h = section.outer_diameter * across
            ax.add_patch(Rectangle((lo, y - h / 2), hi - lo, h, facecolor="#c9d3e0",
                                   edgecolor=SHAFT, lw=0.8, zorder=3))
            if section.inner_diameter > 0:
                hi_d = section.inner_diameter * across
                ax.add_patch(Rectangle((lo, y - hi_d / 2), hi - lo, hi_d, facecolor="white",
                                       edgecolor=SHAFT, lw=0.5, ls="--", zorder=3))
            below.append(ax.text(0.5 * (lo + hi), y - 0.2 * LANE,
                                 f"{index}: Ø{1e3 * section.outer_diameter:g}"
                                 + (f"/{1e3 * section.inner_diameter:g}"
                                    if section.inner_diameter else ""),
                                 ha="center", va="top", fontsize=6.5, color=SHAFT))
            k += section.elements
        ends = x[first:k + 1]
        below.append(ax.text(float(np.min(ends)), y_of[first] - 0.34 * LANE,
                             f"shaft {name}", ha="left", va="top", fontsize=7.5,
                             fontweight="bold", color=SHAFT))
    return below


def disks(ax: Axes, system: System, lay: Lanes) -> list[Any]:
    """Disks on shafts and rigid bodies as blocks of size ~ J^(1/4), named above."""
    from matplotlib.patches import Rectangle

    model = system.model
    x, y_of = lay.x, lay.y
    above = []
    inertias = [d.inertia for d in model.disks.values()]
    size = 0.75 * LANE / max(inertias) ** 0.25 if inertias else 1.0
    width = 0.018 * lay.span
    for name, disk in model.disks.items():
        refs = [name] if disk.at is None else list(disk.at)
        dofs = [system.nodes.resolve(r, path=f"disks.{name}") for r in refs]
        lo, hi = float(np.min(x[dofs])) - width / 2, float(np.max(x[dofs])) + width / 2
        y = float(y_of[dofs[0]])
        h = max(disk.inertia ** 0.25 * size, 0.08 * LANE)
        ax.add_patch(Rectangle((lo, y - h / 2), hi - lo, h, facecolor="#6c8ebf" if disk.at
                               else "#3d5a80", edgecolor=DISK, lw=0.8, zorder=5))
        above.append(ax.text(0.5 * (lo + hi), y + h / 2 + 0.04 * LANE, name, ha="center",
                             va="bottom", fontsize=6.5, color=DISK, zorder=9))
    return above


def springs(ax: Axes, system: System, lay: Lanes) -> list[Any]:
    """Springs and couplings as zigzags (to a hatched frame below where grounded)."""
    x, y_of, span = lay.x, lay.y, lay.span
    above = []
    for name, spring in system.model.springs.items():
        ends = _ends(system, spring.between, "springs", name)
        if None in ends:
            dof = ends[0] if ends[0] is not None else ends[1]
            y = y_of[dof]
            _zigzag(ax, x[dof] - 0.012 * span, x[dof] + 0.012 * span, y - 0.3 * LANE,
                    0.06 * LANE)
            ax.plot([x[dof], x[dof]], [y, y - 0.3 * LANE], color=SPRING, lw=1.0)
            _hatched(ax, x[dof] - 0.02 * span, y - 0.45 * LANE, 0.04 * span, 0.1 * LANE)
            continue  # a spring to the frame is not named
        a, b = ends
        if y_of[a] == y_of[b]:
            lo, hi = sorted((x[a], x[b]))
            if hi - lo < 0.01 * span:
                lo, hi = lo - 0.006 * span, hi + 0.006 * span
            _zigzag(ax, lo, hi, y_of[a], 0.12 * LANE)
            y = y_of[a]
        else:
            ax.plot([x[a], x[b]], [y_of[a], y_of[b]], color=SPRING, lw=1.1)
            lo, hi = sorted((x[a], x[b]))
            y = 0.5 * (y_of[a] + y_of[b])
        above.append(ax.text(0.5 * (lo + hi), y + 0.12 * LANE, name, ha="center",
                             va="bottom", fontsize=6.5, color=SPRING, zorder=9))
    return above


def dampers(ax: Axes, system: System, lay: Lanes) -> list[Any]:
    """Dampers (issue 9) as dashpots below the lane, to the frame where one end is it."""
    from matplotlib.patches import Rectangle

    x, y_of, span = lay.x, lay.y, lay.span
    below = []
    for name, damper in getattr(system.model, "dampers", {}).items():
        ends = _ends(system, damper.between, "dampers", name)
        a = ends[0] if ends[0] is not None else ends[1]
        b = ends[1] if ends[0] is not None else None
        y = y_of[a] - 0.22 * LANE
        x_a = float(x[a])
        x_b = float(x[b]) if b is not None and y_of[b] == y_of[a] else x_a + 0.03 * span
        lo, hi = sorted((x_a, x_b))
        ax.plot([x_a, x_a], [y_of[a], y], color=DAMPER, lw=0.8, zorder=4)
        ax.plot([lo, hi], [y, y], color=DAMPER, lw=0.9, zorder=4)
        ax.add_patch(Rectangle((0.5 * (lo + hi) - 0.006 * span, y - 0.04 * LANE),
                               0.012 * span, 0.08 * LANE, facecolor="white",
                               edgecolor=DAMPER, lw=0.9, zorder=5))
        if b is None or y_of[b] != y_of[a]:
            _hatched(ax, hi, y - 0.06 * LANE, 0.015 * span, 0.12 * LANE)
        else:
            ax.plot([x_b, x_b], [y_of[b], y], color=DAMPER, lw=0.8, zorder=4)
        below.append(ax.text(0.5 * (lo + hi), y - 0.07 * LANE, name, ha="center", va="top",
                             fontsize=6.5, color=DAMPER))
    return below


def _gear(ax, x, lo, height, width, *, internal: bool = False) -> None:
    """A gear seen from the side: a bar from ``lo`` up by ``height``, centred on ``x``."""
    from matplotlib.patches import Rectangle

    ax.add_patch(Rectangle((x - width / 2, lo), width, height, facecolor="#f4c7c3",
                           edgecolor=MESH, lw=0.8, zorder=4, hatch="..." if internal else None))


def _mesh_between(ax, name, mesh, p: int, w: int, lay: Lanes, gear_w: float):
    """A mesh of two gears: each gear up to the pitch point (radii to scale between the
    lanes), joined there; across a lane between them, short gears joined dashed."""
    x, y_of = lay.x, lay.y
    r_p, r_w = gear_radii(mesh)
    internal = mesh.kind == "internal"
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
        _gear(ax, x[dof], lo, hi - lo, gear_w, internal=internal and dof == w)
    if far:  # the mesh passes behind the lanes between its shafts
        ax.plot([x[p], x[w]], [pitch, ends[1][2]], color=MESH, lw=0.9, ls=(0, (3, 2)),
                zorder=1)
    if x[p] != x[w]:
        ax.plot([x[p], x[w]], [pitch, pitch], color=MESH, lw=1.0, zorder=4)
    kind = " (internal)" if internal else ""
    return ax.text(max(x[p], x[w]) + gear_w, pitch,
                   f"{name}{kind} {mesh.pinion.teeth}:{mesh.wheel.teeth}",
                   ha="left", va="center", fontsize=6.5, color=MESH, zorder=9)


def _mesh_on_frame(ax, name, mesh, dof: int, lay: Lanes, gear_w: float):
    """A gear whose mate is held by the frame: the gear down to a hatched frame."""
    x, y0, span = lay.x, lay.y[dof], lay.span
    _gear(ax, float(x[dof]), float(y0) - 0.3 * LANE, 0.3 * LANE, gear_w)
    _hatched(ax, x[dof] - 0.05 * span, y0 - 0.42 * LANE, 0.1 * span, 0.12 * LANE)
    return ax.text(x[dof] + 0.055 * span, y0 - 0.36 * LANE,
                   f"{name}: {mesh.pinion.teeth}:{mesh.wheel.teeth}, wheel on the frame",
                   ha="left", va="center", fontsize=6.5, color=MESH, zorder=9)


def meshes(ax: Axes, system: System, lay: Lanes) -> list[Any]:
    """Every gear mesh: its gears between the lanes of its shafts, or on the frame."""
    gear_w = 0.012 * lay.span
    above = []
    for name, mesh in system.model.gear_meshes.items():
        p, w = system.layout.mesh_dofs[name]
        if p is not None and w is not None:
            above.append(_mesh_between(ax, name, mesh, p, w, lay, gear_w))
        else:  # one gear, its mate on the frame (validation rejects both on the frame)
            dof = p if p is not None else w
            assert dof is not None
            above.append(_mesh_on_frame(ax, name, mesh, dof, lay, gear_w))
    return above
