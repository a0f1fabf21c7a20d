"""Finite-difference steps chosen per parameter, from the eigenproblem's round-off.

A finite difference of f_i over a relative step h carries two errors relative to the
sensitivity S_ij it estimates: round-off e_i / (h |S_ij|), where e_i is the relative
round-off of the frequency f_i (eps / 2 times lambda_max / lambda_i: the conditioning of the
eigenproblem), and truncation C h^2 (central) or C h (forward), C = :data:`TRUNCATION`.
One default step (:data:`~torvib.sensitivities._options.DEFAULT_STEP`) suits a
well-conditioned model; a stiff spring of an ill-conditioned one drowns in round-off at it
and needs a larger step: :func:`scaled_steps` chooses it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..analysis._modal import Modes
from ..errors import ArgumentError
from ..model._origin import located
from ..model._parameters import Parameter, ParameterColumns
from ._analytic import sensitivity
from ._compare import SENSITIVITY_FLOOR
from ._options import DEFAULT_STEP
from ._result import Sensitivity

STEP_GRID = 10.0 ** -np.arange(2.0, 6.01, 0.5)
"""Relative steps :func:`scaled_steps` chooses from (1e-2 .. 1e-6)."""

TRUNCATION = 1e3
"""Coefficient C of the truncation error C h^2 (central) or C h (forward) of a relative
sensitivity; of the order the examples show where modes veer (1e3 on the mill)."""

DROWNED = 0.1
"""A value drowns in round-off where e / step exceeds this share of max(|S|, floor)."""

SCHEMES = ("forward", "central")
"""The difference schemes whose step is chosen (the complex step takes any tiny step)."""


@dataclass(frozen=True, eq=False)
class ScaledSteps(ParameterColumns):
    """Finite-difference sensitivities with a relative step chosen per parameter.

    Attributes
    ----------
    method : str
        ``"forward"`` or ``"central"``.
    numbers : numpy.ndarray
        1-based mode numbers of the rows (those of the analytic reference).
    parameters : tuple of Parameter
        The parameters of the columns.
    default_step : float
        The method's default relative step (:data:`DEFAULT_STEP`).
    steps : numpy.ndarray
        The relative step Delta p / |p| used for each parameter (P values).
    relative : numpy.ndarray
        ``n_modes x P``: relative sensitivities S = (p/f) df/dp from the differences.
    below_round_off : numpy.ndarray
        ``n_modes x P`` booleans: values whose round-off still exceeds a tenth of
        max(|S|, floor) at the step used (no digit to compare).
    """

    method: str
    numbers: np.ndarray
    parameters: tuple[Parameter, ...]
    default_step: float
    steps: np.ndarray
    relative: np.ndarray
    below_round_off: np.ndarray

    @property
    def enlarged(self) -> np.ndarray:
        """True for the parameters differenced with a step larger than the default."""
        return self.steps > self.default_step


def frequency_round_off(modes: Modes, numbers: np.ndarray) -> np.ndarray:
    """Relative round-off e_i of the frequencies of 1-based modes ``numbers``:
    (eps / 2) lambda_max / lambda_i, at least 1e-14; inf for a rigid-body mode."""
    lam = modes.eigenvalues[numbers - 1]
    top = float(np.max(modes.eigenvalues)) if len(modes.eigenvalues) else 0.0
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(lam > 0, np.maximum(1e-14, 1.1e-16 * top / lam), np.inf)


def _balanced_steps(noise: np.ndarray, size: np.ndarray, noisy: np.ndarray,
                    method: str) -> np.ndarray:
    """Per parameter, the step of :data:`STEP_GRID` at or above the one that balances
    round-off and truncation for its worst drowned mode (0 where none drowns)."""
    order, factor = (2.0, 1.0) if method == "forward" else (3.0, 2.0)
    with np.errstate(divide="ignore", invalid="ignore"):
        best = np.where(noisy, (noise / (factor * TRUNCATION * size)) ** (1.0 / order), 0.0)
    best = best.max(axis=0, initial=0.0)
    grid = np.sort(STEP_GRID)
    return grid[np.minimum(np.searchsorted(grid, best), len(grid) - 1)]


@located
def scaled_steps(analytic: Sensitivity, *, method: str = "central") -> ScaledSteps:
    """Finite-difference sensitivities with steps that suit each parameter's scale.

    Every value is first taken at the method's default step. Where a value drowns in the
    eigenproblem's round-off there (e / step above a tenth of max(|S|, floor); e the
    frequency's relative round-off, (eps / 2) lambda_max / lambda), its parameter is
    differenced again with the step that balances round-off e / (h |S|) against truncation
    C h^2 (central) or C h (forward) for its worst such mode, rounded up to
    :data:`STEP_GRID` (1e-2 .. 1e-6), and its drowned values are taken from that step: a
    stiff spring of an ill-conditioned model gets a larger step, a well-conditioned model
    keeps the default. This is how ``torvib sensitivity --compare`` chooses its steps.

    Parameters
    ----------
    analytic : Sensitivity
        Analytic sensitivities (:func:`torvib.sensitivity`, ``method="analytic"``): their
        modes, mode numbers, parameters and cluster tolerance are used, and their relative
        sensitivities give the sizes |S| the round-off is measured against.
    method : str
        ``"central"`` (default) or ``"forward"`` differences.

    Returns
    -------
    ScaledSteps
        The relative sensitivities S of the differences (``relative``, ``n_modes x P``), the
        relative step of each parameter (``steps``, the larger one where used, and
        ``default_step``) and the values whose round-off still exceeds a tenth of |S| at the
        step used (``below_round_off``).

    Raises
    ------
    ArgumentError
        A method other than forward or central, or a reference that is not analytic.

    Examples
    --------
    A helix angle whose pitch radii follow the module has S = 0 by theory (theory.md section 4):
    at the default step 1e-4 its difference is round-off only, so it gets a larger step.

    >>> modes = torvib.modal(torvib.assemble(torvib.load("examples/mill-side-drive.yaml")))
    >>> analytic = torvib.sensitivity(modes, numbers=[1, 2, 3],
    ...                               parameters=["pencoflex.stiffness", "stage_1.helix_angle"])
    >>> central = torvib.scaled_steps(analytic, method="central")
    >>> central.steps.tolist()
    [0.0001, 0.01]
    >>> difference = torvib.relative_difference(central.relative, analytic.relative)
    >>> bool(difference.max() < 1e-3)
    True
    """
    if method not in SCHEMES:
        raise ArgumentError(f"method must be one of {', '.join(SCHEMES)}, not {method!r}")
    if analytic.method != "analytic":
        raise ArgumentError(f"the reference must be analytic sensitivities, not "
                            f"{analytic.method!r} ones")
    return _differenced(analytic, method)


def _differenced(analytic: Sensitivity, method: str) -> ScaledSteps:
    """:func:`scaled_steps`: every value at the default step, then the drowned ones again at
    the larger step of their parameter."""
    modes, names = analytic.modes, list(analytic.names)
    options = {"numbers": analytic.numbers.tolist(), "cluster_tol": analytic.cluster_tol}
    default = DEFAULT_STEP[method]
    noise = frequency_round_off(modes, analytic.numbers)[:, None]
    size = np.maximum(np.abs(analytic.relative), SENSITIVITY_FLOOR)
    flexible = ~analytic.rigid[:, None] & ~analytic.unresolved[:, None]

    def drowned(step):
        return flexible & (noise / (step * size) > DROWNED)

    relative = sensitivity(modes, method=method, step=default, parameters=names,
                           **options).relative.copy()
    steps = np.full(len(names), default)
    noisy = drowned(steps[None, :])
    larger = _balanced_steps(noise, size, noisy, method)
    for h in np.unique(larger[larger > default]):
        columns = np.flatnonzero(larger == h)
        part = sensitivity(modes, method=method, step=float(h),
                           parameters=[names[j] for j in columns], **options)
        relative[:, columns] = np.where(noisy[:, columns], part.relative, relative[:, columns])
        steps[columns] = h
    return ScaledSteps(method=method, numbers=analytic.numbers, parameters=analytic.parameters,
                       default_step=default, steps=steps, relative=relative,
                       below_round_off=drowned(steps[None, :]))
