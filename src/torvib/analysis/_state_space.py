"""The damped state space in the coordinates of the undamped modes (dynamics.md section 1).

One builder for the damped modes (:func:`torvib.damped_modes`: its roots and shapes) and for
the forced response's state-space expansion (``torvib.forced``: the solution of
Z(omega) x = F in all 2n complex modes), so that a response solves it once.

With x = Phi q over mass-normalised undamped modes (Phi^T M Phi = I),
(s^2 M + s C + K + i H) x = F becomes

    (s^2 I + s C_q + K_q) q = Phi^T F,   K_q = Phi^T (K + i H) Phi,  C_q = Phi^T C Phi

(C_q with the modal damping), and in the state z = (q, s q / omega_0), scaled by the mean
undamped eigenvalue omega_0^2, the standard eigenproblem

    A = [[0, I], [-K_q / omega_0^2, -C_q / omega_0]],   A V = V diag(mu),  lambda = omega_0 mu

(LAPACK's geev through NumPy: 1.2 s at 450 DOF, against 14 s for QZ on the physical pencil).
Over the complete basis of a model this is a change of coordinates: exact for non-proportional
damping.

Free rigid-body modes (K r = C r = 0: a double root at 0, a Jordan block) are left out of the
eigenproblem: M-orthogonal to the others and coupled to none, they are split off exactly.
In the rigid-body rows and columns of K_q the products' round-off (eps ||K||, where K r = H r
= 0 holds by the topology, as :func:`torvib.modal` sets their eigenvalues to exactly 0) is
set to zero: it would couple a large rigid-body motion into the lowest modes (a residual
||Z x - F|| / ||F|| of 1e-7 on a 7-DOF chain with a damped rigid-body mode, 1e-12 without).
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property

import numpy as np

from ..fe._assembly import System
from ..fe._damping import DampingMatrices
from ..model._frozen import freeze_arrays
from ._modal import Modes, modal
from ._modal_damping import ModalDamping, dense_products

CLASSICAL_TOL = 1e-10
"""Largest coupling term of Phi^T C Phi and Phi^T H Phi, relative to their largest diagonal
term, that still counts as classical damping (the modes then decouple; the roots are the
coupled problem's to about that relative size)."""

FREE_TOL = 1e-12
"""Largest |Phi^T C r|, relative to the largest term of Phi^T C Phi, of a rigid-body mode r
that counts as undamped (free): Rayleigh stiffness damping b K r is round-off, not zero."""


def complete_basis(modes: Modes) -> Modes:
    """Every undamped mode of the model: ``modes`` where they are complete, else all of them
    from the dense solver (rigid-body modes first, as :func:`torvib.modal` orders them)."""
    if len(modes.eigenvalues) == modes.system.n_free:
        return modes
    return modal(modes.system, solver="dense")


def _projected(basis: np.ndarray, system: System, matrices: DampingMatrices,
               modal_part: ModalDamping | None) -> tuple[np.ndarray, np.ndarray]:
    """(Phi^T C Phi, Phi^T H Phi), symmetric (up to round-off; kept so, which keeps the
    classical test honest)."""
    if dense_products(system):
        c, h = matrices.dense()
    else:
        c, h = matrices.viscous, matrices.hysteretic
    c_q, h_q = basis.T @ (c @ basis), basis.T @ (h @ basis)
    if modal_part is not None:
        c_q = c_q + basis.T @ modal_part.apply(basis)
    return (c_q + c_q.T) / 2, (h_q + h_q.T) / 2


def _diagonal(a: np.ndarray) -> bool:
    """Whether ``a`` is diagonal to :data:`CLASSICAL_TOL` of its largest diagonal term."""
    scale = float(np.max(np.abs(np.diag(a)), initial=0.0))
    off = a - np.diag(np.diag(a))
    return not np.any(off) or float(np.max(np.abs(off))) <= CLASSICAL_TOL * scale


@dataclass(frozen=True, eq=False)
class StateSpace:
    """The damped state space of a model on a basis of its undamped modes.

    Attributes
    ----------
    basis : Modes
        The undamped modes it is set up on (complete or the computed ones).
    matrices : DampingMatrices
        The viscous and hysteretic damping.
    modal : ModalDamping or None
        The modal damping.
    viscous, hysteretic : numpy.ndarray
        Phi^T C Phi (modal damping included) and Phi^T H Phi (zero in the rigid-body rows
        and columns), ``n_modes x n_modes``.
    free : numpy.ndarray of bool
        The free (undamped) rigid-body modes of the basis, split off the eigenproblem.
    """

    basis: Modes
    matrices: DampingMatrices
    modal: ModalDamping | None
    viscous: np.ndarray
    hysteretic: np.ndarray
    free: np.ndarray

    def __post_init__(self) -> None:
        freeze_arrays(self, "viscous", "hysteretic", "free")

    @cached_property
    def stiffness(self) -> np.ndarray:
        """Phi^T K Phi, zero in the rigid-body rows and columns (module docstring); computed
        on first use (the classical roots need only the eigenvalues)."""
        system, shapes = self.basis.system, np.asarray(self.basis.shapes)
        k = system.dense()[0] if dense_products(system) else system.stiffness
        k_q = shapes.T @ (k @ shapes)
        k_q = (k_q + k_q.T) / 2
        rigid = np.asarray(self.basis.rigid)
        k_q[rigid, :] = k_q[:, rigid] = 0.0  # K r = 0 exactly
        k_q.flags.writeable = False
        return k_q

    @property
    def complete(self) -> bool:
        """Whether the basis holds every mode of the model (the state space is then exact)."""
        return len(self.basis.eigenvalues) == self.basis.system.n_free

    @property
    def classical(self) -> bool:
        """Whether Phi^T C Phi and Phi^T H Phi are diagonal to :data:`CLASSICAL_TOL` (the
        modes decouple: each root pair from its own quadratic)."""
        return _diagonal(self.viscous) and _diagonal(self.hysteretic)

    @property
    def kept(self) -> np.ndarray:
        """Indices of the basis modes in the eigenproblem (all but the free rigid ones)."""
        return np.flatnonzero(~self.free)

    @cached_property
    def scale(self) -> float:
        """omega_0 [rad/s]: the root of the mean eigenvalue of the modes kept."""
        k = self.basis.eigenvalues[self.kept]
        return float(np.sqrt(max(float(np.mean(k)) if len(k) else 1.0, 1e-300)))

    @cached_property
    def eigen(self) -> tuple[np.ndarray, np.ndarray]:
        """(lambda, V): the 2m roots [1/s] and the eigenvectors ``2m x 2m`` of the scaled
        state z = (q, lambda q / omega_0) over the modes kept (solved on first use, once)."""
        kept = self.kept
        size, omega0 = len(kept), self.scale
        k = self.stiffness[np.ix_(kept, kept)]
        if np.any(self.hysteretic):
            k = k + 1j * self.hysteretic[np.ix_(kept, kept)]
        a = np.zeros((2 * size, 2 * size), dtype=k.dtype)
        a[:size, size:] = np.eye(size)
        a[size:, :size] = -k / omega0**2
        a[size:, size:] = -self.viscous[np.ix_(kept, kept)] / omega0
        # the standard problem: geev through NumPy (no SciPy import for a small model); real
        # where there is no hysteretic damping (conjugate pairs exactly, four times faster)
        mu, vectors = np.linalg.eig(a)
        return omega0 * mu.astype(complex), vectors.astype(complex)


def state_space(basis: Modes, matrices: DampingMatrices,
                modal_part: ModalDamping | None) -> StateSpace:
    """The damped state space on ``basis``: the projected damping now, Phi^T K Phi and the
    eigen-solution :attr:`StateSpace.eigen` on first use."""
    c_q, h_q = _projected(np.asarray(basis.shapes), basis.system, matrices, modal_part)
    rigid = np.asarray(basis.rigid)
    h_q[rigid, :] = h_q[:, rigid] = 0.0  # H r = sum eta_e K_e r = 0, as K r
    scale = max(float(np.abs(c_q).max(initial=0.0)), 1e-300)
    free = rigid & (np.abs(c_q).max(axis=0, initial=0.0) <= FREE_TOL * scale)
    return StateSpace(basis=basis, matrices=matrices, modal=modal_part, viscous=c_q,
                      hysteretic=h_q, free=free)
