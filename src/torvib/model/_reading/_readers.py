"""Readers of plain data at the input boundary: a mapping, its keys, a value with its unit,
a whole number, a name, node references, a speed-dependent torque; each reports a problem
with its key path.

Shared by every section parser (:mod:`torvib.model._sections`), so that every section gets
the same bounds (text length, number range: :mod:`torvib.model._reading._limits`), the same
hints (a decimal comma) and the same plausibility warnings.
"""

from __future__ import annotations

import math
import re
import warnings
from collections.abc import Callable
from typing import Any, TypeVar, overload

from ...errors import ModelError
from .. import _units as units
from .._types import SpeedTorque
from . import _limits as limits
from ._limits import describe

Path = tuple
T = TypeVar("T")


def dotted(path: Path) -> str:
    """A key path as text: ``("shafts", "input", 2)`` -> ``"shafts.input.2"``."""
    return ".".join(str(p) for p in path)


def as_mapping(data: object, path: Path, *, what: str = "a mapping of keys") -> dict:
    """``data`` where it is a mapping (``what`` names the mapping expected in the message)."""
    if not isinstance(data, dict):
        raise ModelError(f"expected {what}, got {describe(data)}", path=dotted(path))
    return data


def check_keys(data: dict, path: Path, *, required: tuple = (), optional: tuple = ()) -> None:
    """Refuse a key that is neither ``required`` nor ``optional``, and a missing required one."""
    allowed = set(required) | set(optional)
    for key in data:
        if key not in allowed:
            if isinstance(key, str | int | float) and re.match(r"\d", str(key)):
                # YAML's flow mapping {inertia: 1,4 kg*m^2} splits at the comma
                raise ModelError(
                    f"unknown key '{key}': this looks like the end of a number written with "
                    f"a decimal comma (e.g. '1,4 kg*m^2' read as 1 and '4 kg*m^2'); write a "
                    f"decimal point", path=dotted((*path, key)))
            raise ModelError(
                f"unknown key '{limits.short_text(key)}'; allowed here: "
                f"{', '.join(sorted(allowed))}",
                path=dotted((*path, key)),
            )
    for key in required:
        if key not in data:
            raise ModelError(f"missing key '{key}'", path=dotted((*path, key)))


def plausible_quantity(value: object, kind: units.Kind, *, key: str, where: str) -> float:
    """``value`` (with a unit, or a plain SI number) as a checked SI float
    (:func:`torvib.model._reading._limits.quantity`), with a warning where it is implausible for
    ``key`` (:func:`torvib.model._units.plausibility`); ``where`` is its key path."""
    number = limits.check_key_range(limits.quantity(value, kind, path=where), key, path=where)
    warning = units.plausibility(value, number, kind, key=key, path=where)
    if warning is not None:
        warnings.warn(warning, stacklevel=3)
    return number


def quantity_at(data: dict, key: str, kind: units.Kind, path: Path,
                default: Any = None) -> Any:  # float, or the default (most keys: required)
    """:func:`plausible_quantity` of the value at ``key``; ``default`` where it is absent."""
    if key not in data:
        return default
    return plausible_quantity(data[key], kind, key=key, where=dotted((*path, key)))


@overload
def whole_at(data: dict, key: str, path: Path, default: int, *,
             field: str | None = None) -> int: ...
@overload
def whole_at(data: dict, key: str, path: Path, default: None = None, *,
             field: str | None = None) -> int | None: ...
def whole_at(data: dict, key: str, path: Path, default: int | None = None, *,
             field: str | None = None) -> int | None:
    """A whole number at ``key`` (``default`` where the key is absent), finite and within its
    range (:data:`limits.WHOLE_RANGES`)."""
    if key not in data:
        return default
    return limits.whole(data[key], field or key, path=dotted((*path, key)))


def as_name(key: object, path: Path) -> str:
    """A mapping key as a name (text, or a number written as a key)."""
    if isinstance(key, bool) or not isinstance(key, str | int | float):
        raise ModelError(f"expected a name as the key, got {describe(key)}",
                         path=dotted(path))
    if isinstance(key, int) and abs(key) > 10**40:
        raise ModelError(f"expected a name as the key, got the number {limits.short(key)}",
                         path=dotted(path))
    return str(key)


@overload
def name_at(data: dict, key: str, path: Path, default: str) -> str: ...
@overload
def name_at(data: dict, key: str, path: Path, default: None = None) -> str | None: ...
def name_at(data: dict, key: str, path: Path, default: str | None = None) -> str | None:
    """A name at ``key`` (``default`` where the key is absent)."""
    if key not in data:
        return default
    value = data[key]
    if isinstance(value, bool) or not isinstance(value, str | int):
        raise ModelError(f"expected a name, got {describe(value)}", path=dotted((*path, key)))
    return as_name(value, (*path, key))


def present(value: T | None, key: str, path: Path) -> T:
    """A required key's value (:func:`check_keys` checked that it is there)."""
    if value is None:
        raise ModelError(f"missing key '{key}'", path=dotted((*path, key)))
    return value


def by_name(data: dict, key: str, path: Path, build: Callable) -> dict:
    """Parse a mapping ``name -> item`` with ``build(item, path)``."""
    if key not in data or data[key] is None:
        return {}
    section = as_mapping(data[key], (*path, key), what=f"a mapping of {key} by name")
    out = {}
    for key_, item in section.items():
        out[as_name(key_, (*path, key))] = build(item, (*path, key, key_))
    return out


@overload
def number_at(data: dict, key: str, path: Path, default: float) -> float: ...
@overload
def number_at(data: dict, key: str, path: Path, default: None = None) -> float | None: ...
def number_at(data: dict, key: str, path: Path, default: float | None = None) -> float | None:
    """A plain number at ``key`` (``default`` where the key is absent)."""
    if key not in data:
        return default
    value = data[key]
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ModelError(f"expected a number, got {describe(value)}", path=dotted((*path, key)))
    return _as_float(value, (*path, key))


def _as_float(value: int | float, path: Path) -> float:
    """A number read as a float: an integer is range-checked before its conversion (an
    integer beyond 1.8e308 has no float and would raise OverflowError)."""
    if isinstance(value, int) and abs(value) > limits.MAX_NUMBER:
        raise ModelError(f"the number {limits.short(value)} is beyond the range torvib reads "
                         f"(magnitudes up to {limits.MAX_NUMBER:g})", path=dotted(path))
    return float(value)


def finite_at(data: dict, key: str, path: Path, default: Any = None) -> Any:
    """A finite plain number at ``key`` as a float (``default`` where the key is absent),
    within its range where :data:`limits.PLAIN_RANGES` gives one; a number YAML 1.1 read as
    text (``1e6``) is taken as the number, an integer is range-checked before its
    conversion (``float(10**400)`` raises OverflowError)."""
    if key not in data:
        return default
    value = data[key]
    where = dotted((*path, key))
    if isinstance(value, str):  # YAML 1.1 reads 1e6 as text
        try:
            value = float(value)
        except ValueError:
            pass
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ModelError(f"expected a number, got {describe(value)}", path=where)
    number = _as_float(value, (*path, key))
    if not math.isfinite(number):
        raise ModelError(f"expected a number, got {describe(value)}", path=where)
    if key in limits.PLAIN_RANGES:
        low, high = limits.PLAIN_RANGES[key]
        limits.check_magnitude(number, low, high, key.replace("_", " "), where)
    return number


def quantities_at(data: dict, key: str, kind: units.Kind, path: Path, *, least: int = 1,
                  most: int | None = None) -> tuple[float, ...]:
    """The list at ``key`` of ``least`` to ``most`` values of ``kind``, each a checked SI
    float (:func:`torvib.model._reading._limits.quantity`)."""
    raw = data[key]
    if not isinstance(raw, list) or len(raw) < least:
        raise ModelError(f"expected a list of {least} or more values, got {describe(raw)}",
                         path=dotted((*path, key)))
    if most is not None and len(raw) > most:
        raise ModelError(f"{len(raw)} values: at most {most} are read here",
                         path=dotted((*path, key)))
    return tuple(limits.quantity(v, kind, path=dotted((*path, key, i)))
                 for i, v in enumerate(raw))


def node_refs(value: object, path: Path) -> tuple[str, ...]:
    """One node reference or a list of them (``'input.8'``, ``'motor'``), stripped."""
    items = value if isinstance(value, list) else [value]
    out = []
    for i, item in enumerate(items):
        if isinstance(item, bool) or not isinstance(item, str):
            where = (*path, i) if isinstance(value, list) else path
            raise ModelError(f"expected a node reference such as 'input.8' or 'motor', "
                             f"got {describe(item)}", path=dotted(where))
        out.append(item.strip())
    if not out:
        raise ModelError("expected at least one node", path=dotted(path))
    return tuple(out)


def node_at(data: dict, key: str, path: Path) -> str:
    """The one node reference at ``key``: a text that is not empty, stripped."""
    value = data[key]
    if isinstance(value, bool) or not isinstance(value, str) or not value.strip():
        raise ModelError(f"expected a node reference such as 'input.8' or 'motor', got "
                         f"{describe(value)}", path=dotted((*path, key)))
    return value.strip()


MAX_SPEED_EXPONENT = 10.0
"""Largest magnitude of a power-law torque's speed exponent."""


def speed_torque(data: object, path: Path) -> SpeedTorque:
    """A torque amplitude: a number or unit string, ``{value, at_speed, exponent}`` or a
    table ``{speeds: [...], values: [...]}`` (a load's torque, a resisting torque)."""
    if not isinstance(data, dict):
        return SpeedTorque(value=limits.quantity(data, units.TORQUE, path=dotted(path)))
    if "speeds" in data or "values" in data:
        check_keys(data, path, required=("speeds", "values"))
        lists = {}
        for key, kind in (("speeds", units.SPEED), ("values", units.TORQUE)):
            raw = data[key]
            if not isinstance(raw, list) or len(raw) < 2:
                raise ModelError(f"expected a list of two or more {key}, got {describe(raw)}",
                                 path=dotted((*path, key)))
            lists[key] = tuple(limits.quantity(v, kind, path=dotted((*path, key, i)))
                               for i, v in enumerate(raw))
        if len(lists["speeds"]) != len(lists["values"]):
            raise ModelError(f"{len(lists['speeds'])} speeds but {len(lists['values'])} "
                             f"values: the table needs one torque per speed",
                             path=dotted((*path, "values")))
        return SpeedTorque(speeds_rpm=lists["speeds"], values=lists["values"])
    check_keys(data, path, required=("value",), optional=("at_speed", "exponent"))
    if "exponent" in data and "at_speed" not in data:
        raise ModelError("an 'exponent' needs the reference speed 'at_speed' of the value",
                         path=dotted((*path, "at_speed")))
    exponent = float(finite_at(data, "exponent", path, 0.0))
    if abs(exponent) > MAX_SPEED_EXPONENT:
        # (n / n_ref)^p overflows to inf or underflows to 0 away from n_ref long before such
        # a p: a propeller or fan has p = 2, a pump up to 3
        raise ModelError(f"a torque's speed exponent of {limits.short(exponent)} is outside "
                         f"-{MAX_SPEED_EXPONENT:g}..{MAX_SPEED_EXPONENT:g} (T = value "
                         f"(n / at_speed)^exponent: a propeller or fan has 2)",
                         path=dotted((*path, "exponent")))
    return SpeedTorque(value=quantity_at(data, "value", units.TORQUE, path),
                       at_speed_rpm=quantity_at(data, "at_speed", units.SPEED, path),
                       exponent=exponent)
