"""The ``disks`` section: rigid inertias, at shaft nodes or rigid bodies of their own."""

from __future__ import annotations

from .. import _units as units
from .._reading._readers import Path, as_mapping, by_name, check_keys, node_refs, quantity_at
from .._types import Disk


def disks(data: dict) -> dict[str, Disk]:
    """The section of the top-level ``data``: name -> :class:`Disk` (empty if absent)."""
    return by_name(data, "disks", (), _disk)


def _disk(data, path: Path) -> Disk:
    data = as_mapping(data, path)
    check_keys(data, path, required=("inertia",), optional=("at", "damping"))
    at = node_refs(data["at"], (*path, "at")) if "at" in data else None
    return Disk(inertia=quantity_at(data, "inertia", units.INERTIA, path), at=at,
                damping=quantity_at(data, "damping", units.DAMPING, path, 0.0))
