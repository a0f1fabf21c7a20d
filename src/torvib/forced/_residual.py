"""The static response of the modes a truncated modal basis leaves out (dynamics.md section 2).

With the undamped modes phi_j (mass-normalised) of a system, the static flexible response is

    G F = sum_(flexible j) phi_j phi_j^T F / lambda_j,

over every flexible mode. Its share of the modes left out, the residual flexibility

    G_res F = G F - Phi_f Lambda_f^-1 Phi_f^T F       (Phi_f: the computed flexible modes),

is the quasi-static answer of those modes to F, exact where the excitation lies far below
their frequencies (the "static correction" of modal superposition). G F needs no modes: it is
K^-1 F for a train tied to the frame; for a free train (rigid-body modes r, K r = 0) it is the
attachment (inertia-relief) form: K x = F - M R (R^T F) with R the M-orthonormal rigid-body
modes (the load less its rigid-body part, taken as an inertial load), x made M-orthogonal to
R. One LU of K (one DOF of each free part held) serves every load.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..analysis._modal import Modes
from ..fe._assembly import System

DENSE_STATIC = 400
"""Largest model [DOF] whose static solve is a dense LU (above: a sparse LU)."""


class FlexibleStatic:
    """x = G F, the static flexible response of every load column (module docstring).

    Parameters
    ----------
    system : System
        The assembled model (no rigid joints).
    """

    def __init__(self, system: System) -> None:
        self._mass = system.mass
        shapes = np.asarray(system.rigid_shapes, dtype=float)
        held = np.ones(system.n_dof, dtype=bool)
        if shapes.shape[1]:
            # M-orthonormal rigid-body modes (the parts are disjoint, so M-orthogonal)
            norms = np.sqrt(np.einsum("ij,ij->j", shapes, system.mass @ shapes))
            shapes = shapes / norms
            for j in range(shapes.shape[1]):
                held[int(np.argmax(np.abs(shapes[:, j])))] = False
        self._rigid, self._free = shapes, held
        self._solve = _factor(system, held)

    def solve(self, loads: np.ndarray) -> np.ndarray:
        """G F for every column of ``loads`` (``n_dof x n``, real or complex)."""
        rigid, free = self._rigid, self._free
        balanced = np.array(loads, dtype=complex)
        if rigid.shape[1]:  # less the rigid-body part: an inertial (d'Alembert) load
            balanced -= self._mass @ (rigid @ (rigid.T @ balanced))
        x = np.zeros_like(balanced)
        x[free] = self._solve(balanced[free])
        if rigid.shape[1]:  # the flexible part: M-orthogonal to the rigid-body modes
            x -= rigid @ (rigid.T @ (self._mass @ x))
        return x


def _factor(system: System, free: np.ndarray) -> Any:
    """The solve of K[free, free] y = b (b ``n_free x n``, complex), by one LU of K."""
    import scipy.linalg

    if system.n_dof <= DENSE_STATIC:
        k, _ = system.dense()
        factors = scipy.linalg.lu_factor(k[np.ix_(free, free)], check_finite=False)
        return lambda b: (scipy.linalg.lu_solve(factors, b.real, check_finite=False)
                          + 1j * scipy.linalg.lu_solve(factors, b.imag, check_finite=False))
    from scipy.sparse.linalg import splu

    lu = splu(system.stiffness.tocsc()[free][:, free].tocsc())
    return lambda b: lu.solve(np.ascontiguousarray(b.real)) + 1j * lu.solve(
        np.ascontiguousarray(b.imag))


class ResidualFlexibility:
    """G_res F: the static response of the flexible modes left out of ``modes``.

    Parameters
    ----------
    modes : Modes
        The computed undamped modes, mass-normalised (the rigid-body modes among them).
    """

    def __init__(self, modes: Modes) -> None:
        self._static = FlexibleStatic(modes.system)
        flexible = ~np.asarray(modes.rigid)
        self._phi = np.asarray(modes.shapes)[:, flexible]
        self._lam = np.asarray(modes.eigenvalues)[flexible]

    def apply(self, loads: np.ndarray) -> np.ndarray:
        """G_res F for every column of ``loads`` (``n_dof x n``)."""
        modal_part = self._phi @ ((self._phi.T @ loads) / self._lam[:, None])
        return self._static.solve(loads) - modal_part
