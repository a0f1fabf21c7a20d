"""torvib: torsional vibration of geared drivetrains.

The pipeline, one function a stage::

    model = torvib.load("examples/mill-side-drive.yaml")   # file -> Model
    system = torvib.assemble(model)                           # Model -> M, K, elements
    modes = torvib.modal(system)                              # -> eigenfrequencies, shapes
    speeds = torvib.kinematics(system)                        # -> speeds, mesh frequencies
    check = torvib.resonance(model)                           # -> separation margins
    sens = torvib.sensitivity(modes)                          # -> df/dp, relative
    tuned = torvib.tune(model, vary={...})                    # -> tuned parameters, verdict

The stages live in subpackages, each importing only those below it: :mod:`torvib.model`,
:mod:`torvib.fe`, :mod:`torvib.analysis`, :mod:`torvib.sensitivities`, :mod:`torvib.tuning`,
then :mod:`torvib.plot`, :mod:`torvib.report` (``torvib.train_drawing``, ``torvib.html_report``)
and :mod:`torvib.cli`.
"""

from importlib.metadata import PackageNotFoundError
from importlib.metadata import version as _version

from .analysis import (
    Crossing,
    ExcitationLine,
    Excitations,
    FrequencyBands,
    LeftOut,
    ModeCheck,
    Modes,
    Resonance,
    check,
    crossings,
    excitations,
    fixed_bands,
    frequency_bands,
    mac,
    modal,
    pair_modes,
    paired_mac,
    passes,
    resonance,
    separation_margin,
)
from .errors import ModelError, ModelWarning
from .fe import Element, Kinematics, System, assemble, coefficients, kinematics
from .model import (
    GROUND,
    Disk,
    Excitation,
    Gear,
    GearMesh,
    Material,
    Model,
    Operation,
    Order,
    Parameter,
    ResonanceSpec,
    Section,
    Shaft,
    SpeedRange,
    Spring,
    TuningSpec,
    Variable,
    load,
    loads,
    model_from_dict,
    model_text,
    parameters,
    resolve,
    validate,
    with_values,
    write_model,
)
from .report import Report, html_report, train_drawing
from .sensitivities import (
    Cluster,
    ParameterDerivatives,
    Sensitivity,
    ShapeSensitivity,
    StepStudy,
    clusters,
    complex_step,
    find_clusters,
    finite_differences,
    parameter_derivatives,
    relative_difference,
    sensitivity,
    shape_sensitivity,
    step_study,
)
from .tuning import Change, Gaps, Tuning, Uncleared, exclusion_gaps, tune

try:
    __version__ = _version("torvib")
except PackageNotFoundError:  # running from a source tree that was never installed
    __version__ = "0+unknown"

__all__ = [
    "GROUND",
    "Change",
    "Cluster",
    "Crossing",
    "Disk",
    "Element",
    "Excitation",
    "ExcitationLine",
    "Excitations",
    "FrequencyBands",
    "Gaps",
    "Gear",
    "GearMesh",
    "Kinematics",
    "LeftOut",
    "Material",
    "ModeCheck",
    "Model",
    "ModelError",
    "ModelWarning",
    "Modes",
    "Operation",
    "Order",
    "Parameter",
    "ParameterDerivatives",
    "Report",
    "Resonance",
    "ResonanceSpec",
    "Section",
    "Sensitivity",
    "Shaft",
    "ShapeSensitivity",
    "SpeedRange",
    "Spring",
    "StepStudy",
    "System",
    "Tuning",
    "TuningSpec",
    "Uncleared",
    "Variable",
    "__version__",
    "assemble",
    "check",
    "clusters",
    "coefficients",
    "complex_step",
    "crossings",
    "exclusion_gaps",
    "excitations",
    "find_clusters",
    "finite_differences",
    "fixed_bands",
    "frequency_bands",
    "html_report",
    "kinematics",
    "load",
    "loads",
    "mac",
    "modal",
    "model_from_dict",
    "model_text",
    "pair_modes",
    "paired_mac",
    "parameter_derivatives",
    "parameters",
    "passes",
    "relative_difference",
    "resolve",
    "resonance",
    "sensitivity",
    "separation_margin",
    "shape_sensitivity",
    "step_study",
    "train_drawing",
    "tune",
    "validate",
    "with_values",
    "write_model",
]
