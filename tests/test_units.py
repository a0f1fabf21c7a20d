"""Unit strings at the input boundary (torvib.units)."""

import math

import pytest
from numpy.testing import assert_allclose

from torvib import ModelError
from torvib.model import _units as units
from torvib.model._units import _parse as parse_module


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


KINDS_BY_NAME = {k.name: k for k in vars(units).values() if isinstance(k, units.Kind)}


@pytest.mark.parametrize("kind_name", sorted(units.COMMON_UNITS))
def test_common_units_read_without_pint_exactly_as_pint_reads_them(kind_name):
    """The table of common spellings (read without importing pint) against pint itself:
    the same float, to the bit, for magnitudes of every shape."""
    kind = KINDS_BY_NAME[kind_name]
    for unit, factor in units.COMMON_UNITS[kind_name].items():
        one = units.registry().Quantity(1.0, unit)
        assert one.check(kind.dimensionality or "[]"), unit
        for magnitude in ("1", "190", "80.8", "2.5", "0.19", "7850", "1e-3", "12345.678",
                          "-3.25", ".5", "6.02e+23"):
            for text in (f"{magnitude} {unit}", f" {magnitude}{unit} ", f"{magnitude}  {unit}"):
                fast = units.parse(text, kind, path="x")
                number, unit_text = parse_module._strict_split(text, kind, "x")
                assert fast == parse_module._parse_with_pint(text, number, unit_text, kind,
                                                      path="x"), (text, factor)


def test_common_units_need_no_pint():
    import subprocess
    import sys

    code = ("import sys\nfrom torvib.model import _units as u\n"
            "u.parse('190 mm', u.LENGTH, path='x'); u.parse('2.5 MN*m/rad', "
            "u.TORSIONAL_STIFFNESS, path='x'); u.parse('990 rpm', u.SPEED, path='x')\n"
            "print('pint' in sys.modules)")
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                          check=True)
    assert done.stdout.strip() == "False"


def test_unlisted_spellings_and_bad_strings_still_go_to_pint():
    # pint's answers: 1 inch = 25.4 mm exactly; a unit of the wrong dimension is refused
    assert units.parse("2 inch", units.LENGTH, path="x") == pytest.approx(0.0508, rel=1e-15)
    with pytest.raises(ModelError, match="is not a length"):
        units.parse("190 kg", units.LENGTH, path="x")
    with pytest.raises(ModelError, match="not a speed|ambiguous"):
        units.parse("50 Hz", units.SPEED, path="x")
    with pytest.raises(ModelError, match="finite"):
        units.parse("1e308 GPa", units.MODULUS, path="x")
