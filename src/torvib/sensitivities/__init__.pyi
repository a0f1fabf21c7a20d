"""Type stub of :mod:`torvib.sensitivities`: the names its ``__init__.py`` loads on first use
(lazy_loader.attach_stub reads the imports below; type checkers read them all)."""

from ._analytic import sensitivity
from ._clusters import Cluster, clusters, find_clusters
from ._compare import StepStudy, relative_difference, step_study
from ._derivatives import ParameterDerivatives, parameter_derivatives
from ._nelson import ShapeSensitivity, shape_sensitivity
from ._numerical import complex_step, finite_differences
from ._result import Sensitivity
from ._steps import ScaledSteps, scaled_steps

__all__ = [
    "Cluster",
    "ParameterDerivatives",
    "ScaledSteps",
    "Sensitivity",
    "ShapeSensitivity",
    "StepStudy",
    "clusters",
    "complex_step",
    "find_clusters",
    "finite_differences",
    "parameter_derivatives",
    "relative_difference",
    "scaled_steps",
    "sensitivity",
    "shape_sensitivity",
    "step_study",
]
