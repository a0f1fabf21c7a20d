"""The drivetrain as a graph: rigidly joined bodies, and ratios across gear meshes.

Shaft elements and springs join nodes that turn at one speed (one "body" each); gear meshes
join bodies at a ratio. The same propagation gives the operating speeds (teeth ratios) and
the rigid-body mode shapes (pitch-radius ratios, the null space of K).
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np
from scipy.sparse import coo_matrix
from scipy.sparse.csgraph import connected_components

from ..errors import ModelError


@dataclass(frozen=True)
class Link:
    """phi_b = ratio * phi_a between bodies a and b across gear mesh ``name``."""

    a: int
    b: int
    ratio: float
    name: str


def bodies(n_dof: int, rows: np.ndarray, cols: np.ndarray) -> tuple[int, np.ndarray]:
    """Group DOFs joined by unit-ratio links (i, j) into bodies: (count, body of each DOF)."""
    graph = coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(n_dof, n_dof))
    return connected_components(graph, directed=False)


def propagate(n_bodies: int, links: list[Link], start: int, value: float = 1.0,
              *, what: str) -> np.ndarray:
    """Values of every body reachable from ``start`` through ``links`` (NaN elsewhere).

    Raises
    ------
    ModelError
        The links form a closed loop whose ratios do not multiply to one: the train is
        locked (``what`` says which ratios, for the message).
    """
    out = np.full(n_bodies, np.nan)
    out[start] = value
    adjacency: dict[int, list[tuple[int, float, str]]] = {}
    for link in links:
        adjacency.setdefault(link.a, []).append((link.b, link.ratio, link.name))
        adjacency.setdefault(link.b, []).append((link.a, 1.0 / link.ratio, link.name))
    queue = deque([start])
    while queue:
        here = queue.popleft()
        for there, ratio, name in adjacency.get(here, ()):
            expected = out[here] * ratio
            if np.isnan(out[there]):
                out[there] = expected
                queue.append(there)
            elif abs(out[there] - expected) > 1e-9 * max(abs(expected), abs(out[there])):
                raise ModelError(
                    f"the gear meshes form a closed loop whose {what} do not close at mesh "
                    f"'{name}' ({out[there]:.6g} against {expected:.6g}): the train is locked",
                    path=f"gear_meshes.{name}",
                )
    return out
