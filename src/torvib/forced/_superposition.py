"""Z(omega) x = F by modal superposition on the computed undamped modes Phi.

x = Phi Z_r^-1 Phi^T F with the projected (fully coupled, not diagonalised)
Z_r = Phi^T (K + i H) Phi + i omega Phi^T (C + C_m) Phi - omega^2 I. Exact on the full
basis; on a truncated basis the modes left out are neglected (no static correction).
"""

from __future__ import annotations

import numpy as np

from ..analysis._modal import Modes
from ..analysis._state_space import state_space
from ._direct import batched_solve
from ._stiffness import DynamicStiffness


class ModalSuperposition:
    """Dense LU per frequency on the modal matrices of the computed modes.

    Parameters
    ----------
    z : DynamicStiffness
        The system's dynamic stiffness (its damping is projected on the modes).
    modes : Modes
        The computed undamped modes, mass-normalised.
    """

    name = "modal superposition"

    def __init__(self, z: DynamicStiffness, modes: Modes) -> None:
        space = state_space(modes, z.matrices, z.modal)  # the projected matrices alone
        count, n = len(modes.eigenvalues), z.n_dof
        self.exact = count == n
        self.text = (f"modal superposition on {count} of {n} modes"
                     + (" (the full basis: exact)" if self.exact else
                        " (modes left out neglected)"))
        self._phi = np.asarray(modes.shapes)
        self._k = space.stiffness + 1j * space.hysteretic
        self._c, self._m = space.viscous, np.eye(count)

    def solve(self, omega: np.ndarray, loads: np.ndarray) -> np.ndarray:
        """x for every column of ``loads`` (``n_dof x n``) at its own ``omega`` [rad/s]."""
        reduced = self._phi.T @ loads
        return self._phi @ batched_solve(self._k, self._c, self._m,
                                         np.asarray(omega, dtype=float), reduced)
