"""Type stub of :mod:`torvib.fe`: the names its ``__init__.py`` loads on first use
(lazy_loader.attach_stub reads the imports below; type checkers read them all)."""

from ._assembly import Element, System, Triplets, assemble
from ._damping import (
    DampingMatrices,
    TorqueRows,
    damping_coefficients,
    damping_matrices,
    torque_rows,
)
from ._elements import coefficients
from ._kinematics import Kinematics, kinematics
from ._layout import Structure
from ._patterns import Pattern
from ._static import StaticTorques, static_torques

__all__ = [
    "DampingMatrices",
    "Element",
    "Kinematics",
    "Pattern",
    "StaticTorques",
    "Structure",
    "System",
    "TorqueRows",
    "Triplets",
    "assemble",
    "coefficients",
    "damping_coefficients",
    "damping_matrices",
    "kinematics",
    "static_torques",
    "torque_rows",
]
