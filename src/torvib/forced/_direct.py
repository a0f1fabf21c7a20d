"""Direct solvers of Z(omega) x = F, one LU per frequency (exact to the LU's round-off).

- :class:`DenseLU`: NumPy's batched ``solve`` on stacks of dense Z; for small models.
- :class:`BandedLU`: LAPACK gbsv in banded storage after a reverse Cuthill-McKee ordering
  (drivetrains are chains with few branches), one LU per distinct frequency.
- :class:`SparseLU`: SuperLU per distinct frequency, where the band is wide.

Both sparse solvers take modal damping, a low-rank term i omega U diag(w) U^T, by the
Woodbury identity.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from ._stiffness import DynamicStiffness, real_times

_BATCH_BYTES = 32e6
_WOODBURY = ", modal damping by a low-rank (Woodbury) update"

BANDED_LIMIT = 40
"""Largest bandwidth (after reverse Cuthill-McKee) solved in banded storage (LAPACK gbsv)
rather than by SuperLU."""


def batched_solve(k: np.ndarray, c: np.ndarray, m: np.ndarray, omega: np.ndarray,
                  loads: np.ndarray) -> np.ndarray:
    """x of (k + i omega c - omega^2 m) x = F for every column of ``loads`` at its own omega,
    by dense LU on stacks of Z (batches of at most 32 MB)."""
    n = k.shape[0]
    out = np.empty(loads.shape, dtype=complex)
    step = max(1, int(_BATCH_BYTES // (16 * n * n)))
    for start in range(0, len(omega), step):
        w = omega[start:start + step, None, None]
        z = k[None] + 1j * w * c[None] - w**2 * m[None]
        rhs = loads[:, start:start + step].T[:, :, None]
        out[:, start:start + step] = np.linalg.solve(z, rhs)[:, :, 0].T
    return out


class DenseLU:
    """Dense LU per frequency on K + i H, C + C_m and M."""

    name = "direct dense LU"
    exact = True

    def __init__(self, z: DynamicStiffness) -> None:
        self.text = "direct dense LU per frequency (exact)"
        self._k, self._c, self._m = z.dense

    def solve(self, omega: np.ndarray, loads: np.ndarray) -> np.ndarray:
        """x for every column of ``loads`` (``n_dof x n``) at its own ``omega`` [rad/s]."""
        return batched_solve(self._k, self._c, self._m, omega, loads)


def _woodbury(solve: Callable[[np.ndarray], np.ndarray], rhs: np.ndarray,
              low_rank: tuple[np.ndarray, np.ndarray] | None, w: float) -> np.ndarray:
    """x of (Z0 + i w U diag(d) U^T) x = rhs from the solves of Z0:
    (Z0 + U D U^T)^-1 = Z0^-1 - Z0^-1 U (D^-1 + U^T Z0^-1 U)^-1 U^T Z0^-1."""
    if low_rank is None or w == 0:
        return solve(rhs)
    u, weights = low_rank
    y = solve(np.column_stack([rhs, u]).astype(complex))
    y_f, y_u = y[:, :rhs.shape[1]], y[:, rhs.shape[1]:]
    small = np.diag(1.0 / (1j * w * weights)) + real_times(u.T, y_u)
    return y_f - np.einsum("ij,jk->ik", y_u, np.linalg.solve(small, real_times(u.T, y_f)))


def bandwidth(z: DynamicStiffness) -> tuple[np.ndarray, int]:
    """(reverse Cuthill-McKee order, half bandwidth in that order) of Z's pattern."""
    from scipy.sparse.csgraph import reverse_cuthill_mckee

    k, c, m = z.sparse
    pattern = (abs(k) + abs(c) + abs(m)).tocsr()
    order = reverse_cuthill_mckee(pattern, symmetric_mode=True)
    rank = np.empty_like(order)
    rank[order] = np.arange(len(order))
    coo = pattern.tocoo()
    width = int(np.max(np.abs(rank[coo.row] - rank[coo.col]))) if coo.nnz else 0
    return order, width


def _each_frequency(omega: np.ndarray, loads: np.ndarray,
                    solve: Callable[[float, np.ndarray], np.ndarray]) -> np.ndarray:
    """``solve(omega, columns)`` once per distinct frequency, on its columns of ``loads``."""
    out = np.empty(loads.shape, dtype=complex)
    distinct, which = np.unique(omega, return_inverse=True)
    for i, w in enumerate(distinct):
        cols = np.flatnonzero(which == i)
        out[:, cols] = solve(float(w), loads[:, cols])
    return out


class BandedLU:
    """Banded LU (LAPACK gbsv) per distinct frequency, in reverse Cuthill-McKee order."""

    name = "direct banded LU"
    exact = True

    def __init__(self, z: DynamicStiffness, order: np.ndarray, width: int) -> None:
        self.text = (f"direct banded LU per frequency (exact; bandwidth {width} after reverse "
                     f"Cuthill-McKee)" + _WOODBURY * (z.modal is not None))
        self._order, self._width = order, width
        rank = np.empty_like(order)
        rank[order] = np.arange(len(order))
        n = z.n_dof
        self._bands = []
        for matrix in z.sparse:
            coo = matrix.tocoo()
            ab = np.zeros((2 * width + 1, n), dtype=complex)
            np.add.at(ab, (width + rank[coo.row] - rank[coo.col], rank[coo.col]), coo.data)
            self._bands.append(ab)
        low_rank = z.low_rank
        self._low_rank = None if low_rank is None else (low_rank[0][order], low_rank[1])

    def solve(self, omega: np.ndarray, loads: np.ndarray) -> np.ndarray:
        """x for every column of ``loads`` (``n_dof x n``) at its own ``omega`` [rad/s]."""
        import scipy.linalg

        k, c, m = self._bands
        order, width = self._order, self._width

        def one(w: float, rhs: np.ndarray) -> np.ndarray:
            ab = k + (1j * w) * c - (w * w) * m
            y = _woodbury(lambda b: scipy.linalg.solve_banded((width, width), ab, b,
                                                              check_finite=False),
                          rhs[order], self._low_rank, w)
            x = np.empty_like(y)
            x[order] = y
            return x

        return _each_frequency(np.asarray(omega, dtype=float), loads, one)


class SparseLU:
    """Sparse LU (SuperLU) per distinct frequency."""

    name = "direct sparse LU"
    exact = True

    def __init__(self, z: DynamicStiffness) -> None:
        self.text = "direct sparse LU per frequency (exact)" + _WOODBURY * (z.modal is not None)
        self._matrices: tuple[Any, Any, Any] = z.sparse
        self._low_rank = z.low_rank

    def solve(self, omega: np.ndarray, loads: np.ndarray) -> np.ndarray:
        """x for every column of ``loads`` (``n_dof x n``) at its own ``omega`` [rad/s]."""
        from scipy.sparse.linalg import splu

        k, c, m = self._matrices

        def one(w: float, rhs: np.ndarray) -> np.ndarray:
            lu = splu((k + 1j * w * c - w**2 * m).tocsc())
            return _woodbury(lu.solve, rhs, self._low_rank, w)

        return _each_frequency(np.asarray(omega, dtype=float), loads, one)


def sparse_direct(z: DynamicStiffness) -> BandedLU | SparseLU:
    """The banded LU where the band is narrow (:data:`BANDED_LIMIT`), else SuperLU."""
    order, width = bandwidth(z)
    return BandedLU(z, order, width) if width <= BANDED_LIMIT else SparseLU(z)
