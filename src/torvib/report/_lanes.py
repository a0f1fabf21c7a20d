"""Where the train drawing puts things: every DOF's axial place and every part's lane.

The parts come from the power path (:func:`torvib.plot._train.power_path`). A part reached
through a gear mesh is moved to its own lane so that the meshing gears sit one above the
other; a part reached through a spring stays on its parent's lane after a gap for the
coupling symbol where that stretch is free. Lane 0 is the driver's; lanes are stacked
downwards, one :data:`LANE` apart.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..plot._train import Train, power_path

if TYPE_CHECKING:
    from ..fe import System

LANE = 1.0
"""Distance between lanes (drawing units)."""


@dataclass(frozen=True)
class Lanes:
    """The drawing's geometry.

    ``x`` is the axial place [m] of every DOF, ``y`` its height (its part's lane, drawing
    units); ``lane_of`` the lane of every part of ``train``; ``span`` the axial extent [m]
    that sizes the symbols; ``across`` the drawing units per metre of shaft diameter (one
    scale for the whole train).
    """

    train: Train
    x: np.ndarray
    y: np.ndarray
    lane_of: list[int]
    span: float
    across: float


def _offsets() -> Iterator[int]:
    """Lane offsets to try, nearest first: +1, -1, +2, -2, ..."""
    k = 1
    while True:
        yield k
        yield -k
        k += 1


def _place(system: System, train: Train) -> tuple[np.ndarray, list[int]]:
    """(x of every DOF, lane of every part) for the drawing."""
    x = np.zeros(system.n_dof)
    lanes: dict[int, list[tuple[float, float]]] = {}
    lane_of: list[int] = []
    links = {link.name: link for link in train.links}
    part_of = train.part_of()
    pad = 0.5 * train.gap

    def free(lane, lo, hi):
        return all(hi + pad <= a or lo - pad >= b for a, b in lanes.get(lane, []))

    def nearest_free(parent_lane, lo, hi):
        return next(parent_lane + d for d in _offsets() if free(parent_lane + d, lo, hi))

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
                    lane = nearest_free(parent_lane, x0, x0 + local.max())
            else:
                x0 = x[here] - entry
                lane = nearest_free(parent_lane, x0, x0 + local.max())
        x[part.dofs] = x0 + local
        lanes.setdefault(lane, []).append((x0, x0 + float(local.max())))
        lane_of.append(lane)
    return x, lane_of


def lay_out(system: System) -> Lanes:
    """The drawing's geometry of an assembled system."""
    train = power_path(system)
    x, lane_of = _place(system, train)
    part_of = train.part_of()
    y = np.array([-LANE * lane_of[part_of[i]] for i in range(system.n_dof)])
    diameters = [s.outer_diameter for sh in system.model.shafts.values() for s in sh.sections]
    across = 0.32 * LANE / max(diameters) if diameters else 1.0
    span = max(float(np.ptp(x)), 1e-3)
    return Lanes(train=train, x=x, y=y, lane_of=lane_of, span=span, across=across)
