"""Units: unit strings to SI floats at the input boundary, and back for display.

The rest of torvib sees SI floats only (speeds in rpm). The room's modules:

- :mod:`._kinds`: the physical kinds of value (:class:`Kind`: LENGTH, TORQUE...);
- :mod:`._parse`: a value as written (``"190 mm"`` or a plain SI number) to an SI float;
- :mod:`._registry`: pint's registry (loaded on first use) and SI values in other units;
- :mod:`._plausible`: the ranges drivetrains use, and warnings for values outside them.

This package is the room's face: other modules import its names from here.
"""

from ._kinds import (
    ANGLE,
    DAMPING,
    DENSITY,
    FRACTION,
    FREQUENCY,
    INERTIA,
    LENGTH,
    LINEAR_STIFFNESS,
    MODULUS,
    POWER,
    RATE,
    SPEED,
    STIFFNESS_PER_WIDTH,
    STRESS,
    TIME,
    TORQUE,
    TORSIONAL_STIFFNESS,
    TRANSMISSION_ERROR,
    Kind,
)
from ._parse import COMMON_UNITS, explicit, parse, recording, written_unit
from ._plausible import PLAUSIBLE, Plausible, bounds_hint, plausibility
from ._registry import convert, in_display_unit, registry

__all__ = [
    "ANGLE",
    "COMMON_UNITS",
    "DAMPING",
    "DENSITY",
    "FRACTION",
    "FREQUENCY",
    "INERTIA",
    "LENGTH",
    "LINEAR_STIFFNESS",
    "MODULUS",
    "PLAUSIBLE",
    "POWER",
    "RATE",
    "SPEED",
    "STIFFNESS_PER_WIDTH",
    "STRESS",
    "TIME",
    "TORQUE",
    "TORSIONAL_STIFFNESS",
    "TRANSMISSION_ERROR",
    "Kind",
    "Plausible",
    "bounds_hint",
    "convert",
    "explicit",
    "in_display_unit",
    "parse",
    "plausibility",
    "recording",
    "registry",
    "written_unit",
]
