"""Checks of the gear meshes' values: teeth, radii, angles, stiffness, damping, and pitch
radii that match the teeth."""

from __future__ import annotations

import math

from ...errors import ModelError
from .._geometry import gear_radii
from .._types import GearMesh, Model
from ._values import check_loss, check_positive

_RATIO_TOLERANCE = 0.01


def check_meshes(model: Model) -> None:
    """Each mesh: teeth, radii or module, angles, stiffness, damping, internal teeth and
    pitch radii that match the teeth."""
    for name, mesh in model.gear_meshes.items():
        path = f"gear_meshes.{name}"
        for role in ("pinion", "wheel"):
            gear = getattr(mesh, role)
            gp = f"{path}.{role}"
            if isinstance(gear.teeth, bool) or not isinstance(gear.teeth, int) or gear.teeth < 1:
                raise ModelError(f"teeth must be a whole number of 1 or more, got "
                                 f"{gear.teeth!r}", path=f"{gp}.teeth")
            check_positive(gear.radius, f"{gp}.radius", "radius")
            if gear.radius is None and mesh.normal_module is None:
                raise ModelError("missing pitch radius: give 'radius' here or the mesh's "
                                 "'normal_module'", path=f"{gp}.radius")
        check_positive(mesh.normal_module, f"{path}.normal_module", "normal module")
        if not 0 < mesh.pressure_angle < math.pi / 2:
            raise ModelError(f"pressure angle must lie between 0 and 90 deg, got "
                             f"{math.degrees(mesh.pressure_angle):g} deg (a plain number is in "
                             f"rad; write e.g. '20 deg')", path=f"{path}.pressure_angle")
        if not -math.pi / 2 < mesh.helix_angle < math.pi / 2:
            raise ModelError(f"helix angle must lie between -90 and 90 deg, got "
                             f"{math.degrees(mesh.helix_angle):g} deg (a plain number is in "
                             f"rad; write e.g. '10 deg')", path=f"{path}.helix_angle")
        _mesh_stiffness(mesh, path)
        check_loss(mesh.loss_factor, f"{path}.loss_factor")
        if mesh.kind == "internal" and mesh.wheel.teeth <= mesh.pinion.teeth:
            raise ModelError(f"an internal mesh needs a ring wheel with more teeth than the "
                             f"pinion ({mesh.wheel.teeth} <= {mesh.pinion.teeth})",
                             path=f"{path}.wheel.teeth")
        _radius_ratio(mesh, path)


def _mesh_stiffness(mesh: GearMesh, path: str) -> None:
    per_width = mesh.stiffness_per_width is not None or mesh.face_width is not None
    if mesh.mesh_stiffness is not None and per_width:
        raise ModelError("give either 'mesh_stiffness' or 'stiffness_per_width' with "
                         "'face_width', not both", path=f"{path}.mesh_stiffness")
    if mesh.mesh_stiffness is None:
        for key in ("stiffness_per_width", "face_width"):
            if getattr(mesh, key) is None:
                raise ModelError(f"missing key '{key}' (or give 'mesh_stiffness' in N/m)",
                                 path=f"{path}.{key}")
    check_positive(mesh.mesh_stiffness, f"{path}.mesh_stiffness", "mesh stiffness")
    check_positive(mesh.stiffness_per_width, f"{path}.stiffness_per_width", "stiffness per width")
    check_positive(mesh.face_width, f"{path}.face_width", "face width")


def _radius_ratio(mesh: GearMesh, path: str) -> None:
    r_p, r_w = gear_radii(mesh)
    teeth_ratio = mesh.pinion.teeth / mesh.wheel.teeth
    if abs(r_p / r_w / teeth_ratio - 1.0) > _RATIO_TOLERANCE:
        raise ModelError(f"pitch radii {r_p * 1e3:g} mm / {r_w * 1e3:g} mm do not match the "
                         f"teeth {mesh.pinion.teeth}/{mesh.wheel.teeth} (ratio "
                         f"{r_p / r_w:.4f} against {teeth_ratio:.4f})", path=f"{path}.wheel.radius")
