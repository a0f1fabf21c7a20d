"""The same model from YAML, TOML, JSON and Python; the examples as tests."""

import json
import math

import pytest
import yaml
from numpy.testing import assert_allclose

import torvib
from torvib.model._reading import _files as files

from .conftest import EXAMPLES, MILL


def test_example_loads_as_written(mill_model):
    assert mill_model.name == "Cement mill side drive, 6 MW (representative)"
    # Anchors and merge keys: output_b is output_a; stage_2b takes stage_2a's values with
    # its own wheel.
    assert mill_model.shafts["output_b"] == mill_model.shafts["output_a"]
    assert mill_model.gear_meshes["stage_2b"].face_width == 0.3
    assert mill_model.gear_meshes["stage_2b"].wheel.at == "output_b.wheel"
    assert mill_model.gear_meshes["girth_b"].pinion.at == "pinion_b"
    assert mill_model.resonance.mesh_harmonics == 3
    assert mill_model.resonance.separation_margin == pytest.approx(0.10)
    assert mill_model.gear_meshes["stage_1"].helix_angle == pytest.approx(math.radians(10))


def plain(data):
    """YAML data with the line-tracking containers turned into plain dicts and lists."""
    return json.loads(json.dumps(data))


def test_json_and_toml_give_the_same_model(tmp_path, mill_model):
    data = plain(files.read(MILL))
    js = tmp_path / "mill.json"
    js.write_text(json.dumps(data))
    assert torvib.load(js) == mill_model
    toml = tmp_path / "mill.toml"
    toml.write_text(to_toml(data))
    assert torvib.load(toml) == mill_model


def to_toml(data: dict) -> str:
    """A tiny TOML writer for this test (tables of inline tables; no dependency)."""
    def value(v):
        if isinstance(v, dict):
            return "{" + ", ".join(f"{k} = {value(x)}" for k, x in v.items()) + "}"
        if isinstance(v, list):
            return "[" + ", ".join(value(x) for x in v) + "]"
        if isinstance(v, bool):
            return "true" if v else "false"
        if isinstance(v, str):
            return json.dumps(v)
        return repr(v)
    lines = []
    for key, v in data.items():
        if isinstance(v, dict):
            lines.append(f"[{key}]")
            lines += [f"{k} = {value(x)}" for k, x in v.items()]
        else:
            lines.insert(0, f"{key} = {value(v)}")
    return "\n".join(lines) + "\n"


def mill_in_code() -> torvib.Model:
    """examples/mill-side-drive.yaml written out by hand in SI numbers from the dataclasses
    alone (no file, no parser, nothing taken from the loaded model)."""
    from torvib import Disk, Gear, GearMesh, Material, Model, Operation, Section, Shaft, Spring

    def sections(*rows):
        return tuple(Section(length=l_mm / 1e3, outer_diameter=d_mm / 1e3, elements=n)
                     for l_mm, d_mm, n in rows)

    output = Shaft("steel", sections((350, 280, 3), (600, 300, 5), (250, 260, 2)),
                   {"wheel": 2, "gear_coupling": 10})

    def mesh(pinion, wheel, module_mm, helix_deg, width_mm):
        return GearMesh(pinion=pinion, wheel=wheel, normal_module=module_mm / 1e3,
                        pressure_angle=math.radians(20), helix_angle=math.radians(helix_deg),
                        face_width=width_mm / 1e3, stiffness_per_width=20e9)

    return Model(
        name="Cement mill side drive, 6 MW (representative)",
        materials={"steel": Material(shear_modulus=80.8e9, density=7850.0)},
        shafts={
            "input": Shaft("steel", sections((200, 160, 2), (550, 190, 4), (400, 240, 4),
                                             (500, 170, 4)),
                           {"coupling": 0, "pinion": 8, "aux_coupling": 13}),
            "intermediate": Shaft("steel", sections((300, 220, 3), (450, 260, 4),
                                                    (500, 240, 5)), {"wheel": 3, "pinion": 9}),
            "output_a": output, "output_b": output},
        disks={"motor": Disk(420.0), "coupling_motor_half": Disk(18.0),
               "coupling_gear_half": Disk(22.0, ("input.0", "input.1")),
               "aux_coupling": Disk(4.0, ("input.13", "input.14")),
               "wheel_2": Disk(48.0, ("intermediate.wheel",)),
               "pinion_3": Disk(6.5, ("intermediate.pinion",)),
               "wheel_3a": Disk(38.0, ("output_a.wheel",)),
               "wheel_3b": Disk(38.0, ("output_b.wheel",)),
               "pinion_a": Disk(28.0), "pinion_b": Disk(28.0)},
        springs={"motor_shaft": Spring(("motor", "coupling_motor_half"), 28e6),
                 "pencoflex": Spring(("coupling_motor_half", "input.coupling"), 2.5e6),
                 "gear_coupling_a": Spring(("output_a.gear_coupling", "pinion_a"), 900e6),
                 "gear_coupling_b": Spring(("output_b.gear_coupling", "pinion_b"), 900e6)},
        gear_meshes={
            "stage_1": mesh(Gear(27, "input.pinion"), Gear(83, "intermediate.wheel"), 10, 10,
                            190),
            "stage_2a": mesh(Gear(23, "intermediate.pinion"), Gear(41, "output_a.wheel"), 16,
                             8, 300),
            "stage_2b": mesh(Gear(23, "intermediate.pinion"), Gear(41, "output_b.wheel"), 16,
                             8, 300),
            "girth_a": mesh(Gear(19, "pinion_a"), Gear(228, ground=True), 22, 0, 450),
            "girth_b": mesh(Gear(19, "pinion_b"), Gear(228, ground=True), 22, 0, 450)},
        operation=Operation(driver="motor", speed_rpm=990.0),
    )


def test_model_built_in_python_equals_the_file(mill_model):
    data = yaml.safe_load(MILL.read_text())
    assert torvib.model_from_dict(data) == mill_model
    # ... and one written out from the dataclasses by hand, in SI numbers, is the same model
    # up to unit conversion (pint's mm and deg against / 1e3 and math.radians: a few ulp) ...
    model = mill_in_code()
    assert model.shafts.keys() == mill_model.shafts.keys()
    assert model.gear_meshes["stage_2b"].wheel == mill_model.gear_meshes["stage_2b"].wheel
    # ... and gives the same frequencies: inputs a few ulp apart move the lowest eigenvalues
    # by the solver's round-off, about eps times the spread of the eigenvalues (7 Hz against
    # 17 kHz: 1e-16 * (17e3 / 7)^2 ~ 1e-9 relative).
    a = torvib.modal(torvib.assemble(model)).frequencies_hz
    b = torvib.modal(torvib.assemble(mill_model)).frequencies_hz
    assert_allclose(a, b, rtol=1e-9)


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*.*")), ids=lambda p: p.name)
def test_every_example_runs(path, capsys, tmp_path):
    from torvib.cli import main

    assert main(["check", str(path)]) == 0
    assert "the model is valid" in capsys.readouterr().out
    assert main(["modal", str(path), "--json", "-"]) == 0
    data = json.loads(capsys.readouterr().out)
    # The JSON contract of `torvib modal`, against the Python API. The same functions compute
    # both (not an independent check of the numbers): this checks the command and its JSON.
    modes = torvib.modal(torvib.assemble(torvib.load(path)))
    assert data["model"] == modes.system.model.name
    assert data["dof_labels"] == list(modes.system.dof_labels)
    assert_allclose(data["frequencies_hz"], modes.frequencies_hz, rtol=1e-14)
    first = data["modes"][0]
    assert set(first) >= {"number", "frequency_hz", "rigid", "strain_energy",
                          "kinetic_energy"}
    assert [m["number"] for m in data["modes"]] == list(range(1, len(modes.eigenvalues) + 1))
    assert [m["rigid"] for m in data["modes"]] == modes.rigid.tolist()
    assert set(first["kinetic_energy"]) == set(modes.element_names)
    assert main(["modal", str(path), "--modes", "5", "--plot", str(tmp_path / "m.png")]) == 0
    table = capsys.readouterr().out.splitlines()
    assert len(table) == 2 + 5
    assert (tmp_path / "m.png").stat().st_size > 10_000
