"""The same model from YAML, TOML, JSON and Python; the examples as tests."""

import json
import math

import pytest
import yaml
from numpy.testing import assert_allclose

import torvib
from torvib.model import _files as files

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


def test_model_built_in_python_equals_the_file(mill_model):
    data = yaml.safe_load(MILL.read_text())
    assert torvib.model_from_dict(data) == mill_model
    # ... and one built from the dataclasses, in SI numbers, gives the same frequencies.
    steel = torvib.Material(shear_modulus=80.8e9, density=7850.0)
    model = torvib.Model(
        name="in code",
        materials={"steel": steel},
        shafts=dict(mill_model.shafts),
        disks=dict(mill_model.disks),
        springs={name: torvib.Spring(between=s.between, stiffness=s.stiffness)
                 for name, s in mill_model.springs.items()},
        gear_meshes=dict(mill_model.gear_meshes),
        operation=torvib.Operation(driver="motor", speed_rpm=990.0),
    )
    a = torvib.modal(torvib.assemble(model)).frequencies_hz
    b = torvib.modal(torvib.assemble(mill_model)).frequencies_hz
    assert_allclose(a, b, rtol=0)


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*.*")), ids=lambda p: p.name)
def test_every_example_runs(path, capsys, tmp_path):
    from torvib.cli import main

    assert main(["check", str(path)]) == 0
    assert "the model is valid" in capsys.readouterr().out
    assert main(["modal", str(path), "--json", "-"]) == 0
    data = json.loads(capsys.readouterr().out)
    # The JSON contract of issue 2, checked against the Python API (independent path).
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
