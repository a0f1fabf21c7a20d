"""Solving Z(omega) x = F with Z = K + i H + i omega C - omega^2 M, one column per frequency.

- ``dense``: a dense LU per frequency (NumPy's batched ``solve`` on stacks of Z), exact; for
  small models.
- ``sparse``: a banded LU per distinct frequency (LAPACK gbsv, after a reverse Cuthill-McKee
  ordering: drivetrains are chains with few branches) or, for a wide band, a sparse LU
  (SuperLU); exact. Modal damping, a low-rank term i omega U diag(w) U^T, enters by the
  Woodbury identity.
- ``state space``: the complete damped state space, z = (x, s x), s = i omega:
  (s B - A) z = (0, F) with A V = B V diag(mu) solved once (all 2n complex modes; in the
  coordinates of the undamped modes, where B is diagonal and the problem standard), so that
  z = V diag(1 / (s - mu)) (B V)^-1 (0, F): exact (up to the conditioning of V, which is
  checked) and O(n^2) per frequency, for small models and many frequencies. Undamped
  rigid-body modes (K r = C r = 0, a Jordan block at s = 0) are split off exactly first:
  on them x = r r^T F / (s^2 r^T M r).
- ``modal``: modal superposition on the computed undamped modes Phi: x = Phi Z_r^-1 Phi^T F
  with the projected (fully coupled, not diagonalised) Z_r = Lambda + i Phi^T H Phi +
  i omega (Phi^T C Phi + diag(2 zeta omega)) - omega^2 I. Exact on the full basis; on a
  truncated basis the modes left out are neglected (no static correction).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..analysis._modal import Modes
from ..analysis._modal_damping import ModalDamping
from ..fe._assembly import System
from ..fe._damping import DampingMatrices

_BATCH_BYTES = 32e6

CONDITION_LIMIT = 1e10
"""Largest condition number of the state-space eigenvector basis B V used for the expansion;
beyond (a defective or nearly defective pencil) the state space is solved by LU instead."""

BANDED_LIMIT = 40
"""Largest bandwidth (after reverse Cuthill-McKee) solved in banded storage (LAPACK gbsv)
rather than by SuperLU."""


def _real_times(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """a @ b for a real a and a complex b as two real products (NumPy would copy a to complex
    first; on a loaded machine the mixed product is many times slower)."""
    return a @ b.real + 1j * (a @ b.imag)


def _complete_basis(system: System, modes: Modes | None) -> np.ndarray:
    """Every undamped mode shape of ``system``, mass-normalised, rigid-body modes first in
    the order of ``system.rigid_shapes`` (those of ``modes`` where they are complete)."""
    if modes is not None and modes.shapes.shape[1] == system.n_dof:
        return np.asarray(modes.shapes)
    from ..analysis._modal import modal

    return np.asarray(modal(system, n_modes=system.n_dof, solver="dense").shapes)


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
        self._k: Any = None
        self._c: Any = None
        self._m: Any = None
        self._bands: list[np.ndarray] | None = None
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
            self._banded()
        elif method == "state space":
            k, m = system.dense()
            c, h = matrices.dense()
            if modal is not None:
                c = c + modal.matrix()
            self._state_space(k + 1j * h, c, m, system.rigid_shapes, modes)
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
            raise ValueError(f"method must be 'dense', 'sparse', 'state space' or 'modal', not "
                             f"{method!r}")

    def _state_space(self, k, c, m, rigid, modes: Modes | None) -> None:
        import scipy.linalg
        from scipy.linalg import lapack

        n = k.shape[0]
        free, shapes = [], []
        scale_c = max(float(np.abs(c).max()), 1e-300)
        for j in range(rigid.shape[1]):
            r = rigid[:, j] / np.linalg.norm(rigid[:, j])
            if np.abs(c @ r).max() <= 1e-12 * scale_c:
                free.append(j)
                shapes.append(r)
        self._rigid = np.column_stack(shapes) if shapes else np.zeros((n, 0))
        self._rigid_mass = np.einsum("ij,ij->j", self._rigid, m @ self._rigid)  # r^T M r
        # In the coordinates of the undamped modes (Phi^T M Phi = I), B is diagonal and the
        # pencil a standard eigenproblem: NumPy's geev instead of QZ on the physical pencil
        # (14 s against 1.2 s at 450 DOF; as damped_modes, analysis/_damped.py). The free
        # rigid-body modes are left out: M-orthogonal to the rest, they are split off exactly.
        phi = _complete_basis(self.system, modes)
        keep = np.ones(n, dtype=bool)
        keep[free] = False  # modal() puts rigid_shapes' columns first
        phi = phi[:, keep]
        self._basis = phi
        k = phi.T @ (k @ phi)
        c = phi.T @ (c @ phi)
        m = np.eye(phi.shape[1])
        size = k.shape[0]
        k0 = max(float(np.trace(k).real) / size, 1e-300)
        self._omega0 = omega0 = np.sqrt(k0)  # m0 = 1: the basis is mass-normalised
        # (s B - A) z = (0, F) with A = [[0, k0 I], [-K, -omega0 C]], B = diag(k0 I, k0 I):
        # B^-1 A V = V diag(mu), B V = k0 V
        a = np.block([[np.zeros((size, size)), np.eye(size)], [-k / k0, -c / omega0]])
        mu, v = np.linalg.eig(a.astype(complex))
        bv = k0 * v
        self._mu = mu
        self._condition = np.inf
        factors = None
        if np.all(np.isfinite(mu)):
            # The 2-norm condition number decides, as it did; its SVD took 5.6 s at 1,250
            # DOF, so a basis clearly well conditioned is recognised from the LU's 1-norm
            # estimate first (gecon, O(n^2)): kappa_2 <= n kappa_1, and the estimate lies
            # within a factor of about 3 of kappa_1 (Higham), so 10 n times it bounds kappa_2.
            factors = scipy.linalg.lu_factor(bv, check_finite=False)
            rcond, _ = lapack.zgecon(factors[0], float(np.abs(bv).sum(axis=0).max()),
                                     norm="1")
            bound = 10.0 * len(mu) / rcond if rcond > 0 else np.inf
            self._condition = (bound if bound < CONDITION_LIMIT
                               else float(np.linalg.cond(bv)))
        self._fallback = None
        if factors is None or not self._condition < CONDITION_LIMIT:  # (nearly) defective
            self._fallback = (k, c, m)
        else:
            # Both bases folded in once, x = Phi V_x diag(1/(s - mu)) (B V)^-1 (0, Phi^T F):
            # a solve is then two products, W F and V_phys (...)
            rhs = np.zeros((2 * size, n), dtype=complex)
            rhs[size:] = phi.T
            self._w = scipy.linalg.lu_solve(factors, rhs, check_finite=False)
            self._v_phys = phi @ v[:size]

    @property
    def condition(self) -> float:
        """2-norm condition number of B V of the state-space expansion, or the bound of it
        that showed it below :data:`CONDITION_LIMIT` (``state space`` only)."""
        return self._condition

    def solve(self, omega: np.ndarray, loads: np.ndarray) -> np.ndarray:
        """x for every column of ``loads`` (``n_dof x n``) at its own ``omega`` [rad/s]."""
        omega = np.asarray(omega, dtype=float)
        if self.method == "state space":
            return self._expand(omega, loads)
        if self.method == "sparse":
            return self._sparse(omega, loads)
        if self.method == "modal":
            return self._phi @ self._batched(omega, self._phi.T @ loads)
        return self._batched(omega, loads)

    def _expand(self, omega, loads):
        rigid = self._rigid
        if self._fallback is not None:
            k, c, m = self._fallback
            saved = self._k, self._c, self._m
            self._k, self._c, self._m = k, c, m
            try:
                x = self._basis @ self._batched(omega, (self._basis.T @ loads).astype(complex))
            finally:
                self._k, self._c, self._m = saved
        else:
            sigma = 1j * omega / self._omega0
            x = self._v_phys @ ((self._w @ loads) / (sigma[None, :] - self._mu[:, None]))
        if rigid.shape[1]:
            # s^2 r^T M r q = r^T F on each undamped rigid-body mode
            x = x + rigid @ ((rigid.T @ loads)
                             / (-(omega[None, :] ** 2) * self._rigid_mass[:, None]))
        return x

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

    def _banded(self) -> None:
        """Banded storage of K + i H, C and M after a reverse Cuthill-McKee ordering, where
        the bandwidth is small (drivetrains are chains with few branches)."""
        from scipy.sparse.csgraph import reverse_cuthill_mckee

        pattern = (abs(self._k) + abs(self._c) + abs(self._m)).tocsr()
        order = reverse_cuthill_mckee(pattern, symmetric_mode=True)
        rank = np.empty_like(order)
        rank[order] = np.arange(len(order))
        coo = pattern.tocoo()
        width = int(np.max(np.abs(rank[coo.row] - rank[coo.col]))) if coo.nnz else 0
        self.bandwidth = width
        if width > BANDED_LIMIT:
            self._bands = None
            return
        n = pattern.shape[0]
        bands = []
        for matrix in (self._k, self._c, self._m):
            coo = matrix.tocoo()
            ab = np.zeros((2 * width + 1, n), dtype=complex)
            rows, cols = rank[coo.row], rank[coo.col]
            np.add.at(ab, (width + rows - cols, cols), coo.data)
            bands.append(ab)
        self._bands = bands
        self._order = order

    def _sparse(self, omega, loads):
        from scipy.sparse.linalg import splu

        out = np.empty(loads.shape, dtype=complex)
        distinct, which = np.unique(omega, return_inverse=True)
        modal = self.modal
        bands = self._bands
        u = None if modal is None or len(modal.weights) == 0 else modal.factor
        weights = np.ones(0) if modal is None else modal.weights
        if bands is not None:
            import scipy.linalg

            order = self._order
            k, c, m = bands
            width = self.bandwidth
            u_perm = None if u is None else u[order]
        for i, w in enumerate(distinct):
            cols = np.flatnonzero(which == i)
            rhs = loads[:, cols]
            if bands is not None:
                ab = k + (1j * w) * c - (w * w) * m
                if u is None or u_perm is None or w == 0:
                    y = scipy.linalg.solve_banded((width, width), ab, rhs[order],
                                                  check_finite=False)
                    out[order[:, None], cols[None, :]] = y
                    continue
                y = scipy.linalg.solve_banded((width, width), ab, np.column_stack(
                    [rhs[order], u_perm]).astype(complex), check_finite=False)
                y_f, y_u = y[:, :len(cols)], y[:, len(cols):]
                small = np.diag(1.0 / (1j * w * weights)) + _real_times(u_perm.T, y_u)
                x = y_f - np.einsum("ij,jk->ik", y_u,
                                    np.linalg.solve(small, _real_times(u_perm.T, y_f)))
                out[order[:, None], cols[None, :]] = x
                continue
            lu = splu((self._k + 1j * w * self._c - w**2 * self._m).tocsc())
            if u is None or w == 0:
                out[:, cols] = lu.solve(rhs)
                continue
            # Woodbury: (Z0 + U D U^T)^-1 = Z0^-1 - Z0^-1 U (D^-1 + U^T Z0^-1 U)^-1 U^T Z0^-1
            y = lu.solve(np.column_stack([rhs, u]).astype(complex))
            y_f, y_u = y[:, :len(cols)], y[:, len(cols):]
            small = np.diag(1.0 / (1j * w * weights)) + _real_times(u.T, y_u)
            out[:, cols] = y_f - np.einsum("ij,jk->ik", y_u,
                                           np.linalg.solve(small, _real_times(u.T, y_f)))
        return out
