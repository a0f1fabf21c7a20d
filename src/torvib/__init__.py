"""torvib: torsional vibration of geared drivetrains.

The pipeline, one function a stage::

    model = torvib.load("examples/mill-side-drive.yaml")   # file -> Model
    system = torvib.assemble(model)                           # Model -> M, K, elements
    modes = torvib.modal(system)                              # -> eigenfrequencies, shapes
    speeds = torvib.kinematics(system)                        # -> speeds, mesh frequencies
    check = torvib.resonance(model)                           # -> separation margins
    sens = torvib.sensitivity(modes)                          # -> df/dp, relative
    tuned = torvib.tune(model, vary={...})                    # -> tuned parameters, verdict
"""

from .assembly import Element, System, assemble
from .errors import ModelError
from .excitations import ExcitationLine, Excitations, excitations
from .kinematics import Kinematics, kinematics
from .load import load, loads
from .modal import Modes, modal
from .model import (
    Disk,
    Excitation,
    Gear,
    GearMesh,
    Material,
    Model,
    Operation,
    Order,
    ResonanceSpec,
    Section,
    Shaft,
    SpeedRange,
    Spring,
    TuningSpec,
    Variable,
)
from .parse import model_from_dict
from .resonance import Resonance, resonance
from .sensitivity import Sensitivity, sensitivity
from .tuning import Tuning, tune
from .validate import validate

__version__ = "0.1.0"

__all__ = [
    "Disk", "Element", "Excitation", "Gear", "GearMesh", "Kinematics", "Material", "Model",
    "ModelError", "Modes", "Operation", "Order", "ResonanceSpec", "Section", "Shaft",
    "SpeedRange", "Spring", "System", "assemble", "kinematics", "load", "loads", "modal",
    "model_from_dict", "validate",
    "ExcitationLine", "Excitations", "Resonance", "excitations", "resonance",
    "Sensitivity", "sensitivity", "TuningSpec", "Tuning", "Variable", "tune",
]
