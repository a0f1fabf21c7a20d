"""Bounds the model file gives by parameter name (``resonance.ranges``, ``tuning.vary``): the
names resolved to full paths and the bounds converted to SI once the parameters, and so their
kinds, are known."""

from __future__ import annotations

import dataclasses

from ...errors import ModelError
from .. import _units as units
from .._reading._limits import quantity
from .._types import Model, Variable
from ._catalogue import resolve
from ._parameter import Parameter


def convert_ranges(model: Model) -> Model:
    """Resolve ``resonance.ranges``: full parameter paths, bounds converted to SI."""
    ranges = {}
    for name, bounds in model.resonance.ranges.items():
        where = f"resonance.ranges.{name}"
        parameter = resolve(model, name, path=where)
        low, high = (quantity(b, parameter.kind, path=f"{where}.{i}")
                     for i, b in enumerate(bounds))
        ranges[parameter.path] = (low, high)
    return dataclasses.replace(model, resonance=dataclasses.replace(model.resonance,
                                                                    ranges=ranges))


def check_start(parameter: Parameter, low: float, high: float, *, path: str) -> None:
    """Tuning starts from the model's value: bounds [SI] must contain it.

    Raises
    ------
    ModelError
        The bounds miss the start value (with the unit that would fit, where one does).
    """
    if low <= parameter.value <= high or not low < high:
        return  # bounds out of order are reported by the checks of the tuning section
    shown, unit = units.in_display_unit(parameter.value, parameter.kind)
    lo, _ = units.in_display_unit(low, parameter.kind)
    hi, _ = units.in_display_unit(high, parameter.kind)
    raise ModelError(
        f"the bounds {lo:.6g} .. {hi:.6g} {unit} do not contain the start value "
        f"{shown:.6g} {unit} of '{parameter.path}'"
        + units.bounds_hint(low, high, parameter.value, parameter.kind, key=parameter.field),
        path=path)


def convert_tuning(model: Model) -> Model:
    """Resolve ``tuning.vary``: full parameter paths, bounds and steps converted to SI."""
    vary: dict[str, Variable] = {}
    for name, v in model.tuning.vary.items():
        where = f"tuning.vary.{name}"
        parameter = resolve(model, name, path=where)
        if parameter.path in vary:
            raise ModelError(f"'{parameter.path}' is listed twice", path=where)
        low, high = (quantity(value, parameter.kind, path=f"{where}.{key}")
                     for key, value in (("low", v.low), ("high", v.high)))
        step = None if v.step is None else quantity(v.step, parameter.kind,
                                                     path=f"{where}.step")
        check_start(parameter, low, high, path=where)
        vary[parameter.path] = dataclasses.replace(v, low=low, high=high, step=step)
    return dataclasses.replace(model, tuning=dataclasses.replace(model.tuning, vary=vary))
