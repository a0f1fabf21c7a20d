"""Sensitivity of eigenfrequencies to design parameters (theory.md 6, paper eq. 15-25).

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

Numerical methods (paper eq. 18-19 and the complex step) are in :mod:`._numerical`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..analysis._modal import Modes
from ..errors import ArgumentError
from ..model._origin import located
from ..model._parameters import Parameter, ParameterColumns, parameters, resolve
from ..model._records import Tabular
from ..model._types import Model
from . import _numerical as numerical
from ._clusters import (
    Cluster,
    cluster_pairs,
    eigenspace_derivatives,
    find_clusters,
)
from ._derivatives import frequency_derivatives, parameter_derivatives
from ._options import CLUSTER_TOL, DEFAULT_STEP, METHODS


@dataclass(frozen=True, eq=False)
class Sensitivity(ParameterColumns, Tabular):
    """Sensitivities of chosen modes to chosen parameters.

    Attributes
    ----------
    modes : Modes
        The reference modal solution.
    numbers : numpy.ndarray
        1-based mode numbers of the rows.
    parameters : tuple of Parameter
        The parameters of the columns (path, value [SI], kind).
    derivatives : numpy.ndarray
        ``n_modes x n_parameters``: d f / d p [Hz per SI unit of p] (eq. 24).
    clusters : tuple of Cluster
        Clusters holding at least one of the rows.
    method : str
        ``"analytic"``, ``"forward"``, ``"central"`` or ``"complex-step"``.
    step : float or None
        Relative step of a numerical method.
    cluster_tol : float
        Relative frequency gap used to find clusters.
    """

    modes: Modes
    numbers: np.ndarray
    parameters: tuple[Parameter, ...]
    derivatives: np.ndarray
    clusters: tuple[Cluster, ...]
    method: str
    step: float | None
    cluster_tol: float

    def __repr__(self) -> str:
        return self.short_repr()

    def summary(self) -> str:
        return (f"{len(self.numbers)} modes x {len(self.parameters)} parameters, "
                f"{self.method}")

    def records(self) -> list[dict]:
        """One row a (mode, parameter), each mode's largest |relative| first."""
        out = []
        for row, number in enumerate(self.numbers):
            for j in self.ranked(int(number)):
                p = self.parameters[j]
                out.append({"mode": int(number), "frequency_hz": float(self.frequencies_hz[row]),
                            "parameter": p.path, "value": p.value, "unit": p.unit,
                            "display": p.text(), "derivative": float(self.derivatives[row, j]),
                            "relative": float(self.relative[row, j])})
        return out

    @property
    def units(self) -> tuple[str, ...]:
        return tuple(p.unit for p in self.parameters)

    @property
    def frequencies_hz(self) -> np.ndarray:
        return self.modes.frequencies_hz[self.numbers - 1]

    @property
    def rigid(self) -> np.ndarray:
        return self.modes.rigid[self.numbers - 1]

    @property
    def eigenvalue_derivatives(self) -> np.ndarray:
        """d lambda / d p = 8 pi^2 f d f / d p [rad^2/s^2 per SI unit] (eq. 23)."""
        return 8.0 * np.pi**2 * self.frequencies_hz[:, None] * self.derivatives

    @property
    def unresolved(self) -> np.ndarray:
        """True for rows whose mode is lost in the solver's round-off (no sensitivity: 0)."""
        return self.modes.unresolved[self.numbers - 1]

    @property
    def relative(self) -> np.ndarray:
        """S = (d f / d p) p / f (eq. 25); 0 for rigid-body modes and modes lost in
        round-off."""
        none = self.rigid | self.unresolved
        f = np.where(none, 1.0, self.frequencies_hz)
        return np.where(none[:, None], 0.0, self.derivatives * self.values / f[:, None])

    @property
    def clustered(self) -> np.ndarray:
        """True for rows whose mode is in a cluster."""
        inside = {n for c in self.clusters for n in c.numbers}
        return np.array([int(n) in inside for n in self.numbers], dtype=bool)

    def cluster_of(self, number: int) -> Cluster | None:
        """The cluster holding mode ``number`` (1-based), if any."""
        return next((c for c in self.clusters if number in c.numbers), None)

    def row(self, number: int) -> int:
        """Row index of mode ``number`` (1-based)."""
        hits = np.flatnonzero(self.numbers == number)
        if not len(hits):
            raise ArgumentError(f"mode {number} is not in this result (modes: "
                                f"{', '.join(map(str, self.numbers.tolist()))})")
        return int(hits[0])

    def ranked(self, number: int, *, top: int | None = None) -> np.ndarray:
        """Parameter indices of mode ``number``, largest |relative sensitivity| first (equal
        ones, to 1e-9, by name)."""
        from ..analysis._modal import ranked_by_share

        order = np.array(ranked_by_share(np.abs(self.relative[self.row(number)]), self.names),
                         dtype=np.intp)
        return order[:top]

    def rotated_shapes(self, number: int, parameter: int) -> np.ndarray:
        """Mode shapes of the cluster of ``number`` rotated for parameter index ``parameter``.

        Returns ``n_dof x m`` (mass-normalised), column k belonging to the k-th derivative.
        """
        cluster = self.cluster_of(number)
        if cluster is None or cluster.rotations is None:
            raise ArgumentError(f"mode {number} has no rotated shapes: it is not in a cluster, "
                             f"or the method is not analytic")
        shapes = self.modes.shapes[:, np.array(cluster.numbers) - 1]
        return shapes @ cluster.rotations[parameter]


def choose_parameters(model: Model, names: Sequence[str] | None) -> tuple[Parameter, ...]:
    """Parameters by full or short path (default all), duplicates dropped.

    Raises
    ------
    ArgumentError
        A name that is no parameter of the model, or an ambiguous short name.
    """
    if names is None:
        return parameters(model)
    chosen = [resolve(model, name) for name in names]
    return tuple({p.path: p for p in chosen}.values())


def choose_modes(modes: Modes, numbers: Sequence[int] | None) -> np.ndarray:
    """0-based indices of 1-based mode numbers, in the order given.

    The default is every mode; for a partial solution (the lowest modes of a large model)
    every mode but the highest, whose upper neighbour, and so whether it is in a cluster,
    is unknown.

    Raises
    ------
    ArgumentError
        A mode number outside 1..n, or the highest mode of a partial solution.
    """
    n = len(modes.eigenvalues)
    partial = n < modes.system.n_free
    if numbers is None:
        return np.arange(n - 1 if partial else n)
    index = []
    for number in numbers:
        if not 1 <= int(number) <= n:
            raise ArgumentError(f"mode {number} does not exist: the modes are numbered 1..{n}")
        if partial and int(number) == n:
            raise ArgumentError(f"mode {n} is the highest of the {n} modes computed: whether it "
                             f"has a close neighbour is unknown; compute more modes")
        if int(number) - 1 not in index:
            index.append(int(number) - 1)
    return np.array(index, dtype=np.intp)


@dataclass(frozen=True, eq=False)
class _Plan:
    """Which modes a computation needs: the rows plus the clusters they belong to."""

    needed: np.ndarray
    groups: tuple[np.ndarray, ...]


def _plan(modes: Modes, index: np.ndarray, tol: float) -> _Plan:
    wanted = np.zeros(len(modes.eigenvalues), dtype=bool)
    wanted[index] = True
    found = find_clusters(modes, tol=tol)
    if found and not wanted.all():
        hit = np.logical_or.reduceat(wanted[np.concatenate(found)],
                                     np.cumsum([0] + [len(g) for g in found[:-1]]))
        found = tuple(g for g, h in zip(found, hit.tolist(), strict=True) if h)
    groups = found
    top = len(modes.eigenvalues) - 1
    for g in groups:
        if top < modes.system.n_free - 1 and top in g:  # (a full solution has no such top)
            raise ArgumentError(f"the cluster of modes {', '.join(str(i + 1) for i in g)} "
                             f"reaches the highest mode computed and may go on: compute "
                             f"more modes")
    if groups:
        wanted[np.concatenate(groups)] = True
    return _Plan(np.flatnonzero(wanted), groups)


def _analytic(modes: Modes, chosen, plan: _Plan):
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


@located
def sensitivity(modes: Modes, *, parameters: Sequence[str] | None = None,
                numbers: Sequence[int] | None = None, method: str = "analytic",
                step: float | None = None, cluster_tol: float = CLUSTER_TOL) -> Sensitivity:
    """Sensitivities of eigenfrequencies to design parameters.

    Parameters
    ----------
    modes
        Modal solution of the reference model (:func:`torvib.modal`).
    parameters
        Full or short parameter paths (``gear_meshes.stage_1.face_width``,
        ``stage_1.face_width``); default every parameter of the model.
    numbers
        1-based mode numbers; default every mode of ``modes`` (of a partial solution all
        but the highest, see :func:`choose_modes`).
    method
        ``"analytic"`` (eq. 23-25), ``"forward"`` (eq. 18), ``"central"`` differences, or
        ``"complex-step"`` (see :mod:`torvib.sensitivities._numerical`).
    step
        Relative step of a numerical method; default :data:`DEFAULT_STEP`.
    cluster_tol
        Relative frequency gap below which modes form a cluster (module docstring); 0 turns
        cluster treatment off (then only exactly equal frequencies cluster).

    Returns
    -------
    Sensitivity

    Raises
    ------
    ArgumentError
        An unknown or ambiguous parameter, a mode number that does not exist, a cluster
        that reaches the highest mode of a partial solution, an unknown method or a step
        that is not positive.
    """
    if method not in METHODS:
        raise ArgumentError(f"method must be one of {', '.join(METHODS)}, not {method!r}")
    chosen = choose_parameters(modes.system.model, parameters)
    index = choose_modes(modes, numbers)
    plan = _plan(modes, index, cluster_tol)
    rotations = [None] * len(plan.groups)
    if method == "analytic":
        step = None
        df, rotations = _analytic(modes, chosen, plan)
    else:
        step = DEFAULT_STEP[method] if step is None else float(step)
        if not 0 < step < 1:  # also NaN and inf; a relative step of 1 would reach p = 0
            raise ArgumentError(f"the relative step must lie between 0 and 1 (e.g. "
                                f"{DEFAULT_STEP[method]:g}), not {step:g}")
        if method == "complex-step":
            df = numerical.complex_step(modes, chosen, plan.needed, plan.groups, step=step)
        else:
            df = numerical.finite_differences(modes, chosen, plan.groups, step=step,
                                              scheme=method)
    # a mode lost in round-off has a frequency without a digit, and so no derivative
    df = np.where(modes.unresolved[:, None], 0.0, df)
    found = tuple(Cluster(tuple(int(i) + 1 for i in g), r)
                  for g, r in zip(plan.groups, rotations, strict=True))
    return Sensitivity(modes=modes, numbers=index + 1, parameters=chosen, derivatives=df[index],
                       clusters=found, method=method, step=step, cluster_tol=cluster_tol)


SENSITIVITY_FLOOR = 1e-6
"""Relative sensitivities below this count as zero when two methods are compared."""

STUDY_STEPS = 10.0 ** -np.arange(1, 13)
"""Relative steps of :func:`step_study`: 1e-1 .. 1e-12."""


def relative_difference(other: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """|S_other - S_ref| / max(|S_ref|, :data:`SENSITIVITY_FLOOR`) for relative sensitivities.

    The floor keeps a sensitivity that is zero by theory (a helix angle whose radii follow
    the module) from turning round-off into a huge ratio.
    """
    return np.abs(other - reference) / np.maximum(np.abs(reference), SENSITIVITY_FLOOR)


@dataclass(frozen=True, eq=False)
class StepStudy:
    """Finite differences and the complex step against the analytic value over many steps.

    Attributes
    ----------
    number : int
        1-based mode number.
    parameter : Parameter
    frequency_hz : float
    clustered : bool
        The mode is in a cluster (derivatives are the eigenspace ones).
    analytic : float
        Relative sensitivity S (eq. 25) from eq. 23-24.
    steps : numpy.ndarray
        Relative steps Delta p / |p|.
    forward, central, complex_step : numpy.ndarray
        Relative sensitivities from each method at each step.
    """

    number: int
    parameter: Parameter
    frequency_hz: float
    clustered: bool
    analytic: float
    steps: np.ndarray
    forward: np.ndarray
    central: np.ndarray
    complex_step: np.ndarray

    def error(self, method: str) -> np.ndarray:
        """:func:`relative_difference` of ``"forward"``, ``"central"`` or ``"complex-step"``."""
        values = getattr(self, method.replace("-", "_"))
        return relative_difference(values, np.full_like(values, self.analytic))


@located
def step_study(modes: Modes, *, number: int, parameter: str,
               steps: Sequence[float] | None = None,
               cluster_tol: float = CLUSTER_TOL) -> StepStudy:
    """The paper's "proper selection of Delta p": numerical against analytic sensitivities.

    Parameters
    ----------
    modes
        Reference modal solution.
    number
        1-based mode number.
    parameter
        Full or short parameter path.
    steps
        Relative steps; default :data:`STUDY_STEPS`.
    cluster_tol
        As in :func:`sensitivity`.
    """
    relative_steps = STUDY_STEPS if steps is None else np.asarray(steps, dtype=float)

    def relative(method: str, step: float | None = None) -> tuple[float, Sensitivity]:
        result = sensitivity(modes, parameters=[parameter], numbers=[number], method=method,
                             step=step, cluster_tol=cluster_tol)
        return float(result.relative[0, 0]), result

    analytic, reference = relative("analytic")
    runs = {method: np.array([relative(method, float(s))[0] for s in relative_steps])
            for method in ("forward", "central", "complex-step")}
    return StepStudy(number=int(reference.numbers[0]), parameter=reference.parameters[0],
                     frequency_hz=float(reference.frequencies_hz[0]),
                     clustered=bool(reference.clustered[0]), analytic=analytic,
                     steps=relative_steps,
                     forward=runs["forward"], central=runs["central"],
                     complex_step=runs["complex-step"])
