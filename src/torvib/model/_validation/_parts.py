"""Checks of the values of the train's parts: materials, shaft sections, disks, springs and
dampers."""

from __future__ import annotations

from ...errors import ModelError
from .._reading._limits import short
from .._types import Model
from ._values import check_loss, check_positive

MAX_STRESS_CONCENTRATION = 20.0
"""Largest stress concentration factor read. Shoulders, keyways and shrink fits in torsion
give 1.2 to 5 (Peterson); beyond 20 a value is a slip, and it would scale the stress past any
limit (an SCF of 1e300 gave stresses of 1e300 MPa)."""


def check_shafts(model: Model) -> None:
    """Materials (modulus, density, damping, stress limit) and shaft sections (lengths,
    diameters, stress concentration)."""
    for m_name, material in model.materials.items():
        check_positive(material.shear_modulus, f"materials.{m_name}.shear_modulus", "shear modulus")
        check_positive(material.density, f"materials.{m_name}.density", "density")
        check_loss(material.loss_factor, f"materials.{m_name}.loss_factor")
        check_positive(material.allowable_shear_stress,
                       f"materials.{m_name}.allowable_shear_stress", "allowable shear stress")
    for name, shaft in model.shafts.items():
        for i, s in enumerate(shaft.sections):
            sp = f"shafts.{name}.sections.{i}"
            check_positive(s.length, f"{sp}.length", "length")
            check_positive(s.outer_diameter, f"{sp}.outer_diameter", "outer diameter")
            check_positive(s.inner_diameter, f"{sp}.inner_diameter", "inner diameter",
                           allow_zero=True)
            if s.inner_diameter >= s.outer_diameter:
                raise ModelError(
                    f"inner diameter {s.inner_diameter * 1e3:g} mm must be smaller than the "
                    f"outer diameter {s.outer_diameter * 1e3:g} mm", path=f"{sp}.inner_diameter")
            check_positive(s.stress_concentration, f"{sp}.stress_concentration",
                           "stress concentration factor")
            if not 1 <= s.stress_concentration <= MAX_STRESS_CONCENTRATION:
                raise ModelError(f"a stress concentration factor lies in 1.."
                                 f"{MAX_STRESS_CONCENTRATION:g}, got "
                                 f"{s.stress_concentration:g}", path=f"{sp}.stress_concentration")


def check_discrete(model: Model) -> None:
    """Disks (inertia, damping), springs (stiffness or rigid, damping, rating), dampers."""
    for name, disk in model.disks.items():
        check_positive(disk.inertia, f"disks.{name}.inertia", "inertia (a node with no inertia "
                       "makes the mass matrix singular)")
        check_positive(disk.damping, f"disks.{name}.damping", "damping", allow_zero=True)
    for name, spring in model.springs.items():
        path = f"springs.{name}"
        if not isinstance(spring.rigid, bool):
            raise ModelError(f"rigid must be true or false, got {short(spring.rigid)}",
                             path=f"{path}.rigid")
        if spring.rigid:
            if spring.stiffness is not None or spring.damping or spring.loss_factor \
                    or spring.relative_damping or spring.rated_vibratory_torque is not None:
                raise ModelError("a rigid joint has no stiffness and no damping", path=path)
            continue
        if spring.stiffness is None:
            raise ModelError("missing stiffness (or rigid=True)", path=path)
        check_positive(spring.stiffness, f"{path}.stiffness", "stiffness")
        if spring.loss_factor is not None and spring.relative_damping is not None:
            raise ModelError("give either 'loss_factor' (eta) or 'relative_damping' (psi = "
                             "2 pi eta), not both", path=f"{path}.relative_damping")
        check_loss(spring.loss_factor, f"{path}.loss_factor")
        check_loss(spring.relative_damping, f"{path}.relative_damping", relative=True)
        check_positive(spring.damping, f"{path}.damping", "damping", allow_zero=True)
        check_positive(spring.rated_vibratory_torque, f"{path}.rated_vibratory_torque",
                       "rated vibratory torque")
    for name, damper in model.dampers.items():
        check_positive(damper.coefficient, f"dampers.{name}.coefficient", "damping coefficient")
