"""Parameter groups: one design variable (``parameter_groups.NAME``) that scales several
parameters of one kind alike; its value is its first member's.

The file's globs and short paths are resolved once the model is built
(:func:`convert_groups`); a group's value is turned into its members' values for
:func:`torvib.with_values` (:func:`expand_groups`) and its derivative into theirs
(:func:`group_members`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

from ...errors import ModelError
from .._types import Model
from ._catalogue import parameters, resolve
from ._parameter import GROUPS, Parameter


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
    plain = dataclasses.replace(model, parameter_groups={})
    catalogue = parameters(plain)
    groups = {}
    for name, items in model.parameter_groups.items():
        where = f"{GROUPS}.{name}"
        members = _members(plain, catalogue, items, where)
        kinds = {p.kind.name for p in catalogue if p.path in members}
        if len(kinds) > 1:
            raise ModelError(f"the members of a group scale as one and must be of one kind, "
                             f"got {', '.join(sorted(kinds))}", path=where)
        values = [p.value for p in catalogue if p.path in members]
        if any(v == 0 for v in values):
            raise ModelError("a member at 0 cannot be scaled", path=where)
        groups[name] = tuple(members)
    return dataclasses.replace(model, parameter_groups=groups)


def _members(plain: Model, catalogue: tuple[Parameter, ...], items: tuple[str, ...],
             where: str) -> list[str]:
    """The full paths a group's globs and paths name, each once, in their order."""
    import fnmatch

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
    return members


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
