"""Z(omega) x = F by the expansion in all 2n complex modes of the damped state space.

With the eigen-solution A V = V diag(mu) of the scaled state space on the complete basis of
undamped modes (:mod:`torvib.analysis._state_space`, the one the damped modes come from),
(sigma I - A) z = (0, Phi^T F / omega_0^2) at sigma = i omega / omega_0 gives

    x = Phi V_q diag(1 / (sigma - mu)) V^-1 (0, Phi^T F / omega_0^2):

both bases folded in once, a solve is two products, O(n^2) per frequency, exact up to the
conditioning of V (checked: beyond :data:`CONDITION_LIMIT` the solver is not used). Free
rigid-body modes (K r = C r = 0, a Jordan block at s = 0) are split off exactly: on them
x = r r^T F / s^2 (r mass-normalised).
"""

from __future__ import annotations

import numpy as np

from ..analysis._state_space import StateSpace

CONDITION_LIMIT = 1e10
"""Largest condition number of the state-space eigenvector basis V used for the expansion;
beyond (a defective or nearly defective pencil) the state space is solved by LU instead."""


def _condition(v: np.ndarray) -> tuple[float, tuple | None]:
    """(2-norm condition number of V, or a bound of it below :data:`CONDITION_LIMIT`; its LU
    factors where V is not singular)."""
    import scipy.linalg
    from scipy.linalg import lapack

    # The 2-norm condition number decides; its SVD took 5.6 s at 1,250 DOF, so a basis
    # clearly well conditioned is recognised from the LU's 1-norm estimate first (gecon,
    # O(n^2)): kappa_2 <= n kappa_1, and the estimate lies within a factor of about 3 of
    # kappa_1 (Higham), so 10 n times it bounds kappa_2.
    factors = scipy.linalg.lu_factor(v, check_finite=False)
    rcond, _ = lapack.zgecon(factors[0], float(np.abs(v).sum(axis=0).max()), norm="1")
    bound = 10.0 * len(v) / rcond if rcond > 0 else np.inf
    return (bound if bound < CONDITION_LIMIT else float(np.linalg.cond(v))), factors


class StateSpaceExpansion:
    """The expansion of Z(omega)^-1 F in the damped modes of a complete state space.

    Parameters
    ----------
    space : StateSpace
        The state space on every undamped mode of the model.
    """

    name = "state-space expansion"
    exact = True
    text = "exact expansion in all 2n complex modes of the damped state space"

    def __init__(self, space: StateSpace) -> None:
        roots, v = space.eigen
        basis = space.basis.shapes
        omega0 = space.scale
        self._mu = roots / omega0
        self._omega0 = omega0
        self._rigid = np.asarray(basis[:, space.free])
        self.condition = np.inf
        """2-norm condition number of V (or the bound of it that showed it below
        :data:`CONDITION_LIMIT`); infinite where a root is not finite."""
        factors = None
        if len(v) and np.all(np.isfinite(roots)):
            self.condition, factors = _condition(v)
        elif not len(v):
            self.condition = 1.0
        if factors is None or not self.well_conditioned:
            return
        import scipy.linalg

        phi = np.asarray(basis[:, space.kept])
        size = phi.shape[1]
        rhs = np.zeros((2 * size, phi.shape[0]), dtype=complex)
        rhs[size:] = phi.T / omega0**2
        self._w = scipy.linalg.lu_solve(factors, rhs, check_finite=False)
        self._v_phys = phi @ v[:size]

    @property
    def well_conditioned(self) -> bool:
        """Whether the condition number of V is below :data:`CONDITION_LIMIT`."""
        return bool(self.condition < CONDITION_LIMIT)

    def solve(self, omega: np.ndarray, loads: np.ndarray) -> np.ndarray:
        """x for every column of ``loads`` (``n_dof x n``) at its own ``omega`` [rad/s]."""
        omega = np.asarray(omega, dtype=float)
        sigma = 1j * omega / self._omega0
        if len(self._mu):
            x = self._v_phys @ ((self._w @ loads) / (sigma[None, :] - self._mu[:, None]))
        else:
            x = np.zeros(loads.shape, dtype=complex)
        rigid = self._rigid
        if rigid.shape[1]:
            # s^2 q = r^T F on each undamped rigid-body mode (r^T M r = 1)
            x = x + rigid @ ((rigid.T @ loads) / (-(omega[None, :] ** 2)))
        return x
