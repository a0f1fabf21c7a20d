"""The dynamic stiffness Z(omega) = K + i H + i omega C - omega^2 M of a system
(dynamics.md section 2), its products and the residual that checks every solution.

Modal damping C_m = U diag(w) U^T (:func:`torvib.analysis.modal_damping`) is kept as its
low-rank factors: dense solvers add it to C, sparse ones by the Woodbury identity, products
apply it as U (w (U^T x)).
"""

from __future__ import annotations

from functools import cached_property
from typing import Any

import numpy as np

from ..analysis._modal_damping import ModalDamping
from ..fe._assembly import System
from ..fe._damping import DampingMatrices

DENSE_PRODUCTS = 400
"""Largest model [DOF] whose residual products go through dense matrices (above: sparse)."""


def real_times(a: Any, b: np.ndarray) -> np.ndarray:
    """a @ b for a real a (dense or sparse) and a complex b as two real products (NumPy would
    copy a to complex first; on a loaded machine the mixed product is many times slower)."""
    return a @ b.real + 1j * (a @ b.imag)


class DynamicStiffness:
    """Z(omega) of a system with its viscous, hysteretic and modal damping.

    Parameters
    ----------
    system : System
        The assembled model.
    matrices : DampingMatrices
        Its viscous C and hysteretic H damping.
    modal : ModalDamping or None
        Its modal damping.
    """

    def __init__(self, system: System, matrices: DampingMatrices,
                 modal: ModalDamping | None) -> None:
        self.system, self.matrices, self.modal = system, matrices, modal

    @property
    def n_dof(self) -> int:
        return self.system.n_dof

    @property
    def low_rank(self) -> tuple[np.ndarray, np.ndarray] | None:
        """(U, w) of the modal damping C_m = U diag(w) U^T, or None where there is none."""
        if self.modal is None or len(self.modal.weights) == 0:
            return None
        return self.modal.factor, self.modal.weights

    @cached_property
    def dense(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(K + i H, C + C_m, M), dense (for small models)."""
        k, m = self.system.dense()
        c, h = self.matrices.dense()
        if self.modal is not None:
            c = c + self.modal.matrix()
        return k + 1j * h, c, m

    @cached_property
    def sparse(self) -> tuple[Any, Any, Any]:
        """(K + i H, C, M) as sparse CSC matrices; C without the modal damping."""
        return ((self.system.stiffness + 1j * self.matrices.hysteretic).tocsc(),
                self.matrices.viscous.tocsc(), self.system.mass.tocsc())

    @cached_property
    def _parts(self) -> tuple[Any, Any, Any, Any]:
        """(K, H, C, M), real, dense up to :data:`DENSE_PRODUCTS` DOF, else sparse; C with
        the modal damping where dense."""
        if self.n_dof <= DENSE_PRODUCTS:
            k, m = self.system.dense()
            c, h = self.matrices.dense()
            if self.modal is not None:
                c = c + self.modal.matrix()
            return k, h, c, m
        return (self.system.stiffness, self.matrices.hysteretic, self.matrices.viscous,
                self.system.mass)

    def times(self, omega: np.ndarray, x: np.ndarray) -> np.ndarray:
        """Z(omega_j) x_j for every column j of ``x`` (``n_dof x n``) at its own omega
        [rad/s]."""
        k, h, c, m = self._parts
        viscous = real_times(c, x)
        low_rank = self.low_rank
        if self.n_dof > DENSE_PRODUCTS and low_rank is not None:  # U (w (U^T x))
            u, w = low_rank
            viscous = viscous + real_times(u, w[:, None] * real_times(u.T, x))
        return (real_times(k, x) + 1j * real_times(h, x) + (1j * omega) * viscous
                - (omega * omega) * real_times(m, x))

    def residual(self, omega: np.ndarray, x: np.ndarray, loads: np.ndarray) -> np.ndarray:
        """||Z x - F|| / ||F|| (2-norms) of every column; ||Z x|| where F is 0."""
        miss = np.linalg.norm(self.times(omega, x) - loads, axis=0)
        size = np.linalg.norm(loads, axis=0)
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(size > 0, miss / size, miss)
