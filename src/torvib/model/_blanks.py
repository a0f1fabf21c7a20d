"""Gear blanks: gears whose inertia follows from their geometry (``inertia: auto``).

A blank is a solid disk of the mesh's face width b and the gear's pitch radius r, in its
material's density rho, times a rim factor (1 for a solid blank, less for a rim and web):

    J = rim pi rho b r^4 / 2

It enters the model as a disk at the gear's node (named ``MESH_pinion`` / ``MESH_wheel``), and
its inertia is recomputed whenever the module, face width, helix angle, radius or density
changes, so that sensitivities and tuning see the inertia move with the gear.
"""

from __future__ import annotations

import dataclasses
import math

from ..errors import ModelError
from ._geometry import gear_radii
from ._types import Disk, Model


def _material(model: Model, gear, path: str) -> str:
    if gear.material is not None:
        if gear.material not in model.materials:
            raise ModelError(f"unknown material '{gear.material}' (materials: "
                             f"{', '.join(model.materials) or 'none defined'})",
                             path=f"{path}.material")
        return gear.material
    if len(model.materials) != 1:
        raise ModelError("'inertia: auto' needs the blank's density: give the gear a "
                         "'material'", path=f"{path}.material")
    return next(iter(model.materials))


def blank_inertia(model: Model, mesh_name: str, role: str) -> float:
    """J = rim pi rho b r^4 / 2 [kg m^2] of a mesh's gear."""
    mesh = model.gear_meshes[mesh_name]
    gear = getattr(mesh, role)
    path = f"gear_meshes.{mesh_name}.{role}"
    if mesh.face_width is None:
        raise ModelError("'inertia: auto' needs the mesh's 'face_width' (with "
                         "'stiffness_per_width')", path=f"{path}.inertia")
    radius = gear_radii(mesh)[0 if role == "pinion" else 1]
    rho = model.materials[_material(model, gear, path)].density
    return gear.rim * math.pi * rho * mesh.face_width * radius**4 / 2.0


def with_blanks(model: Model) -> Model:
    """The model with a disk for every ``inertia: auto`` gear (done once, on loading)."""
    blanks = {}
    disks = dict(model.disks)
    for name, mesh in model.gear_meshes.items():
        for role in ("pinion", "wheel"):
            gear = getattr(mesh, role)
            if gear.rim is None:
                continue
            disk = f"{name}_{role}"
            if disk in disks or disk in model.shafts or disk in model.springs:
                raise ModelError(f"the blank of this gear is the disk '{disk}', a name already "
                                 f"in use", path=f"gear_meshes.{name}.{role}.inertia")
            blanks[disk] = (name, role)
            disks[disk] = Disk(inertia=blank_inertia(model, name, role), at=(gear.at,))
    if not blanks:
        return model
    return dataclasses.replace(model, disks=disks, gear_blanks=blanks)


def update_blanks(model: Model) -> Model:
    """The blanks' inertias recomputed from the model's current geometry."""
    disks = dict(model.disks)
    for disk, (mesh, role) in model.gear_blanks.items():
        disks[disk] = dataclasses.replace(disks[disk], inertia=blank_inertia(model, mesh, role))
    return dataclasses.replace(model, disks=disks)


def log_derivatives(model: Model, path: str, value: float) -> list[tuple[str, float]]:
    """(blank disk, d ln J / dp) of every blank that parameter ``path`` moves."""
    out = []
    group, _, rest = path.partition(".")
    for disk, (mesh_name, role) in model.gear_blanks.items():
        mesh = model.gear_meshes[mesh_name]
        gear = getattr(mesh, role)
        from_module = gear.radius is None
        g = 0.0
        if group == "materials":
            material, _, field = rest.partition(".")
            if field == "density" and _material(model, gear, "") == material:
                g = 1.0 / value
        elif group == "gear_meshes" and rest.partition(".")[0] == mesh_name:
            field = rest.partition(".")[2]
            if field == "face_width":
                g = 1.0 / value
            elif field == "normal_module" and from_module:
                g = 4.0 / value  # r = m_n z / (2 cos beta)
            elif field == "helix_angle" and from_module:
                g = 4.0 * math.tan(value)  # d ln r / d beta = tan beta
            elif field == f"{role}.radius":
                g = 4.0 / value
        if g:
            out.append((disk, g))
    return out
