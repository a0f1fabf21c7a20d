"""Parts of a drivetrain that nothing connects to the driver (a forgotten ``at`` or spring).

Such a part is not silently wrong in the eigenvalue problem (it is a rigid-body mode of its
own, or it hangs on the frame by springs), but the driver does not turn it: it has no running
speed and its meshes no mesh frequency. A model that looks complete but falls apart is nearly
always a typing slip, so every such part gets a :class:`~torvib.errors.ModelWarning` naming it.
"""

from __future__ import annotations

import warnings

from ..errors import ModelWarning
from ._nodes import Nodes
from ._types import GROUND, Model


class _Union:
    def __init__(self, n: int) -> None:
        self.parent = list(range(n))

    def find(self, i: int) -> int:
        while self.parent[i] != i:
            self.parent[i] = self.parent[self.parent[i]]
            i = self.parent[i]
        return i

    def join(self, a: int, b: int) -> None:
        a, b = self.find(a), self.find(b)
        if a != b:
            self.parent[max(a, b)] = min(a, b)


def _ref(nodes: Nodes, ref: str | None) -> int | None:
    if ref is None or ref == GROUND:
        return None
    try:
        return nodes.resolve(ref, path="")
    except ValueError:  # reported by validation; nothing to connect
        return None


def rigid_bodies(model: Model, nodes: Nodes) -> tuple[_Union, set[int]]:
    """DOFs joined into rigidly turning bodies (shaft elements, disks spread over several
    nodes, springs between nodes), and the DOFs a spring holds to ``ground``."""
    union = _Union(nodes.n_dof)
    grounded: set[int] = set()
    for name, shaft in model.shafts.items():
        # A shaft's elements join its nodes first..first+N in a chain; the shafts come
        # first and own disjoint DOFs, so this is what N joins would make, at list speed.
        first, n = nodes.shaft_offsets[name], shaft.n_elements
        union.parent[first + 1:first + n + 1] = [first] * n
    for disk in model.disks.values():
        dofs = [d for d in (_ref(nodes, r) for r in disk.at or ()) if d is not None]
        for d in dofs[1:]:
            union.join(dofs[0], d)
    for spring in model.springs.values():
        a, b = (_ref(nodes, r) for r in spring.between)
        if a is not None and b is not None:
            union.join(a, b)
        elif a is not None or b is not None:
            grounded.add(a if a is not None else b)  # type: ignore[arg-type]
    return union, grounded


def parts(model: Model, nodes: Nodes) -> tuple[list[list[int]], set[int]]:
    """The connected parts (lists of DOF indices, in DOF order) and the DOFs held by the
    frame (a spring to ``ground`` or a mesh with a ground gear)."""
    union, grounded = rigid_bodies(model, nodes)
    for mesh in model.gear_meshes.values():
        p = None if mesh.pinion.ground else _ref(nodes, mesh.pinion.at)
        w = None if mesh.wheel.ground else _ref(nodes, mesh.wheel.at)
        if p is not None and w is not None:
            union.join(p, w)
        elif p is not None or w is not None:
            grounded.add(p if p is not None else w)  # type: ignore[arg-type]
    groups: dict[int, list[int]] = {}
    for dof in range(nodes.n_dof):
        groups.setdefault(union.find(dof), []).append(dof)
    held = {union.find(d) for d in grounded}
    return list(groups.values()), {d for g in groups.values() if union.find(g[0]) in held
                                   for d in g}


def _describe(model: Model, nodes: Nodes, part: list[int]) -> tuple[str, str, bool]:
    """Readable names of a part's shafts, rigid bodies and meshes, and a key path."""
    members = set(part)
    shafts = [n for n, first in nodes.shaft_offsets.items() if first in members]
    bodies = [label for label in (nodes.labels[d] for d in part) if "." not in label]
    meshes = [n for n, m in model.gear_meshes.items()
              if any(_ref(nodes, g.at) in members for g in (m.pinion, m.wheel) if not g.ground)]
    names = [f"shaft '{n}'" for n in shafts] + [f"disk '{n}'" for n in bodies]
    text = " and ".join([", ".join(names[:-1]), names[-1]] if len(names) > 1 else names)
    if meshes:
        text += f" (with gear mesh{'es' if len(meshes) > 1 else ''} {', '.join(meshes)})"
    path = f"shafts.{shafts[0]}" if shafts else f"disks.{bodies[0]}"
    return text, path, len(names) > 1


def layout_warnings(model: Model, nodes: Nodes) -> None:
    """Warn about every part of the train that nothing connects to the driver (without an
    ``operation``: to the largest part)."""
    groups, grounded = parts(model, nodes)
    if len(groups) < 2:
        return
    driver = _ref(nodes, model.operation.driver) if model.operation is not None else None
    if driver is not None:
        main = next(g for g in groups if driver in g)
        against = f"the driver '{model.operation.driver}'"  # type: ignore[union-attr]
    else:
        main = max(groups, key=len)
        against = "the rest of the train"
    for part in groups:
        if part is main:
            continue
        text, path, several = _describe(model, nodes, part)
        held = part[0] in grounded
        it, its, is_ = ("they", "their", "are") if several else ("it", "its", "is")
        how = (f"{it} {'hang' if several else 'hangs'} on the frame alone" if held
               else f"{it} {'turn' if several else 'turns'} freely (a rigid-body mode of "
                    f"{its} own)")
        driven = (f", and the driver does not turn {'them' if several else 'it'}: no running "
                  f"or mesh line" if driver is not None else "")
        warnings.warn(ModelWarning(
            f"{text} {is_} not connected to {against}: no shaft, spring or gear mesh leads "
            f"from {'them' if several else 'it'} to the rest, so {how}{driven}; connect "
            f"{'them' if several else 'it'} (a disk on a shaft needs 'at', a coupling a "
            f"spring)", path=path), stacklevel=2)
