"""Messages, JSON lines, units as written, critical speeds, determinism (issue 12)."""

from __future__ import annotations

import json

import numpy as np
import pytest
import yaml

import torvib
from torvib import ModelError, ModelWarning
from torvib.cli import main
from torvib.model._parameters import parameters

from .conftest import EXAMPLES, MILL

CONVEYOR = EXAMPLES / "variable-speed-conveyor.yaml"


def _mill_json(tmp_path, old: str = "", new: str = ""):
    text = json.dumps(yaml.safe_load(MILL.read_text()), indent=2)
    path = tmp_path / "mill.json"
    path.write_text(text.replace(old, new) if old else text)
    return path, text


def test_json_errors_and_warnings_carry_the_line(tmp_path):
    path, text = _mill_json(tmp_path, '"teeth": 83', '"teeth": "x"')
    line = next(i for i, t in enumerate(text.splitlines(), 1) if '"teeth": 83' in t)
    with pytest.raises(ModelError) as info:
        torvib.load(path)
    assert info.value.line == line and info.value.path == "gear_meshes.stage_1.wheel.teeth"
    path, text = _mill_json(tmp_path, '"normal_module": "10 mm"', '"normal_module": 10')
    line = next(i for i, t in enumerate(text.splitlines(), 1) if '"normal_module": "10 mm"' in t)
    with pytest.warns(ModelWarning) as record:
        torvib.load(path)
    assert record[0].message.line == line


def test_json_duplicate_key_names_both_lines(tmp_path):
    path = tmp_path / "d.json"
    path.write_text('{"name": "a",\n "name": "b"}')
    with pytest.raises(ModelError, match=r"d.json:2: duplicate key 'name' \(first on line 1\)"):
        torvib.load(path)


def test_missing_operation_is_named_by_check_and_resonance(tmp_path, capsys):
    path = tmp_path / "m.yaml"
    path.write_text(MILL.read_text().split("operation:")[0])
    assert main(["check", str(path)]) == 0
    assert f"torvib: warning: {path}, key 'operation': the model has no 'operation'" in \
        capsys.readouterr().err
    assert main(["resonance", str(path)]) == 2
    assert f"torvib: error: {path}, key 'operation'" in capsys.readouterr().err


def test_parameters_are_shown_in_the_files_units(capsys):
    by_path = {p.path: p for p in parameters(torvib.load(MILL))}
    p = by_path["gear_meshes.stage_1.pressure_angle"]
    assert (p.display_unit, p.text()) == ("deg", "20 deg")
    assert by_path["materials.steel.shear_modulus"].text() == "80.8 GPa"
    assert main(["sensitivity", str(MILL), "--list", "--json", "-"]) == 0
    data = json.loads(capsys.readouterr().out)
    entry = next(e for e in data["parameters"]
                 if e["parameter"] == "gear_meshes.stage_1.stiffness_per_width")
    assert entry["unit"] == "N/m^2" and entry["value"] == pytest.approx(2e10)  # SI as before
    assert entry["display"] == "20 N/(mm*um)"


def test_critical_speeds_over_a_speed_range(capsys):
    # Every crossing in the range: a speed-proportional line f = c n meets mode f_n at
    # n = f_n / c (the Campbell diagram's intersections), independently recomputed here.
    assert main(["resonance", str(CONVEYOR), "--json", "-"]) == 0
    data = json.loads(capsys.readouterr().out)
    low, high = data["speed_range_rpm"]
    expected = []
    for check in data["checks"]:
        for line in data["excitations"]:
            if line["hz_per_rpm"] > 0:
                n = (check["frequency_hz"] - line["fixed_hz"]) / line["hz_per_rpm"]
                if low <= n <= high:
                    expected.append((check["mode"], line["name"], n))
    found = [(c["mode"], c["excitation"], c["speed_rpm"]) for c in data["crossings"]]
    assert found and len(found) == len(expected)
    for (m, e, n), (m2, e2, n2) in zip(sorted(found), sorted(expected), strict=True):
        assert (m, e) == (m2, e2) and n == pytest.approx(n2, rel=1e-12)
    assert main(["resonance", str(CONVEYOR)]) == 0
    assert "critical speeds in the range" in capsys.readouterr().out


def test_equal_shares_are_listed_by_name(mill_modes):
    # girth_a and girth_b carry equal energy (to round-off) in the symmetric modes: the
    # order must not depend on the round-off.
    for number in range(1, 14):
        top = mill_modes.dominant(number, count=54)
        for (name_a, a), (name_b, b) in zip(top, top[1:], strict=False):
            if abs(a - b) <= 1e-9 * top[0][1]:
                assert name_a < name_b
            else:
                assert a > b
    assert np.isfinite(mill_modes.frequencies_hz).all()
