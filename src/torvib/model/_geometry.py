"""Geometry that follows from the model's values alone (pitch radii)."""

from __future__ import annotations

import numpy as np

from ._types import GearMesh


def gear_radii(mesh: GearMesh):
    """Pitch radii (r_p, r_w) [m]: the given radius, else m_n z / (2 cos beta)."""
    def radius(gear):
        if gear.radius is not None:
            return gear.radius
        return mesh.normal_module * gear.teeth / (2.0 * np.cos(mesh.helix_angle))

    return radius(mesh.pinion), radius(mesh.wheel)
