"""Model -> sparse M and K with DOF labels and the blocks of every element (theory.md 5).

Every element contributes coordinate triplets (row, column, value) to K and M; the global
matrices are their sums. The triplets are kept per element: a mode's energy in an element is
v^T K_e v, and the sensitivities need the blocks that a parameter touches.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from scipy.sparse import csr_matrix

from . import elements
from .errors import ModelError
from .graph import Link, bodies, propagate
from .model import GROUND, Model
from .nodes import Nodes
from .validate import validate

_EMPTY_I = np.zeros(0, dtype=np.intp)
_EMPTY_F = np.zeros(0)


@dataclass(frozen=True)
class Triplets:
    """A symmetric matrix contribution in coordinate form (all entries, both triangles)."""

    rows: np.ndarray
    cols: np.ndarray
    values: np.ndarray


@dataclass(frozen=True)
class Element:
    """One named model element and its contributions to K and M.

    ``kind`` is ``"shaft section"``, ``"disk"``, ``"spring"`` or ``"gear mesh"``; ``name`` is
    the element's key path without its group (``input.sections.2``, ``motor``,
    ``pencoflex``, ``stage_1``).
    """

    name: str
    kind: str
    stiffness: Triplets
    mass: Triplets


@dataclass(frozen=True)
class System:
    """The assembled torsional model.

    Attributes
    ----------
    model : Model
    nodes : Nodes
        DOF numbering and node references.
    mass, stiffness : scipy.sparse.csr_matrix
        M [kg m^2] and K [N m/rad], symmetric, ``n_dof x n_dof``.
    elements : tuple of Element
    positions : dict
        Axial coordinate [m] of each node of each shaft, for plots.
    body : numpy.ndarray
        For each DOF, the index of the rigidly joined body it belongs to.
    mesh_links : tuple of Link
        Teeth-ratio links between bodies, one per mesh between two nodes.
    rigid_shapes : numpy.ndarray
        ``n_dof x n_rigid``: one rigid-body motion per free part (K v = 0), not normalised.
    """

    model: Model
    nodes: Nodes
    mass: csr_matrix
    stiffness: csr_matrix
    elements: tuple[Element, ...]
    positions: dict[str, np.ndarray]
    body: np.ndarray
    mesh_links: tuple[Link, ...]
    rigid_shapes: np.ndarray
    _energy: dict = field(repr=False, compare=False)

    @property
    def dof_labels(self) -> tuple[str, ...]:
        return self.nodes.labels

    @property
    def n_dof(self) -> int:
        return self.nodes.n_dof

    @property
    def element_names(self) -> tuple[str, ...]:
        return tuple(e.name for e in self.elements)

    @property
    def n_rigid(self) -> int:
        return self.rigid_shapes.shape[1]

    def element_energies(self, shapes: np.ndarray, which: str) -> np.ndarray:
        """v^T A_e v for every element e and every column v of ``shapes``.

        ``which`` is ``"strain"`` (A = K) or ``"kinetic"`` (A = M). Returns
        ``(n_modes, n_elements)``.
        """
        rows, cols, values, selector = self._energy[which]
        products = shapes[rows] * shapes[cols] * values[:, None]
        return np.asarray((selector @ products).T)


def _pair(i, j, a, b) -> Triplets:
    """Entries of [[a, b], [b, a]] placed at (i, j) for arrays of node pairs."""
    rows = np.concatenate([i, j, i, j])
    cols = np.concatenate([i, j, j, i])
    values = np.concatenate([np.broadcast_to(a, i.shape), np.broadcast_to(a, i.shape),
                             np.broadcast_to(b, i.shape), np.broadcast_to(b, i.shape)])
    return Triplets(rows, cols, values)


def _diagonal(dofs, values) -> Triplets:
    dofs = np.asarray(dofs, dtype=np.intp)
    return Triplets(dofs, dofs, np.broadcast_to(np.asarray(values, dtype=float), dofs.shape)
                    .astype(float))


_NONE = Triplets(_EMPTY_I, _EMPTY_I, _EMPTY_F)


def _shaft_elements(model: Model, nodes: Nodes):
    for name, shaft in model.shafts.items():
        first = nodes.shaft_offsets[name]
        material = model.materials[shaft.material]
        for index, section in enumerate(shaft.sections):
            i = np.arange(first, first + section.elements, dtype=np.intp)
            k_e, m_e = elements.shaft_element(material, section)
            yield Element(f"{name}.sections.{index}", "shaft section",
                          _pair(i, i + 1, k_e, -k_e), _pair(i, i + 1, 2 * m_e, m_e))
            first += section.elements


def _discrete_elements(model: Model, nodes: Nodes):
    for name, disk in model.disks.items():
        if disk.at is None:
            dofs = [nodes.index[name]]
        else:
            dofs = [nodes.resolve(ref, path=f"disks.{name}.at") for ref in disk.at]
        yield Element(name, "disk", _NONE, _diagonal(dofs, disk.inertia / len(dofs)))
    for name, spring in model.springs.items():
        ends = [None if ref == GROUND else nodes.resolve(ref, path=f"springs.{name}.between")
                for ref in spring.between]
        k = spring.stiffness
        if None in ends:
            dof = ends[0] if ends[1] is None else ends[1]
            block = _diagonal([dof], k)
        else:
            block = _pair(np.array([ends[0]]), np.array([ends[1]]), k, -k)
        yield Element(name, "spring", block, _NONE)


def _mesh_dofs(mesh, nodes: Nodes, name: str):
    return [None if gear.ground else nodes.resolve(gear.at, path=f"gear_meshes.{name}.{role}")
            for role, gear in (("pinion", mesh.pinion), ("wheel", mesh.wheel))]


def _mesh_elements(model: Model, nodes: Nodes):
    for name, mesh in model.gear_meshes.items():
        dofs = _mesh_dofs(mesh, nodes, name)
        block = elements.mesh_block(mesh)
        kept = [i for i, dof in enumerate(dofs) if dof is not None]
        local = np.array(kept)
        rows = np.repeat([dofs[i] for i in kept], len(kept)).astype(np.intp)
        cols = np.tile([dofs[i] for i in kept], len(kept)).astype(np.intp)
        values = block[np.ix_(local, local)].ravel()
        yield Element(name, "gear mesh", Triplets(rows, cols, values), _NONE)


def _stack(parts: list[Triplets]):
    rows = np.concatenate([p.rows for p in parts])
    cols = np.concatenate([p.cols for p in parts])
    values = np.concatenate([p.values for p in parts])
    owner = np.concatenate([np.full(len(p.rows), e, dtype=np.intp) for e, p in enumerate(parts)])
    return rows, cols, values, owner


def _selector(owner: np.ndarray, n_elements: int) -> csr_matrix:
    n = len(owner)
    return csr_matrix((np.ones(n), (owner, np.arange(n))), shape=(n_elements, n))


def _positions(model: Model) -> dict[str, np.ndarray]:
    out = {}
    for name, shaft in model.shafts.items():
        steps = [np.full(s.elements, s.length / s.elements) for s in shaft.sections]
        out[name] = np.concatenate([[0.0], np.cumsum(np.concatenate(steps))])
    return out


def _topology(model: Model, nodes: Nodes, elems: tuple[Element, ...]):
    """Bodies, mesh links, and one rigid-body shape per part not tied to the frame."""
    joined = [e.stiffness for e in elems if e.kind in ("shaft section", "spring")]
    r = np.concatenate([t.rows for t in joined] or [_EMPTY_I])
    c = np.concatenate([t.cols for t in joined] or [_EMPTY_I])
    n_bodies, body = bodies(nodes.n_dof, r, c)
    grounded = np.zeros(n_bodies, dtype=bool)
    for name, spring in model.springs.items():
        if GROUND in spring.between:
            ref = spring.between[0] if spring.between[1] == GROUND else spring.between[1]
            grounded[body[nodes.resolve(ref, path=f"springs.{name}")]] = True
    teeth_links, radius_links = [], []
    for name, mesh in model.gear_meshes.items():
        p, w = _mesh_dofs(mesh, nodes, name)
        if p is None or w is None:
            grounded[body[w if p is None else p]] = True
            continue
        sign = -elements.mesh_sign(mesh)
        teeth_links.append(Link(body[p], body[w], sign * mesh.pinion.teeth / mesh.wheel.teeth,
                                name))
        radius_links.append(Link(body[p], body[w], float(elements.mesh_ratio(mesh)), name))
    parts_seen = np.zeros(n_bodies, dtype=bool)
    shapes = []
    for start in range(n_bodies):
        if parts_seen[start]:
            continue
        values = propagate(n_bodies, radius_links, start, what="pitch-radius ratios")
        part = ~np.isnan(values)
        parts_seen |= part
        if not grounded[part].any():
            shapes.append(np.nan_to_num(values[body], nan=0.0))
    rigid = np.column_stack(shapes) if shapes else np.zeros((nodes.n_dof, 0))
    return body, tuple(teeth_links), rigid


def assemble(model: Model, *, check: bool = True) -> System:
    """Assemble the global mass and stiffness matrices of a model.

    Parameters
    ----------
    model
        The drivetrain.
    check
        Validate the model first (:func:`torvib.validate.validate`). Turn off only for a
        model already validated, e.g. in a parameter sweep.

    Returns
    -------
    System
        M = sum of shaft mass blocks + disks, K = shaft blocks + springs + gear meshes
        (theory.md eq. in section 5), in CSR form.
    """
    if check:
        nodes = validate(model)
    else:
        from .nodes import number_nodes

        nodes = number_nodes(model)
    elems = (*_shaft_elements(model, nodes), *_discrete_elements(model, nodes),
             *_mesh_elements(model, nodes))
    n = nodes.n_dof
    energy = {}
    matrices = {}
    for which, attr in (("strain", "stiffness"), ("kinetic", "mass")):
        rows, cols, values, owner = _stack([getattr(e, attr) for e in elems])
        matrices[attr] = csr_matrix((values, (rows, cols)), shape=(n, n))
        energy[which] = (rows, cols, values, _selector(owner, len(elems)))
    diagonal = matrices["mass"].diagonal()
    if np.any(diagonal <= 0):
        label = nodes.labels[int(np.argmin(diagonal))]
        raise ModelError(f"node '{label}' has no inertia: the mass matrix is singular")
    body, links, rigid = _topology(model, nodes, elems)
    return System(model=model, nodes=nodes, mass=matrices["mass"],
                  stiffness=matrices["stiffness"], elements=elems, positions=_positions(model),
                  body=body, mesh_links=links, rigid_shapes=rigid, _energy=energy)
