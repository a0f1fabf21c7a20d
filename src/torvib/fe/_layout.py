"""The layout of a drivetrain: where every element's triplets sit, independent of values.

Two models that differ only in parameter values (diameters, stiffnesses, inertias...) share
one :class:`Structure`; it is cached, so re-analysis in sweeps and tuning pays only for the
values. The cache key is :func:`torvib.model._nodes.layout_key`, and a :class:`Structure`
holds nothing that depends on anything else: node positions along the shafts depend on the
section lengths and are computed per model (:func:`node_positions`).
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass

import numpy as np

from ..model._frozen import freeze_fields
from ..model._nodes import Nodes, layout_key
from ..model._types import GROUND, Model
from ._graph import bodies

_CACHE: OrderedDict = OrderedDict()
_CACHE_SIZE = 16


@dataclass(frozen=True, eq=False)
class Pattern:
    """Triplets of one global matrix: value = coefficient[coefficient] * pattern.

    ``span[e]`` is the (start, stop) slice of element e's triplets; ``nonempty`` the
    elements with triplets and ``starts`` their first triplets (for ``np.add.reduceat``);
    ``flat`` = rows * n + cols (for dense accumulation); ``diagonal`` the triplets on the
    diagonal.
    """

    rows: np.ndarray
    cols: np.ndarray
    coefficient: np.ndarray
    pattern: np.ndarray
    span: tuple[tuple[int, int], ...]
    nonempty: np.ndarray
    starts: np.ndarray
    flat: np.ndarray
    diagonal: np.ndarray


@dataclass(frozen=True, eq=False)
class Structure:
    """Topology of a model: DOFs, element names and kinds, triplet layout, bodies.

    ``c`` holds the triplets of the elements' viscous damping matrix (disks to the frame,
    springs' parallel dampers, dampers), over the damping coefficients of
    :func:`torvib.fe.damping_coefficients`. The element torques are rows: ``tk`` gives the
    elastic torque of each row from the K coefficients (rows of a pattern are torque rows,
    columns DOFs), ``tc`` the damping torque per unit angular velocity from the C
    coefficients; ``torque_element[row]`` is the element of each row and
    ``torque_rows[e]`` the (start, stop) rows of element e (one row per finite element of a
    shaft section, one per spring, mesh (the pinion torque) and damper; none for disks).
    """

    nodes: Nodes
    names: tuple[str, ...]
    kinds: tuple[str, ...]
    k: Pattern
    m: Pattern
    body: np.ndarray
    n_bodies: int
    mesh_dofs: dict[str, tuple[int | None, int | None]]
    free_starts: tuple[int, ...]
    c: Pattern
    tk: Pattern
    tc: Pattern
    torque_element: np.ndarray
    torque_rows: tuple[tuple[int, int], ...] = ()
    reduced: np.ndarray = None  # type: ignore[assignment]
    n_free: int = 0
    representative: np.ndarray = None  # type: ignore[assignment]

    @property
    def n_torques(self) -> int:
        return len(self.torque_element)

    def __post_init__(self) -> None:
        freeze_fields(self, "mesh_dofs")


class _Builder:
    """Collects (row, col, coefficient index, pattern) per element for one matrix."""

    def __init__(self) -> None:
        self.parts: list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]] = []
        self.n_coef = 0

    def add(self, rows, cols, coef_offsets, pattern, n_coef: int) -> None:
        rows = np.asarray(rows, dtype=np.intp)
        self.parts.append((rows, np.asarray(cols, dtype=np.intp),
                           self.n_coef + np.asarray(coef_offsets, dtype=np.intp),
                           np.asarray(pattern, dtype=float)))
        self.n_coef += n_coef

    def empty(self, n_coef: int = 0) -> None:
        self.parts.append((np.zeros(0, np.intp),) * 3 + (np.zeros(0),))
        self.n_coef += n_coef

    def build(self, n_dof: int) -> Pattern:
        lengths = [len(p[0]) for p in self.parts]
        stops = np.cumsum(lengths)
        starts = stops - lengths
        rows, cols, coef, pattern = (np.concatenate([p[i] for p in self.parts])
                                     for i in range(4))
        nonempty = np.flatnonzero(np.array(lengths) > 0)
        return Pattern(rows, cols, coef, pattern,
                       tuple(zip(starts.tolist(), stops.tolist(), strict=True)), nonempty,
                       starts[nonempty], rows * n_dof + cols, np.flatnonzero(rows == cols))


def _pair(i: np.ndarray, j: np.ndarray):
    """Rows and columns of [[a, b], [b, a]] blocks at node pairs (i, j)."""
    return np.concatenate([i, j, i, j]), np.concatenate([i, j, j, i])


class _Torques:
    """Torque rows of the elements: elastic (over K coefficients), viscous (over C ones)."""

    def __init__(self) -> None:
        self.tk, self.tc = _Builder(), _Builder()
        self.element: list[int] = []
        self.spans: list[tuple[int, int]] = []

    def add(self, element: int, n_rows: int, elastic=None, viscous=None) -> None:
        """``elastic``/``viscous``: (local rows, cols, coefficient offsets, pattern, n_coef),
        or the number of the element's coefficients (of K, of C) that give no torque."""
        start = len(self.element)
        for builder, part in ((self.tk, elastic), (self.tc, viscous)):
            if part is None or isinstance(part, int):
                builder.empty(part or 0)
            else:
                rows, cols, offsets, pattern, n_coef = part
                builder.add(start + np.asarray(rows, dtype=np.intp), cols, offsets, pattern,
                            n_coef)
        self.element.extend([element] * n_rows)
        self.spans.append((start, start + n_rows))

    def two_node(self, element: int, ends, n_coef_k: int | None, n_coef_c: int | None):
        """One row: coefficient x (x_b - x_a), or x at the one end off the frame."""
        if None in ends:
            dof = ends[0] if ends[1] is None else ends[1]
            part = ([0], [dof], [0], [1.0])
        else:
            part = ([0, 0], [ends[0], ends[1]], [0, 0], [-1.0, 1.0])
        self.add(element, 1, None if n_coef_k is None else (*part, n_coef_k),
                 None if n_coef_c is None else (*part, n_coef_c))


def _two_node(builder: _Builder, ends) -> None:
    """[[1, -1], [-1, 1]] between two DOFs, or 1 on the diagonal where one end is ground."""
    if None in ends:
        dof = ends[0] if ends[1] is None else ends[1]
        builder.add([dof], [dof], [0], [1.0], 1)
    else:
        rows, cols = _pair(np.array([ends[0]]), np.array([ends[1]]))
        builder.add(rows, cols, np.zeros(4), [1.0, 1.0, -1.0, -1.0], 1)


def _build(model: Model, nodes: Nodes) -> Structure:
    k, m, c = _Builder(), _Builder(), _Builder()
    torques = _Torques()
    names: list[str] = []
    kinds: list[str] = []
    for name, shaft in model.shafts.items():
        first = nodes.shaft_offsets[name]
        for index, section in enumerate(shaft.sections):
            n = section.elements
            i = np.arange(first, first + n, dtype=np.intp)
            rows, cols = _pair(i, i + 1)
            k.add(rows, cols, np.zeros(4 * n), np.repeat([1.0, 1.0, -1.0, -1.0], n), 1)
            m.add(rows, cols, np.zeros(4 * n), np.repeat([2.0, 2.0, 1.0, 1.0], n), 1)
            c.empty()
            local = np.arange(n)
            torques.add(len(names), n, elastic=(np.concatenate([local, local]),
                                                np.concatenate([i, i + 1]), np.zeros(2 * n),
                                                np.repeat([-1.0, 1.0], n), 1))
            names.append(f"{name}.sections.{index}")
            kinds.append("shaft section")
            first += n
    for name, disk in model.disks.items():
        dofs = ([nodes.index[name]] if disk.at is None else
                [nodes.resolve(ref, path=f"disks.{name}.at") for ref in disk.at])
        k.empty()
        m.add(dofs, dofs, np.zeros(len(dofs)), np.ones(len(dofs)), 1)
        c.add(dofs, dofs, np.zeros(len(dofs)), np.ones(len(dofs)), 1)
        torques.add(len(names), 0, viscous=1)
        names.append(name)
        kinds.append("disk")
    # Shaft elements and springs between nodes join nodes into rigidly turning bodies.
    joined_rows = [part[0] for part in k.parts]
    joined_cols = [part[1] for part in k.parts]
    grounded_dofs = []
    rigid_pairs, rigid_ground = [], []
    for name, spring in model.springs.items():
        ends = [None if ref == GROUND else nodes.resolve(ref, path=f"springs.{name}.between")
                for ref in spring.between]
        if spring.rigid:  # a constraint: joins (or grounds) the nodes, adds no stiffness
            k.empty()
            if None in ends:
                dof = ends[0] if ends[1] is None else ends[1]
                grounded_dofs.append(dof)
                rigid_ground.append(dof)
            else:
                rows, cols = _pair(np.array([ends[0]]), np.array([ends[1]]))
                joined_rows.append(rows)
                joined_cols.append(cols)
                rigid_pairs.append(ends)
            m.empty()
            c.empty()
            torques.add(len(names), 0)  # no deflection: the joint's torque is not computed
            names.append(name)
            kinds.append("rigid joint")
            continue
        if None in ends:
            dof = ends[0] if ends[1] is None else ends[1]
            k.add([dof], [dof], [0], [1.0], 1)
            grounded_dofs.append(dof)
        else:
            rows, cols = _pair(np.array([ends[0]]), np.array([ends[1]]))
            k.add(rows, cols, np.zeros(4), [1.0, 1.0, -1.0, -1.0], 1)
            joined_rows.append(rows)
            joined_cols.append(cols)
        m.empty()
        _two_node(c, ends)
        torques.two_node(len(names), ends, 1, 1)
        names.append(name)
        kinds.append("spring")
    mesh_dofs = {}
    for name, mesh in model.gear_meshes.items():
        p, w = (None if gear.ground else nodes.resolve(gear.at, path=f"gear_meshes.{name}.{r}")
                for r, gear in (("pinion", mesh.pinion), ("wheel", mesh.wheel)))
        mesh_dofs[name] = (p, w)
        # coefficients of a mesh: 0 -> c r_p^2, 1 -> s c r_p r_w, 2 -> c r_w^2
        if w is None:
            k.add([p], [p], [0], [1.0], 3)
            grounded_dofs.append(p)
        elif p is None:
            k.add([w], [w], [2], [1.0], 3)
            grounded_dofs.append(w)
        else:
            k.add([p, w, p, w], [p, w, w, p], [0, 2, 1, 1], np.ones(4), 3)
        m.empty()
        c.empty()
        # the pinion torque: c r_p^2 phi_p + s c r_p r_w phi_w (coefficients 0 and 1)
        present = [(dof, offset) for dof, offset in ((p, 0), (w, 1)) if dof is not None]
        torques.add(len(names), 1, elastic=([0] * len(present), [d for d, _ in present],
                                            [o for _, o in present], [1.0] * len(present), 3))
        names.append(name)
        kinds.append("gear mesh")
    for name, damper in model.dampers.items():
        ends = [None if ref == GROUND else nodes.resolve(ref, path=f"dampers.{name}.between")
                for ref in damper.between]
        k.empty()
        m.empty()
        _two_node(c, ends)
        torques.two_node(len(names), ends, None, 1)
        names.append(name)
        kinds.append("damper")
    n_bodies, body = bodies(nodes.n_dof, np.concatenate(joined_rows),
                            np.concatenate(joined_cols))
    # Parts = bodies joined through meshes; a part with a grounded body has no rigid mode.
    mesh_rows = [body[p] for p, w in mesh_dofs.values() if p is not None and w is not None]
    mesh_cols = [body[w] for p, w in mesh_dofs.values() if p is not None and w is not None]
    n_parts, part = bodies(n_bodies, np.array(mesh_rows, dtype=np.intp),
                           np.array(mesh_cols, dtype=np.intp))
    grounded = np.zeros(n_parts, dtype=bool)
    grounded[part[body[np.array(grounded_dofs, dtype=np.intp)]]] = True
    free_starts = tuple(int(np.flatnonzero(part == q)[0]) for q in range(n_parts)
                        if not grounded[q])
    reduced, n_free, representative = _constraint(nodes.n_dof, rigid_pairs, rigid_ground)
    return Structure(nodes=nodes, names=tuple(names), kinds=tuple(kinds),
                     k=k.build(nodes.n_dof), m=m.build(nodes.n_dof),
                     body=body, n_bodies=int(n_bodies), mesh_dofs=mesh_dofs,
                     free_starts=free_starts, c=c.build(nodes.n_dof),
                     tk=torques.tk.build(nodes.n_dof), tc=torques.tc.build(nodes.n_dof),
                     torque_element=np.array(torques.element, dtype=np.intp),
                     torque_rows=tuple(torques.spans), reduced=reduced, n_free=n_free,
                     representative=representative)


def node_positions(model: Model) -> dict[str, np.ndarray]:
    """Axial coordinate [m] of every node of every shaft, from the section lengths."""
    positions = {}
    for name, shaft in model.shafts.items():
        steps = [np.full(s.elements, s.length / s.elements) for s in shaft.sections]
        positions[name] = np.concatenate([[0.0], np.cumsum(np.concatenate(steps))])
    return positions


def _constraint(n_dof: int, pairs: list, grounded: list):
    """Independent DOFs under rigid joints: (index of each node's DOF or -1, count, one
    representative node per independent DOF). Nodes joined rigidly share one DOF; a group
    rigidly joined to the ground has none."""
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


def structure(model: Model, nodes: Nodes) -> Structure:
    """The (cached) layout of a model; ``nodes`` is its DOF numbering."""
    key = layout_key(model)
    hit = _CACHE.get(key)
    if hit is not None:
        _CACHE.move_to_end(key)
        return hit
    layout = _build(model, nodes)
    _CACHE[key] = layout
    if len(_CACHE) > _CACHE_SIZE:
        _CACHE.popitem(last=False)
    return layout
