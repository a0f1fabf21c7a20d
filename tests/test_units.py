"""Unit strings at the input boundary (torvib.units)."""

import math

import pytest
from numpy.testing import assert_allclose

from torvib import ModelError
from torvib.model import _units as units


@pytest.mark.parametrize(
    ("text", "kind", "expected"),
    [
        # expected values: the unit definitions (1 mm = 1e-3 m, 1 GPa = 1e9 Pa, ...)
        ("190 mm", units.LENGTH, 0.19),
        ("0.19", units.LENGTH, 0.19),
        (0.19, units.LENGTH, 0.19),
        ("2.5 MN*m/rad", units.TORSIONAL_STIFFNESS, 2.5e6),
        ("2.5 MN*m", units.TORSIONAL_STIFFNESS, 2.5e6),
        ("1 kN*m/deg", units.TORSIONAL_STIFFNESS, 1e3 * 180 / math.pi),
        ("20 N/(mm*um)", units.STIFFNESS_PER_WIDTH, 2e10),
        ("3.8 GN/m", units.LINEAR_STIFFNESS, 3.8e9),
        ("80.8 GPa", units.MODULUS, 80.8e9),
        ("7850 kg/m^3", units.DENSITY, 7850.0),
        ("7.85 g/cm^3", units.DENSITY, 7850.0),
        ("420 kg*m^2", units.INERTIA, 420.0),
        ("20 deg", units.ANGLE, math.radians(20)),
        ("0.5 rad", units.ANGLE, 0.5),
        ("10 %", units.FRACTION, 0.1),
        ("10%", units.FRACTION, 0.1),
        ("50 Hz", units.FREQUENCY, 50.0),
        ("3000 rpm", units.FREQUENCY, 50.0),  # 3000 rev/min = 50 rev/s = 50 Hz
        ("314.159 rad/s", units.FREQUENCY, 314.159 / (2 * math.pi)),
        ("990 rpm", units.SPEED, 990.0),
        ("16.5 rev/s", units.SPEED, 990.0),
        ("990rpm", units.SPEED, 990.0),
        ("103.67255756846316 rad/s", units.SPEED, 990.0),
        (990, units.SPEED, 990.0),  # a plain speed is in rpm, as the schema says
    ],
)
def test_unit_strings(text, kind, expected):
    assert_allclose(units.parse(text, kind, path="x"), expected, rtol=1e-12)


@pytest.mark.parametrize(
    ("value", "kind", "message"),
    [
        ("190 kg", units.LENGTH, "is not a length"),
        ("80 GPa", units.DENSITY, "is not a density"),
        ("190 mmm", units.LENGTH, "cannot read"),
        ("16.5 Hz", units.SPEED, "ambiguous"),
        ("20 N/m", units.TORSIONAL_STIFFNESS, "is not a torsional stiffness"),
        (True, units.LENGTH, "expected a length"),
        ([1, 2], units.LENGTH, "expected a length"),
        (float("nan"), units.LENGTH, "finite"),
        ("", units.LENGTH, "cannot read"),
    ],
)
def test_bad_unit_strings(value, kind, message):
    with pytest.raises(ModelError, match=message) as info:
        units.parse(value, kind, path="shafts.input.sections.0.length")
    assert info.value.path == "shafts.input.sections.0.length"
