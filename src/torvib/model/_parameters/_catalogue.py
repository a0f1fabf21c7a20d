"""A model's catalogue of design parameters, in file order, and the parameter a name names.

Building a catalogue reads every part's fields; :func:`parameters` remembers the last few
catalogues by their layout, so that re-analysis with new values (sensitivities, tuning)
reads only the values.
"""

from __future__ import annotations

import dataclasses
import itertools
import operator
from collections import OrderedDict
from collections.abc import Iterable
from dataclasses import dataclass

import numpy as np

from ...errors import ArgumentError, ModelError
from .._types import Model
from ._parameter import FIELD_KINDS, GROUPS, Parameter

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

    Every numeric input that may vary (a shaft section's length and diameters, a disk's
    inertia, a spring's stiffness, a mesh's stiffness and geometry, a material's modulus and
    density), addressed by its key path in the model file; teeth are whole numbers and no
    parameter. A gear blank's inertia (``inertia: auto``) follows its gear's geometry and is
    no parameter either; groups (``parameter_groups``) come last.

    The catalogue (paths and kinds) is remembered per *catalogue layout*: the part names in
    their order, the classes of the parts and which of their fields hold parameters (a gear
    radius may be None, an inner diameter 0) - exactly what the paths depend on. The values
    are read afresh on every call; a remembered :class:`Parameter` is reused only where its
    value is the same to the bit.

    Parameters
    ----------
    model : Model
        The model whose parameters are listed.

    Returns
    -------
    tuple of Parameter
        One per parameter: ``path`` (``"shafts.input.sections.0.length"``), ``value`` [SI],
        ``kind`` (its :class:`~torvib.model.Kind`), ``display_unit`` (the unit the file
        wrote it in, SI where it gave a plain number); ``text()`` shows the value in it.

    Examples
    --------
    >>> model = torvib.load("examples/mill-side-drive.yaml")
    >>> catalogue = torvib.parameters(model)
    >>> catalogue[0].path, catalogue[0].kind.name
    ('materials.steel.shear_modulus', 'shear modulus')
    >>> by_path = {p.path: p for p in catalogue}
    >>> by_path["shafts.input.sections.0.outer_diameter"].text()
    '160 mm'
    """
    runs = _runs(model)
    key, values, kept = _layout_and_values(model, runs)
    bits = np.array(values, dtype=float).view(np.int64)
    hit = _CATALOGUES.get(key)
    if hit is None:
        entry = _CATALOGUES[key] = _Catalogue(_new_catalogue(runs, kept, values), bits)
        if len(_CATALOGUES) > _CATALOGUES_SIZE:
            _CATALOGUES.popitem(last=False)
        return _shown(model, entry.parameters, entry)
    _CATALOGUES.move_to_end(key)
    changed = np.flatnonzero(bits != hit.bits)
    if len(changed):
        out = list(hit.parameters)
        for i in changed.tolist():
            out[i] = dataclasses.replace(out[i], value=values[i])
        hit.parameters, hit.bits = tuple(out), bits
    return _shown(model, hit.parameters, hit)


def resolve(model: Model, name: str, *, path: str | None = None) -> Parameter:
    """The parameter a full or short path names.

    The short form leaves out the group (``stage_1.face_width`` for
    ``gear_meshes.stage_1.face_width``) and names a parameter where exactly one path ends
    with it.

    Parameters
    ----------
    model : Model
        The model whose parameter is looked up.
    name : str
        A full parameter path or a unique end of one.
    path : str, optional
        The key path where the model file names the parameter
        (``resonance.ranges.NAME``); without it, ``name`` is an argument of a library call.

    Returns
    -------
    Parameter
        The parameter: its full ``path``, ``value`` [SI] and ``kind``.

    Raises
    ------
    ModelError
        No parameter or several match ``name``, which the model names at ``path``.
    ArgumentError
        The same, for a ``name`` given as an argument (no ``path``).

    Examples
    --------
    >>> model = torvib.load("examples/mill-side-drive.yaml")
    >>> parameter = torvib.resolve(model, "pencoflex.stiffness")
    >>> parameter.path, f"{parameter.value:.4g} {parameter.unit}"
    ('springs.pencoflex.stiffness', '2.5e+06 N*m/rad')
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


def _layout_and_values(model: Model, runs: list) -> tuple[tuple, list[float], list]:
    """(catalogue layout, the parameters' values, (fields, kept flags) of each run)."""
    key: list = [tuple(model.materials), tuple(len(x.sections) for x in model.shafts.values()),
                 tuple(model.shafts), tuple(model.disks), tuple(model.gear_blanks),
                 tuple(model.springs), tuple(model.gear_meshes)]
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
            # An inner diameter of 0 (a solid shaft) has a derivative of 0 and no relative
            # change; it is listed only for hollow sections.
            if "inner_diameter" in names:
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
    return tuple(key), values, kept


def _new_catalogue(runs: list, kept: list, values: list[float]) -> tuple[Parameter, ...]:
    """The parameters of a layout seen for the first time: their paths built."""
    out = []
    value = iter(values)
    for (_, prefixes), (fields, keep) in zip(runs, kept, strict=True):
        paths = [(prefix, name) for prefix, own in zip(prefixes(), fields, strict=True)
                 for name in own]
        marks: Iterable[bool] = keep if keep is not None else itertools.repeat(True, len(paths))
        for (prefix, name), k in zip(paths, marks, strict=True):
            if k:
                out.append(Parameter(f"{prefix}.{name}", next(value), FIELD_KINDS[name]))
    return tuple(out)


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
