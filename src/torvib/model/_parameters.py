"""Design parameters: every numeric input of a model, addressed by its key path.

A path is the value's key path in the model file (``gear_meshes.stage_1.face_width``,
``shafts.input.sections.2.outer_diameter``, ``materials.steel.shear_modulus``); the short
form without the group (``stage_1.face_width``) is accepted where it is unique. Teeth are
whole numbers and not continuous parameters.
"""

from __future__ import annotations

import dataclasses
import itertools
import operator
from collections import OrderedDict
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import ArgumentError, ModelError
from . import _units as units
from ._reading import _limits as limits
from ._types import Model, Variable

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


_FIELDS: dict[type, tuple[str, ...]] = {}


def _parameter_fields(cls: type) -> tuple[str, ...]:
    """The fields of a model dataclass that hold design parameters (remembered per class:
    they depend on the class alone)."""
    fields = _FIELDS.get(cls)
    if fields is None:
        fields = _FIELDS[cls] = tuple(f.name for f in dataclasses.fields(cls)
                                      if f.name in FIELD_KINDS)
    return fields


def _runs(model: Model) -> list:
    """The parts that hold parameters, in file order, in runs: (objects, a function giving
    their key path prefixes). Prefixes are built only when a catalogue is new."""
    meshes = model.gear_meshes
    return [
        (list(model.materials.values()), lambda: [f"materials.{n}" for n in model.materials]),
        ([x for shaft in model.shafts.values() for x in shaft.sections],
         lambda: [f"shafts.{n}.sections.{i}" for n, shaft in model.shafts.items()
                  for i in range(len(shaft.sections))]),
        # a gear blank's inertia (inertia: auto) follows its gear's geometry: no parameter
        ([d for n, d in model.disks.items() if n not in model.gear_blanks],
         lambda: [f"disks.{n}" for n in model.disks if n not in model.gear_blanks]),
        (list(model.springs.values()), lambda: [f"springs.{n}" for n in model.springs]),
        ([x for mesh in meshes.values() for x in (mesh, mesh.pinion, mesh.wheel)],
         lambda: [f"gear_meshes.{n}{role}" for n in meshes for role in ("", ".pinion", ".wheel")]),
    ]


def _is_parameter(name: str, value) -> bool:
    # An inner diameter of 0 (a solid shaft) has a derivative of 0 and no relative change;
    # it is listed only for hollow sections.
    return isinstance(value, float | int) and not (name == "inner_diameter" and value == 0)


def _run_fields(objects: list) -> tuple[object, list, set]:
    """(class key, field names of each object, all field names) of a run of parts."""
    classes = set(map(type, objects))
    if len(classes) == 1:
        cls = classes.pop()
        fields = _parameter_fields(cls)
        return cls, [fields] * len(objects), set(fields)
    per_object = [_parameter_fields(type(x)) for x in objects]
    return tuple(map(type, objects)), per_object, {n for names in per_object for n in names}


def _field_values(objects: list, cls, fields: list) -> list:
    """The values of every field of every object, object by object (C loops for one class)."""
    if not isinstance(cls, type):
        return [getattr(x, name) for x, own in zip(objects, fields, strict=True) for name in own]
    if not objects or not fields[0]:
        return []
    if len(fields[0]) == 1:
        return list(map(operator.attrgetter(fields[0][0]), objects))
    return list(itertools.chain.from_iterable(map(operator.attrgetter(*fields[0]), objects)))


_CATALOGUES: OrderedDict = OrderedDict()
_CATALOGUES_SIZE = 16


@dataclass(eq=False)
class _Catalogue:
    """A catalogue as last built: its parameters and the bit patterns of their values."""

    parameters: tuple[Parameter, ...]
    bits: np.ndarray
    shown: tuple | None = None  # (parameters, written units, groups, :func:`_shown` of them)


def parameters(model: Model) -> tuple[Parameter, ...]:
    """All design parameters of a model, in file order.

    The catalogue (paths and kinds) is remembered per *catalogue layout*: the part names in
    their order, the classes of the parts and which of their fields hold parameters (a gear
    radius may be None, an inner diameter 0) - exactly what the paths depend on. The values
    are read afresh on every call; a remembered :class:`Parameter` is reused only where its
    value is the same to the bit. A gear blank's inertia (``inertia: auto``) follows its gear's
    geometry and is no parameter; groups (``parameter_groups``) come last.
    """
    key: list = [tuple(model.materials), tuple(len(x.sections) for x in model.shafts.values()),
                 tuple(model.shafts), tuple(model.disks), tuple(model.gear_blanks),
                 tuple(model.springs), tuple(model.gear_meshes)]
    runs = _runs(model)
    values: list[float] = []
    kept = []
    for objects, _ in runs:
        cls, fields, names = _run_fields(objects)
        raw = _field_values(objects, cls, fields)
        if "inner_diameter" not in names and set(map(type, raw)) <= {float, int}:
            keep = None  # every field of every part is a parameter
            values.extend(map(float, raw))
        else:
            flags = [isinstance(v, float | int) for v in raw]
            if "inner_diameter" in names:  # as _is_parameter: a solid section's 0 is none
                at = 0
                for own in fields:
                    if "inner_diameter" in own:
                        i = at + own.index("inner_diameter")
                        flags[i] = flags[i] and raw[i] != 0
                    at += len(own)
            keep = tuple(flags)
            values.extend([float(v) for v, k in zip(raw, keep, strict=True) if k])
        key.append((cls, keep))
        kept.append((fields, keep))
    bits = np.array(values, dtype=float).view(np.int64)
    hit = _CATALOGUES.get(tuple(key))
    if hit is None:
        out = []
        value = iter(values)
        for (_, prefixes), (fields, keep) in zip(runs, kept, strict=True):
            paths = [(prefix, name) for prefix, own in zip(prefixes(), fields, strict=True)
                     for name in own]
            marks: Iterable[bool] = keep if keep is not None else itertools.repeat(True,
                                                                                  len(paths))
            for (prefix, name), k in zip(paths, marks, strict=True):
                if k:
                    out.append(Parameter(f"{prefix}.{name}", next(value), FIELD_KINDS[name]))
        entry = _CATALOGUES[tuple(key)] = _Catalogue(tuple(out), bits)
        if len(_CATALOGUES) > _CATALOGUES_SIZE:
            _CATALOGUES.popitem(last=False)
        return _shown(model, entry.parameters, entry)
    _CATALOGUES.move_to_end(tuple(key))
    changed = np.flatnonzero(bits != hit.bits)
    if len(changed):
        out = list(hit.parameters)
        for i in changed.tolist():
            out[i] = dataclasses.replace(out[i], value=values[i])
        hit.parameters, hit.bits = tuple(out), bits
    return _shown(model, hit.parameters, hit)


def _shown(model: Model, catalogue: tuple[Parameter, ...],
           entry: _Catalogue | None = None) -> tuple[Parameter, ...]:
    """The catalogue with the units the file wrote and the parameter groups: remembered with
    the catalogue entry for the same parameters, written units and groups (its whole key)."""
    written, groups = model.written_units, model.parameter_groups
    if not written and not groups:
        return catalogue
    if entry is not None and entry.shown is not None:
        base, known_written, known_groups, result = entry.shown
        if base is catalogue and known_written == written and known_groups == groups:
            return result
    result = _show(model, catalogue)
    if entry is not None:
        entry.shown = (catalogue, dict(written), dict(groups), result)
    return result


def _show(model: Model, catalogue: tuple[Parameter, ...]) -> tuple[Parameter, ...]:
    out = list(catalogue)
    written = model.written_units
    if written:
        out = [dataclasses.replace(p, display=written[p.path]) if p.path in written else p
               for p in out]
    if model.parameter_groups:
        by_path = {p.path: p for p in out}
        for name, members in model.parameter_groups.items():
            first = by_path.get(members[0]) if members else None
            if first is not None:
                out.append(dataclasses.replace(first, path=f"{GROUPS}.{name}"))
    return tuple(out)


GROUPS = "parameter_groups"


def group_members(model: Model, parameter: Parameter) -> list[tuple[Parameter, float]]:
    """(member, d p_member / d v) of a parameter: itself with 1, or for a group (value v, its
    first member's) each member with weight p_i / v (every member scales alike)."""
    if not parameter.path.startswith(GROUPS + "."):
        return [(parameter, 1.0)]
    name = parameter.path[len(GROUPS) + 1:]
    by_path = {p.path: p for p in parameters(dataclasses.replace(model, parameter_groups={}))}
    members = [by_path[m] for m in model.parameter_groups[name]]
    return [(m, m.value / parameter.value) for m in members]


def convert_groups(model: Model) -> Model:
    """Resolve ``parameter_groups``: globs and short paths -> full member paths.

    Raises
    ------
    ModelError
        A glob that matches nothing, a path that is no parameter, members of different
        kinds (a length and a stiffness cannot scale as one), or a group named like a
        parameter.
    """
    if not model.parameter_groups:
        return model
    import fnmatch

    plain = dataclasses.replace(model, parameter_groups={})
    catalogue = parameters(plain)
    groups = {}
    for name, items in model.parameter_groups.items():
        where = f"{GROUPS}.{name}"
        members: list[str] = []
        for item in items:
            if any(ch in item for ch in "*?["):
                found = [p.path for p in catalogue if fnmatch.fnmatchcase(p.path, item)]
                if not found:
                    raise ModelError(f"'{item}' matches no parameter of this model (see "
                                     f"'torvib sensitivity MODEL --list')", path=where)
            else:
                found = [resolve(plain, item, path=where).path]
            members += [f for f in found if f not in members]
        kinds = {p.kind.name for p in catalogue if p.path in members}
        if len(kinds) > 1:
            raise ModelError(f"the members of a group scale as one and must be of one kind, "
                             f"got {', '.join(sorted(kinds))}", path=where)
        values = [p.value for p in catalogue if p.path in members]
        if any(v == 0 for v in values):
            raise ModelError("a member at 0 cannot be scaled", path=where)
        groups[name] = tuple(members)
    return dataclasses.replace(model, parameter_groups=groups)


def expand_groups(model: Model, values: Mapping[str, Any]) -> dict[str, Any]:
    """Values [SI] by full path with each group's value turned into its members' values."""
    out: dict[str, Any] = {}
    catalogue = {p.path: p for p in parameters(model)}
    for path, value in values.items():
        if path.startswith(GROUPS + "."):
            group = catalogue[path]
            for member, weight in group_members(model, group):
                out[member.path] = weight * value
        else:
            out[path] = value
    return out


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


def _replace(obj: Any, segments: list[str], value: float | complex) -> Any:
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


def with_values(model: Model, values: Mapping[str, float | complex]) -> Model:
    """A copy of ``model`` with the parameters at the given full paths set [SI] (complex
    values for the complex-step derivatives); a group
    (``parameter_groups.NAME``) scales its members by value / its first member's value."""
    if model.parameter_groups and any(p.startswith(GROUPS + ".") for p in values):
        values = expand_groups(model, values)
    for path, value in values.items():
        model = _replace(model, path.split("."), value)
    if model.gear_blanks and values:
        from ._blanks import update_blanks

        model = update_blanks(model)
    return model


def convert_ranges(model: Model) -> Model:
    """Resolve ``resonance.ranges``: full parameter paths, bounds converted to SI."""
    ranges = {}
    for name, bounds in model.resonance.ranges.items():
        where = f"resonance.ranges.{name}"
        parameter = resolve(model, name, path=where)
        low, high = (limits.quantity(b, parameter.kind, path=f"{where}.{i}")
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
        low, high = (limits.quantity(value, parameter.kind, path=f"{where}.{key}")
                     for key, value in (("low", v.low), ("high", v.high)))
        step = None if v.step is None else limits.quantity(v.step, parameter.kind,
                                                            path=f"{where}.step")
        check_start(parameter, low, high, path=where)
        vary[parameter.path] = dataclasses.replace(v, low=low, high=high, step=step)
    return dataclasses.replace(model, tuning=dataclasses.replace(model.tuning, vary=vary))

