"""Finer shaft discretisations of a model, with its node references carried along.

A shaft node is written ``shaft.k`` in the model's own numbering; refining a section into more
elements adds nodes inside it, so every such reference (disks' ``at``, springs, gears, the
driver, orders) and every station is renumbered to the same physical node. Node references
by station or by rigid body are unchanged.
"""

from __future__ import annotations

import dataclasses

from ._types import Model, Shaft


def _node_map(shaft: Shaft, factors: tuple[int, ...]) -> list[int]:
    """New node number of each old node k = 0..N of a shaft."""
    out = [0]
    new = 0
    for section, factor in zip(shaft.sections, factors, strict=True):
        for _ in range(section.elements):
            new += factor
            out.append(new)
    return out


def refine(model: Model, factors: dict[str, tuple[int, ...]]) -> Model:
    """A copy of ``model`` with section i of shaft s in ``factors[s][i]`` times as many
    elements; shafts not named keep theirs. References to shaft nodes follow."""
    maps = {name: _node_map(shaft, factors[name]) for name, shaft in model.shafts.items()
            if name in factors}

    def ref(text: str | None) -> str | None:
        if text is None:
            return None
        shaft, _, node = text.rpartition(".")
        if shaft in maps and node.isdigit() and int(node) < len(maps[shaft]):
            return f"{shaft}.{maps[shaft][int(node)]}"
        return text

    shafts = {}
    for name, shaft in model.shafts.items():
        if name not in maps:
            shafts[name] = shaft
            continue
        sections = tuple(dataclasses.replace(s, elements=s.elements * f)
                         for s, f in zip(shaft.sections, factors[name], strict=True))
        stations = {k: maps[name][v] if 0 <= v < len(maps[name]) else v
                    for k, v in shaft.stations.items()}
        shafts[name] = dataclasses.replace(shaft, sections=sections, stations=stations)
    disks = {n: d if d.at is None else dataclasses.replace(d, at=tuple(ref(r) for r in d.at))
             for n, d in model.disks.items()}
    springs = {n: dataclasses.replace(s, between=tuple(ref(r) for r in s.between))
               for n, s in model.springs.items()}
    meshes = {n: dataclasses.replace(m, pinion=dataclasses.replace(m.pinion, at=ref(m.pinion.at)),
                                     wheel=dataclasses.replace(m.wheel, at=ref(m.wheel.at)))
              for n, m in model.gear_meshes.items()}
    operation = model.operation
    if operation is not None:
        operation = dataclasses.replace(operation, driver=ref(operation.driver))
    orders = {n: dataclasses.replace(o, of=ref(o.of)) for n, o in model.resonance.orders.items()}
    return dataclasses.replace(
        model, shafts=shafts, disks=disks, springs=springs, gear_meshes=meshes,
        operation=operation, resonance=dataclasses.replace(model.resonance, orders=orders))


def doubled(model: Model) -> Model:
    """Every shaft element halved (the re-solve of the convergence estimate)."""
    return refine(model, {name: (2,) * len(s.sections) for name, s in model.shafts.items()})
