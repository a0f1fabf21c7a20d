"""Element coefficients (theory.md sections 2-4), one element at a time and for a whole model.

Each function maps the element's input values to the scalars that fill its matrices. They
use NumPy operations only, so that they also accept complex arguments (complex-step
derivatives of element matrices are exact to round-off). :func:`coefficients` lists every
element's coefficients in the order the layout's triplets refer to them, and
:func:`triplet_values` puts them on the triplets.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..model._geometry import gear_radii, line_of_action_factor, polar_moment
from ..model._types import GearMesh, Material, Model, Section
from ._layout import Structure


def shaft_element(material: Material, section: Section) -> tuple[Any, Any]:
    """Coefficients (k_e, m_e) of one finite element of a section.

    K_e = k_e [[1, -1], [-1, 1]] with k_e = G Jp / l_e [N m/rad];
    M_e = m_e [[2, 1], [1, 2]] with m_e = rho Jp l_e / 6 [kg m^2] (consistent mass),
    l_e = L / n.
    """
    jp = polar_moment(section.outer_diameter, section.inner_diameter)
    element_length = section.length / section.elements
    return (material.shear_modulus * jp / element_length,
            material.density * jp * element_length / 6.0)


def mesh_stiffness(mesh: GearMesh) -> float:
    """Mesh stiffness k_G [N/m] along the line of action: given, or c_gamma * b."""
    if mesh.mesh_stiffness is not None:
        return mesh.mesh_stiffness
    assert mesh.stiffness_per_width is not None and mesh.face_width is not None  # validated
    return mesh.stiffness_per_width * mesh.face_width


def mesh_sign(mesh: GearMesh) -> int:
    """s = +1 for an external mesh, -1 for an internal one (theory.md section 4)."""
    return 1 if mesh.kind == "external" else -1


def teeth_ratio(mesh: GearMesh) -> float:
    """n_w / n_p = -s z_p / z_w: the wheel's speed per pinion speed (theory.md section 4)."""
    return -mesh_sign(mesh) * mesh.pinion.teeth / mesh.wheel.teeth


def mesh_block(mesh: GearMesh) -> np.ndarray:
    """The 2x2 mesh stiffness block K_G over (pinion, wheel) [N m/rad].

    K_G = k_G cos^2(alpha) cos^2(beta) [[r_p^2, s r_p r_w], [s r_p r_w, r_w^2]].
    For a wheel on the ground, only the [0, 0] entry enters the model.
    """
    r_p, r_w = gear_radii(mesh)
    c = mesh_stiffness(mesh) * line_of_action_factor(mesh) ** 2
    s = mesh_sign(mesh)
    return np.array([[c * r_p * r_p, s * c * r_p * r_w], [s * c * r_p * r_w, c * r_w * r_w]])


def mesh_ratio(mesh: GearMesh) -> Any:
    """phi_w / phi_p in a rigid-body motion: -s r_p / r_w (zero tooth deflection)."""
    r_p, r_w = gear_radii(mesh)
    return -mesh_sign(mesh) * r_p / r_w


def coefficients(model: Model, layout: Structure) -> tuple[np.ndarray, np.ndarray]:
    """Element coefficients of K and M, in the order the layout's triplets refer to them.

    Complex inputs give complex coefficients (complex-step derivatives).

    Parameters
    ----------
    model : Model
        The drivetrain whose values fill the coefficients.
    layout : Structure
        Its layout (``System.layout``; any model with the same topology shares it).

    Returns
    -------
    tuple of numpy.ndarray
        (k, m): the K coefficients [N m/rad], per shaft section k_e = G J_p / l_e
        (theory.md section 2), per spring k, per gear mesh c r_p^2, s c r_p r_w, c r_w^2 with
        c = k_G cos^2(alpha) cos^2(beta) (theory.md section 4); the M coefficients
        [kg m^2], per shaft section m_e = rho J_p l_e / 6, per disk J / (the nodes it is
        spread over).

    Examples
    --------
    >>> model = torvib.load("examples/mill-side-drive.yaml")
    >>> k, m = torvib.coefficients(model, torvib.assemble(model).layout)
    >>> len(k), len(m)
    (32, 23)
    >>> f"{k[0]:.4g} N m/rad, {m[0]:.4g} kg m^2"      # input.sections.0: 160 mm, 2 elements
    '5.199e+07 N m/rad, 0.008418 kg m^2'
    """
    k_coef: list = []
    m_coef: list = []
    for shaft in model.shafts.values():
        material = model.materials[shaft.material]
        for section in shaft.sections:
            k_e, m_e = shaft_element(material, section)
            k_coef.append(k_e)
            m_coef.append(m_e)
    for disk in model.disks.values():
        m_coef.append(disk.inertia / (1 if disk.at is None else len(disk.at)))
    for spring in model.springs.values():
        if not spring.rigid:  # a rigid joint is a constraint, not a coefficient
            k_coef.append(spring.stiffness)
    for mesh in model.gear_meshes.values():
        block = mesh_block(mesh)
        k_coef.extend((block[0, 0], block[0, 1], block[1, 1]))
    return np.array(k_coef), np.array(m_coef)


def triplet_values(model: Model, layout: Structure) -> tuple[np.ndarray, np.ndarray]:
    """Values of the K and M triplets of ``layout`` for the values of ``model``: each is its
    element's coefficient (:func:`coefficients`) times the layout's fixed pattern factor."""
    k_coef, m_coef = coefficients(model, layout)
    return (k_coef[layout.k.coefficient] * layout.k.pattern,
            m_coef[layout.m.coefficient] * layout.m.pattern)
