"""torvib: torsional vibration of geared drivetrains.

The pipeline, one function a stage::

    model = torvib.load("examples/mill-side-drive.yaml")   # file -> Model
    system = torvib.assemble(model)                           # Model -> M, K, elements
    modes = torvib.modal(system)                              # -> eigenfrequencies, shapes
    speeds = torvib.kinematics(system)                        # -> speeds, mesh frequencies
    check = torvib.resonance(model)                           # -> separation margins
    sens = torvib.sensitivity(modes)                          # -> df/dp, relative
    tuned = torvib.tune(model, vary={...})                    # -> tuned parameters, verdict
    forced = torvib.response(model)                           # -> vibratory torques, checks
    run = torvib.transient(model)                             # -> start-up peaks, fatigue

The stages live in subpackages, each importing only those below it: :mod:`torvib.model`,
:mod:`torvib.fe`, :mod:`torvib.analysis`, :mod:`torvib.sensitivities`, :mod:`torvib.tuning`,
:mod:`torvib.forced`, then :mod:`torvib.plot`, :mod:`torvib.report` (``torvib.train_drawing``,
``torvib.html_report``) and :mod:`torvib.cli`.
"""

from .analysis import (
    Conditioning,
    Crossing,
    DampedModes,
    ExcitationLine,
    Excitations,
    FrequencyBands,
    LeftOut,
    ModalDamping,
    ModeCheck,
    Modes,
    Resonance,
    check,
    crossings,
    damped_modes,
    excitations,
    fixed_bands,
    frequency_bands,
    mac,
    modal,
    modal_damping,
    pair_modes,
    paired_mac,
    passes,
    resonance,
    separation_margin,
)
from .errors import ArgumentError, ModelError, ModelWarning
from .fe import (
    DampingMatrices,
    Element,
    Kinematics,
    Pattern,
    StaticTorques,
    Structure,
    System,
    TorqueRows,
    Triplets,
    assemble,
    coefficients,
    damping_coefficients,
    damping_matrices,
    kinematics,
    static_torques,
    torque_rows,
)
from .forced import (
    Contribution,
    ElementResponse,
    FrequencyResponse,
    HarmonicLoad,
    LimitCheck,
    ResonanceCrossing,
    Response,
    frf,
    response,
)
from .model import (
    GROUND,
    Damper,
    Damping,
    Disk,
    Excitation,
    Fatigue,
    Gear,
    GearMesh,
    GroundGears,
    Kind,
    Material,
    Model,
    Motor,
    Nodes,
    Operation,
    Order,
    Parameter,
    ResistingTorque,
    ResonanceSpec,
    Section,
    Shaft,
    SlipTable,
    SpeedRange,
    SpeedTorque,
    Spring,
    TorqueLoad,
    TransientEvent,
    TransientSpec,
    TransmissionError,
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
from .transients import ElementPeak, Transient, TransientCheck, transient
from .tuning import Change, Gaps, Tuning, Uncleared, exclusion_gaps, tune

_REPORT_NAMES = ("Report", "html_report", "train_drawing")
"""Public names of :mod:`torvib.report`, imported on first use (they bring the figures)."""


def __getattr__(name: str):
    """``__version__``, looked up on first use (the lookup scans the installed packages);
    the report's names, imported on first use."""
    if name in _REPORT_NAMES:
        from . import report

        return getattr(report, name)
    if name != "__version__":
        raise AttributeError(f"module 'torvib' has no attribute {name!r}")
    from importlib.metadata import PackageNotFoundError, version

    try:
        value = version("torvib")
    except PackageNotFoundError:  # running from a source tree that was never installed
        value = "0+unknown"
    globals()["__version__"] = value
    return value


__all__ = [
    "GROUND",
    "ArgumentError",
    "Change",
    "Cluster",
    "Conditioning",
    "Contribution",
    "Crossing",
    "DampedModes",
    "Damper",
    "Damping",
    "DampingMatrices",
    "Disk",
    "Element",
    "ElementPeak",
    "ElementResponse",
    "Excitation",
    "ExcitationLine",
    "Excitations",
    "Fatigue",
    "FrequencyBands",
    "FrequencyResponse",
    "Gaps",
    "Gear",
    "GearMesh",
    "GroundGears",
    "HarmonicLoad",
    "Kind",
    "Kinematics",
    "LeftOut",
    "LimitCheck",
    "Material",
    "ModalDamping",
    "ModeCheck",
    "Model",
    "ModelError",
    "ModelWarning",
    "Modes",
    "Motor",
    "Nodes",
    "Operation",
    "Order",
    "Parameter",
    "ParameterDerivatives",
    "Pattern",
    "Report",
    "ResistingTorque",
    "Resonance",
    "ResonanceCrossing",
    "ResonanceSpec",
    "Response",
    "Section",
    "Sensitivity",
    "Shaft",
    "ShapeSensitivity",
    "SlipTable",
    "SpeedRange",
    "SpeedTorque",
    "Spring",
    "StaticTorques",
    "StepStudy",
    "Structure",
    "System",
    "TorqueLoad",
    "TorqueRows",
    "Transient",
    "TransientCheck",
    "TransientEvent",
    "TransientSpec",
    "TransmissionError",
    "Triplets",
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
    "damped_modes",
    "damping_coefficients",
    "damping_matrices",
    "excitations",
    "exclusion_gaps",
    "find_clusters",
    "finite_differences",
    "fixed_bands",
    "frequency_bands",
    "frf",
    "html_report",
    "kinematics",
    "load",
    "loads",
    "mac",
    "modal",
    "modal_damping",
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
    "response",
    "sensitivity",
    "separation_margin",
    "shape_sensitivity",
    "static_torques",
    "step_study",
    "torque_rows",
    "train_drawing",
    "transient",
    "tune",
    "validate",
    "with_values",
    "write_model",
]
