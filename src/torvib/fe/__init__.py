"""The finite-element model: element coefficients, layout, assembly of M and K, kinematics."""

from ._assembly import Element, System, assemble, coefficients
from ._kinematics import Kinematics, kinematics

__all__ = ["Element", "Kinematics", "System", "assemble", "coefficients", "kinematics"]
