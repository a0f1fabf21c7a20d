"""Numbering of the degrees of freedom and resolution of node references.

One torsional angle per node (theory.md section 1): the nodes 0..N of each shaft in the
order the shafts are listed, then one node per rigid body (a disk without ``at``).
"""

from __future__ import annotations

from dataclasses import dataclass

from ..errors import ModelError
from ._frozen import freeze_fields
from ._types import GROUND, Model


@dataclass(frozen=True)
class Nodes:
    """DOF labels and the map from node references to DOF indices (read-only mappings)."""

    labels: tuple[str, ...]
    index: dict[str, int]
    shaft_offsets: dict[str, int]
    stations: dict[str, int]

    def __post_init__(self) -> None:
        freeze_fields(self, "labels", "index", "shaft_offsets", "stations")

    @property
    def n_dof(self) -> int:
        return len(self.labels)

    def resolve(self, ref: str | None, *, path: str) -> int:
        """DOF index of a node reference (``input.8``, ``input.pinion``, ``motor``).

        Raises
        ------
        ModelError
            The reference names no node of the model (or is missing: None).
        """
        if ref is None:
            raise ModelError("missing node reference", path=path)
        if ref in self.index:
            return self.index[ref]
        if ref in self.stations:
            return self.stations[ref]
        if ref == GROUND:
            raise ModelError("'ground' is not a node here", path=path)
        import difflib  # only for a reference that resolves to nothing: an error follows

        if ref.strip().lower() in ("frame", "earth") or difflib.get_close_matches(
                ref.strip().lower(), [GROUND], cutoff=0.7):
            raise ModelError(f"'{ref}' is no node; the rigid frame is written 'ground' "
                             f"(lower case, in a spring's 'between')", path=path)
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
            f"'{ref}' is no node: write 'shaft.NUMBER', 'shaft.STATION', the name of a "
            f"disk (without 'at', or at one node), or in a spring 'ground' "
            f"(shafts: {', '.join(self.shaft_offsets) or 'none'}; "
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
    index = {label: i for i, label in enumerate(labels)}
    shafts_only = Nodes(labels=tuple(labels), index=index, shaft_offsets=offsets,
                        stations=stations)
    # A disk placed at a single node may be named as that node (``between: [propeller, ...]``).
    aliases = {}
    for name, disk in model.disks.items():
        if disk.at is not None and len(disk.at) == 1 and name not in index:
            try:
                aliases[name] = shafts_only.resolve(disk.at[0], path="")
            except ModelError:
                pass  # reported where the disk's 'at' is checked
    nodes = Nodes(labels=tuple(labels), index=index, shaft_offsets=offsets,
                  stations={**stations, **aliases})
    return nodes


def _exact(value: object) -> tuple[type, object]:
    """A value with its type, for cache keys: 1, 1.0 and True are equal in Python but are
    not the same input (validation refuses 1.0 and True where a whole number is due)."""
    return type(value), value


def layout_key(model: Model) -> tuple:
    """Everything the layout depends on (and nothing that is a parameter value).

    Names and order of all elements, each shaft's material and element counts per section,
    stations, disks' ``at``, springs' ``between``, and where each gear sits. Section lengths,
    diameters and every other value are not in it: the layout built from this key
    (:mod:`torvib.fe`) holds nothing that depends on them.
    """
    return (
        tuple((n, s.material, tuple(_exact(x.elements) for x in s.sections),
               tuple((k, _exact(v)) for k, v in s.stations.items()))
              for n, s in model.shafts.items()),
        tuple((n, d.at) for n, d in model.disks.items()),
        tuple((n, s.between, s.rigid) for n, s in model.springs.items()),
        tuple((n, g.pinion.at, g.pinion.ground, g.wheel.at, g.wheel.ground)
              for n, g in model.gear_meshes.items()),
        tuple((n, d.between) for n, d in model.dampers.items()),
    )
