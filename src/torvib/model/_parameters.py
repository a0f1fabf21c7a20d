"""Design parameters: every numeric input of a model, addressed by its key path.

A path is the value's key path in the model file (``gear_meshes.stage_1.face_width``,
``shafts.input.sections.2.outer_diameter``, ``materials.steel.shear_modulus``); the short
form without the group (``stage_1.face_width``) is accepted where it is unique. Teeth are
whole numbers and not continuous parameters.
"""

from __future__ import annotations

import dataclasses
import functools
from dataclasses import dataclass

import numpy as np

from ..errors import ArgumentError, ModelError
from . import _limits as limits
from . import _units as units
from ._types import Model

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

    @property
    def unit(self) -> str:
        return self.kind.si_unit

    @property
    def field(self) -> str:
        return self.path.rpartition(".")[2]


@functools.cache
def _parameter_fields(cls) -> tuple[str, ...]:
    """The fields of a model dataclass that hold design parameters."""
    return tuple(f.name for f in dataclasses.fields(cls) if f.name in FIELD_KINDS)


def _numeric_fields(obj, prefix: str):
    for name in _parameter_fields(type(obj)):
        value = getattr(obj, name)
        if isinstance(value, float | int):
            # An inner diameter of 0 (a solid shaft) has a derivative of 0 and no relative
            # change; it is listed only for hollow sections.
            if name == "inner_diameter" and value == 0:
                continue
            yield Parameter(f"{prefix}.{name}", float(value), FIELD_KINDS[name])


def parameters(model: Model) -> tuple[Parameter, ...]:
    """All design parameters of a model, in file order."""
    out: list[Parameter] = []
    for name, material in model.materials.items():
        out.extend(_numeric_fields(material, f"materials.{name}"))
    for name, shaft in model.shafts.items():
        for i, section in enumerate(shaft.sections):
            out.extend(_numeric_fields(section, f"shafts.{name}.sections.{i}"))
    for group in ("disks", "springs"):
        for name, item in getattr(model, group).items():
            out.extend(_numeric_fields(item, f"{group}.{name}"))
    for name, mesh in model.gear_meshes.items():
        out.extend(_numeric_fields(mesh, f"gear_meshes.{name}"))
        for role in ("pinion", "wheel"):
            out.extend(_numeric_fields(getattr(mesh, role), f"gear_meshes.{name}.{role}"))
    return tuple(out)


def resolve(model: Model, name: str, *, path: str | None = None) -> Parameter:
    """The parameter a full or short path names.

    ``path`` is the key path where the model file names the parameter
    (``resonance.ranges.NAME``); without it, ``name`` is an argument of a library call.

    Raises
    ------
    ModelError
        No parameter or several match ``name``, which the model names at ``path``.
    ArgumentError
        The same, for a ``name`` given as an argument (no ``path``).
    """
    catalogue = parameters(model)
    exact = [p for p in catalogue if p.path == name]
    if exact:
        return exact[0]
    matches = [p for p in catalogue if p.path.endswith("." + name)]
    if len(matches) == 1:
        return matches[0]
    if matches:
        message = f"'{name}' is ambiguous: it may be " + ", ".join(p.path for p in matches)
    else:
        message = (f"'{name}' is not a design parameter of this model (see "
                   f"'torvib sensitivity MODEL --list')")
    raise ModelError(message, path=path) if path is not None else ArgumentError(message)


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


def _replace(obj, segments: list[str], value: float):
    head, rest = segments[0], segments[1:]
    if isinstance(obj, dict):
        new = dict(obj)
        new[head] = _replace(obj[head], rest, value) if rest else value
        return new
    if isinstance(obj, tuple):
        i = int(head)
        return (*obj[:i], _replace(obj[i], rest, value) if rest else value, *obj[i + 1:])
    current = getattr(obj, head)
    return dataclasses.replace(obj, **{head: _replace(current, rest, value) if rest else value})


def with_values(model: Model, values: dict[str, float]) -> Model:
    """A copy of ``model`` with the parameters at the given full paths set [SI]."""
    for path, value in values.items():
        model = _replace(model, path.split("."), value)
    return model


def convert_ranges(model: Model) -> Model:
    """Resolve ``resonance.ranges``: full parameter paths, bounds converted to SI."""
    ranges = {}
    for name, bounds in model.resonance.ranges.items():
        where = f"resonance.ranges.{name}"
        parameter = resolve(model, name, path=where)
        ranges[parameter.path] = tuple(
            limits.quantity(b, parameter.kind, path=f"{where}.{i}") for i, b in enumerate(bounds))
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
    vary = {}
    for name, v in model.tuning.vary.items():
        where = f"tuning.vary.{name}"
        parameter = resolve(model, name, path=where)
        if parameter.path in vary:
            raise ModelError(f"'{parameter.path}' is listed twice", path=where)
        si = {key: None if value is None else limits.quantity(value, parameter.kind,
                                                              path=f"{where}.{key}")
              for key, value in (("low", v.low), ("high", v.high), ("step", v.step))}
        check_start(parameter, si["low"], si["high"], path=where)
        vary[parameter.path] = dataclasses.replace(v, **si)
    return dataclasses.replace(model, tuning=dataclasses.replace(model.tuning, vary=vary))

