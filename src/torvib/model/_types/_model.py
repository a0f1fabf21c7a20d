"""The whole drivetrain: a :class:`Model` of named parts and sections."""

from __future__ import annotations

from dataclasses import dataclass, field

from .._frozen import FrozenDict, freeze_fields
from ._operation import Operation, TorqueLoad, TransmissionError
from ._parts import Damper, Disk, GearMesh, Material, Shaft, Spring
from ._settings import Damping, ResonanceSpec, TuningSpec
from ._transient import TransientSpec


@dataclass(frozen=True)
class Model:
    """A whole drivetrain. Element names are unique across all element kinds.

    Compares by value and is hashable; the mappings are read-only (module docstring).
    """

    name: str
    materials: dict[str, Material] = field(default_factory=FrozenDict)
    shafts: dict[str, Shaft] = field(default_factory=FrozenDict)
    disks: dict[str, Disk] = field(default_factory=FrozenDict)
    springs: dict[str, Spring] = field(default_factory=FrozenDict)
    gear_meshes: dict[str, GearMesh] = field(default_factory=FrozenDict)
    operation: Operation | None = None
    resonance: ResonanceSpec = field(default_factory=ResonanceSpec)
    tuning: TuningSpec = field(default_factory=TuningSpec)
    dampers: dict[str, Damper] = field(default_factory=FrozenDict)
    damping: Damping = field(default_factory=Damping)
    loads: dict[str, TorqueLoad | TransmissionError] = field(default_factory=FrozenDict)
    transient: TransientSpec | None = None
    #: Where the model was read from (file and lines), for messages; None when built in
    #: Python. Not part of the model's value: equality, hash and copies ignore it.
    origin: object = field(default=None, repr=False, compare=False)

    def __post_init__(self) -> None:
        freeze_fields(self, "materials", "shafts", "disks", "springs", "gear_meshes",
                      "dampers", "loads", "written_units", "parameter_groups", "gear_blanks")
    #: The unit each value was written in (key path -> unit such as ``"mm"``), for display
    #: only; the values themselves are SI.
    written_units: dict[str, str] = field(default_factory=FrozenDict, compare=False, repr=False)
    #: ``discretisation.max_frequency_error``: the relative frequency error allowed from the
    #: shaft elements (None: not given).
    max_frequency_error: float | None = None
    #: ``parameter_groups``: a group's name -> its members' full parameter paths; a group is
    #: one design variable (``parameter_groups.NAME``) that scales every member alike.
    parameter_groups: dict[str, tuple[str, ...]] = field(default_factory=FrozenDict)
    #: Disks that are gear blanks (``inertia: auto``): disk name -> (mesh, "pinion"/"wheel");
    #: their inertia follows the mesh's geometry whenever it changes.
    gear_blanks: dict[str, tuple[str, str]] = field(default_factory=FrozenDict)
