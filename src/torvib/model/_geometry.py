"""Geometry that follows from the model's values alone: pitch radii, the line-of-action
factor of a mesh, a section's polar moment and its shear stress per torque.

The one home of each: every stage that needs one of these calls it from here.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..errors import ModelError
from ._types import Gear, GearMesh, Section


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


def line_of_action_factor(mesh: GearMesh) -> Any:
    """g = cos(alpha) cos(beta) [-]: a tooth force along the line of action F gives the
    torque g r F on a gear of pitch radius r (theory.md section 4).

    NumPy operations only, so that complex (complex-step) angles pass through.
    """
    return np.cos(mesh.pressure_angle) * np.cos(mesh.helix_angle)


def polar_moment(outer_diameter: Any, inner_diameter: Any) -> Any:
    """Jp = pi (D^4 - d^4) / 32 [m^4] (theory.md section 2)."""
    return np.pi * (outer_diameter**4 - inner_diameter**4) / 32.0


def shear_stress_factor(section: Section) -> float:
    """SCF (D/2) / Jp [1/m^3]: the nominal shear stress at the surface per N m of torque,
    raised by the section's stress concentration factor (theory.md section 2)."""
    jp = polar_moment(section.outer_diameter, section.inner_diameter)
    return float(section.stress_concentration * section.outer_diameter / 2.0 / jp)
