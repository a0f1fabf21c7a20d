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

import contextlib
import contextvars
import math
import re
from collections.abc import Iterator
from dataclasses import dataclass
from functools import lru_cache
from typing import Any, cast

from ..errors import ModelError, ModelWarning


@dataclass(frozen=True)
class Kind:
    """A physical kind of value: its pint dimensionality and how to read it."""

    name: str
    dimensionality: str
    si_unit: str
    example: str
    display: str = ""


LENGTH = Kind("length", "[length]", "m", "190 mm", display="mm")
# a length too, but a small one: the hard bounds of lengths (from 1 um) would refuse it
TRANSMISSION_ERROR = Kind("transmission error", "[length]", "m", "4 um", display="um")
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
RATE = Kind("rate", "1 / [time]", "1/s", "0.5 1/s")
TIME = Kind("time", "[time]", "s", "2e-5 s")
DAMPING = Kind("torsional damping coefficient", "[mass] * [length] ** 2 / [time]",
               "N*m*s/rad", "3 kN*m*s/rad", display="kN*m*s/rad")
TORQUE = Kind("torque", "[mass] * [length] ** 2 / [time] ** 2", "N*m", "20 kN*m",
              display="kN*m")
STRESS = Kind("stress", "[mass] / [length] / [time] ** 2", "Pa", "30 MPa", display="MPa")
POWER = Kind("power", "[mass] * [length] ** 2 / [time] ** 3", "W", "6 MW", display="kW")

_EXPLICIT: contextvars.ContextVar[bool] = contextvars.ContextVar("torvib_units_explicit",
                                                                default=False)


_WRITTEN: contextvars.ContextVar[dict | None] = contextvars.ContextVar("torvib_units_written",
                                                                      default=None)


@contextlib.contextmanager
def recording() -> Iterator[dict[str, str]]:
    """Within the block, :func:`parse` records the unit each value was written in
    (key path -> unit, e.g. ``"mm"``), yielded as a dict."""
    written: dict[str, str] = {}
    token = _WRITTEN.set(written)
    try:
        yield written
    finally:
        _WRITTEN.reset(token)


def convert(value: float, kind: Kind, unit: str) -> float:
    """An SI value of a kind in another unit of that kind (``0.19`` m -> 190 in mm)."""
    if not unit or unit == kind.si_unit:
        return value
    return float(registry().Quantity(value, kind.si_unit).to(unit).magnitude)


@contextlib.contextmanager
def explicit(flag: bool = True) -> Iterator[None]:
    """Within the block, a plain number for a dimensioned value is an error
    (the model file's ``units: explicit``)."""
    token = _EXPLICIT.set(bool(flag))
    try:
        yield
    finally:
        _EXPLICIT.reset(token)


COMMON_UNITS: dict[str, dict[str, float]] = {
    "length": {"m": 1.0, "mm": 0.001, "cm": 0.01, "um": 1e-06, "km": 1000.0},
    "transmission error": {"m": 1.0, "mm": 0.001, "um": 1e-06},
    "shear modulus": {"Pa": 1.0, "kPa": 1000.0, "MPa": 1000000.0, "GPa": 1000000000.0,
                      "N/mm^2": 1000000.0},
    "density": {"kg/m^3": 1.0},
    "moment of inertia": {"kg*m^2": 1.0, "kg m^2": 1.0, "kg*mm^2": 1e-06},
    "torsional stiffness": {"N*m/rad": 1.0, "kN*m/rad": 1000.0, "MN*m/rad": 1000000.0,
                            "GN*m/rad": 1000000000.0, "N*m/deg": 57.29577951308232},
    "mesh stiffness": {"N/m": 1.0, "kN/m": 1000.0, "MN/m": 1000000.0, "GN/m": 1000000000.0,
                       "N/um": 1000000.0, "kN/mm": 1000000.0, "N/mm": 1000.0},
    "stiffness per face width": {"N/m^2": 1.0, "N/(mm*um)": 1000000000.0},
    "angle": {"rad": 1.0, "deg": 0.017453292519943295},
    "fraction": {"%": 0.01},
    "frequency": {"Hz": 1.0},
    "speed": {"rpm": 1.0, "rev/s": 60.0, "rad/s": 9.549296585513721},
    "torque": {"N*m": 1.0, "kN*m": 1000.0, "MN*m": 1000000.0},
    "stress": {"Pa": 1.0, "kPa": 1000.0, "MPa": 1000000.0, "GPa": 1000000000.0,
               "N/mm^2": 1000000.0},
    "power": {"W": 1.0, "kW": 1000.0, "MW": 1000000.0},
    "torsional damping coefficient": {"N*m*s/rad": 1.0, "kN*m*s/rad": 1000.0,
                                      "MN*m*s/rad": 1000000.0},
    "time": {"s": 1.0, "ms": 0.001},
}
"""The commonest unit spellings of each kind (by name) and pint's own factor to the unit
:func:`parse` returns (SI; rpm for a speed), so that a model written in them is read without
importing pint (which takes longer than the whole modal analysis of a small model). pint
converts by one multiplication, magnitude * factor, so the result is the same to the bit;
tests/test_units.py checks every entry against pint. Any other spelling goes to pint."""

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


_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_STRICT = re.compile(rf"\s*({_NUMBER})\s*(.*?)\s*$")
_UNIT_START = re.compile(r"[^\W\d_]|%|°|\(|1\s*/")


def _strict_split(value: str, kind: Kind, path: str) -> tuple[float, str]:
    """``"190 mm"`` -> (190.0, "mm"): one number, then a unit, nothing else.

    pint alone reads far more than that, silently: ``"190,5 mm"`` as 1905 mm, ``"1..2 mm"``
    as 0.2 mm, a bare ``"mm"`` as 1 mm and ``"2*3 mm"`` as 6 mm.
    """
    text = value.strip()
    if re.search(r"\d,\d", text):
        fixed = re.sub(r"(\d),(\d)", r"\1.\2", text)
        raise ModelError(f"{value!r} has a decimal comma: write a decimal point, e.g. "
                         f"'{fixed}' (a comma is read as a thousands separator or a list)",
                         path=path)
    if ".." in text:
        raise ModelError(f"{value!r} is not a number: it holds '..'", path=path)
    match = _STRICT.fullmatch(text)
    if not match:
        if not text:
            raise ModelError(f"cannot read {value!r} as a {kind.name}: it is empty (e.g. "
                             f"'{kind.example}')", path=path)
        if _UNIT_START.match(text):
            raise ModelError(f"{value!r} has no number: write the value before its unit, e.g. "
                             f"'{kind.example}'", path=path)
        raise ModelError(f"cannot read {value!r} as a {kind.name}: expected a number and a "
                         f"unit, e.g. '{kind.example}'", path=path)
    number, unit = match.groups()
    if unit and not _UNIT_START.match(unit):
        raise ModelError(f"cannot read {value!r} as a {kind.name}: after the number "
                         f"{number} comes {unit!r}, which is no unit (write one number and a "
                         f"unit, e.g. '{kind.example}')", path=path)
    if "%" in unit and kind is not FRACTION:
        raise ModelError(f"{value!r}: '%' is a fraction, not {_a(kind.name)} (e.g. "
                         f"'{kind.example}')", path=path)
    return float(number), unit


def _a(noun: str) -> str:
    return ("an " if noun[:1] in "aeiou" else "a ") + noun


def _unit_fix(unit: str, kind: Kind) -> str | None:
    """A likely fix of a unit typo: a missing ``*`` between two units (``MNm`` -> ``MN*m``)."""
    ureg = registry()
    target = kind.dimensionality or "[]"
    for match in re.finditer(r"[^\W\d_]{2,}", unit):
        word = match.group()
        for cut in range(1, len(word)):
            candidate = unit[:match.start() + cut] + "*" + unit[match.start() + cut:]
            try:
                ureg.parse_units(word[:cut])
                ureg.parse_units(word[cut:])
                if ureg.Quantity(1.0, candidate).check(target):
                    return candidate
            except Exception:  # noqa: S112 - a split that is no unit: try the next
                continue
    return None


def _unit_error(value: str, unit: str, kind: Kind, path: str, problem: str) -> ModelError:
    fix = _unit_fix(unit, kind)
    if fix is not None:
        number = value.strip()[: len(value.strip()) - len(unit)].strip()
        hint = f"; did you mean '{number} {fix}'?"
    else:
        hint = f" (e.g. '{kind.example}')"
    return ModelError(f"{problem}{hint}", path=path)


def parse(value: object, kind: Kind, *, path: str) -> float:
    """Convert one input value to an SI float (``SPEED`` to rpm).

    Parameters
    ----------
    value
        A number (taken as SI; rpm for a speed) or a string: one number and a unit
        (``"190 mm"``). A decimal comma, a bare unit, ``".."``, arithmetic or a ``%`` for
        anything but a fraction is refused.
    kind
        What the value must be.
    path
        Key path, for the error message.

    Raises
    ------
    ModelError
        Unknown unit (with the likely fix of a typo), malformed string, a unit of the wrong
        dimension, or a plain number where ``units: explicit`` asks for a unit.
    """
    if isinstance(value, bool):
        raise ModelError(f"expected a {kind.name} (e.g. '{kind.example}'), got {value!r}",
                         path=path)
    if isinstance(value, int | float):
        number = float(value)
        if not math.isfinite(number):
            raise ModelError(f"expected a finite {kind.name}, got {value!r}", path=path)
        if _EXPLICIT.get() and kind is not FRACTION:
            raise ModelError(f"a plain number {value!r} is not allowed with 'units: explicit': "
                             f"give the unit, e.g. '{kind.example}'", path=path)
        return number
    if not isinstance(value, str):
        raise ModelError(
            f"expected a {kind.name}: a number in {kind.si_unit} or a string with a unit "
            f"(e.g. '{kind.example}'), got {type(value).__name__} {value!r}",
            path=path,
        )
    number, unit = _strict_split(value, kind, path)
    if not unit:
        return parse(number, kind, path=path)
    written = _WRITTEN.get()
    if written is not None and kind not in (SPEED, FREQUENCY, FRACTION):
        written[path] = unit
    factor = COMMON_UNITS.get(kind.name, {}).get(unit)
    if factor is not None:
        si = number * factor
        if math.isfinite(si):
            return si
    return _parse_with_pint(value, number, unit, kind, path=path)


def _parse_with_pint(value: str, number: float, unit: str, kind: Kind, *, path: str) -> float:
    """:func:`parse` of a number with a unit, by pint (units outside :data:`COMMON_UNITS`)."""
    ureg = registry()
    try:
        quantity = ureg.Quantity(number, unit)
    except Exception as exc:  # pint raises several types for a bad string
        raise _unit_error(value, unit, kind, path,
                          f"cannot read {value!r} as a {kind.name}: {exc}") from None
    if not quantity.check(kind.dimensionality or "[]"):
        raise _unit_error(
            value, unit, kind, path,
            f"{value!r} is not a {kind.name}: its unit '{quantity.units:~}' has dimension "
            f"{quantity.dimensionality}; expected a unit like {kind.si_unit}")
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


def _field(key: str, kind: Kind) -> str:
    return "speed" if kind is SPEED else "frequency" if kind is FREQUENCY else key


def _written_unit(value: str) -> tuple[str, str]:
    match = _STRICT.fullmatch(value.strip())
    return (match.group(1), match.group(2)) if match else (value, "")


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
    field = _field(key, kind)
    limits = PLAUSIBLE.get(field)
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
        number, unit = _written_unit(value)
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


def in_display_unit(value: float, kind: Kind) -> tuple[float, str]:
    """An SI value in the unit engineers read for its kind (mm, GPa, MN*m/rad, deg...)."""
    if not kind.display or kind.display == kind.si_unit:
        return value, kind.si_unit
    quantity = registry().Quantity(value, kind.si_unit).to(kind.display)
    return float(quantity.magnitude), kind.display


def in_unit_of(value: float, kind: Kind, written: str) -> str | None:
    """An SI value written in the unit of ``written`` (a value as the user gave it, e.g.
    ``"190 mm"``), with 12 significant digits; None where ``written`` holds no unit."""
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
