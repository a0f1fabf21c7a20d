"""Numbering of the degrees of freedom and resolution of node references.

One torsional angle per node (theory.md section 1): the nodes 0..N of each shaft in the
order the shafts are listed, then one node per rigid body (a disk without ``at``).
"""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import ModelError
from ._types import GROUND, Model


@dataclass(frozen=True)
class Nodes:
    """DOF labels and the map from node references to DOF indices."""

    labels: tuple[str, ...]
    index: dict[str, int]
    shaft_offsets: dict[str, int]
    stations: dict[str, int]

    @property
    def n_dof(self) -> int:
        return len(self.labels)

    def resolve(self, ref: str, *, path: str) -> int:
        """DOF index of a node reference (``input.8``, ``input.pinion``, ``motor``).

        Raises
        ------
        ModelError
            The reference names no node of the model.
        """
        if ref in self.index:
            return self.index[ref]
        if ref in self.stations:
            return self.stations[ref]
        if ref == GROUND:
            raise ModelError("'ground' is not a node here", path=path)
        shaft, _, node = ref.rpartition(".")
        if shaft in self.shaft_offsets:
            n_nodes = sum(1 for label in self.labels if label.startswith(shaft + "."))
            if node.lstrip("-").isdigit():
                raise ModelError(
                    f"node {node} does not exist on shaft '{shaft}' (nodes 0..{n_nodes - 1})",
                    path=path,
                )
            known = sorted(s.rpartition(".")[2] for s in self.stations
                           if s.rpartition(".")[0] == shaft)
            raise ModelError(
                f"shaft '{shaft}' has no station '{node}'"
                + (f" (stations: {', '.join(known)})" if known else " (it has no stations)"),
                path=path,
            )
        rigid = [label for label in self.labels if "." not in label]
        raise ModelError(
            f"'{ref}' is no node: write 'shaft.NUMBER', 'shaft.STATION' or the name of a "
            f"disk without 'at' (shafts: {', '.join(self.shaft_offsets) or 'none'}; "
            f"rigid bodies: {', '.join(rigid) or 'none'})",
            path=path,
        )


def number_nodes(model: Model) -> Nodes:
    """Number the DOFs of a model: shafts' nodes first, then the rigid bodies."""
    labels: list[str] = []
    offsets: dict[str, int] = {}
    stations: dict[str, int] = {}
    for name, shaft in model.shafts.items():
        offsets[name] = len(labels)
        labels.extend(f"{name}.{k}" for k in range(shaft.n_elements + 1))
        for station, k in shaft.stations.items():
            if 0 <= k <= shaft.n_elements:
                stations[f"{name}.{station}"] = offsets[name] + k
    for name, disk in model.disks.items():
        if disk.at is None:
            labels.append(name)
    return Nodes(labels=tuple(labels), index={label: i for i, label in enumerate(labels)},
                 shaft_offsets=offsets, stations=stations)


def layout_key(model: Model) -> tuple:
    """Everything the layout depends on (and nothing that is a parameter value)."""
    return (
        tuple((n, s.material, tuple(x.elements for x in s.sections), tuple(s.stations.items()))
              for n, s in model.shafts.items()),
        tuple((n, d.at) for n, d in model.disks.items()),
        tuple((n, s.between, s.rigid) for n, s in model.springs.items()),
        tuple((n, g.pinion.at, g.pinion.ground, g.wheel.at, g.wheel.ground)
              for n, g in model.gear_meshes.items()),
    )
