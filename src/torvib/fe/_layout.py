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
from ._graph import bodies, independent_dofs
from ._patterns import Pattern, PatternBuilder, TorqueBuilder, add_two_node, pair

_CACHE: OrderedDict = OrderedDict()
_CACHE_SIZE = 16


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


class _Layout:
    """The triplets, torque rows and names of the elements, collected element by element in
    the model's order (shafts, disks, springs, meshes, dampers), and the links they make."""

    def __init__(self) -> None:
        self.k, self.m, self.c = PatternBuilder(), PatternBuilder(), PatternBuilder()
        self.torques = TorqueBuilder()
        self.names: list[str] = []
        self.kinds: list[str] = []
        # DOF pairs of shaft elements and springs: they turn at one speed (one body)
        self.joined_rows: list[np.ndarray] = []
        self.joined_cols: list[np.ndarray] = []
        self.grounded_dofs: list = []  # DOFs tied to the frame by a spring or a mesh
        self.rigid_pairs: list = []    # rigid joints between two nodes
        self.rigid_ground: list = []   # nodes rigidly joined to the frame
        self.mesh_dofs: dict[str, tuple[int | None, int | None]] = {}

    @property
    def element(self) -> int:
        """Index of the element being added."""
        return len(self.names)

    def named(self, name: str, kind: str) -> None:
        """The element just added is ``name`` of ``kind``."""
        self.names.append(name)
        self.kinds.append(kind)

    def join(self, rows: np.ndarray, cols: np.ndarray) -> None:
        self.joined_rows.append(rows)
        self.joined_cols.append(cols)


def _ends(nodes: Nodes, between, path: str) -> list[int | None]:
    """The DOFs of a two-node element (None for ``ground``)."""
    return [None if ref == GROUND else nodes.resolve(ref, path=path) for ref in between]


def _add_shafts(layout: _Layout, model: Model, nodes: Nodes) -> None:
    """Each shaft section: K_e and M_e of its n elements over nodes i, i + 1 (coefficients
    k_e, m_e), one torque row k_e (x_(i+1) - x_i) per element, no damping triplets."""
    for name, shaft in model.shafts.items():
        first = nodes.shaft_offsets[name]
        for index, section in enumerate(shaft.sections):
            n = section.elements
            i = np.arange(first, first + n, dtype=np.intp)
            rows, cols = pair(i, i + 1)
            layout.k.add(rows, cols, np.zeros(4 * n), np.repeat([1.0, 1.0, -1.0, -1.0], n), 1)
            layout.m.add(rows, cols, np.zeros(4 * n), np.repeat([2.0, 2.0, 1.0, 1.0], n), 1)
            layout.c.empty()
            layout.join(rows, cols)
            local = np.arange(n)
            layout.torques.add(layout.element, n, elastic=(
                np.concatenate([local, local]), np.concatenate([i, i + 1]), np.zeros(2 * n),
                np.repeat([-1.0, 1.0], n), 1))
            layout.named(f"{name}.sections.{index}", "shaft section")
            first += n


def _add_disks(layout: _Layout, model: Model, nodes: Nodes) -> None:
    """Each disk: J and its damping to the frame on the diagonal of its node(s)."""
    for name, disk in model.disks.items():
        dofs = ([nodes.index[name]] if disk.at is None else
                [nodes.resolve(ref, path=f"disks.{name}.at") for ref in disk.at])
        layout.k.empty()
        layout.m.add(dofs, dofs, np.zeros(len(dofs)), np.ones(len(dofs)), 1)
        layout.c.add(dofs, dofs, np.zeros(len(dofs)), np.ones(len(dofs)), 1)
        layout.torques.add(layout.element, 0, viscous=1)
        layout.named(name, "disk")


def _add_rigid_joint(layout: _Layout, name: str, ends: list[int | None]) -> None:
    """A constraint: joins (or grounds) the nodes, adds no stiffness, and its torque (no
    deflection) is not computed."""
    layout.k.empty()
    if None in ends:
        dof = ends[0] if ends[1] is None else ends[1]
        layout.grounded_dofs.append(dof)
        layout.rigid_ground.append(dof)
    else:
        layout.join(*pair(np.array([ends[0]]), np.array([ends[1]])))
        layout.rigid_pairs.append(ends)
    layout.m.empty()
    layout.c.empty()
    layout.torques.add(layout.element, 0)
    layout.named(name, "rigid joint")


def _add_springs(layout: _Layout, model: Model, nodes: Nodes) -> None:
    """Each spring: k [[1, -1], [-1, 1]] (k on the diagonal to the frame), its parallel
    damper on the same pattern, one torque row."""
    for name, spring in model.springs.items():
        ends = _ends(nodes, spring.between, f"springs.{name}.between")
        if spring.rigid:
            _add_rigid_joint(layout, name, ends)
            continue
        add_two_node(layout.k, ends)
        if None in ends:
            layout.grounded_dofs.append(ends[0] if ends[1] is None else ends[1])
        else:
            layout.join(*pair(np.array([ends[0]]), np.array([ends[1]])))
        layout.m.empty()
        add_two_node(layout.c, ends)
        layout.torques.two_node(layout.element, ends, 1, 1)
        layout.named(name, "spring")


def _add_meshes(layout: _Layout, model: Model, nodes: Nodes) -> None:
    """Each gear mesh: its block over (pinion, wheel) with the three coefficients
    0 -> c r_p^2, 1 -> s c r_p r_w, 2 -> c r_w^2 (one entry where a gear is on the ground),
    and one torque row, the pinion torque c r_p^2 phi_p + s c r_p r_w phi_w."""
    for name, mesh in model.gear_meshes.items():
        p, w = (None if gear.ground else nodes.resolve(gear.at, path=f"gear_meshes.{name}.{r}")
                for r, gear in (("pinion", mesh.pinion), ("wheel", mesh.wheel)))
        layout.mesh_dofs[name] = (p, w)
        if w is None:
            layout.k.add([p], [p], [0], [1.0], 3)
            layout.grounded_dofs.append(p)
        elif p is None:
            layout.k.add([w], [w], [2], [1.0], 3)
            layout.grounded_dofs.append(w)
        else:
            layout.k.add([p, w, p, w], [p, w, w, p], [0, 2, 1, 1], np.ones(4), 3)
        layout.m.empty()
        layout.c.empty()
        present = [(dof, offset) for dof, offset in ((p, 0), (w, 1)) if dof is not None]
        layout.torques.add(layout.element, 1, elastic=(
            [0] * len(present), [d for d, _ in present], [o for _, o in present],
            [1.0] * len(present), 3))
        layout.named(name, "gear mesh")


def _add_dampers(layout: _Layout, model: Model, nodes: Nodes) -> None:
    """Each damper: c on the two-node pattern of C, one torque row (viscous only)."""
    for name, damper in model.dampers.items():
        ends = _ends(nodes, damper.between, f"dampers.{name}.between")
        layout.k.empty()
        layout.m.empty()
        add_two_node(layout.c, ends)
        layout.torques.two_node(layout.element, ends, None, 1)
        layout.named(name, "damper")


def _bodies_and_parts(layout: _Layout, n_dof: int) -> tuple[int, np.ndarray, tuple[int, ...]]:
    """(number of bodies, body of each DOF, first DOF of each free part).

    Bodies: nodes joined by shaft elements and springs. Parts: bodies joined through
    meshes; a part with a body tied to the frame has no rigid-body mode.
    """
    n_bodies, body = bodies(n_dof, np.concatenate(layout.joined_rows or [np.zeros(0, np.intp)]),
                            np.concatenate(layout.joined_cols or [np.zeros(0, np.intp)]))
    between = [(p, w) for p, w in layout.mesh_dofs.values() if p is not None and w is not None]
    n_parts, part = bodies(n_bodies, np.array([body[p] for p, _ in between], dtype=np.intp),
                           np.array([body[w] for _, w in between], dtype=np.intp))
    grounded = np.zeros(n_parts, dtype=bool)
    grounded[part[body[np.array(layout.grounded_dofs, dtype=np.intp)]]] = True
    free_starts = tuple(int(np.flatnonzero(part == q)[0]) for q in range(n_parts)
                        if not grounded[q])
    return int(n_bodies), body, free_starts


def _build(model: Model, nodes: Nodes) -> Structure:
    """The layout of every element, in the model's order, and the bodies they form."""
    layout = _Layout()
    for add in (_add_shafts, _add_disks, _add_springs, _add_meshes, _add_dampers):
        add(layout, model, nodes)
    n = nodes.n_dof
    n_bodies, body, free_starts = _bodies_and_parts(layout, n)
    reduced, n_free, representative = independent_dofs(n, layout.rigid_pairs,
                                                       layout.rigid_ground)
    torques = layout.torques
    return Structure(nodes=nodes, names=tuple(layout.names), kinds=tuple(layout.kinds),
                     k=layout.k.build(n), m=layout.m.build(n), body=body, n_bodies=n_bodies,
                     mesh_dofs=layout.mesh_dofs, free_starts=free_starts, c=layout.c.build(n),
                     tk=torques.tk.build(n), tc=torques.tc.build(n),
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
