"""Sensitivity of eigenfrequencies to design parameters (theory.md section 6, paper eq. 15-25).

Analytic (paper eq. 23-25), for a simple eigenvalue and a mass-normalised mode v::

    d lambda / d p = v^T (dK/dp - lambda dM/dp) v,   d f / d p = (d lambda / d p) / (8 pi^2 f)
    relative sensitivity  S = (d f / d p) p / f

with dK/dp and dM/dp exact at element level (:mod:`._derivatives`). A rigid-body mode
has derivative 0: its frequency stays 0 whatever the parameters (v^T dK v = 0 because K v = 0
for every parameter value, and lambda = 0).

Repeated and close eigenvalues (:mod:`._clusters`). Modes whose frequencies lie within
a relative gap ``tol`` (f_{i+1} - f_i <= tol f_{i+1}, chained) form a *cluster*. For a
cluster the eigenvectors are not defined one by one, and the derivative of a repeated
eigenvalue is an eigenvalue mu_k of the small matrix D = V^T (dK/dp - lambda dM/dp) V over
the cluster's modes V (paper ref. [13]); for eigenvalues that are close but not equal,
D_ab = v_a^T (dK/dp - (lambda_a + lambda_b)/2 dM/dp) v_b, whose diagonal is the simple
formula (so trace D, the sum of the cluster's derivatives, is the same in both treatments).
mu_k, ascending, is the rate of change of the k-th lowest frequency of the cluster as p
increases (as p decreases the order reverses), and the eigenvectors of D give the rotated
mode shapes that the modes continue into. For a pair split by a gap much smaller than a
design change, this is what the frequencies do; the simple formula holds only for changes
small against the gap. Clustered modes are flagged in the result.

Numerical methods (paper eq. 18-19 and the complex step) are in :mod:`._numerical`, the
result in :mod:`._result`, the choice of parameters and modes in :mod:`._selection`.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from ..analysis._modal import Modes
from ..errors import ArgumentError
from ..model._origin import located
from . import _numerical as numerical
from ._clusters import Cluster, cluster_pairs, eigenspace_derivatives
from ._derivatives import frequency_derivatives, parameter_derivatives
from ._options import CLUSTER_TOL, DEFAULT_STEP, METHODS
from ._result import Sensitivity
from ._selection import Needed, choose_modes, choose_parameters, needed_modes


def _analytic(modes: Modes, chosen, plan: Needed):
    """d f / d p of the needed modes, and the rotations of each cluster."""
    derivs = parameter_derivatives(modes.system, chosen)
    first, second = cluster_pairs(plan.groups)
    # every quadratic form, simple modes and cluster entries, from one sparse product
    a = np.concatenate([plan.needed, first])
    b = np.concatenate([plan.needed, second])
    dk, dm = derivs.quadratic(modes.shapes[:, a], modes.shapes[:, b])
    n = len(plan.needed)
    lam = modes.eigenvalues
    dlam = np.zeros((len(lam), len(chosen)))
    dlam[plan.needed] = (dk[:, :n] - dm[:, :n] * lam[plan.needed]).T  # eq. 23
    rotations = []
    for members, (mu, q) in zip(plan.groups, eigenspace_derivatives(
            plan.groups, dk[:, n:], dm[:, n:], lam), strict=True):
        dlam[members] = mu.T
        rotations.append(q)
    return frequency_derivatives(modes, dlam), rotations


def _numerical(modes: Modes, chosen, plan: Needed, method: str,
               step: float | None) -> tuple[np.ndarray, float]:
    """d f / d p of the needed modes by a numerical method, and the relative step used."""
    step = DEFAULT_STEP[method] if step is None else float(step)
    if not 0 < step < 1:  # also NaN and inf; a relative step of 1 would reach p = 0
        raise ArgumentError(f"the relative step must lie between 0 and 1 (e.g. "
                            f"{DEFAULT_STEP[method]:g}), not {step:g}")
    if method == "complex-step":
        return numerical.complex_step(modes, chosen, plan.needed, plan.groups, step=step), step
    return numerical.finite_differences(modes, chosen, plan.groups, step=step,
                                        scheme=method), step


@located
def sensitivity(modes: Modes, *, parameters: Sequence[str] | None = None,
                numbers: Sequence[int] | None = None, method: str = "analytic",
                step: float | None = None, cluster_tol: float = CLUSTER_TOL) -> Sensitivity:
    """Sensitivities of eigenfrequencies to design parameters.

    Analytic by default: d lambda / dp = v^T (dK/dp - lambda dM/dp) v with dK/dp and dM/dp
    exact at element level, df/dp = (d lambda / dp) / (8 pi^2 f) and S = (p/f) df/dp (paper
    eq. 23-25, theory.md section 6); for a cluster of close modes the derivatives over its
    eigenspace (paper ref. [13]): the eigenvalues of V^T (dK/dp - lambda dM/dp) V, ascending.
    Numerical methods re-solve the model (finite differences) or solve it at a complex
    parameter value (complex step).

    Parameters
    ----------
    modes : Modes
        Modal solution of the reference model (:func:`torvib.modal`).
    parameters : sequence of str, optional
        Full or short parameter paths (``gear_meshes.stage_1.face_width``,
        ``stage_1.face_width``); default every parameter of the model.
    numbers : sequence of int, optional
        1-based mode numbers; default every mode of ``modes`` (of a partial solution all
        but the highest, whose upper neighbour is unknown).
    method : str
        ``"analytic"`` (eq. 23-25), ``"forward"`` (eq. 18), ``"central"`` differences, or
        ``"complex-step"`` (see :mod:`torvib.sensitivities._numerical`).
    step : float, optional
        Relative step Delta p / |p| of a numerical method [-]; default 1e-6 forward, 1e-4
        central, 1e-20 complex step.
    cluster_tol : float
        Relative frequency gap [-] below which modes form a cluster; 0 turns cluster
        treatment off (then only exactly equal frequencies cluster).

    Returns
    -------
    Sensitivity
        ``derivatives`` df/dp [Hz per SI unit of p] and ``relative`` S [-], one row a mode
        (``numbers``) and one column a parameter (``parameters``); the ``clusters`` the
        rows belong to, with their rotated shapes (analytic method).

    Raises
    ------
    ArgumentError
        An unknown or ambiguous parameter, a mode number that does not exist, a cluster
        that reaches the highest mode of a partial solution, an unknown method or a step
        that is not positive.

    Examples
    --------
    >>> modes = torvib.modal(torvib.assemble(torvib.load("examples/mill-side-drive.yaml")))
    >>> sens = torvib.sensitivity(modes, numbers=[1],
    ...                           parameters=["pencoflex.stiffness", "steel.density"])
    >>> print(f"mode 1: {sens.frequencies_hz[0]:.3f} Hz")
    mode 1: 7.146 Hz
    >>> [round(float(s), 4) for s in sens.relative[0]]
    [0.1721, -0.0008]
    """
    if method not in METHODS:
        raise ArgumentError(f"method must be one of {', '.join(METHODS)}, not {method!r}")
    chosen = choose_parameters(modes.system.model, parameters)
    index = choose_modes(modes, numbers)
    plan = needed_modes(modes, index, cluster_tol)
    rotations: list = [None] * len(plan.groups)
    if method == "analytic":
        step = None
        df, rotations = _analytic(modes, chosen, plan)
    else:
        df, step = _numerical(modes, chosen, plan, method, step)
    # a mode lost in round-off has a frequency without a digit, and so no derivative
    df = np.where(modes.unresolved[:, None], 0.0, df)
    found = tuple(Cluster(tuple(int(i) + 1 for i in g), r)
                  for g, r in zip(plan.groups, rotations, strict=True))
    return Sensitivity(modes=modes, numbers=index + 1, parameters=chosen, derivatives=df[index],
                       clusters=found, method=method, step=step, cluster_tol=cluster_tol)
