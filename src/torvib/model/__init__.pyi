"""Type stub of :mod:`torvib.model`: the names its ``__init__.py`` loads on first use
(lazy_loader.attach_stub reads the imports below; type checkers read them all)."""

from ._load import load, loads
from ._nodes import Nodes
from ._parameters._catalogue import parameters, resolve
from ._parameters._parameter import Parameter
from ._parameters._values import with_values
from ._parse import model_from_dict
from ._types._model import Model
from ._types._operation import (
    Operation,
    SpeedRange,
    SpeedTorque,
    TorqueLoad,
    TransmissionError,
)
from ._types._parts import (
    GROUND,
    Damper,
    Disk,
    Gear,
    GearMesh,
    Material,
    Section,
    Shaft,
    Spring,
)
from ._types._settings import (
    Damping,
    Excitation,
    Order,
    ResonanceSpec,
    TuningSpec,
    Variable,
)
from ._types._transient import (
    Fatigue,
    GroundGears,
    Motor,
    ResistingTorque,
    SlipTable,
    TransientEvent,
    TransientSpec,
)
from ._units._kinds import Kind
from ._validate import validate
from ._writer._text import model_text, write_model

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
