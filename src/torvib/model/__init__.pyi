"""Type stub of :mod:`torvib.model`: the names its ``__init__.py`` loads on first use
(lazy_loader.attach_stub reads the imports below; type checkers read them all)."""

from ._load import load, loads
from ._nodes import Nodes
from ._parameters import Parameter, parameters, resolve, with_values
from ._parse import model_from_dict
from ._transient import (
    Fatigue,
    GroundGears,
    Motor,
    ResistingTorque,
    SlipTable,
    TransientEvent,
    TransientSpec,
)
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
from ._units._kinds import Kind
from ._validate import validate
from ._writer import model_text, write_model

__all__ = [
    "GROUND",
    "Damper",
    "Damping",
    "Disk",
    "Excitation",
    "Fatigue",
    "Gear",
    "GearMesh",
    "GroundGears",
    "Kind",
    "Material",
    "Model",
    "Motor",
    "Nodes",
    "Operation",
    "Order",
    "Parameter",
    "ResistingTorque",
    "ResonanceSpec",
    "Section",
    "Shaft",
    "SlipTable",
    "SpeedRange",
    "SpeedTorque",
    "Spring",
    "TorqueLoad",
    "TransientEvent",
    "TransientSpec",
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
