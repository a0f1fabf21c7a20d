"""Numerical against analytic sensitivities: the relative difference and the step study.

The paper's "proper selection of Delta p": finite differences over a range of relative steps
against the analytic value, where truncation (large steps) and round-off (small steps) meet;
the complex step subtracts nothing and holds at any tiny step.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..analysis._modal import Modes
from ..model._origin import located
from ..model._parameters import Parameter
from ._analytic import sensitivity
from ._options import CLUSTER_TOL
from ._result import Sensitivity

SENSITIVITY_FLOOR = 1e-6
"""Relative sensitivities below this count as zero when two methods are compared."""

STUDY_STEPS = 10.0 ** -np.arange(1, 13)
"""Relative steps of :func:`step_study`: 1e-1 .. 1e-12."""


def relative_difference(other: np.ndarray, reference: np.ndarray) -> np.ndarray:
    """|S_other - S_ref| / max(|S_ref|, :data:`SENSITIVITY_FLOOR`) for relative sensitivities.

    The floor (1e-6) keeps a sensitivity that is zero by theory (a helix angle whose radii
    follow the module) from turning round-off into a huge ratio.

    Parameters
    ----------
    other : numpy.ndarray
        Relative sensitivities S [-] to compare (e.g. a numerical method's).
    reference : numpy.ndarray
        Reference relative sensitivities S_ref [-] (e.g. the analytic ones), same shape.

    Returns
    -------
    numpy.ndarray
        The relative differences [-], element by element.

    Examples
    --------
    >>> import numpy as np
    >>> torvib.relative_difference(np.array([0.101, 0.0]), np.array([0.1, 1e-9])).round(6)
    array([0.01 , 0.001])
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

    The relative sensitivity of one mode to one parameter by forward and central differences
    and by the complex step at each relative step, beside the analytic value: where
    truncation (large steps) and round-off (small steps) meet, the differences are best.

    Parameters
    ----------
    modes : Modes
        Reference modal solution (:func:`torvib.modal`).
    number : int
        1-based mode number.
    parameter : str
        Full or short parameter path (``stage_1.face_width``).
    steps : sequence of float, optional
        Relative steps Delta p / |p| [-]; default 1e-1 .. 1e-12 (:data:`STUDY_STEPS`).
    cluster_tol : float
        Relative frequency gap [-] below which modes form a cluster, as in
        :func:`torvib.sensitivity`.

    Returns
    -------
    StepStudy
        The analytic relative sensitivity S [-] (``analytic``), the ``steps``, and the values
        of each method at each step (``forward``, ``central``, ``complex_step``);
        :meth:`StepStudy.error` gives their relative differences from the analytic one.

    Examples
    --------
    The complex step's error falls as h^2 (it subtracts nothing):

    >>> modes = torvib.modal(torvib.assemble(torvib.load("examples/mill-side-drive.yaml")))
    >>> study = torvib.step_study(modes, number=1, parameter="pencoflex.stiffness",
    ...                           steps=[1e-2, 1e-4])
    >>> round(study.analytic, 4)
    0.1721
    >>> [f"{e:.1e}" for e in study.error("complex-step")]
    ['4.4e-05', '4.4e-09']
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
