"""Round-trip model files (issue 12, item 4): the tuned file is the original with only the
tuned values replaced, in the file's own units."""

from __future__ import annotations

import difflib
import math

import pytest

import torvib
from torvib.cli import main
from torvib.model import _units as units
from torvib.model._writer import format_value, model_text

from .conftest import EXAMPLES, MILL

COMMENTED = """\
# A model full of comments, anchors, aliases and merge keys.
name: round trip   # trailing comment
materials:
  steel: &steel {shear_modulus: 80.8 GPa, density: 7850 kg/m^3}  # flow mapping
shafts:
  a: &shaft   # anchored shaft
    material: steel
    sections:
      # a comment inside a sequence
      - {length: 300 mm, outer_diameter: "120 mm", elements: 3}
      - length: 0.4        # plain SI number
        outer_diameter: 150 mm
        elements: 4
  b: *shaft   # alias: the same shaft again
disks:
  motor: {inertia: 40 kg*m^2}
  hub_a: {at: a.0, inertia: 2 kg*m^2}
  hub_b: {at: b.0, inertia: 2 kg*m^2}
springs:
  ca: {between: [motor, a.0], stiffness: 1 MN*m/rad}
  cb: {between: [motor, b.0], stiffness: 1 MN*m/rad}
gear_meshes:
  m1: &mesh
    pinion: {at: a.7, teeth: 20}
    wheel: {ground: true, teeth: 80}
    normal_module: 8 mm
    face_width: 'not tuned' # placeholder replaced below
    stiffness_per_width: 20 N/(mm*um)
  m2:
    <<: *mesh          # merge key
    pinion: {at: b.7, teeth: 20}
operation: {driver: motor, speed: 1000 rpm}
""".replace("'not tuned' # placeholder replaced below", "200 mm   # face width")


def _diff(old: str, new: str) -> list[str]:
    return [line for line in difflib.unified_diff(old.splitlines(), new.splitlines(),
                                                  lineterm="", n=0)
            if line[:1] in "+-" and not line.startswith(("+++", "---"))]


def test_yaml_round_trip_changes_exactly_the_tuned_values(tmp_path):
    path = tmp_path / "m.yaml"
    path.write_text(COMMENTED)
    torvib.load(path)
    values = {"gear_meshes.m1.face_width": 0.2637431,  # -> 6 significant digits, in mm
              "shafts.a.sections.0.outer_diameter": 0.125,  # quoted: stays quoted
              "shafts.b.sections.0.outer_diameter": 0.125,  # its alias twin, alike
              "materials.steel.density": 7900.0}
    text = model_text(path, values, suffix=".yaml", header="tuned")
    assert _diff(COMMENTED, text) == [
        "+# tuned",
        "-  steel: &steel {shear_modulus: 80.8 GPa, density: 7850 kg/m^3}  # flow mapping",
        "+  steel: &steel {shear_modulus: 80.8 GPa, density: 7900 kg/m^3}  # flow mapping",
        '-      - {length: 300 mm, outer_diameter: "120 mm", elements: 3}',
        '+      - {length: 300 mm, outer_diameter: "125 mm", elements: 3}',
        "-    face_width: 200 mm   # face width",
        "+    face_width: 263.743 mm   # face width",
        # m2 merges m1: it keeps its face width, now as a key of its own
        "+    face_width: 200 mm",
    ]
    tuned = tmp_path / "t.yaml"
    tuned.write_text(text)
    model = torvib.load(tuned)
    assert model.gear_meshes["m1"].face_width == pytest.approx(0.263743, rel=1e-12)
    assert model.gear_meshes["m2"].face_width == pytest.approx(0.2, rel=1e-12)
    assert model.materials["steel"].density == 7900.0


def test_yaml_round_trip_keeps_an_alias_when_both_twins_get_the_value(tmp_path):
    path = tmp_path / "m.yaml"
    path.write_text(COMMENTED)
    values = {"shafts.a.sections.1.length": 0.45, "shafts.b.sections.1.length": 0.45}
    diff = _diff(COMMENTED, model_text(path, values, suffix=".yaml"))
    assert diff == ["-      - length: 0.4        # plain SI number",
                    "+      - length: 0.45        # plain SI number"]


def test_yaml_alias_is_expanded_only_where_twins_differ(tmp_path):
    path = tmp_path / "m.yaml"
    path.write_text(COMMENTED)
    text = model_text(path, {"shafts.a.sections.1.length": 0.45}, suffix=".yaml")
    tuned = tmp_path / "t.yaml"
    tuned.write_text(text)
    model = torvib.load(tuned)
    assert model.shafts["a"].sections[1].length == 0.45
    assert model.shafts["b"].sections[1].length == 0.4  # the twin keeps its value
    assert "# a comment inside a sequence" in text and "<<: *mesh" in text
    # the alias alone is written out (its anchored block copied); nothing else changes
    block = COMMENTED.split("  a: &shaft   # anchored shaft\n")[1].split("  b: *shaft")[0]
    expected = COMMENTED.replace("  b: *shaft   # alias: the same shaft again\n",
                                 "  b:   # alias: the same shaft again\n" + block)
    expected = expected.replace("      - length: 0.4        # plain SI number",
                                "      - length: 0.45        # plain SI number", 1)
    assert text == expected


def test_mill_round_trip_keeps_everything_else(tmp_path):
    original = MILL.read_text()
    text = model_text(MILL, {"gear_meshes.stage_1.face_width": 0.2637431,
                             "gear_meshes.stage_2a.face_width": 0.31,
                             "gear_meshes.stage_2b.face_width": 0.31}, suffix=".yaml")
    assert _diff(original, text) == ["-    face_width: 190 mm", "+    face_width: 263.743 mm",
                                     "-    face_width: 300 mm", "+    face_width: 310 mm"]


def test_toml_round_trip_changes_exactly_the_tuned_values():
    path = EXAMPLES / "compressor-train.toml"
    original = path.read_text()
    text = model_text(path, {"gear_meshes.speed_increaser.face_width": 0.1755,
                             "disks.motor.inertia": 101.25}, suffix=".toml", header="tuned")
    assert _diff(original, text) == [
        "+# tuned",
        '-motor = { inertia = "95 kg*m^2" }', '+motor = { inertia = "101.25 kg*m^2" }',
        '-face_width = "160 mm"', '+face_width = "175.5 mm"']


@pytest.mark.parametrize(
    ("value", "kind", "written", "step", "expected"),
    [
        (0.2637431589, units.LENGTH, "190 mm", None, "263.743 mm"),
        (0.265, units.LENGTH, "190 mm", 0.005, "265 mm"),
        (0.2655, units.LENGTH, "190 mm", 0.0005, "265.5 mm"),
        (2.63743e10, units.STIFFNESS_PER_WIDTH, "20 N/(mm*um)", None, "26.3743 N/(mm*um)"),
        (0.263743, units.LENGTH, 0.19, None, "0.263743"),
        (1.0e6, units.TORSIONAL_STIFFNESS, 5e5, None, "1.0e+06"),
        # deg is not a power of ten of rad: more digits where 6 would not give the value back
        (math.radians(20.5), units.ANGLE, "20 deg", None, "20.5 deg"),
    ],
)
def test_values_in_the_files_unit(value, kind, written, step, expected):
    assert format_value(value, kind, written, step)[0] == expected


TWO = """\
# two inertias on a coupling
name: two
disks: {a: {inertia: 2 kg*m^2}, b: {inertia: 3 kg*m^2}}
springs:
  k: {between: [a, b], stiffness: 522 kN*m/rad}   # mode 2 at 105 Hz
operation: {driver: a, speed: 60 rpm}
resonance: {frequencies: {exc: 100 Hz}}
"""


def test_cli_tuned_file_header_states_the_changes_in_the_files_units(tmp_path, capsys):
    source = tmp_path / "two.yaml"
    source.write_text(TWO)
    target = tmp_path / "tuned.yaml"
    code = main(["tune", str(source), "--quiet", "--vary",
                 "k.stiffness=300kN*m/rad:900kN*m/rad:5kN*m/rad", "-o", str(target)])
    assert code == 0
    text = target.read_text()
    header = [line for line in text.splitlines() if line.startswith("#")][:2]
    assert header[1].startswith("#   springs.k.stiffness: 522 kN*m/rad -> ")
    tuned = header[1].rsplit("-> ", 1)[1]
    assert tuned.endswith(" kN*m/rad") and float(tuned.split()[0]) % 5 == 0  # on the step
    body = text[text.index("# two inertias"):]
    assert _diff(TWO, body) == [
        "-  k: {between: [a, b], stiffness: 522 kN*m/rad}   # mode 2 at 105 Hz",
        f"+  k: {{between: [a, b], stiffness: {tuned}}}   # mode 2 at 105 Hz"]
