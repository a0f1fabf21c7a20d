"""Modal reduction of a train for a transient run, with static correction.

The equations of motion M phi'' + C phi' + K phi = T(t, phi, phi') are integrated in modal
coordinates phi = Phi_r q over the rigid-body modes and the flexible modes up to a cutoff
frequency; the modes above it respond quasi-statically to the applied torques and enter the
outputs through the residual flexibility G_res = sum_(truncated j) phi_j phi_j^T / lambda_j
(static correction, the "mode-acceleration" form). Why:

- the finite-element discretisation puts modes at many kHz (17 kHz in the mill example)
  that no start-up or fault excites; integrated explicitly, they would force steps of
  microseconds, and an implicit integrator in physical coordinates would still control the
  error of the large rigid rotation (thousands of rad) together with twists of milliradians;
- in modal coordinates the rigid rotation and each mode's deformation are separate state
  variables, so the error control sees the twists at their own scale, and the reduced
  system is not stiff: DOP853 (explicit, 8th order) takes steps set by the physics.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..analysis._modal import DENSE_LIMIT, Modes, modal
from ..fe._assembly import System, assemble
from ..model._types import Disk, Model

if TYPE_CHECKING:
    from scipy.sparse import csr_matrix


def turning_ground(model: Model) -> Model:
    """The model with its ground gears on one rigid body (``transient.ground_gears``).

    Every gear with ``ground: true`` moves to a new rigid node named after the section, of
    the given inertia: a mill's girth gear that the modal model takes as the frame turns
    with the mill in the run.
    """
    spec = model.transient.ground_gears if model.transient is not None else None
    if spec is None:
        return model
    meshes = {}
    for name, mesh in model.gear_meshes.items():
        changes = {}
        for role in ("pinion", "wheel"):
            gear = getattr(mesh, role)
            if gear.ground:
                changes[role] = dataclasses.replace(gear, ground=False, at=spec.name)
        meshes[name] = dataclasses.replace(mesh, **changes) if changes else mesh
    disks = {**model.disks, spec.name: Disk(inertia=spec.inertia)}
    return dataclasses.replace(model, gear_meshes=meshes, disks=disks)


@dataclass(frozen=True, eq=False)
class Reduction:
    """The modal basis of a run.

    Attributes
    ----------
    system : System
        The assembled (possibly ground-gear-augmented) model.
    modes : Modes
        The computed modes.
    kept : numpy.ndarray
        Indices (into ``modes``) of the integrated modes: all rigid-body modes and the
        flexible ones up to ``cutoff_hz``.
    cutoff_hz : float
    shapes : numpy.ndarray
        ``n_dof x r``: the integrated mass-normalised modes Phi_r.
    eigenvalues : numpy.ndarray
        Their lambda = omega^2.
    residual : numpy.ndarray
        ``n_dof x n_forced``: G_res columns at the forced DOFs (static correction).
    complete : bool
        Whether every mode of the model was computed.
    """

    system: System
    modes: Modes
    kept: np.ndarray
    cutoff_hz: float
    shapes: np.ndarray
    eigenvalues: np.ndarray
    residual: np.ndarray
    complete: bool

    @property
    def n_kept(self) -> int:
        return len(self.kept)

    @property
    def rigid(self) -> np.ndarray:
        return self.modes.rigid[self.kept]


def _sparse_modes(system: System, cutoff_hz: float) -> Modes:
    n = system.n_dof
    count = min(n, system.n_rigid + 24)
    while True:
        modes = modal(system, n_modes=count, solver="sparse")
        if modes.frequencies_hz[-1] > cutoff_hz or count >= n:
            return modes
        count = min(n, 2 * count)


def _flexible_pseudo_inverse(system: System, loads: np.ndarray) -> np.ndarray:
    """x with K x = P F and x M-orthogonal to the rigid-body modes (P removes the rigid-body
    part of F as inertial load), for each column F of ``loads``."""
    from scipy.sparse.linalg import splu

    shapes = system.rigid_shapes
    k = system.stiffness.tocsc()
    free = np.ones(system.n_dof, dtype=bool)
    balanced = loads.copy()
    if shapes.shape[1]:
        m_shapes = system.mass @ shapes
        norms = np.einsum("ij,ij->j", shapes, m_shapes)
        balanced -= m_shapes @ ((shapes.T @ loads) / norms[:, None])
        for j in range(shapes.shape[1]):
            free[int(np.argmax(np.abs(shapes[:, j])))] = False
    x = np.zeros_like(loads)
    lu = splu(k[free][:, free].tocsc())
    x[free] = lu.solve(balanced[free])
    if shapes.shape[1]:
        m_shapes = system.mass @ shapes
        norms = np.einsum("ij,ij->j", shapes, m_shapes)
        x -= shapes @ ((m_shapes.T @ x) / norms[:, None])
    return x


def reduce(system: System, forced: np.ndarray, cutoff_hz: float) -> Reduction:
    """Modes up to ``cutoff_hz`` and the residual flexibility at the ``forced`` DOFs."""
    n = system.n_dof
    complete = n <= DENSE_LIMIT
    modes = modal(system) if complete else _sparse_modes(system, cutoff_hz)
    complete = complete or len(modes.eigenvalues) == n
    f = modes.frequencies_hz
    keep = modes.rigid | (f <= cutoff_hz)
    flexible = np.flatnonzero(~modes.rigid)
    if len(flexible) and not keep[flexible].any():
        keep[flexible[0]] = True  # always integrate the lowest flexible mode
    kept = np.flatnonzero(keep)
    shapes = modes.shapes[:, kept]
    values = modes.eigenvalues[kept]
    if complete:
        cut = np.flatnonzero(~keep & ~modes.rigid)
        phi_cut = modes.shapes[:, cut]
        residual = (phi_cut / modes.eigenvalues[cut]) @ phi_cut[forced].T
    else:
        unit = np.zeros((n, len(forced)))
        unit[forced, np.arange(len(forced))] = 1.0
        flex = ~modes.rigid[kept]
        phi = shapes[:, flex]
        residual = _flexible_pseudo_inverse(system, unit) - (phi / values[flex]) @ phi[forced].T
    return Reduction(system=system, modes=modes, kept=kept, cutoff_hz=float(cutoff_hz),
                     shapes=shapes, eigenvalues=values, residual=residual, complete=complete)


def dominant_omega(modes: Modes) -> np.ndarray:
    """Per element, the angular frequency [rad/s] of the flexible mode in which the element
    holds its largest share of strain energy (NaN for elements with no stiffness)."""
    flexible = np.flatnonzero(~modes.rigid)
    out = np.full(len(modes.element_names), np.nan)
    if not len(flexible):
        return out
    shares = modes.strain_energy[flexible]
    best = np.argmax(shares, axis=0)
    has = shares.max(axis=0) > 0
    out[has] = modes.omega[flexible[best[has]]]
    return out


def equivalent_viscous(system: System, h_values: np.ndarray,
                       omega_e: np.ndarray) -> csr_matrix:
    """sum_e (eta_e / omega_e) K_e: the equivalent viscous form of the hysteretic triplets
    ``h_values`` (eta K on the K pattern), each element at its own frequency ``omega_e``."""
    from scipy.sparse import csr_matrix

    t = system.layout.k
    scale = np.zeros(len(h_values))
    for e, (start, stop) in enumerate(t.span):
        if stop > start and np.isfinite(omega_e[e]) and omega_e[e] > 0:
            scale[start:stop] = 1.0 / omega_e[e]
    return csr_matrix((h_values * scale, (t.rows, t.cols)), shape=(system.n_dof,) * 2)


def prepare(model: Model) -> System:
    """The system a run integrates: the model with turning ground gears, assembled."""
    augmented = turning_ground(model)
    return assemble(augmented, check=augmented is model)
