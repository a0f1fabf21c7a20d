"""Model -> sparse M and K with DOF labels and the blocks of every element (theory.md section 5).

Every element contributes coordinate triplets (row, column, value) to K and M; the global
matrices are their sums. A triplet's value is one of its element's coefficients times a
fixed pattern factor (k_e times +1 or -1 for a shaft element, m_e times 2 or 1, ...), so the
topology (rows, columns, patterns: the :class:`Structure`) is computed once per drivetrain
layout and a change of parameter values only recomputes the few coefficients. The triplets
are kept per element: a mode's energy in an element is v^T K_e v, and the sensitivities need
the blocks that a parameter touches.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import ModelError
from ..model._frozen import freeze_arrays
from ..model._nodes import Nodes, number_nodes
from ..model._origin import located
from ..model._types import GROUND, Model
from ..model._validate import validate
from . import _elements as el
from ._elements import coefficients, triplet_values
from ._graph import Link
from ._layout import Structure, node_positions, structure
from ._links import check_loops, mesh_links, rigid_shapes
from ._patterns import Pattern

if TYPE_CHECKING:  # scipy.sparse is imported where a sparse matrix is asked for
    from scipy.sparse import csr_matrix


@dataclass(frozen=True, eq=False)
class Triplets:
    """A symmetric matrix contribution in coordinate form (all entries, both triangles)."""

    rows: np.ndarray
    cols: np.ndarray
    values: np.ndarray


@dataclass(frozen=True, eq=False)
class Element:
    """One named model element and its contributions to K and M.

    ``kind`` is ``"shaft section"``, ``"disk"``, ``"spring"``, ``"rigid joint"`` (no
    triplets: a constraint) or ``"gear mesh"``; ``name`` is
    the element's key path without its group (``input.sections.2``, ``motor``,
    ``pencoflex``, ``stage_1``).
    """

    name: str
    kind: str
    stiffness: Triplets
    mass: Triplets


@dataclass(frozen=True, eq=False)
class System:
    """The assembled torsional model.

    Attributes
    ----------
    model : Model
    layout : Structure
        Topology: DOF numbering, triplet positions, bodies (shared by all models with the
        same layout).
    k_values, m_values : numpy.ndarray
        Values of the K and M triplets of the layout.
    rigid_shapes : numpy.ndarray
        ``n_dof x n_rigid``: one rigid-body motion per free part (K v = 0), not normalised.
    """

    model: Model
    layout: Structure
    k_values: np.ndarray
    m_values: np.ndarray
    rigid_shapes: np.ndarray

    def __post_init__(self) -> None:
        freeze_arrays(self, "k_values", "m_values", "rigid_shapes")

    @property
    def nodes(self) -> Nodes:
        return self.layout.nodes

    @property
    def dof_labels(self) -> tuple[str, ...]:
        return self.layout.nodes.labels

    @property
    def n_dof(self) -> int:
        return self.layout.nodes.n_dof

    @property
    def n_rigid(self) -> int:
        return self.rigid_shapes.shape[1]

    @property
    def n_free(self) -> int:
        """Independent DOFs: ``n_dof`` less those removed by rigid joints (the modes)."""
        return self.layout.n_free

    @property
    def constrained(self) -> bool:
        """True where rigid joints tie DOFs together (or to the ground)."""
        return self.layout.n_free != self.layout.nodes.n_dof

    @cached_property
    def constraint(self) -> csr_matrix:
        """T, ``n_dof x n_free``: theta = T q. Row i has a 1 in the column of the independent
        DOF that node i turns with (no entry for a node rigidly fixed to the ground)."""
        from scipy.sparse import csr_matrix

        free = np.flatnonzero(self.layout.reduced >= 0)
        return csr_matrix((np.ones(len(free)), (free, self.layout.reduced[free])),
                          shape=(self.n_dof, self.n_free))

    def reduce(self, matrix: Any) -> Any:
        """T^T A T for a full ``n_dof x n_dof`` matrix (dense or sparse, real or complex)."""
        t = self.constraint
        if isinstance(matrix, np.ndarray):
            return np.asarray(t.T @ (t.T @ matrix.T).T)
        return (t.T @ matrix @ t).tocsr()

    def expand(self, reduced_shapes: np.ndarray) -> np.ndarray:
        """theta = T q: shapes over the independent DOFs to every node (``n_dof x k``)."""
        return np.asarray(self.constraint @ reduced_shapes)

    def restrict(self, shapes: np.ndarray) -> np.ndarray:
        """q from theta = T q (one representative node per independent DOF)."""
        return shapes[self.layout.representative]

    @property
    def element_names(self) -> tuple[str, ...]:
        return self.layout.names

    @cached_property
    def positions(self) -> dict[str, np.ndarray]:
        """Axial coordinate [m] of each node of each shaft, for plots (from this model's
        section lengths; the shared layout holds no values)."""
        return node_positions(self.model)

    @property
    def body(self) -> np.ndarray:
        """For each DOF, the index of the rigidly joined body it belongs to."""
        return self.layout.body

    @property
    def n_bodies(self) -> int:
        """Number of rigidly joined bodies (:attr:`body` runs over 0..n_bodies - 1)."""
        return self.layout.n_bodies

    @cached_property
    def mesh_links(self) -> tuple[Link, ...]:
        """Teeth-ratio links between bodies, one per mesh between two nodes:
        n_w = -s (z_p / z_w) n_p (theory.md section 4)."""
        return mesh_links(self.model, self.layout, el.teeth_ratio)

    @cached_property
    def stiffness(self) -> csr_matrix:
        """K [N m/rad], sparse, symmetric."""
        from scipy.sparse import csr_matrix

        t = self.layout.k
        return csr_matrix((self.k_values, (t.rows, t.cols)), shape=(self.n_dof,) * 2)

    @cached_property
    def mass(self) -> csr_matrix:
        """M [kg m^2], sparse, symmetric."""
        from scipy.sparse import csr_matrix

        t = self.layout.m
        return csr_matrix((self.m_values, (t.rows, t.cols)), shape=(self.n_dof,) * 2)

    def dense(self) -> tuple[np.ndarray, np.ndarray]:
        """(K, M) as dense arrays (for small models), computed once."""
        return self._dense

    @cached_property
    def _dense(self) -> tuple[np.ndarray, np.ndarray]:
        n = self.n_dof

        def accumulate(t: Pattern, v: np.ndarray) -> np.ndarray:
            if np.isrealobj(v):
                return np.bincount(t.flat, weights=v, minlength=n * n).reshape(n, n)
            return (np.bincount(t.flat, weights=v.real, minlength=n * n)
                    + 1j * np.bincount(t.flat, weights=v.imag, minlength=n * n)).reshape(n, n)

        return accumulate(self.layout.k, self.k_values), accumulate(self.layout.m, self.m_values)

    @cached_property
    def element_coefficients(self) -> tuple[np.ndarray, np.ndarray]:
        """(k, m): the element coefficients before their patterns (computed once)."""
        return coefficients(self.model, self.layout)

    @cached_property
    def elements(self) -> tuple[Element, ...]:
        """Every element with its own K and M triplets."""
        out = []
        k, m = self.layout.k, self.layout.m
        for e, (name, kind) in enumerate(zip(self.layout.names, self.layout.kinds,
                                             strict=True)):
            ks, ms = slice(*k.span[e]), slice(*m.span[e])
            out.append(Element(name, kind,
                               Triplets(k.rows[ks], k.cols[ks], self.k_values[ks]),
                               Triplets(m.rows[ms], m.cols[ms], self.m_values[ms])))
        return tuple(out)

    def element_energies(self, shapes: np.ndarray, which: str) -> np.ndarray:
        """v^T A_e v for every element e and every column v of ``shapes``.

        ``which`` is ``"strain"`` (A = K) or ``"kinetic"`` (A = M). Returns
        ``(n_modes, n_elements)``.
        """
        t, values = (self.layout.k, self.k_values) if which == "strain" else (
            self.layout.m, self.m_values)
        products = shapes[t.rows] * shapes[t.cols] * values[:, None]
        out = np.zeros((len(self.layout.names), shapes.shape[1]), dtype=products.dtype)
        if len(t.nonempty):
            out[t.nonempty] = np.add.reduceat(products, t.starts, axis=0)
        return out.T


@located
def assemble(model: Model, *, check: bool = True) -> System:
    """Assemble the global mass and stiffness matrices of a model.

    Parameters
    ----------
    model : Model
        The drivetrain.
    check : bool
        Validate the model first (:func:`torvib.validate`). Turn off only for a
        model already validated, e.g. in a parameter sweep, or for complex-step values.

    Returns
    -------
    System
        M [kg m^2] = sum of shaft mass blocks + disks, K [N m/rad] = shaft blocks + springs +
        gear meshes (theory.md section 5), as triplets on the model's layout, with the DOF
        labels, the elements and their blocks, and one rigid-body shape per free part.

    Raises
    ------
    ModelError
        An invalid model, a node without inertia, or meshes whose teeth ratios lock a loop.

    Examples
    --------
    >>> system = torvib.assemble(torvib.load("examples/mill-side-drive.yaml"))
    >>> system.n_dof, system.n_rigid          # the girth gears tie the mill to the frame
    (54, 0)
    >>> system.dof_labels[:3], system.element_names[0]
    (('input.0', 'input.1', 'input.2'), 'input.sections.0')
    >>> torvib.assemble(torvib.load("examples/propeller-drive.yaml")).n_rigid
    1
    """
    nodes = validate(model) if check else number_nodes(model)
    layout = structure(model, nodes)
    k_values, m_values = triplet_values(model, layout)
    if check:
        on_diagonal = layout.m.diagonal
        diagonal = np.bincount(layout.m.rows[on_diagonal], weights=m_values[on_diagonal],
                               minlength=nodes.n_dof)
        if not np.all(diagonal > 0):
            label = nodes.labels[int(np.argmin(np.nan_to_num(diagonal, nan=-1.0)))]
            raise ModelError(f"node '{label}' has no inertia: the mass matrix is singular "
                             f"(its mass {float(diagonal[nodes.index[label]]):.3g} kg*m^2; "
                             f"the shaft's density, diameters or element lengths are too small)"
                             if "." in label else
                             f"node '{label}' has no inertia: the mass matrix is singular",
                             path=_node_path(model, label))
    system = System(model=model, layout=layout, k_values=k_values, m_values=m_values,
                    rigid_shapes=rigid_shapes(model, layout))
    if check:
        check_loops(system.mesh_links, int(system.body.max()) + 1)
    return system


def _node_path(model: Model, label: str) -> str:
    """The key path of the element that owns a node: a shaft, or a rigid body's disk."""
    shaft, dot, _ = label.rpartition(".")
    if dot and shaft in model.shafts:
        return f"shafts.{shaft}"
    return f"disks.{label}.inertia"


__all__ = ["GROUND", "Element", "System", "Triplets", "assemble"]
