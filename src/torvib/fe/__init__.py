"""The finite-element model: element coefficients, layout, assembly of M and K, kinematics."""

from ._assembly import Element, System, Triplets, assemble, coefficients
from ._kinematics import Kinematics, kinematics
from ._layout import Pattern, Structure

__all__ = [
    "Element",
    "Kinematics",
    "Pattern",
    "Structure",
    "System",
    "Triplets",
    "assemble",
    "coefficients",
    "kinematics",
]
