"""Unit strings to SI floats: the one place where a value's unit is read.

A value in a model file is a plain number in SI units or a string such as ``"190 mm"`` or
``"2.5 MN*m/rad"``; strings are read here, at the input boundary (the common spellings by
table, any other by pint), so that the rest of torvib sees SI floats only.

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

from ...errors import ModelError
from ._kinds import FRACTION, FREQUENCY, SPEED, Kind
from ._registry import has_angle, registry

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
        if not has_angle(quantity):
            raise ModelError(
                f"{value!r}: a speed in cycles per second is ambiguous; write it in rpm, "
                f"rev/s or rad/s (e.g. '{kind.example}')",
                path=path,
            )
        return float(quantity.to("revolutions_per_minute").magnitude)
    if kind is FREQUENCY and has_angle(quantity):
        return float(quantity.to("revolution / second").magnitude)
    magnitude = float(quantity.to_base_units().magnitude)
    if not math.isfinite(magnitude):
        raise ModelError(f"expected a finite {kind.name}, got {value!r}", path=path)
    return magnitude


def written_unit(value: str) -> tuple[str, str]:
    """``"190 mm"`` -> ("190", "mm"): the number and the unit of a value as written (the
    text itself and "" where it is no number with a unit)."""
    match = _STRICT.fullmatch(value.strip())
    return (match.group(1), match.group(2)) if match else (value, "")
