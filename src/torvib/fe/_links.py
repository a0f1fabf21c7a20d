"""The gear meshes as links between bodies: the rigid-body shapes and the closing of loops.

Across a mesh between two nodes the wheel's body turns at a fixed ratio of the pinion's:
-s r_p / r_w in a motion without tooth deflection (the rigid-body shapes, the null space of
K), -s z_p / z_w in speed (the operating speeds, theory.md section 4). Meshes in a closed loop
must give one value to every body along both ways round.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from ..model._types import GearMesh, Model
from . import _elements as el
from ._graph import Link, propagate
from ._layout import Structure


def mesh_links(model: Model, layout: Structure, ratio: Callable[[GearMesh], float],
               ) -> tuple[Link, ...]:
    """phi_w = ratio(mesh) phi_p between the bodies of every mesh between two nodes."""
    links = []
    for name, mesh in model.gear_meshes.items():
        p, w = layout.mesh_dofs[name]
        if p is not None and w is not None:
            links.append(Link(int(layout.body[p]), int(layout.body[w]), float(ratio(mesh)),
                              name))
    return tuple(links)


def rigid_shapes(model: Model, layout: Structure) -> np.ndarray:
    """One rigid-body shape per part not tied to the frame: the null space of K.

    Across a mesh, phi_w = -s (r_p / r_w) phi_p (zero tooth deflection).
    """
    if not layout.free_starts:
        return np.zeros((layout.nodes.n_dof, 0))
    links = list(mesh_links(model, layout, el.mesh_ratio))
    shapes = [np.nan_to_num(propagate(layout.n_bodies, links, start,
                                      what="pitch-radius ratios")[layout.body], nan=0.0)
              for start in layout.free_starts]
    return np.column_stack(shapes)


def check_loops(teeth_links: tuple[Link, ...], n_bodies: int) -> None:
    """Refuse a locked train: meshes in a closed loop whose teeth ratios do not close.

    Such a train cannot turn (theory.md section 4); its modes would be those of a
    pre-loaded, over-constrained structure. Checked for every command, with or without an
    operation.

    Raises
    ------
    ModelError
        The teeth ratios round a loop do not multiply to one.
    """
    links = list(teeth_links)
    if len(links) < 2:
        return
    seen = np.zeros(n_bodies, dtype=bool)
    for start in sorted({link.a for link in links}):
        if not seen[start]:
            values = propagate(n_bodies, links, start, what="teeth ratios")
            seen |= ~np.isnan(values)
