"""pint's unit registry, and SI values shown in other units of their kind.

The registry is created on first use: pint takes longer to start than the whole modal
analysis of a small model, and a model written in the common spellings never needs it
(:data:`torvib.model._units._parse.COMMON_UNITS`).
"""

from __future__ import annotations

from functools import lru_cache
from typing import Any

from ._kinds import Kind


@lru_cache(maxsize=1)
def registry() -> Any:
    """The shared pint registry (created on first use: pint is slow to start)."""
    import pint

    try:
        # pint's on-disk cache of its parsed definitions (the user's cache folder, as
        # matplotlib keeps its font cache) saves most of the registry's start-up time.
        ureg: Any = pint.UnitRegistry(autoconvert_offset_to_baseunit=True,
                                      cache_folder=":auto:")
    except (OSError, RuntimeError, ValueError):
        ureg = pint.UnitRegistry(autoconvert_offset_to_baseunit=True)
    ureg.define("rev = revolution")
    ureg.define("rps = revolution / second")
    return ureg


def has_angle(quantity: Any) -> bool:
    """Whether a pint quantity's unit holds an angle (rpm, rad/s: an angular speed)."""
    base = quantity.to_base_units()
    return "radian" in base.units._units  # noqa: SLF001 - pint keeps no public view of this


def convert(value: float, kind: Kind, unit: str) -> float:
    """An SI value of a kind in another unit of that kind (``0.19`` m -> 190 in mm)."""
    if not unit or unit == kind.si_unit:
        return value
    return float(registry().Quantity(value, kind.si_unit).to(unit).magnitude)


def in_display_unit(value: float, kind: Kind) -> tuple[float, str]:
    """An SI value in the unit engineers read for its kind (mm, GPa, MN*m/rad, deg...)."""
    if not kind.display or kind.display == kind.si_unit:
        return value, kind.si_unit
    quantity = registry().Quantity(value, kind.si_unit).to(kind.display)
    return float(quantity.magnitude), kind.display
