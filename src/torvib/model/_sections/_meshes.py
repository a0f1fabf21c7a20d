"""The ``gear_meshes`` section: pinion and wheel, geometry, stiffness and damping of each
mesh (a gear's inertia may follow from its geometry: ``inertia: auto``)."""

from __future__ import annotations

from ...errors import ModelError
from .. import _units as units
from .._reading._readers import (
    Path,
    as_mapping,
    by_name,
    check_keys,
    describe,
    dotted,
    name_at,
    node_refs,
    number_at,
    present,
    quantity_at,
    whole_at,
)
from .._types import Gear, GearMesh


def gear_meshes(data: dict) -> dict[str, GearMesh]:
    """The section of the top-level ``data``: name -> :class:`GearMesh` (empty if absent)."""
    return by_name(data, "gear_meshes", (), _mesh)


def _gear(data, path: Path) -> Gear:
    data = as_mapping(data, path)
    check_keys(data, path, required=("teeth",),
               optional=("at", "radius", "ground", "inertia", "rim", "material"))
    rim = None
    if "inertia" in data:
        if data["inertia"] != "auto":
            raise ModelError(f"a gear's inertia is 'auto' (from its geometry), got "
                             f"{describe(data['inertia'])}; give a fixed inertia as a disk at "
                             f"the gear's node", path=dotted((*path, "inertia")))
        rim = 1.0
        if "rim" in data:
            rim = number_at(data, "rim", path, 1.0)
            if not 0 < rim <= 1:
                raise ModelError(f"the rim factor (the blank's inertia over a solid disk's) "
                                 f"lies in (0, 1], got {rim:g}", path=dotted((*path, "rim")))
    elif "rim" in data or "material" in data:
        raise ModelError("'rim' and 'material' belong to a gear with 'inertia: auto'",
                         path=dotted((*path, "inertia")))
    ground = data.get("ground", False)
    if not isinstance(ground, bool):
        raise ModelError(f"expected true or false, got {describe(ground)}",
                         path=dotted((*path, "ground")))
    if ground and "at" in data:
        raise ModelError("a gear is either 'at' a node or on the 'ground', not both",
                         path=dotted((*path, "at")))
    if not ground and "at" not in data:
        raise ModelError("missing key 'at' (or 'ground: true' for a gear fixed to the frame)",
                         path=dotted((*path, "at")))
    at = node_refs(data["at"], (*path, "at")) if "at" in data else None
    if at is not None and len(at) != 1:
        raise ModelError("a gear sits at one node", path=dotted((*path, "at")))
    if rim is not None and ground:
        raise ModelError("a gear on the ground has no node to carry an inertia",
                         path=dotted((*path, "inertia")))
    return Gear(
        teeth=present(whole_at(data, "teeth", path), "teeth", path),
        at=at[0] if at else None,
        radius=quantity_at(data, "radius", units.LENGTH, path),
        ground=ground,
        rim=rim,
        material=name_at(data, "material", path),
    )


_MESH_KEYS = ("kind", "normal_module", "pressure_angle", "helix_angle", "mesh_stiffness",
              "stiffness_per_width", "face_width", "loss_factor")


def _mesh(data, path: Path) -> GearMesh:
    data = as_mapping(data, path)
    check_keys(data, path, required=("pinion", "wheel"), optional=_MESH_KEYS)
    kind = name_at(data, "kind", path, "external")
    if kind not in ("external", "internal"):
        raise ModelError(f"kind must be 'external' or 'internal', got {kind!r}",
                         path=dotted((*path, "kind")))
    return GearMesh(
        pinion=_gear(data["pinion"], (*path, "pinion")),
        wheel=_gear(data["wheel"], (*path, "wheel")),
        kind=kind,
        normal_module=quantity_at(data, "normal_module", units.LENGTH, path),
        pressure_angle=quantity_at(data, "pressure_angle", units.ANGLE, path,
                                   GearMesh.pressure_angle),
        helix_angle=quantity_at(data, "helix_angle", units.ANGLE, path, 0.0),
        mesh_stiffness=quantity_at(data, "mesh_stiffness", units.LINEAR_STIFFNESS, path),
        stiffness_per_width=quantity_at(data, "stiffness_per_width", units.STIFFNESS_PER_WIDTH,
                                        path),
        face_width=quantity_at(data, "face_width", units.LENGTH, path),
        loss_factor=quantity_at(data, "loss_factor", units.FRACTION, path, 0.0),
    )
