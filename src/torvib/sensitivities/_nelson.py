"""Mode-shape sensitivities dv/dp by Nelson's method (simple eigenvalues).

Differentiating (K - lambda M) v = 0 and v^T M v = 1 gives, for every parameter p,

    (K - lambda M) dv = -F,   F = (dK/dp - lambda dM/dp) v - (d lambda/dp) M v,
    v^T M dv = -v^T (dM/dp) v / 2.

K - lambda M is singular (rank n - 1 for a simple eigenvalue). Nelson's method solves for a
particular solution w with w_r = 0 at the entry r of largest |v_r| (delete row and column r:
the rest is regular), then adds the multiple of v that the normalisation asks for:
dv = w + c v, c = -v^T M w - v^T (dM/dp) v / 2. One factorisation serves all parameters.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import scipy.linalg

from ..analysis._modal import DENSE_LIMIT, Modes
from ..errors import ArgumentError, ModelError
from ..model._origin import located
from ..model._parameters import Parameter, ParameterColumns
from ._clusters import find_clusters
from ._derivatives import parameter_derivatives
from ._options import CLUSTER_TOL
from ._selection import choose_modes, choose_parameters


@dataclass(frozen=True, eq=False)
class ShapeSensitivity(ParameterColumns):
    """Derivatives of one mass-normalised mode shape by the chosen parameters.

    Attributes
    ----------
    modes : Modes
    number : int
        1-based mode number.
    parameters : tuple of Parameter
    eigenvalue_derivatives : numpy.ndarray
        d lambda / d p per parameter [rad^2/s^2 per SI unit] (eq. 23).
    derivatives : numpy.ndarray
        ``n_dof x P``: dv/dp [(kg m^2)^-1/2 per SI unit of p], with v^T M v = 1 kept.
    """

    modes: Modes
    number: int
    parameters: tuple[Parameter, ...]
    eigenvalue_derivatives: np.ndarray
    derivatives: np.ndarray

    @property
    def shape(self) -> np.ndarray:
        return self.modes.shapes[:, self.number - 1]

    @property
    def frequency_hz(self) -> float:
        return float(self.modes.frequencies_hz[self.number - 1])

    @property
    def scaled(self) -> np.ndarray:
        """p dv/dp: change of the shape per relative change of each parameter."""
        return self.derivatives * self.values

    @property
    def change(self) -> np.ndarray:
        """Mass norm of p dv/dp per parameter: the relative shape change (v has norm 1)."""
        mass = self.modes.system.mass
        scaled = self.scaled
        return np.sqrt(np.maximum(np.einsum("ij,ij->j", scaled, mass @ scaled), 0.0))


def _solve_reduced(system, lam: float, keep: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """Solve (K - lambda M)[keep, keep] x = rhs (dense LU for small models, sparse LU else)."""
    if system.n_dof <= DENSE_LIMIT:
        k, m = system.dense()
        a = (k - lam * m)[np.ix_(keep, keep)]
        return scipy.linalg.solve(a, rhs, assume_a="sym", check_finite=False)
    a = (system.stiffness - lam * system.mass).tocsr()[keep][:, keep].tocsc()
    from scipy.sparse.linalg import splu

    return splu(a).solve(rhs)


def _simple_mode(modes: Modes, number: int, cluster_tol: float) -> int:
    """The 0-based index of mode ``number``, a flexible mode outside every cluster of a model
    without rigid joints (else the error :func:`shape_sensitivity` raises)."""
    if modes.system.constrained:
        raise ModelError("mode-shape sensitivities (Nelson) are not available for a model "
                         "with rigid joints", path="springs")
    index = int(choose_modes(modes, [number])[0])
    if modes.rigid[index]:
        raise ArgumentError(f"mode {number} is a rigid-body mode: its shape follows the gear "
                         f"ratios, not Nelson's method")
    for group in find_clusters(modes, tol=cluster_tol):
        if index in group:
            raise ArgumentError(
                f"mode {number} is in a cluster with modes "
                f"{', '.join(str(i + 1) for i in group if i != index)} (relative gap within "
                f"{cluster_tol:g}): its shape is not defined on its own")
    return index


@located
def shape_sensitivity(modes: Modes, number: int, *, parameters: Sequence[str] | None = None,
                      cluster_tol: float = CLUSTER_TOL) -> ShapeSensitivity:
    """dv/dp of mode ``number`` (1-based) for the chosen parameters, by Nelson's method.

    Solves (K - lambda M) dv = -F with the row and column of the largest entry of v
    deleted, and adds the multiple of v that keeps v^T M v = 1 (module docstring); one
    factorisation serves all parameters.

    Parameters
    ----------
    modes : Modes
        Modal solution of the reference model (:func:`torvib.modal`).
    number : int
        1-based mode number of a flexible mode with a simple eigenvalue.
    parameters : sequence of str, optional
        Full or short parameter paths; default all. Memory is n_dof x P.
    cluster_tol : float
        Relative frequency gap [-]: a mode in a cluster (:func:`torvib.find_clusters`) is
        refused, its shape is not defined on its own. ``cluster_tol=0`` forces the simple
        formula for a close but distinct pair (dv grows like 1 / gap).

    Returns
    -------
    ShapeSensitivity
        ``derivatives`` dv/dp (``n_dof x P``) [(kg m^2)^-1/2 per SI unit of p],
        ``eigenvalue_derivatives`` d lambda / dp [rad^2/s^2 per SI unit], and ``change``,
        the mass norm of p dv/dp [-]: the relative change of the shape per relative change
        of each parameter.

    Raises
    ------
    ArgumentError
        Unknown parameter or mode number, a rigid-body mode or a mode in a cluster.
    ModelError
        A model with rigid joints.

    Examples
    --------
    >>> modes = torvib.modal(torvib.assemble(torvib.load("examples/mill-side-drive.yaml")))
    >>> shape = torvib.shape_sensitivity(modes, 3,
    ...                                  parameters=["pencoflex.stiffness", "steel.density"])
    >>> [round(float(c), 3) for c in shape.change]
    [0.131, 0.076]
    """
    index = _simple_mode(modes, number, cluster_tol)
    chosen = choose_parameters(modes.system.model, parameters)
    system = modes.system
    derivs = parameter_derivatives(system, chosen)
    v, lam = modes.shapes[:, index], float(modes.eigenvalues[index])
    dk_v, dm_v = derivs.times(v)  # P x n
    mv = system.mass @ v
    dlam = dk_v @ v - lam * (dm_v @ v)
    forcing = dk_v - lam * dm_v - np.outer(dlam, mv)
    r = int(np.argmax(np.abs(v)))
    keep = np.flatnonzero(np.arange(system.n_dof) != r)
    w = np.zeros((system.n_dof, len(chosen)))
    w[keep] = _solve_reduced(system, lam, keep, -forcing[:, keep].T)
    c = -(mv @ w) - 0.5 * (dm_v @ v)
    return ShapeSensitivity(modes=modes, number=index + 1, parameters=chosen,
                            eigenvalue_derivatives=dlam, derivatives=w + np.outer(v, c))
