"""Every kind of bad input gets one clear ModelError naming file, key path and line."""

import subprocess
import sys

import pytest

import torvib
from torvib import ModelError

from .conftest import EXAMPLES, MILL

EXAMPLE = MILL.read_text()


def mutated(tmp_path, old: str, new: str, name: str = "model.yaml"):
    assert EXAMPLE.count(old) == 1, f"test setup: {old!r} must occur once in the example"
    path = tmp_path / name
    path.write_text(EXAMPLE.replace(old, new))
    return path


def line_of(path, fragment: str) -> int:
    return next(i for i, line in enumerate(path.read_text().splitlines(), 1) if fragment in line)


CASES = [
    # (id, old text, new text, expected key path, message fragment, line holding this text)
    ("unknown key", "{length: 200 mm, outer_diameter: 160 mm, elements: 2}",
     "{length: 200 mm, outer_diameter: 160 mm, elements: 2, colour: red}",
     "shafts.input.sections.0.colour", "unknown key 'colour'", "colour: red"),
    ("missing key", "motor: {inertia: 420 kg*m^2}", "motor: {at_: 1}",
     "disks.motor.at_", "unknown key 'at_'", "motor: {at_"),
    ("missing required", "  stage_1:\n    pinion: {at: input.pinion, teeth: 27}\n",
     "  stage_1:\n", "gear_meshes.stage_1.pinion", "missing key 'pinion'", None),
    ("wrong unit", "outer_diameter: 190 mm", "outer_diameter: 190 kg",
     "shafts.input.sections.1.outer_diameter", "is not a length", "190 kg"),
    ("bad unit", "outer_diameter: 190 mm", "outer_diameter: 190 mmm",
     "shafts.input.sections.1.outer_diameter", "cannot read", "190 mmm"),
    ("negative length", "length: 550 mm", "length: -550 mm",
     "shafts.input.sections.1.length", "must be positive", "-550 mm"),
    ("zero elements", "outer_diameter: 190 mm, elements: 4", "outer_diameter: 190 mm, elements: 0",
     "shafts.input.sections.1.elements", "1 or more", "elements: 0"),
    ("fractional elements", "outer_diameter: 190 mm, elements: 4",
     "outer_diameter: 190 mm, elements: 2.5", "shafts.input.sections.1.elements",
     "whole number", "elements: 2.5"),
    ("inner not below outer", "outer_diameter: 190 mm,", "outer_diameter: 190 mm, "
     "inner_diameter: 190 mm,", "shafts.input.sections.1.inner_diameter",
     "must be smaller than the outer diameter", "inner_diameter: 190 mm"),
    ("no such node", "at: [input.13, input.14]", "at: [input.13, input.15]",
     "disks.aux_coupling.at.1", "node 15 does not exist on shaft 'input' (nodes 0..14)",
     "input.15"),
    ("no such station", "pinion_3: {at: intermediate.pinion",
     "pinion_3: {at: intermediate.pinon",
     "disks.pinion_3.at", "no station 'pinon'", "intermediate.pinon"),
    ("no such rigid body", "between: [motor, coupling_motor_half]",
     "between: [motr, coupling_motor_half]", "springs.motor_shaft.between.0",
     "'motr' is no node", "motr"),
    ("station out of range", "stations: {wheel: 3, pinion: 9}",
     "stations: {wheel: 3, pinion: 19}", "shafts.intermediate.stations.pinion",
     "station node 19 does not exist", "pinion: 19"),
    ("no inertia", "pinion_3: {at: intermediate.pinion, inertia: 6.5 kg*m^2}",
     "pinion_3: {at: intermediate.pinion, inertia: 0 kg*m^2}", "disks.pinion_3.inertia",
     "mass matrix singular", "inertia: 0 kg"),
    ("duplicate key", "  pinion_b: {inertia: 28 kg*m^2}",
     "  pinion_b: {inertia: 28 kg*m^2}\n  pinion_a: {inertia: 28 kg*m^2}", None,
     "duplicate key 'pinion_a' (first on line 43)", None),
    ("duplicate name across groups", "  pencoflex: {between", "  motor: {between",
     "springs.motor", "duplicate name 'motor'", "  motor: {between"),
    ("mesh at one node", "wheel: {at: intermediate.wheel, teeth: 83}",
     "wheel: {at: input.pinion, teeth: 83}", "gear_meshes.stage_1.wheel.at",
     "same node 'input.8'", "wheel: {at: input.pinion"),
    ("unknown material", "  intermediate:\n    material: steel",
     "  intermediate:\n    material: stel", "shafts.intermediate.material",
     "unknown material 'stel'", "material: stel"),
    ("both stiffness forms", "    face_width: 190 mm\n",
     "    face_width: 190 mm\n    mesh_stiffness: 3.8 GN/m\n",
     "gear_meshes.stage_1.mesh_stiffness", "not both", "mesh_stiffness: 3.8"),
    ("missing face width", "    face_width: 190 mm\n", "", "gear_meshes.stage_1.face_width",
     "missing key 'face_width'", None),
    ("angle without unit", "pressure_angle: 20 deg\n    helix_angle: 10 deg",
     "pressure_angle: 20\n    helix_angle: 10 deg", "gear_meshes.stage_1.pressure_angle",
     "write e.g. '20 deg'", "pressure_angle: 20\n"),
    ("margin as plain percent", "separation_margin: 10 %", "separation_margin: 10",
     "resonance.separation_margin", "a plain number is a fraction", "separation_margin: 10"),
    ("speed in Hz", "speed: 990 rpm", "speed: 16.5 Hz", "operation.speed", "ambiguous",
     "16.5 Hz"),
    ("driver missing", "driver: motor", "driver: motorr", "operation.driver",
     "'motorr' is no node", "motorr"),
    ("unknown top-level key", "operation:\n", "operations:\n", "operations",
     "unknown key 'operations'", "operations:"),
    ("radii against teeth", "    pinion: {at: input.pinion, teeth: 27}",
     "    pinion: {at: input.pinion, teeth: 27, radius: 200 mm}",
     "gear_meshes.stage_1.wheel.radius", "do not match the teeth", None),
    # issue 20: an integer beyond 1.8e308 raised OverflowError (a traceback) in float()
    ("order beyond any float", "motor_2f: {at: motor, torque: 290 N*m, frequency: 100 Hz}",
     "motor_2f: {at: motor, torque: 290 N*m, order: 1" + "0" * 400 + "}",
     "loads.motor_2f.order", "beyond the range torvib reads", "motor_2f:"),
    # a load's order is bounded as every order (resonance.orders): 1e-3 .. 1e3
    ("order out of range", "motor_2f: {at: motor, torque: 290 N*m, frequency: 100 Hz}",
     "motor_2f: {at: motor, torque: 290 N*m, order: 5000}",
     "loads.motor_2f.order", "too large to be physical", "motor_2f:"),
    # issue 20: 1e9 Hz integrated every mode of the mill (17 kHz) and ran past 30 s
    ("modes up to 1e9 Hz", "  output_step: 1 ms\n", "  output_step: 1 ms\n  modes_up_to: 1e9 Hz\n",
     "transient.modes_up_to", "at most 10000 Hz", "modes_up_to"),
]


@pytest.mark.parametrize(("old", "new", "path", "message", "line_text"),
                         [c[1:] for c in CASES], ids=[c[0] for c in CASES])
def test_bad_model_file(tmp_path, old, new, path, message, line_text):
    file = mutated(tmp_path, old, new)
    with pytest.raises(ModelError) as info:
        torvib.load(file)
    error = info.value
    assert message in error.message
    assert error.source == str(file)
    assert error.path == path
    if line_text is not None:
        assert error.line == line_of(file, line_text.strip().splitlines()[0])
    text = str(error)
    assert text.startswith(str(file))
    if path:
        assert f"key '{path}'" in text


@pytest.mark.parametrize(
    ("text", "message", "line"),
    [
        ("", "the file is empty", None),
        ("# only a comment\n", "the file is empty", None),
        ("- a\n- b\n", "top level must be a mapping", None),
        ("name: x\nshafts: {a: [1, 2}\n", "malformed YAML", 2),
        ("name: x\n  bad indent: 1\n", "malformed YAML", 2),
    ],
)
def test_malformed_files(tmp_path, text, message, line):
    file = tmp_path / "model.yaml"
    file.write_text(text)
    with pytest.raises(ModelError, match=message) as info:
        torvib.load(file)
    assert info.value.source == str(file)
    assert info.value.line == line


def test_toml_and_json_errors(tmp_path):
    toml = tmp_path / "model.toml"
    toml.write_text("name = 'x'\n[shafts\n")
    with pytest.raises(ModelError, match="malformed TOML"):
        torvib.load(toml)
    js = tmp_path / "model.json"
    js.write_text('{"name": "x",\n "disks": {"a": {"inertia": 1}, "a": {"inertia": 2}}}')
    with pytest.raises(ModelError, match="duplicate key 'a'"):
        torvib.load(js)
    js.write_text('{"name": "x",\n "disks": }')
    with pytest.raises(ModelError, match="malformed JSON") as info:
        torvib.load(js)
    assert info.value.line == 2


def test_missing_file_and_unknown_suffix(tmp_path):
    with pytest.raises(ModelError, match="cannot read the file"):
        torvib.load(tmp_path / "nothing.yaml")
    other = tmp_path / "model.txt"
    other.write_text("name: x")
    with pytest.raises(ModelError, match="unknown model file type '.txt'"):
        torvib.load(other)


def test_python_built_model_gets_the_same_checks():
    model = torvib.Model(name="m", disks={"a": torvib.Disk(inertia=-1.0)})
    with pytest.raises(ModelError, match="inertia .* must be positive") as info:
        torvib.assemble(model)
    assert info.value.path == "disks.a.inertia"
    assert info.value.source is None


def test_cli_reports_bad_input_with_exit_status_2(tmp_path):
    file = mutated(tmp_path, "outer_diameter: 190 mm", "outer_diameter: 190 kg")
    for command in ("modal", "check"):
        result = subprocess.run([sys.executable, "-m", "torvib", command, str(file)],
                                capture_output=True, text=True, check=False)
        assert result.returncode == 2
        assert "Traceback" not in result.stderr
        line = line_of(file, "190 kg")
        assert result.stderr.strip() == (
            f"torvib: error: {file}:{line}, key 'shafts.input.sections.1.outer_diameter': "
            "'190 kg' is not a length: its unit 'kg' has dimension [mass]; expected a unit "
            "like m (e.g. '190 mm')")
        assert result.stdout == ""


@pytest.mark.parametrize("exponent", ["-1e+300", "-1e300", "11", "1e6"])
def test_a_speed_exponent_beyond_any_machine_is_refused(tmp_path, exponent):
    # Found by benchmarks/fuzz.py --dynamics: exponent -1e300 made (n / n_ref)^p infinite
    # below the reference speed, and the response printed 'residual: inf'. A propeller or
    # fan has p = 2; |p| > 10 is refused where it is written.
    source = (EXAMPLES / "propeller-drive.yaml").read_text()
    old = "torque: {value: 60 kN*m, at_speed: 85 rpm, exponent: 2}"
    assert source.count(old) == 1
    file = tmp_path / "propeller.yaml"
    file.write_text(source.replace(old, old.replace("exponent: 2", f"exponent: {exponent}")))
    with pytest.raises(ModelError) as info:
        torvib.load(file)
    assert info.value.path == "loads.blade_pass.torque.exponent"
    assert "outside -10..10" in info.value.message
    assert info.value.line == line_of(file, "blade_pass:") + 3
