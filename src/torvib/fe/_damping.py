"""Damping matrices of the elements (dynamics.md section 1) and the torque of every element.

- Viscous C [N m s/rad]: dampers between nodes or to the frame, disks' absolute damping to
  the frame, springs' parallel viscous damping, and Rayleigh damping a M + b K.
- Hysteretic H [N m/rad]: sum of eta_e K_e over the elements, with eta_e the material's loss
  factor on shaft elements, a spring's loss factor (or its relative damping psi / (2 pi)), a
  mesh's loss factor. The dynamic stiffness is K + i H + i omega C - omega^2 M.

Both come from coordinate triplets on the layout (:class:`~torvib.fe._layout.Structure`):
C from its own pattern ``layout.c`` (coefficient x pattern, as K and M), H on the pattern of
K, each triplet's value times its element's loss factor. Modal damping needs the modes: see
:func:`torvib.analysis.modal_damping`.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING, Any

import numpy as np

from ..model._types import Model
from ._assembly import System
from ._layout import Structure
from ._patterns import Pattern

if TYPE_CHECKING:  # scipy.sparse is imported on use: the dense path never needs it
    from scipy.sparse import csr_matrix


def _pattern(pattern: Pattern | None) -> Pattern:
    """A damping or torque pattern of the layout (always built by the layout)."""
    assert pattern is not None
    return pattern


def damping_coefficients(model: Model, layout: Structure) -> tuple[np.ndarray, np.ndarray]:
    """Coefficients of the viscous triplets ``layout.c`` and one loss factor per K
    coefficient (in the order of :func:`torvib.fe.coefficients`).

    Parameters
    ----------
    model : Model
        The drivetrain whose damping values fill the coefficients.
    layout : Structure
        Its layout (``System.layout``).

    Returns
    -------
    tuple of numpy.ndarray
        (c, eta): c [N m s/rad], per disk its damping to the frame over the nodes it is
        spread on, per spring its parallel viscous damping, per damper its coefficient;
        eta [-], per shaft section its material's loss factor, per spring its loss factor or
        psi / (2 pi), per gear mesh its loss factor (for each of its three coefficients)
        (dynamics.md section 1).

    Examples
    --------
    >>> model = torvib.load("examples/propeller-drive.yaml")
    >>> c, eta = torvib.damping_coefficients(model, torvib.assemble(model).layout)
    >>> float(c.max())                     # the propeller in water, dT/domega
    180000.0
    >>> print(f"{eta.max():.4f}")          # the coupling's psi / (2 pi) = 0.8 / (2 pi)
    0.1273
    """
    c_coef: list[float] = []
    eta: list[float] = []
    for shaft in model.shafts.values():
        eta.extend([model.materials[shaft.material].loss_factor] * len(shaft.sections))
    for disk in model.disks.values():
        c_coef.append(disk.damping / (1 if disk.at is None else len(disk.at)))
    for spring in model.springs.values():
        if spring.rigid:  # a constraint: no K or C coefficient
            continue
        c_coef.append(spring.damping)
        eta.append(spring.hysteretic_loss_factor)
    for mesh in model.gear_meshes.values():
        eta.extend([mesh.loss_factor] * 3)
    for damper in model.dampers.values():
        c_coef.append(damper.coefficient)
    return np.array(c_coef, dtype=float), np.array(eta, dtype=float)


@dataclass(frozen=True, eq=False)
class DampingMatrices:
    """The viscous and hysteretic damping of a system (modal damping not included).

    Attributes
    ----------
    system : System
    c_coefficients : numpy.ndarray
        Element viscous coefficients (see :func:`damping_coefficients`).
    loss_factors : numpy.ndarray
        eta of every K coefficient.
    c_values : numpy.ndarray
        Values of the triplets ``system.layout.c`` (element dampers, no Rayleigh part).
    h_values : numpy.ndarray
        Values of H on the triplets of K: eta_e times the K triplet.
    rayleigh_mass, rayleigh_stiffness : float
        a [1/s] and b [s] of C += a M + b K.
    """

    system: System
    c_coefficients: np.ndarray
    loss_factors: np.ndarray
    c_values: np.ndarray
    h_values: np.ndarray
    rayleigh_mass: float = 0.0
    rayleigh_stiffness: float = 0.0

    @property
    def has_viscous(self) -> bool:
        """Whether C is not zero."""
        return bool(np.any(self.c_values) or self.rayleigh_mass or self.rayleigh_stiffness)

    @property
    def has_hysteretic(self) -> bool:
        """Whether H is not zero."""
        return bool(np.any(self.h_values))

    @cached_property
    def element_viscous(self) -> csr_matrix:
        """The elements' viscous damping matrix [N m s/rad] (without Rayleigh)."""
        t = _pattern(self.system.layout.c)
        from scipy.sparse import csr_matrix

        return csr_matrix((self.c_values, (t.rows, t.cols)), shape=(self.system.n_dof,) * 2)

    @cached_property
    def viscous(self) -> csr_matrix:
        """C = element dampers + a M + b K [N m s/rad], sparse, symmetric."""
        c = self.element_viscous
        if self.rayleigh_mass:
            c = c + self.rayleigh_mass * self.system.mass
        if self.rayleigh_stiffness:
            c = c + self.rayleigh_stiffness * self.system.stiffness
        from scipy.sparse import csr_matrix

        return csr_matrix(c)

    @cached_property
    def hysteretic(self) -> csr_matrix:
        """H = sum eta_e K_e [N m/rad], sparse, symmetric."""
        t = self.system.layout.k
        from scipy.sparse import csr_matrix

        return csr_matrix((self.h_values, (t.rows, t.cols)), shape=(self.system.n_dof,) * 2)

    def dense(self) -> tuple[np.ndarray, np.ndarray]:
        """(C, H) as dense arrays (for small models; accumulated from the triplets, no
        sparse matrix)."""
        system = self.system
        n = system.n_dof
        c: np.ndarray = np.bincount(_pattern(system.layout.c).flat, weights=self.c_values,
                                    minlength=n * n).reshape(n, n)
        h: np.ndarray = np.bincount(system.layout.k.flat, weights=self.h_values,
                                    minlength=n * n).reshape(n, n)
        if self.rayleigh_mass or self.rayleigh_stiffness:
            k, m = system.dense()
            c = c + self.rayleigh_mass * m + self.rayleigh_stiffness * k
        return c, h


def damping_matrices(system: System) -> DampingMatrices:
    """The viscous matrix C and the hysteretic matrix H of an assembled model.

    Parameters
    ----------
    system : System
        The assembled model (:func:`torvib.assemble`).

    Returns
    -------
    DampingMatrices
        C [N m s/rad] = sum of element dampers (dampers, disks to the frame, springs' viscous
        part) + a M + b K (Rayleigh, the model's ``damping.rayleigh``) and H [N m/rad] =
        sum eta_e K_e (dynamics.md section 1), as triplet values (``c_values``,
        ``h_values``) and as matrices (``viscous``, ``hysteretic``, ``dense()``). Modal
        damping is not included (:func:`torvib.modal_damping`).

    Examples
    --------
    >>> system = torvib.assemble(torvib.load("examples/propeller-drive.yaml"))
    >>> damping = torvib.damping_matrices(system)
    >>> damping.has_viscous, damping.has_hysteretic
    (True, True)
    >>> c, h = damping.dense()
    >>> i = system.dof_labels.index("propeller_shaft.48")   # the propeller's node
    >>> float(c[i, i])
    180000.0
    """
    model, layout = system.model, system.layout
    c_coef, eta = damping_coefficients(model, layout)
    c_pattern = _pattern(layout.c)
    c_values = c_coef[c_pattern.coefficient] * c_pattern.pattern
    h_values = system.k_values * eta[layout.k.coefficient]
    return DampingMatrices(system=system, c_coefficients=c_coef, loss_factors=eta,
                           c_values=c_values, h_values=h_values,
                           rayleigh_mass=model.damping.rayleigh_mass,
                           rayleigh_stiffness=model.damping.rayleigh_stiffness)


@dataclass(frozen=True, eq=False)
class TorqueRows:
    """The torque of every element as rows acting on the DOF amplitudes.

    Row r belongs to element ``element[r]`` (an index into ``system.elements``); element e
    has rows ``spans[e]`` (one per finite element of a shaft section, one for a spring, a
    damper, a mesh; none for a disk). For an angle amplitude x at omega [rad/s]:

        T = (1 + i eta) (elastic @ x) + i omega (viscous @ x)

    the elastic torque of the element's own stiffness with its loss factor, plus its own
    viscous damping (global modal and Rayleigh damping is not attributed to elements). A
    shaft element or spring between nodes a, b carries k (x_b - x_a); a spring to the frame
    k x; a mesh its pinion torque c r_p^2 x_p + s c r_p r_w x_w (a transmission error e adds
    -k (1 + i eta) cos(alpha) cos(beta) r_p e, which the caller adds).

    Attributes
    ----------
    element : numpy.ndarray
        Element index of each row.
    spans : tuple of (int, int)
        Rows of each element.
    elastic, viscous : scipy.sparse.csr_matrix
        ``n_rows x n_dof`` [N m/rad], [N m s/rad].
    loss_factor : numpy.ndarray
        eta of each row.
    """

    element: np.ndarray
    spans: tuple[tuple[int, int], ...]
    elastic: Any  # scipy.sparse.csr_matrix (not imported on the dense path)
    viscous: Any  # scipy.sparse.csr_matrix
    loss_factor: np.ndarray

    @property
    def n_rows(self) -> int:
        return len(self.element)

    def torques(self, x: np.ndarray, omega: float | np.ndarray = 0.0) -> np.ndarray:
        """Row torques for amplitudes ``x`` (``n_dof`` or ``n_dof x n``; omega a scalar or
        one per column)."""
        eta = self.loss_factor if x.ndim == 1 else self.loss_factor[:, None]
        return (1.0 + 1j * eta) * (self.elastic @ x) + 1j * omega * (self.viscous @ x)


def torque_rows(system: System, damping: DampingMatrices | None = None) -> TorqueRows:
    """The element torque rows of a system: the torque of every element from DOF amplitudes.

    Parameters
    ----------
    system : System
        The assembled model (:func:`torvib.assemble`).
    damping : DampingMatrices, optional
        Its damping (:func:`torvib.damping_matrices`), if already built.

    Returns
    -------
    TorqueRows
        Sparse rows over the DOFs: ``elastic`` [N m/rad] and ``viscous`` [N m s/rad] with
        each row's loss factor, so that ``torques(x, omega)`` gives the complex torque
        (1 + i eta) (elastic @ x) + i omega (viscous @ x) [N m] of every row; ``spans[e]``
        are the rows of element e (dynamics.md section 2).

    Examples
    --------
    The motor shaft's torque in the mill's static state, -P / omega:

    >>> system = torvib.assemble(torvib.load("examples/mill-side-drive.yaml"))
    >>> rows = torvib.torque_rows(system)
    >>> static = torvib.static_torques(system, rows=rows)
    >>> start, stop = rows.spans[system.element_names.index("motor_shaft")]
    >>> round(float(rows.torques(static.angles)[start].real) / 1e3, 2)
    -57.87
    """
    layout = system.layout
    damping = damping_matrices(system) if damping is None else damping
    k_coef = _k_coefficients(system)
    n_rows, n = layout.n_torques, system.n_dof
    tk, tc = _pattern(layout.tk), _pattern(layout.tc)
    from scipy.sparse import csr_matrix

    elastic = csr_matrix((k_coef[tk.coefficient] * tk.pattern, (tk.rows, tk.cols)),
                         shape=(n_rows, n))
    viscous = csr_matrix((damping.c_coefficients[tc.coefficient] * tc.pattern,
                          (tc.rows, tc.cols)), shape=(n_rows, n))
    eta = np.zeros(n_rows)
    eta[tk.rows] = damping.loss_factors[tk.coefficient]
    assert layout.torque_element is not None  # built with the layout
    return TorqueRows(element=layout.torque_element, spans=layout.torque_rows,
                      elastic=elastic, viscous=viscous, loss_factor=eta)


def _k_coefficients(system: System) -> np.ndarray:
    """The K coefficients of the system (computed once per system)."""
    return system.element_coefficients[0]
