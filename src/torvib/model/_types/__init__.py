"""The schema: the frozen dataclasses a drivetrain model is made of, in SI (speeds in rpm).

A model is a plain description, as written in a model file; nothing here computes. Nodes are
addressed by reference strings:

- ``"shaft.k"``: node k (0..N) of a shaft of N elements;
- ``"shaft.station"``: a named station of a shaft;
- ``"name"``: a rigid body, i.e. a disk given without ``at``;
- ``"ground"`` (springs only): the rigid frame.

Frozen means frozen: the mappings inside are :class:`~torvib.model._frozen.FrozenDict` and the
sequences tuples (plain dicts and lists given to a constructor are converted), so models
compare by value, are hashable and cannot be changed in place; a changed model is a new one
(:func:`torvib.with_values`, :func:`dataclasses.replace`).

The room's modules, one a part of the file:

- :mod:`._parts`: materials, sections, shafts, disks, springs, dampers, gears, gear meshes;
- :mod:`._operation`: the operating point and the harmonic loads;
- :mod:`._settings`: global damping, the resonance check's and tuning's settings;
- :mod:`._transient`: the ``transient`` section (and a material's S-N curve);
- :mod:`._model`: the :class:`Model` that holds them all.

This package is the room's face: other modules import its names from here.
"""

from ._model import Model
from ._operation import Operation, SpeedRange, SpeedTorque, TorqueLoad, TransmissionError
from ._parts import GROUND, Damper, Disk, Gear, GearMesh, Material, Section, Shaft, Spring
from ._settings import Damping, Excitation, Order, ResonanceSpec, TuningSpec, Variable
from ._transient import (
    EVENT_KINDS,
    MOTOR_KINDS,
    Fatigue,
    GroundGears,
    Motor,
    ResistingTorque,
    SlipTable,
    TransientEvent,
    TransientSpec,
)

__all__ = [
    "EVENT_KINDS",
    "GROUND",
    "MOTOR_KINDS",
    "Damper",
    "Damping",
    "Disk",
    "Excitation",
    "Fatigue",
    "Gear",
    "GearMesh",
    "GroundGears",
    "Material",
    "Model",
    "Motor",
    "Operation",
    "Order",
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
]
