"""The model and its file: dataclasses in SI, unit strings, model files in and out, checks.

The lowest stage: imports nothing from the rest of torvib but :mod:`torvib.errors`.
"""

from ._load import load, loads
from ._nodes import Nodes
from ._parameters import Parameter, parameters, resolve, with_values
from ._parse import model_from_dict
from ._types import (
    GROUND,
    Damper,
    Damping,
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
    SpeedTorque,
    Spring,
    TorqueLoad,
    TransmissionError,
    TuningSpec,
    Variable,
)
from ._units import Kind
from ._validate import validate
from ._writer import model_text, write_model

__all__ = [
    "GROUND",
    "Damper",
    "Damping",
    "Disk",
    "Excitation",
    "Gear",
    "GearMesh",
    "Kind",
    "Material",
    "Model",
    "Nodes",
    "Operation",
    "Order",
    "Parameter",
    "ResonanceSpec",
    "Section",
    "Shaft",
    "SpeedRange",
    "SpeedTorque",
    "Spring",
    "TorqueLoad",
    "TransmissionError",
    "TuningSpec",
    "Variable",
    "load",
    "loads",
    "model_from_dict",
    "model_text",
    "parameters",
    "resolve",
    "validate",
    "with_values",
    "write_model",
]
