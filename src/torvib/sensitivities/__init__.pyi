"""Type stub of :mod:`torvib.sensitivities`: the names its ``__init__.py`` loads on first use
(lazy_loader.attach_stub reads the imports below; type checkers read them all)."""

from ._analytic import Sensitivity, StepStudy, relative_difference, sensitivity, step_study
from ._clusters import Cluster, clusters, find_clusters
from ._derivatives import ParameterDerivatives, parameter_derivatives
from ._nelson import ShapeSensitivity, shape_sensitivity
from ._numerical import complex_step, finite_differences

__all__ = [
    "Cluster",
    "ParameterDerivatives",
    "Sensitivity",
    "ShapeSensitivity",
    "StepStudy",
    "clusters",
    "complex_step",
    "find_clusters",
    "finite_differences",
    "parameter_derivatives",
    "relative_difference",
    "sensitivity",
    "shape_sensitivity",
    "step_study",
]
