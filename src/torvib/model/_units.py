"""Unit strings to SI floats. The only module that knows about units.

A value in a model file is a plain number in SI units or a string such as ``"190 mm"`` or
``"2.5 MN*m/rad"``; strings are parsed with pint and converted here, at the input boundary,
so that the rest of torvib sees SI floats only.

Radian is dimensionless in pint, so ``Hz`` and ``rad/s`` would convert into each other
one-to-one. Rates are therefore converted by hand: a rate whose unit holds an angle
(``rpm``, ``rev/s``, ``rad/s``) is an angular speed, one without (``Hz``, ``1/s``) counts
cycles per second.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

from ..errors import ModelError


@dataclass(frozen=True)
class Kind:
    """A physical kind of value: its pint dimensionality and how to read it."""

    name: str
    dimensionality: str
    si_unit: str
    example: str
    display: str = ""


LENGTH = Kind("length", "[length]", "m", "190 mm", display="mm")
MODULUS = Kind("shear modulus", "[mass] / [length] / [time] ** 2", "Pa", "80.8 GPa", display="GPa")
DENSITY = Kind("density", "[mass] / [length] ** 3", "kg/m^3", "7850 kg/m^3", display="kg/m^3")
INERTIA = Kind("moment of inertia", "[mass] * [length] ** 2", "kg*m^2", "420 kg*m^2")
TORSIONAL_STIFFNESS = Kind(
    "torsional stiffness", "[mass] * [length] ** 2 / [time] ** 2", "N*m/rad", "2.5 MN*m/rad"
, display="MN*m/rad")
LINEAR_STIFFNESS = Kind("mesh stiffness", "[mass] / [time] ** 2", "N/m", "3.8 GN/m", display="GN/m")
STIFFNESS_PER_WIDTH = Kind(
    "stiffness per face width", "[mass] / [length] / [time] ** 2", "N/m^2", "20 N/(mm*um)"
, display="N/(mm*um)")
ANGLE = Kind("angle", "", "rad", "20 deg", display="deg")
FRACTION = Kind("fraction", "", "1", "10 %")
FREQUENCY = Kind("frequency", "1 / [time]", "Hz", "50 Hz")
SPEED = Kind("speed", "1 / [time]", "rpm", "990 rpm")

_ANGLE_UNITS = {"radian", "degree", "revolution", "turn", "arcminute", "arcsecond", "gradian"}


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


def _has_angle(quantity) -> bool:
    base = quantity.to_base_units()
    return "radian" in base.units._units  # noqa: SLF001 - pint keeps no public view of this


def parse(value: object, kind: Kind, *, path: str) -> float:
    """Convert one input value to an SI float (``SPEED`` to rpm).

    Parameters
    ----------
    value
        A number (taken as SI; rpm for a speed) or a string with a unit.
    kind
        What the value must be.
    path
        Key path, for the error message.

    Raises
    ------
    ModelError
        Unknown unit, malformed string, or a unit of the wrong dimension.
    """
    if isinstance(value, bool):
        raise ModelError(f"expected a {kind.name} (e.g. '{kind.example}'), got {value!r}",
                         path=path)
    if isinstance(value, int | float):
        number = float(value)
        if not math.isfinite(number):
            raise ModelError(f"expected a finite {kind.name}, got {value!r}", path=path)
        return number
    if not isinstance(value, str):
        raise ModelError(
            f"expected a {kind.name}: a number in {kind.si_unit} or a string with a unit "
            f"(e.g. '{kind.example}'), got {type(value).__name__} {value!r}",
            path=path,
        )
    try:
        return parse(float(value), kind, path=path)
    except ValueError:
        pass
    ureg = registry()
    try:
        quantity = ureg.Quantity(value.strip())
    except Exception as exc:  # pint raises several types for a bad string
        raise ModelError(
            f"cannot read {value!r} as a {kind.name} (e.g. '{kind.example}'): {exc}", path=path
        ) from None
    if not quantity.check(kind.dimensionality or "[]"):
        raise ModelError(
            f"{value!r} is not a {kind.name}: its unit '{quantity.units:~}' has dimension "
            f"{quantity.dimensionality}; expected a unit like {kind.si_unit} "
            f"(e.g. '{kind.example}')",
            path=path,
        )
    if kind is SPEED:
        if not _has_angle(quantity):
            raise ModelError(
                f"{value!r}: a speed in cycles per second is ambiguous; write it in rpm, "
                f"rev/s or rad/s (e.g. '{kind.example}')",
                path=path,
            )
        return float(quantity.to("revolutions_per_minute").magnitude)
    if kind is FREQUENCY and _has_angle(quantity):
        return float(quantity.to("revolution / second").magnitude)
    magnitude = float(quantity.to_base_units().magnitude)
    if not math.isfinite(magnitude):
        raise ModelError(f"expected a finite {kind.name}, got {value!r}", path=path)
    return magnitude


def in_display_unit(value: float, kind: Kind) -> tuple[float, str]:
    """An SI value in the unit engineers read for its kind (mm, GPa, MN*m/rad, deg...)."""
    if not kind.display or kind.display == kind.si_unit:
        return value, kind.si_unit
    quantity = registry().Quantity(value, kind.si_unit).to(kind.display)
    return float(quantity.magnitude), kind.display


def in_unit_of(value: float, kind: Kind, written: str) -> str | None:
    """An SI value written in the unit of ``written`` (a value as the user gave it, e.g.
    ``"190 mm"``), with 12 significant digits; None where ``written`` holds no unit."""
    import re

    match = re.match(r"\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s*(.*\S)\s*$", written)
    if not match:
        return None
    unit = match.group(3)
    ureg = registry()
    try:
        factor = ureg.Quantity(1.0, unit).to(kind.si_unit).magnitude
    except Exception:  # an unparseable unit: the caller writes SI instead
        return None
    return f"{value / factor:.12g} {unit}"
