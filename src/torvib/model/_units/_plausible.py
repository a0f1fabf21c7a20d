"""Plausible ranges: the values drivetrains use, and the unit a value outside was likely
meant in.

A value outside its range is read as written and warned about (never refused: the hard
bounds of :mod:`torvib.model._reading._limits` refuse only what is not physical), with the
reading that would be plausible (``15`` for a length: "did you mean 15 mm?").
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import cast

from ...errors import ModelWarning
from ._kinds import FREQUENCY, SPEED, Kind
from ._parse import written_unit
from ._registry import registry


@dataclass(frozen=True)
class Plausible:
    """The range [SI] of a value that drivetrains use, and the units a plain number outside
    it was likely meant in."""

    low: float
    high: float
    text: str
    alternatives: tuple[str, ...]


_DEG = math.pi / 180
#: Plausible ranges by key (the last key of the value's path; ``speed`` for every speed and
#: ``frequency`` for every frequency). Values outside get a ModelWarning, never an error.
PLAUSIBLE: dict[str, Plausible] = {
    "normal_module": Plausible(0.3e-3, 60e-3, "0.3 mm .. 60 mm", ("mm",)),
    "outer_diameter": Plausible(3e-3, 6.0, "3 mm .. 6 m", ("mm", "cm")),
    "inner_diameter": Plausible(1e-3, 6.0, "1 mm .. 6 m", ("mm", "cm")),
    "length": Plausible(1e-3, 100.0, "1 mm .. 100 m", ("mm", "cm")),
    "face_width": Plausible(1e-3, 3.0, "1 mm .. 3 m", ("mm", "cm")),
    "radius": Plausible(1.5e-3, 10.0, "1.5 mm .. 10 m", ("mm", "cm")),
    "stiffness_per_width": Plausible(3e9, 40e9, "3 .. 40 N/(mm*um)", ("N/(mm*um)",)),
    "mesh_stiffness": Plausible(1e6, 1e12, "1 N/um .. 1000 GN/m", ("N/um", "GN/m")),
    "stiffness": Plausible(10.0, 1e12, "10 N*m/rad .. 1e6 MN*m/rad",
                           ("kN*m/rad", "MN*m/rad")),
    "inertia": Plausible(1e-7, 1e9, "1e-7 .. 1e9 kg*m^2", ("kg*cm^2", "t*m^2")),
    # gear quality grades give a few um to some 100 um of transmission error
    "transmission_error": Plausible(1e-8, 1e-3, "0.01 um .. 1 mm", ("um", "mm")),
    "shear_modulus": Plausible(1e9, 250e9, "1 GPa .. 250 GPa", ("GPa", "MPa")),
    "density": Plausible(500.0, 25e3, "500 .. 25000 kg/m^3", ("g/cm^3",)),
    "pressure_angle": Plausible(10 * _DEG, 35 * _DEG, "10 deg .. 35 deg", ("deg",)),
    "helix_angle": Plausible(0.0, 45 * _DEG, "0 deg .. 45 deg", ("deg",)),
    "speed": Plausible(0.1, 2e5, "0.1 rpm .. 200000 rpm", ()),
    "frequency": Plausible(1e-3, 1e6, "0.001 Hz .. 1 MHz", ()),
}


#: Plausible ranges of single values by key path, before those by key: the same key may mean
#: another thing elsewhere (``transient.motor.line_frequency`` keeps the range of every
#: frequency, where a test runs a motor on a 60 uHz line on purpose).
PLAUSIBLE_AT: dict[str, Plausible] = {
    # grids run at 50 or 60 Hz, railways at 16.7 Hz, aircraft and ships at up to 400 Hz
    "operation.line_frequency": Plausible(10.0, 500.0, "10 Hz .. 500 Hz", ("Hz",)),
}


def _field(key: str, kind: Kind) -> str:
    return "speed" if kind is SPEED else "frequency" if kind is FREQUENCY else key


def _candidates(unit: str, alternatives: tuple[str, ...]) -> list[str]:
    """Units a written one may have been meant as: the alternatives, and the unit with its
    prefix's case swapped (``Mm`` -> ``mm``), most similar first."""
    import difflib

    options = list(alternatives)
    if unit and unit[0].isalpha():
        options.append(unit[0].swapcase() + unit[1:])
    options = [o for o in dict.fromkeys(options) if o != unit]
    return sorted(options, key=lambda o: -difflib.SequenceMatcher(None, unit, o).ratio())


def plausibility(value: object, si: float, kind: Kind, *, key: str,
                 path: str) -> ModelWarning | None:
    """A warning where ``si`` (the parsed ``value``) lies outside the range drivetrains use
    for ``key``, with the reading that would be plausible; None where it is plausible.

    Zero and negative values are left to the checks of the model's values.
    """
    field = key if path in PLAUSIBLE_AT else _field(key, kind)
    limits = PLAUSIBLE_AT.get(path) or PLAUSIBLE.get(field)
    if limits is None or not si > 0:
        return None
    magnitude = abs(si)
    if limits.low <= magnitude <= limits.high:
        return None
    ureg = registry()
    if limits.alternatives and not ureg.Quantity(1.0, limits.alternatives[0]).check(
            kind.dimensionality or "[]"):
        return None  # a key of the same name with another meaning (rayleigh.stiffness in s)

    def fits(number: float, unit: str) -> bool:
        try:
            quantity = ureg.Quantity(number, unit)
            if not quantity.check(kind.dimensionality or "[]"):
                return False
            return limits.low <= abs(float(quantity.to(kind.si_unit).magnitude)) <= limits.high
        except Exception:  # an alternative that does not parse: not a candidate
            return False

    if isinstance(value, str):
        number, unit = written_unit(value)
        shown = f"{value.strip()!r} is {si:.4g} {kind.si_unit}"
        options = [f"'{number} {u}'" for u in _candidates(unit, limits.alternatives)
                   if fits(float(number), u)]
    else:
        number = f"{value:g}"
        shown = f"{number} is {number} {kind.si_unit}"
        options = [f"{number} {u}" for u in limits.alternatives
                   if fits(float(cast(float, value)), u)]
    hint = (f"; did you mean {options[0]}?" if options
            else "; check the value and its unit")
    return ModelWarning(f"{field}: {shown} (drivetrains use {limits.text}){hint}", path=path)


def bounds_hint(low: float, high: float, value: float, kind: Kind, *, key: str) -> str:
    """Why bounds [SI] that miss ``value`` may be in the wrong unit: the unit in which the
    same numbers would contain it (``" (a plain number is in m: did you mean 150mm:320mm?)"``),
    or an empty string."""
    limits = PLAUSIBLE.get(_field(key, kind))
    if limits is None or kind is SPEED:
        return ""
    ureg = registry()
    for unit in limits.alternatives:
        factor = float(ureg.Quantity(1.0, unit).to(kind.si_unit).magnitude)
        if low * factor <= value <= high * factor:
            return (f" (a plain number is in {kind.si_unit}: did you mean "
                    f"{low:g}{unit}:{high:g}{unit}?)")
    return ""
