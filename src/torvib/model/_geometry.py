"""Geometry that follows from the model's values alone (pitch radii)."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..errors import ModelError
from ._types import Gear, GearMesh


def gear_radii(mesh: GearMesh) -> tuple[Any, Any]:
    """Pitch radii (r_p, r_w) [m]: the given radius, else m_n z / (2 cos beta)."""
    def radius(gear: Gear) -> Any:
        if gear.radius is not None:
            return gear.radius
        if mesh.normal_module is None:
            raise ModelError("missing pitch radius: give the gear's 'radius' or the mesh's "
                             "'normal_module'")
        return mesh.normal_module * gear.teeth / (2.0 * np.cos(mesh.helix_angle))

    return radius(mesh.pinion), radius(mesh.wheel)
