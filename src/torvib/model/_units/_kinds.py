"""The physical kinds of value a model file holds, each with its SI unit and an example.

A :class:`Kind` names what a value must be (a length, a torsional stiffness...): its pint
dimensionality, the SI unit torvib keeps it in (rpm for a speed), how a message shows an
example, and the unit engineers read it in.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Kind:
    """A physical kind of value: its pint dimensionality and how to read it."""

    name: str
    dimensionality: str
    si_unit: str
    example: str
    display: str = ""


LENGTH = Kind("length", "[length]", "m", "190 mm", display="mm")
# a length too, but a small one: the hard bounds of lengths (from 1 um) would refuse it
TRANSMISSION_ERROR = Kind("transmission error", "[length]", "m", "4 um", display="um")
MODULUS = Kind("shear modulus", "[mass] / [length] / [time] ** 2", "Pa", "80.8 GPa", display="GPa")
DENSITY = Kind("density", "[mass] / [length] ** 3", "kg/m^3", "7850 kg/m^3", display="kg/m^3")
INERTIA = Kind("moment of inertia", "[mass] * [length] ** 2", "kg*m^2", "420 kg*m^2")
TORSIONAL_STIFFNESS = Kind(
    "torsional stiffness", "[mass] * [length] ** 2 / [time] ** 2", "N*m/rad", "2.5 MN*m/rad"
, display="MN*m/rad")
LINEAR_STIFFNESS = Kind("mesh stiffness", "[mass] / [time] ** 2", "N/m", "3.8 GN/m", display="GN/m")
STIFFNESS_PER_WIDTH = Kind(
    "stiffness per face width", "[mass] / [length] / [time] ** 2", "N/m^2", "20 N/(mm*um)"
, display="N/(mm*um)")
ANGLE = Kind("angle", "", "rad", "20 deg", display="deg")
FRACTION = Kind("fraction", "", "1", "10 %")
FREQUENCY = Kind("frequency", "1 / [time]", "Hz", "50 Hz")
SPEED = Kind("speed", "1 / [time]", "rpm", "990 rpm")
RATE = Kind("rate", "1 / [time]", "1/s", "0.5 1/s")
TIME = Kind("time", "[time]", "s", "2e-5 s")
DAMPING = Kind("torsional damping coefficient", "[mass] * [length] ** 2 / [time]",
               "N*m*s/rad", "3 kN*m*s/rad", display="kN*m*s/rad")
TORQUE = Kind("torque", "[mass] * [length] ** 2 / [time] ** 2", "N*m", "20 kN*m",
              display="kN*m")
STRESS = Kind("stress", "[mass] / [length] / [time] ** 2", "Pa", "30 MPa", display="MPa")
POWER = Kind("power", "[mass] * [length] ** 2 / [time] ** 3", "W", "6 MW", display="kW")
