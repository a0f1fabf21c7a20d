"""Z(omega) x = F by modal superposition on the computed undamped modes Phi, with static
correction of the modes left out (dynamics.md section 2).

The computed modes answer dynamically, x_k = Phi Z_r^-1 Phi^T F with the projected (fully
coupled, not diagonalised) Z_r = Phi^T (K + i H) Phi + i omega Phi^T (C + C_m) Phi
- omega^2 I; the flexible modes left out answer statically, through their residual
flexibility G_res (:mod:`._residual`), to the force they feel: the load less the damping
forces of the computed modes' motion,

    x = x_k + G_res (F - i (H + omega C) x_k).

With classical damping (modal, Rayleigh, one loss factor everywhere) the damping forces of
x_k have no share on the modes left out, and this is the plain static correction
x_k + G_res F; with non-classical damping the second term carries the coupling one way (the
modes left out do not act back on the computed ones). Exact on the full basis (no mode left
out); on a truncated basis the modes left out keep their inertia and damping out, an error
of the order (omega / Omega_j)^2 of mode j's share.
"""

from __future__ import annotations

import numpy as np

from ..analysis._modal import Modes
from ..analysis._state_space import state_space
from ._direct import batched_solve
from ._residual import ResidualFlexibility
from ._stiffness import DynamicStiffness, real_times


class ModalSuperposition:
    """Dense LU per frequency on the modal matrices of the computed modes, plus the static
    response of the modes left out.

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
                        f", static correction of the {n - count} left out (their residual "
                        f"flexibility: exact far below their resonances)"))
        self._phi = np.asarray(modes.shapes)
        self._k = space.stiffness + 1j * space.hysteretic
        self._c, self._m = space.viscous, np.eye(count)
        self._residual = None if self.exact else ResidualFlexibility(modes)
        # C_m has no share on the modes left out (they are M-orthogonal to the computed
        # ones), so the damping forces need the element and Rayleigh damping alone
        self._h, self._v = z.matrices.hysteretic, z.matrices.viscous

    def solve(self, omega: np.ndarray, loads: np.ndarray) -> np.ndarray:
        """x for every column of ``loads`` (``n_dof x n``) at its own ``omega`` [rad/s]."""
        omega = np.asarray(omega, dtype=float)
        x = self._phi @ batched_solve(self._k, self._c, self._m, omega, self._phi.T @ loads)
        if self._residual is None:
            return x
        damping = 1j * (real_times(self._h, x) + omega * real_times(self._v, x))
        return x + self._residual.apply(loads - damping)
