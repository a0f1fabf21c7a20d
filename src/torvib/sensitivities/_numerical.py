"""Numerical eigenfrequency sensitivities: finite differences and the complex step.

Finite differences (paper eq. 18-19) re-assemble and re-solve the model at p +- Delta p
(Delta p = step |p|, or step where p = 0) and pair the perturbed modes with the reference
modes by shape (MAC, :func:`torvib.pair_modes`), so that modes that veer or swap order under the
step are still compared with themselves. Within a cluster of close modes the shapes are not
defined one by one: there the perturbed frequencies of the cluster are sorted, ascending at
p + Delta p and descending at p - Delta p (the branch with the k-th smallest slope is the
k-th lowest above p and the k-th highest below), which matches the eigenspace derivatives
of :func:`torvib.sensitivity` for steps large against the cluster's gap.

The complex step evaluates the element coefficients at p + i h, so K and M are complex, and
solves the complex eigenproblem (K - lambda M) v = 0, v^T M v = 1 (no conjugates: the
problem stays analytic in p) by Newton's method from the real eigenpair, which matches it to
the real mode. Im(lambda) / h is d lambda / d p with an error of order h^2 and no
subtraction, so h can be tiny (default 1e-20 relative) and the result is accurate to
round-off for simple eigenvalues. For a cluster, the same complex matrices are projected on
the cluster's modes: the eigenvalues of Im(D) / h, D_ab = v_a^T (K - (lambda_a + lambda_b)/2
M) v_b (as :func:`torvib.sensitivities._clusters.eigenspace_derivatives`).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..analysis._modal import DENSE_LIMIT, Modes, modal
from ..analysis._pairing import pair_modes
from ..fe._assembly import System, assemble
from ..fe._elements import triplet_values
from ..model._parameters import Parameter, with_values
from ._derivatives import frequency_derivatives

NEWTON_STEPS = 2
"""Newton steps of the complex eigen-solution: the first gives the O(h) part exactly (the
real start is already a solution), the second confirms it."""


def absolute_step(parameter: Parameter, step: float) -> float:
    """Delta p = step |p|, or ``step`` itself for a parameter at 0 (a helix angle)."""
    return step * (abs(parameter.value) or 1.0)


def _frequencies(reference: Modes, model, groups, *, descending: bool) -> np.ndarray:
    """Frequencies of a perturbed model, in the reference's mode order (MAC pairing)."""
    other = modal(assemble(model, check=False), n_modes=len(reference.eigenvalues),
                  solver=reference.solver)
    pair = pair_modes(reference, other)
    if np.any(pair < 0):
        raise RuntimeError("a perturbed model has fewer modes than the reference")
    f = other.frequencies_hz[pair]
    for members in groups:
        values = np.sort(f[members])
        f[members] = values[::-1] if descending else values
    return f


def finite_differences(modes: Modes, chosen: Sequence[Parameter],
                       groups: Sequence[np.ndarray], *, step: float,
                       scheme: str) -> np.ndarray:
    """d f / d p of every mode by forward (eq. 18) or central differences.

    Each parameter p is moved by Delta p = step |p| (or ``step`` where p = 0); the model is
    re-assembled and re-solved and its modes are paired with the reference by shape (MAC);
    within a cluster the frequencies are sorted (module docstring).

    Parameters
    ----------
    modes : Modes
        Reference modal solution (:func:`torvib.modal`).
    chosen : sequence of Parameter
        The parameters (:func:`torvib.parameters`, :func:`torvib.resolve`).
    groups : sequence of numpy.ndarray
        Clusters as arrays of 0-based mode indices (:func:`torvib.find_clusters`).
    step : float
        Relative step Delta p / |p| [-].
    scheme : str
        ``"forward"`` or ``"central"``.

    Returns
    -------
    numpy.ndarray
        ``n_modes x P``: d f / d p [Hz per SI unit of p]; 0 for rigid-body modes.

    Examples
    --------
    >>> model = torvib.load("examples/mill-side-drive.yaml")
    >>> modes = torvib.modal(torvib.assemble(model))
    >>> chosen = [torvib.resolve(model, "pencoflex.stiffness")]
    >>> df = torvib.finite_differences(modes, chosen, torvib.find_clusters(modes), step=1e-4,
    ...                                scheme="central")
    >>> print(f"{df[0, 0]:.4g} Hz per N m/rad")
    4.918e-07 Hz per N m/rad
    """
    model = modes.system.model
    f0 = modes.frequencies_hz
    out = np.zeros((len(f0), len(chosen)))
    for j, parameter in enumerate(chosen):
        delta = absolute_step(parameter, step)
        plus = _frequencies(modes, with_values(model, {parameter.path: parameter.value + delta}),
                            groups, descending=False)
        if scheme == "forward":
            out[:, j] = (plus - f0) / delta
        else:
            minus = _frequencies(
                modes, with_values(model, {parameter.path: parameter.value - delta}), groups,
                descending=True)
            out[:, j] = (plus - minus) / (2.0 * delta)
    out[modes.rigid] = 0.0
    return out


def complex_system(system: System, parameter: Parameter, h: float) -> System:
    """The system with parameter p at p + i h: complex K and M values, same layout."""
    model = with_values(system.model, {parameter.path: parameter.value + 1j * h})
    k_values, m_values = triplet_values(model, system.layout)
    return System(model=model, layout=system.layout, k_values=k_values, m_values=m_values,
                  rigid_shapes=system.rigid_shapes)


def _newton_dense(k, m, lam, shapes) -> np.ndarray:
    """Complex eigenvalues near (lam, shapes) of dense complex (k, m), all modes at once.

    Newton on F(v, lambda) = [(K - lambda M) v, (1 - v^T M v) / 2] with the bordered
    Jacobian [[K - lambda M, -M v], [-(M v)^T, 0]].
    """
    n = k.shape[0]
    out = np.empty(len(lam), dtype=complex)
    chunk = max(1, int(4e6 // (n + 1) ** 2))  # bound the m x n x n work array
    for start in range(0, len(lam), chunk):
        v = shapes[:, start:start + chunk].T.astype(complex)
        mu = lam[start:start + chunk].astype(complex)
        for _ in range(NEWTON_STEPS):
            a = k[None] - mu[:, None, None] * m[None]
            mv = v @ m  # rows: (M v)^T, M symmetric
            jac = np.zeros((len(mu), n + 1, n + 1), dtype=complex)
            jac[:, :n, :n] = a
            jac[:, :n, n] = -mv
            jac[:, n, :n] = -mv
            residual = np.concatenate([np.einsum("kij,kj->ki", a, v),
                                       0.5 * (1.0 - np.einsum("ki,ki->k", v, mv))[:, None]],
                                      axis=1)
            d = np.linalg.solve(jac, -residual[..., None])[..., 0]
            v = v + d[:, :n]
            mu = mu + d[:, n]
        out[start:start + chunk] = mu
    return out


def _newton_sparse(k, m, lam, shapes) -> np.ndarray:
    """As :func:`_newton_dense`, mode by mode with a sparse LU of the bordered Jacobian."""
    from scipy.sparse import bmat, csc_matrix
    from scipy.sparse.linalg import splu

    out = np.empty(len(lam), dtype=complex)
    for i in range(len(lam)):
        v = shapes[:, i].astype(complex)
        mu = complex(lam[i])
        for _ in range(NEWTON_STEPS):
            a = (k - mu * m).tocsc()
            mv = m @ v
            jac = bmat([[a, csc_matrix(-mv[:, None])], [csc_matrix(-mv[None, :]), None]],
                       format="csc")
            residual = np.concatenate([a @ v, [0.5 * (1.0 - v @ mv)]])
            d = splu(jac).solve(-residual)
            v = v + d[:-1]
            mu = mu + d[-1]
        out[i] = mu
    return out


def complex_step(modes: Modes, chosen: Sequence[Parameter], needed: np.ndarray,
                 groups: Sequence[np.ndarray], *, step: float) -> np.ndarray:
    """d f / d p of the ``needed`` modes (0-based) by the complex step.

    Each parameter p is set to p + i h (h = step |p|, or ``step`` where p = 0); the complex
    eigenvalue of each simple mode is found by Newton's method from the real eigenpair and
    d lambda / d p = Im(lambda) / h, with no subtraction, so h can be tiny. A cluster's
    derivatives are the eigenvalues of its projected matrix (module docstring).

    Parameters
    ----------
    modes : Modes
        Reference modal solution (:func:`torvib.modal`).
    chosen : sequence of Parameter
        The parameters (:func:`torvib.parameters`, :func:`torvib.resolve`).
    needed : numpy.ndarray
        0-based indices of the simple modes wanted.
    groups : sequence of numpy.ndarray
        Clusters as arrays of 0-based mode indices (:func:`torvib.find_clusters`).
    step : float
        Relative imaginary step h / |p| [-] (1e-20 is the default of
        :func:`torvib.sensitivity`).

    Returns
    -------
    numpy.ndarray
        ``n_modes x P``: d f / d p [Hz per SI unit of p]; 0 for rows neither needed nor in a
        cluster, and for rigid-body modes.

    Examples
    --------
    >>> import numpy as np
    >>> model = torvib.load("examples/mill-side-drive.yaml")
    >>> modes = torvib.modal(torvib.assemble(model))
    >>> chosen = [torvib.resolve(model, "pencoflex.stiffness")]
    >>> df = torvib.complex_step(modes, chosen, np.array([0]), torvib.find_clusters(modes),
    ...                          step=1e-20)
    >>> print(f"{df[0, 0]:.4g} Hz per N m/rad")
    4.918e-07 Hz per N m/rad
    """
    system = modes.system
    lam, shapes = modes.eigenvalues, modes.shapes
    in_cluster = np.concatenate([np.zeros(0, np.intp), *groups])
    simple = np.setdiff1d(needed, in_cluster)
    simple = simple[~modes.rigid[simple]]
    dense = system.n_dof <= DENSE_LIMIT
    dlam = np.zeros((len(lam), len(chosen)))
    for j, parameter in enumerate(chosen):
        h = absolute_step(parameter, step)
        csys = complex_system(system, parameter, h)
        k, m = csys.dense() if dense else (csys.stiffness, csys.mass)
        if len(simple):
            solve = _newton_dense if dense else _newton_sparse
            if system.constrained:  # Newton on the independent DOFs of the rigid joints
                dlam[simple, j] = solve(system.reduce(k), system.reduce(m), lam[simple],
                                        system.restrict(shapes[:, simple])).imag / h
            else:
                dlam[simple, j] = solve(k, m, lam[simple], shapes[:, simple]).imag / h
        for members in groups:
            v, pair = shapes[:, members], lam[members]
            projected = v.T @ (k @ v) - 0.5 * np.add.outer(pair, pair) * (v.T @ (m @ v))
            dlam[members, j] = np.linalg.eigvalsh(np.asarray(projected).imag / h)
    return frequency_derivatives(modes, dlam)
