"""Solving Z(omega) x = F with Z = K + i H + i omega C - omega^2 M, one column per frequency.

- ``dense``: a dense LU per frequency (NumPy's batched ``solve`` on stacks of Z), exact; for
  small models.
- ``sparse``: a sparse LU per distinct frequency (SuperLU), exact; modal damping, a low-rank
  term i omega U diag(w) U^T, enters by the Woodbury identity.
- ``modal``: modal superposition on the computed undamped modes Phi: x = Phi Z_r^-1 Phi^T F
  with the projected (fully coupled, not diagonalised) Z_r = Lambda + i Phi^T H Phi +
  i omega (Phi^T C Phi + diag(2 zeta omega)) - omega^2 I. Exact on the full basis; on a
  truncated basis the modes left out are neglected (no static correction).
"""

from __future__ import annotations

import numpy as np

from ..analysis._modal import Modes
from ..analysis._modal_damping import ModalDamping
from ..fe._assembly import System
from ..fe._damping import DampingMatrices

_BATCH_BYTES = 32e6


class DynamicStiffness:
    """Z(omega) of a system and its solution for many frequencies.

    Parameters
    ----------
    system, matrices, modal
        The model, its viscous and hysteretic damping, its modal damping (or None).
    method
        ``"dense"``, ``"sparse"`` or ``"modal"`` (then ``modes`` are the basis).
    """

    def __init__(self, system: System, matrices: DampingMatrices, modal: ModalDamping | None,
                 method: str, modes: Modes | None = None) -> None:
        self.system, self.method, self.modal = system, method, modal
        if method == "dense":
            k, m = system.dense()
            c, h = matrices.dense()
            if modal is not None:
                c = c + modal.matrix()
            self._k, self._c, self._m = k + 1j * h, c, m
        elif method == "sparse":
            self._k = (system.stiffness + 1j * matrices.hysteretic).tocsc()
            self._c = matrices.viscous.tocsc()
            self._m = system.mass.tocsc()
        elif method == "modal":
            if modes is None:
                raise ValueError("modal superposition needs the modes")
            phi = modes.shapes
            self._phi = phi
            self._k = np.diag(modes.eigenvalues) + 1j * (phi.T @ (matrices.hysteretic @ phi))
            c = phi.T @ (matrices.viscous @ phi)
            if modal is not None:
                c = c + phi.T @ modal.apply(phi)
            self._c, self._m = c, np.eye(phi.shape[1])
        else:
            raise ValueError(f"method must be 'dense', 'sparse' or 'modal', not {method!r}")

    def solve(self, omega: np.ndarray, loads: np.ndarray) -> np.ndarray:
        """x for every column of ``loads`` (``n_dof x n``) at its own ``omega`` [rad/s]."""
        omega = np.asarray(omega, dtype=float)
        if self.method == "sparse":
            return self._sparse(omega, loads)
        if self.method == "modal":
            return self._phi @ self._batched(omega, self._phi.T @ loads)
        return self._batched(omega, loads)

    def _batched(self, omega, loads):
        n = self._k.shape[0]
        out = np.empty(loads.shape, dtype=complex)
        step = max(1, int(_BATCH_BYTES // (16 * n * n)))
        for start in range(0, len(omega), step):
            w = omega[start:start + step, None, None]
            z = self._k[None] + 1j * w * self._c[None] - w**2 * self._m[None]
            rhs = loads[:, start:start + step].T[:, :, None]
            out[:, start:start + step] = np.linalg.solve(z, rhs)[:, :, 0].T
        return out

    def _sparse(self, omega, loads):
        from scipy.sparse.linalg import splu

        out = np.empty(loads.shape, dtype=complex)
        distinct, which = np.unique(omega, return_inverse=True)
        modal = self.modal
        for i, w in enumerate(distinct):
            cols = np.flatnonzero(which == i)
            lu = splu((self._k + 1j * w * self._c - w**2 * self._m).tocsc())
            rhs = loads[:, cols]
            if modal is None or len(modal.weights) == 0 or w == 0:
                out[:, cols] = lu.solve(rhs)
                continue
            # Woodbury: (Z0 + U D U^T)^-1 = Z0^-1 - Z0^-1 U (D^-1 + U^T Z0^-1 U)^-1 U^T Z0^-1
            u = modal.factor
            y = lu.solve(np.column_stack([rhs, u]).astype(complex))
            y_f, y_u = y[:, :len(cols)], y[:, len(cols):]
            small = np.diag(1.0 / (1j * w * modal.weights)) + u.T @ y_u
            out[:, cols] = y_f - y_u @ np.linalg.solve(small, u.T @ y_f)
        return out
