"""A design parameter: one numeric input of a model, addressed by its key path, with its
physical kind and the unit the file wrote it in.

``FIELD_KINDS`` names the fields of the model's dataclasses that are design parameters.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from .. import _units as units

GROUPS = "parameter_groups"
"""The path prefix of a group's parameter (``parameter_groups.NAME``)."""

FIELD_KINDS: dict[str, units.Kind] = {
    "shear_modulus": units.MODULUS,
    "density": units.DENSITY,
    "length": units.LENGTH,
    "outer_diameter": units.LENGTH,
    "inner_diameter": units.LENGTH,
    "inertia": units.INERTIA,
    "stiffness": units.TORSIONAL_STIFFNESS,
    "mesh_stiffness": units.LINEAR_STIFFNESS,
    "stiffness_per_width": units.STIFFNESS_PER_WIDTH,
    "face_width": units.LENGTH,
    "normal_module": units.LENGTH,
    "pressure_angle": units.ANGLE,
    "helix_angle": units.ANGLE,
    "radius": units.LENGTH,
}


@dataclass(frozen=True)
class Parameter:
    """One design parameter: full key path, current value [SI] and physical kind."""

    path: str
    value: float
    kind: units.Kind
    display: str = ""

    @property
    def unit(self) -> str:
        return self.kind.si_unit

    @property
    def display_unit(self) -> str:
        """The unit the model file wrote the value in (SI where it gave a plain number)."""
        return self.display or self.kind.si_unit

    def shown(self, value: float | None = None) -> float:
        """A value of this parameter [SI] (default its own) in :attr:`display_unit`."""
        return units.convert(self.value if value is None else value, self.kind,
                             self.display_unit)

    def text(self, value: float | None = None, digits: int = 6) -> str:
        """``"190 mm"``: a value [SI] (default its own) in the file's unit."""
        return f"{self.shown(value):.{digits}g} {self.display_unit}"

    @property
    def field(self) -> str:
        return self.path.rpartition(".")[2]


class ParameterColumns:
    """Mixin for results with one column per parameter (a ``parameters`` attribute)."""

    parameters: tuple[Parameter, ...]

    @property
    def names(self) -> tuple[str, ...]:
        """Full parameter paths of the columns."""
        return tuple(p.path for p in self.parameters)

    @property
    def values(self) -> np.ndarray:
        """Parameter values p_0 [SI]."""
        return np.array([p.value for p in self.parameters])
