"""The drivetrain as a graph: rigidly joined bodies, and ratios across gear meshes.

Shaft elements and springs join nodes that turn at one speed (one "body" each); gear meshes
join bodies at a ratio. The same propagation gives the operating speeds (teeth ratios) and
the rigid-body mode shapes (pitch-radius ratios, the null space of K). Rigid joints merge
nodes into one independent DOF (:func:`independent_dofs`).
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass

import numpy as np

from ..errors import ModelError

SMALL_GRAPH = 20_000
"""Most links grouped by a plain union-find; larger graphs go to scipy.sparse.csgraph (whose
import a small model's dense path need not pay)."""


@dataclass(frozen=True)
class Link:
    """phi_b = ratio * phi_a between bodies a and b across gear mesh ``name``."""

    a: int
    b: int
    ratio: float
    name: str


def bodies(n_dof: int, rows: np.ndarray, cols: np.ndarray) -> tuple[int, np.ndarray]:
    """Group DOFs joined by unit-ratio links (i, j) into bodies: (count, body of each DOF).

    Bodies are numbered in the order of their lowest DOF (as ``connected_components`` does).
    """
    if len(rows) > SMALL_GRAPH:
        from scipy.sparse import coo_matrix
        from scipy.sparse.csgraph import connected_components

        graph = coo_matrix((np.ones(len(rows)), (rows, cols)), shape=(n_dof, n_dof))
        count, labels = connected_components(graph, directed=False)
        return int(count), labels
    return _union_find(n_dof, rows, cols)


def _union_find(n_dof: int, rows: np.ndarray, cols: np.ndarray) -> tuple[int, np.ndarray]:
    """Connected components by union-find, each root the lowest DOF of its component."""
    parent = list(range(n_dof))

    def root(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for i, j in zip(np.asarray(rows).tolist(), np.asarray(cols).tolist(), strict=True):
        a, b = root(i), root(j)
        if a != b:
            parent[max(a, b)] = min(a, b)
    roots = np.array([root(i) for i in range(n_dof)], dtype=np.intp)
    first = roots == np.arange(n_dof)  # a root is the lowest DOF of its component
    labels = (np.cumsum(first) - 1)[roots].astype(np.int32)
    return int(first.sum()), labels


def independent_dofs(n_dof: int, pairs: list, grounded: list,
                     ) -> tuple[np.ndarray, int, np.ndarray]:
    """Independent DOFs under rigid joints: (index of each node's DOF or -1, count, one
    representative node per independent DOF).

    Nodes joined rigidly (``pairs`` of DOFs) share one DOF; a group rigidly joined to the
    ground (a DOF in ``grounded``) has none.
    """
    if not pairs and not grounded:
        index = np.arange(n_dof)
        return index, n_dof, index
    rows = np.array([a for a, _ in pairs], dtype=np.intp)
    cols = np.array([b for _, b in pairs], dtype=np.intp)
    _, group = bodies(n_dof, rows, cols)
    fixed = np.zeros(int(group.max()) + 1, dtype=bool)
    fixed[group[np.array(grounded, dtype=np.intp)]] = True
    free_groups = np.flatnonzero(~fixed)
    renumber = np.full(len(fixed), -1)
    renumber[free_groups] = np.arange(len(free_groups))
    index = renumber[group]
    values, first = np.unique(index, return_index=True)
    representative = first[values >= 0].astype(np.intp)
    return index, len(free_groups), representative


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
