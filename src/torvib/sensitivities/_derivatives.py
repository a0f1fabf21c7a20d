"""Element-level parameter derivatives dK/dp and dM/dp (theory.md sections 2-4, paper eq. 23).

A design parameter touches a few elements only: a section's diameter one shaft section, a
material every section made of it, a face width one gear mesh. Every triplet of the assembly
(:mod:`torvib.fe._assembly`) is one of its element's coefficients times a fixed pattern, so the
derivative of a triplet's value is the value times a logarithmic derivative,

    d(value_t)/dp = value_t * d ln(coefficient)/dp,

in closed form for each kind of element (:mod:`._elements`; helix angle and normal module act
on the mesh through the pitch radii too: chain rule). The derivatives of all parameters are
kept in one sparse ``parameter x triplet`` matrix for K and one for M, built by a plan cached
per layout (:mod:`._planned`), or parameter by parameter where parameter groups or gear
blanks reach further (:mod:`._general`). Then v^T (dK/dp_j) v for all parameters and all
modes is one sparse product with the triplet products V[rows] * V[cols]: no full matrix is
rebuilt per parameter.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ..analysis._modal import Modes
from ..fe._assembly import System
from ..model._parameters import GROUPS, Parameter, parameters
from ._general import general_derivatives
from ._planned import planned_derivatives

if TYPE_CHECKING:  # scipy.sparse is imported on first use, not with torvib
    from scipy.sparse import csr_matrix


@dataclass(frozen=True, eq=False)
class ParameterDerivatives:
    """dK/dp_j and dM/dp_j of a model for a list of parameters, in triplet form.

    Attributes
    ----------
    parameters : tuple of Parameter
        The parameters p_j, one row each.
    stiffness, mass : scipy.sparse.csr_matrix
        ``P x N_K`` and ``P x N_M``: entry (j, t) is the derivative of the value of triplet t
        of K (of M) by p_j [N m/rad or kg m^2 per SI unit of p_j].
    stiffness_rows, stiffness_cols, mass_rows, mass_cols : numpy.ndarray
        DOF row and column of every triplet (all entries, both triangles).
    n_dof : int
    """

    parameters: tuple[Parameter, ...]
    stiffness: Any  # scipy.sparse.csr_matrix (imported on use)
    mass: Any  # scipy.sparse.csr_matrix
    stiffness_rows: np.ndarray
    stiffness_cols: np.ndarray
    mass_rows: np.ndarray
    mass_cols: np.ndarray
    n_dof: int

    def quadratic(self, a: np.ndarray,
                  b: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """a_k^T (dK/dp_j) b_k and a_k^T (dM/dp_j) b_k for every column pair and parameter.

        Parameters
        ----------
        a, b : numpy.ndarray
            ``n_dof x k`` (``b`` defaults to ``a``).

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            Two ``P x k`` arrays.
        """
        b = a if b is None else b
        dk = self.stiffness @ (a[self.stiffness_rows] * b[self.stiffness_cols])
        dm = self.mass @ (a[self.mass_rows] * b[self.mass_cols])
        return np.asarray(dk), np.asarray(dm)

    def times(self, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(dK/dp_j) v and (dM/dp_j) v for every parameter: two ``P x n_dof`` arrays."""
        return (_times(self.stiffness, self.stiffness_rows, self.stiffness_cols, v, self.n_dof),
                _times(self.mass, self.mass_rows, self.mass_cols, v, self.n_dof))

    def matrices(self, j: int) -> tuple[csr_matrix, csr_matrix]:
        """dK/dp_j and dM/dp_j as sparse ``n_dof x n_dof`` matrices (for checks and tests)."""
        from scipy.sparse import csr_matrix

        shape = (self.n_dof, self.n_dof)
        k = self.stiffness[[j]].toarray().ravel()
        m = self.mass[[j]].toarray().ravel()
        return (csr_matrix((k, (self.stiffness_rows, self.stiffness_cols)), shape=shape),
                csr_matrix((m, (self.mass_rows, self.mass_cols)), shape=shape))


def frequency_derivatives(modes: Modes, dlam: np.ndarray) -> np.ndarray:
    """d f / d p = (d lambda / d p) / (8 pi^2 f) (paper eq. 24) of every mode row of ``dlam``
    (``n_modes x P``); exactly 0 for rigid-body modes (their frequency stays 0)."""
    f = modes.frequencies_hz
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(modes.rigid[:, None], 0.0, dlam / (8.0 * np.pi**2 * f[:, None]))


def _times(derivative: csr_matrix, rows, cols, v, n_dof) -> np.ndarray:
    """Row j: sum over the triplets t of derivative[j, t] v[cols_t], gathered at rows_t."""
    from scipy.sparse import csr_matrix

    scatter = csr_matrix((np.ones(len(rows)), (np.arange(len(rows)), rows)),
                         shape=(len(rows), n_dof))
    return (derivative.multiply(v[cols][None, :]).tocsr() @ scatter).toarray()


def parameter_derivatives(system: System,
                          chosen: Sequence[Parameter] | None = None) -> ParameterDerivatives:
    """dK/dp and dM/dp of an assembled model for the chosen parameters (default all).

    Every triplet value of K and M is differentiated in closed form (theory.md sections 2-4): a
    triplet's derivative is its value times the logarithmic derivative of its element's
    coefficient by the parameter; element blocks that a parameter does not touch are left
    out of the sparse result.

    Parameters
    ----------
    system : System
        The assembled model (:func:`torvib.assemble`); its ``model`` gives the parameter
        values [SI].
    chosen : sequence of Parameter, optional
        Parameters from :func:`torvib.parameters` or :func:`torvib.resolve` (full paths);
        default every parameter of the model.

    Returns
    -------
    ParameterDerivatives
        ``stiffness`` and ``mass``: ``P x N`` sparse matrices whose entry (j, t) is the
        derivative of triplet t of K [N m/rad] (of M [kg m^2]) by p_j [per SI unit of p_j];
        with the DOF rows and columns of the triplets, :meth:`~ParameterDerivatives.quadratic`
        gives v^T (dK/dp_j) v and v^T (dM/dp_j) v for many modes at once.

    Examples
    --------
    The derivative of K by a spring's stiffness is the spring's pattern [[1, -1], [-1, 1]];
    d lambda / dp = v^T (dK/dp - lambda dM/dp) v (paper eq. 23) of the first mode:

    >>> model = torvib.load("examples/mill-side-drive.yaml")
    >>> system = torvib.assemble(model)
    >>> spring = torvib.resolve(model, "pencoflex.stiffness")
    >>> d = torvib.parameter_derivatives(system, [spring])
    >>> dk, dm = d.matrices(0)
    >>> print(dk.toarray()[dk.toarray() != 0], dm.count_nonzero())
    [ 1. -1. -1.  1.] 0
    >>> modes = torvib.modal(system)
    >>> v_dk_v, v_dm_v = d.quadratic(modes.shapes[:, :1])
    >>> dlam = v_dk_v[0, 0] - modes.eigenvalues[0] * v_dm_v[0, 0]
    >>> import math
    >>> print(f"{dlam / (8 * math.pi**2 * modes.frequencies_hz[0]):.4g} Hz per N m/rad")
    4.918e-07 Hz per N m/rad
    """
    model = system.model
    chosen = tuple(parameters(model) if chosen is None else chosen)
    if model.gear_blanks or any(p.path.startswith(GROUPS + ".") for p in chosen):
        stiffness, mass = general_derivatives(system, chosen)
    else:
        stiffness, mass = planned_derivatives(system, chosen)
    k, m = system.layout.k, system.layout.m
    return ParameterDerivatives(
        parameters=chosen, stiffness=stiffness, mass=mass, stiffness_rows=k.rows,
        stiffness_cols=k.cols, mass_rows=m.rows, mass_cols=m.cols, n_dof=system.n_dof)
