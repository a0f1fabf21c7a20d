"""Logarithmic derivatives of the element coefficients by one design parameter.

A parameter path (``shafts.input.sections.2.outer_diameter``) is read once, by
:func:`parameter_site`, into the element it names and its field. Each kind of element then
has its closed form (the elements of theory.md sections 2-4): a shaft section's
k_e = G Jp n / L and m_e = rho Jp L / (6 n), a material's G and rho (every section made of
it), a disk's inertia, a spring's stiffness, and a gear mesh, whose entries s_ab c r_a r_b
hold the pitch radii to different powers (so a mesh parameter is differentiated entry by
entry: :func:`mesh_log_derivatives`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model._parameters import Parameter
from ..model._refs import ElementRef
from ..model._types import Model, Section


@dataclass(frozen=True)
class ParameterSite:
    """What a parameter path points at.

    Attributes
    ----------
    group : str
        ``materials``, ``shafts``, ``disks``, ``springs`` or ``gear_meshes``.
    name : str
        The key of the material, shaft, disk, spring or mesh.
    section : int or None
        The section's index along the shaft, for a shaft parameter.
    field : str
        What is varied: ``outer_diameter``, ``shear_modulus``, ``pinion.radius``, ...
    """

    group: str
    name: str
    section: int | None
    field: str

    @property
    def element(self) -> ElementRef:
        """The FE element the parameter belongs to (not for a material)."""
        return ElementRef(self.name, self.section)


def parameter_site(path: str) -> ParameterSite:
    """The site of a full parameter path.

    ``shafts.input.sections.2.outer_diameter`` -> ('shafts', 'input', 2, 'outer_diameter');
    ``gear_meshes.stage_1.pinion.radius`` -> ('gear_meshes', 'stage_1', None,
    'pinion.radius').
    """
    group, _, rest = path.partition(".")
    if group == "shafts":
        element, _, field = rest.rpartition(".")
        ref = ElementRef.parse(element)
        return ParameterSite(group, ref.name, ref.section, field)
    name, _, field = rest.partition(".")
    return ParameterSite(group, name, None, field)


def section_log_derivatives(section: Section, field: str) -> tuple[float, float]:
    """(d ln k_e/dp, d ln m_e/dp) of a shaft section by its length or a diameter."""
    if field == "length":
        # k_e = G Jp n / L, m_e = rho Jp L / (6 n)
        return -1.0 / section.length, 1.0 / section.length
    big, small = section.outer_diameter, section.inner_diameter
    # d ln Jp / dD = 4 D^3 / (D^4 - d^4), d ln Jp / dd = -4 d^3 / (D^4 - d^4)
    g = (4.0 * big**3 if field == "outer_diameter" else -4.0 * small**3) / (big**4 - small**4)
    return g, g


def material_terms(model: Model, material: str, field: str,
                   value: float) -> list[tuple[str, float, float]]:
    """(section, d ln k_e/dp, d ln m_e/dp) of every section made of ``material``."""
    g_k, g_m = (1.0 / value, 0.0) if field == "shear_modulus" else (0.0, 1.0 / value)
    return [(ElementRef(name, i).label, g_k, g_m)
            for name, shaft in model.shafts.items() if shaft.material == material
            for i in range(len(shaft.sections))]


def element_terms(model: Model, parameter: Parameter) -> list[tuple[str, float, float]]:
    """(element name, d ln k_e/dp, d ln m_e/dp) of a parameter not of a gear mesh."""
    site = parameter_site(parameter.path)
    if site.group == "materials":
        return material_terms(model, site.name, site.field, parameter.value)
    if site.group == "shafts":
        assert site.section is not None  # a shaft parameter is a section's
        section = model.shafts[site.name].sections[site.section]
        return [(site.element.label, *section_log_derivatives(section, site.field))]
    if site.group == "disks":
        return [(site.name, 0.0, 1.0 / parameter.value)]
    return [(site.name, 1.0 / parameter.value, 0.0)]  # springs


_MESH_FORMS = ("helix_angle", "pressure_angle", "pinion.radius", "wheel.radius",
               "normal_module")
"""Mesh fields with a formula of their own; the others (mesh_stiffness, stiffness_per_width,
face_width) enter k_G = c_gamma b linearly."""


def mesh_fields(meshes: tuple[tuple[int, str, str], ...]) -> dict:
    """Which formula of :func:`mesh_log_derivatives` each mesh parameter takes (``meshes``:
    (parameter, mesh, field)), as index and mask arrays."""
    field = np.array([f for _, _, f in meshes], dtype=str)
    return {"param": np.array([j for j, _, _ in meshes], dtype=np.intp),
            "names": tuple(name for _, name, _ in meshes),
            "angle": (field == "helix_angle") | (field == "pressure_angle"),
            "helix": field == "helix_angle",
            "pinion": field == "pinion.radius", "wheel": field == "wheel.radius",
            "module": field == "normal_module",
            "linear": ~np.isin(field, list(_MESH_FORMS))}


def mesh_log_derivatives(model: Model, fields: dict,
                         values: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(d ln c, [d ln r_p, d ln r_w]) of every mesh parameter of ``fields``
    (:func:`mesh_fields`), c = k_G cos^2(alpha) cos^2(beta) (theory.md section 4).

    ``values`` holds the parameter values, indexed by ``fields["param"]``.
    """
    n = len(fields["param"])
    d_c, d_r = np.zeros(n), np.zeros((n, 2))
    if not n:
        return d_c, d_r
    value = values[fields["param"]]
    gears = [model.gear_meshes[name] for name in fields["names"]]
    # a pitch radius follows the module (r = m_n z / (2 cos beta)) where no radius is given
    module = np.array([[m.pinion.radius is None, m.wheel.radius is None] for m in gears])
    angle, linear = fields["angle"], fields["linear"]
    # d ln cos^2 = -2 tan; k_G = c_gamma b is linear in each of its factors
    tan = np.tan(value[angle])
    d_c[angle] = -2.0 * tan
    d_c[linear] = 1.0 / value[linear]
    for role, column in (("pinion", 0), ("wheel", 1)):
        d_r[fields[role], column] = 1.0 / value[fields[role]]
        on_module = fields["module"] & module[:, column]
        d_r[on_module, column] = 1.0 / value[on_module]
        # d ln r / d beta = tan(beta) where the radius follows the module
        d_r[fields["helix"] & module[:, column], column] = np.tan(
            value[fields["helix"] & module[:, column]])
    return d_c, d_r
