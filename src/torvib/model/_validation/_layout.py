"""Checks of a model's layout: names, materials, stations and every node reference.

They depend on the layout alone (which parts, their names and nodes), not on the values, so
the node numbering they give is remembered for the last few layouts: re-analysis of a model
with new parameter values checks only the values.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Sequence

from ...errors import ModelError
from .._nodes import Nodes, layout_key, number_nodes
from .._reading._limits import MAX_DOF, MAX_SECTION_ELEMENTS, short
from .._types import GROUND, Model


def _names(model: Model) -> None:
    seen: dict[str, str] = {}
    for group in ("shafts", "disks", "springs", "gear_meshes", "dampers"):
        for name in getattr(model, group):
            path = f"{group}.{name}"
            if not name or "." in name or name == GROUND or name.isdigit():
                raise ModelError(
                    f"'{name}' cannot be a name: names are not empty, hold no '.', are not "
                    f"'ground' and not a number", path=path)
            if name in seen:
                raise ModelError(f"duplicate name '{name}': already used in {seen[name]}; "
                                 f"element names are unique across shafts, disks, springs, "
                                 f"gear meshes and dampers", path=path)
            seen[name] = path


def _shaft_layout(model: Model) -> None:
    for name, shaft in model.shafts.items():
        path = f"shafts.{name}"
        if shaft.material not in model.materials:
            known = ", ".join(model.materials) or "none defined"
            raise ModelError(f"unknown material '{shaft.material}' (materials: {known})",
                             path=f"{path}.material")
        if not shaft.sections:
            raise ModelError("a shaft needs at least one section", path=f"{path}.sections")
        for i, s in enumerate(shaft.sections):
            if isinstance(s.elements, bool) or not isinstance(s.elements, int) or s.elements < 1:
                raise ModelError(f"elements must be a whole number of 1 or more, got "
                                 f"{short(s.elements)}", path=f"{path}.sections.{i}.elements")
            if s.elements > MAX_SECTION_ELEMENTS:
                raise ModelError(f"elements must be at most {MAX_SECTION_ELEMENTS}, got "
                                 f"{short(s.elements)}", path=f"{path}.sections.{i}.elements")
        for station, k in shaft.stations.items():
            sp = f"{path}.stations.{station}"
            if station.isdigit() or "." in station or not station:
                raise ModelError(f"'{station}' cannot be a station name (not a number, no '.')",
                                 path=sp)
            if isinstance(k, bool) or not isinstance(k, int):
                raise ModelError(f"a station is a node number (a whole number), got {k!r}",
                                 path=sp)
            if not 0 <= k <= shaft.n_elements:
                raise ModelError(f"station node {k} does not exist: shaft '{name}' has nodes "
                                 f"0..{shaft.n_elements}", path=sp)


def _size(model: Model) -> None:
    """Degrees of freedom counted from the model, before the nodes are numbered."""
    n_dof = (sum(shaft.n_elements + 1 for shaft in model.shafts.values())
             + sum(1 for disk in model.disks.values() if disk.at is None))
    if n_dof > MAX_DOF:
        largest = max(model.shafts, key=lambda name: model.shafts[name].n_elements)
        raise ModelError(f"the model would have {n_dof} degrees of freedom; at most {MAX_DOF} "
                         f"are analysed (shaft '{largest}' alone has "
                         f"{model.shafts[largest].n_elements} elements)",
                         path=f"shafts.{largest}.sections")


def _refs(nodes: Nodes, refs: Sequence[str], path: str, *,
          ground: bool = False) -> list[int | None]:
    out: list[int | None] = []
    for i, ref in enumerate(refs):
        p = f"{path}.{i}" if len(refs) > 1 else path
        if ground and ref == GROUND:
            out.append(None)
        else:
            out.append(nodes.resolve(ref, path=p))
    return out


def _discrete_layout(model: Model, nodes: Nodes) -> None:
    for name, disk in model.disks.items():
        if disk.at is not None:
            dofs = _refs(nodes, disk.at, f"disks.{name}.at")
            if len(set(dofs)) != len(dofs):
                raise ModelError("the same node is listed twice", path=f"disks.{name}.at")
    for group, what in (("springs", "spring"), ("dampers", "damper")):
        for name, element in getattr(model, group).items():
            path = f"{group}.{name}.between"
            a, b = _refs(nodes, element.between, path, ground=True)
            if a is None and b is None:
                raise ModelError(f"a {what} cannot join the ground to itself", path=path)
            if a == b:
                raise ModelError(f"a {what} joins two different nodes; both ends are "
                                 f"'{element.between[0]}' and '{element.between[1]}'",
                                 path=path)


def _mesh_layout(model: Model, nodes: Nodes) -> None:
    for name, mesh in model.gear_meshes.items():
        path = f"gear_meshes.{name}"
        dofs = [None if gear.ground else nodes.resolve(gear.at, path=f"{path}.{role}.at")
                for role, gear in (("pinion", mesh.pinion), ("wheel", mesh.wheel))]
        if dofs[0] is None and dofs[1] is None:
            raise ModelError("pinion and wheel cannot both be on the ground", path=path)
        if dofs[0] is not None and dofs[0] == dofs[1]:
            raise ModelError(f"pinion and wheel are at the same node "
                             f"'{nodes.labels[dofs[0]]}'", path=f"{path}.wheel.at")


def _references(model: Model, nodes: Nodes) -> None:
    """Node references outside the elements: the driver, the orders' speed sources."""
    if model.operation is not None:
        nodes.resolve(model.operation.driver, path="operation.driver")
    for name, order in model.resonance.orders.items():
        _speed_reference(model, nodes, order.of, f"resonance.orders.{name}.of")


def _speed_reference(model: Model, nodes: Nodes, ref: str, path: str) -> None:
    """A speed reference is a node or a gear of a mesh (``girth_a.wheel``)."""
    mesh, _, role = ref.rpartition(".")
    if mesh in model.gear_meshes and role in ("pinion", "wheel"):
        return
    nodes.resolve(ref, path=path)


def layout(model: Model) -> Nodes:
    """Check the layout of ``model`` (remembered for the last few layouts); its node
    numbering.

    Raises
    ------
    ModelError
        The first problem found, with its key path.
    """
    key = _layout_key(model)
    nodes = _LAYOUTS.get(key)
    if nodes is None:
        nodes = _layout(model)
        _LAYOUTS[key] = nodes
        if len(_LAYOUTS) > _LAYOUTS_SIZE:
            _LAYOUTS.popitem(last=False)
    return nodes


def _layout_key(model: Model) -> tuple:
    """What the layout checks (:func:`_layout`) read: the layout, the material names, the
    driver and the orders' speed sources; nothing else."""
    return (layout_key(model), tuple(model.materials),
            model.operation.driver if model.operation else None,
            tuple((n, o.of) for n, o in model.resonance.orders.items()))


_LAYOUTS: OrderedDict = OrderedDict()
_LAYOUTS_SIZE = 16


def _layout(model: Model) -> Nodes:
    """Names, materials, stations and node references: what depends on the layout only."""
    _names(model)
    _shaft_layout(model)
    _size(model)
    nodes = number_nodes(model)
    if nodes.n_dof == 0:
        raise ModelError("the model has no degrees of freedom: add shafts or disks",
                         path="shafts")
    _discrete_layout(model, nodes)
    _mesh_layout(model, nodes)
    _references(model, nodes)
    return nodes
