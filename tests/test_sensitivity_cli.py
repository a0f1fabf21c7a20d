"""``torvib sensitivity`` through ``main(argv)`` and as a subprocess."""

import json
import subprocess
import sys

import numpy as np
import pytest
from numpy.testing import assert_allclose

from torvib.cli import main
from torvib.model._parameters import parameters
from torvib.sensitivities._analytic import sensitivity

from .conftest import MILL


def run_json(capsys, *args):
    assert main(["sensitivity", str(MILL), *args, "--json", "-"]) == 0
    captured = capsys.readouterr()
    return json.loads(captured.out), captured.err


def test_list_prints_every_parameter_with_value_and_unit(capsys, mill_model):
    assert main(["sensitivity", str(MILL), "--list"]) == 0
    lines = capsys.readouterr().out.splitlines()
    catalogue = parameters(mill_model)
    assert len(lines) == 1 + len(catalogue)
    for line, p in zip(lines[1:], catalogue, strict=True):
        path, value, unit = line.split()
        # in the unit the file wrote it in (issue 12): 190 mm, 80.8 GPa
        assert (path, unit) == (p.path, p.display_unit)
        assert_allclose(float(value), p.shown(), rtol=1e-5)
    assert "shafts.input.sections.1.outer_diameter  " in lines[6] and lines[6].endswith(
        "190  mm")


def test_json_contract_matches_the_python_api(capsys, mill_modes):
    data, table = run_json(capsys, "--modes", "2,3,13")
    # the contract: these keys in every entry, mode numbers 1-based
    required = {"mode", "frequency_hz", "parameter", "value", "unit", "derivative", "relative"}
    assert all(required <= set(entry) for entry in data["sensitivities"])
    result = sensitivity(mill_modes, numbers=[2, 3, 13])
    assert len(data["sensitivities"]) == 3 * len(result.parameters)
    for entry in data["sensitivities"]:
        row, j = result.row(entry["mode"]), result.names.index(entry["parameter"])
        assert_allclose(entry["relative"], result.relative[row, j], rtol=1e-14)
        assert_allclose(entry["derivative"], result.derivatives[row, j], rtol=1e-14)
        assert_allclose(entry["frequency_hz"], mill_modes.frequencies_hz[entry["mode"] - 1])
    # per mode, sorted by size
    for mode in (2, 3, 13):
        values = [abs(e["relative"]) for e in data["sensitivities"] if e["mode"] == mode]
        # sorted by size; values equal to 1e-9 of the largest are ordered by name
        assert all(b <= a + 1e-9 * values[0] for a, b in zip(values, values[1:], strict=False))
    assert table == ""  # with --json - stdout carries the JSON only


def test_table_top_and_clusters(capsys):
    assert main(["sensitivity", str(MILL), "--modes", "3,20", "--top", "4"]) == 0
    text = capsys.readouterr().out
    # frequencies as torvib modal prints them; 20/21 are 2e-5 apart (docs/sensitivity.md)
    assert "mode 3: 180.256 Hz" in text
    assert "clustered with mode 21" in text
    assert "clusters (relative gap <= 0.001): 20-21" in text
    block = text.split("mode 3:")[1].split("mode 20:")[0].strip().splitlines()
    # heading, column titles, 4 parameter lines, the count
    assert len(block) == 2 + 4 + 1 and "(4 of 67 parameters" in block[-1]


def test_numerical_methods_and_compare(capsys, mill_modes):
    data, _ = run_json(capsys, "--modes", "3", "--parameters",
                       "pencoflex.stiffness,steel.shear_modulus", "--method", "complex-step")
    assert data["method"] == "complex-step" and data["step"] == 1e-20
    analytic = sensitivity(mill_modes, numbers=[3], parameters=["pencoflex.stiffness",
                                                               "steel.shear_modulus"])
    by_name = {e["parameter"]: e["relative"] for e in data["sensitivities"]}
    assert_allclose([by_name[n] for n in analytic.names], analytic.relative[0], rtol=1e-10)
    data, _ = run_json(capsys, "--modes", "3", "--parameters", "pencoflex.stiffness",
                       "--compare")
    (row,) = data["compare"]
    assert row["complex-step difference"] < 1e-10 and row["central difference"] < 1e-6
    assert main(["sensitivity", str(MILL), "--modes", "3", "--compare", "--top", "2"]) == 0
    text = capsys.readouterr().out
    assert "largest relative difference" in text and "complex-step" in text


def test_step_study(capsys):
    data, _ = run_json(capsys, "--modes", "13", "--parameters", "stage_1.face_width",
                       "--step-study")
    study = data["step_study"]
    assert study["parameter"] == "gear_meshes.stage_1.face_width" and study["mode"] == 13
    assert_allclose(study["steps"], 10.0 ** -np.arange(1, 13))
    assert max(study["complex-step error"][6:]) < 1e-10
    assert main(["sensitivity", str(MILL), "--modes", "3", "--step-study", "--top", "1"]) == 0
    assert "step study: mode 3" in capsys.readouterr().out


def test_shapes_and_plot(capsys, tmp_path):
    data, _ = run_json(capsys, "--modes", "13,20", "--top", "3", "--shapes")
    shapes = data["shape_sensitivities"]
    assert {s["mode"] for s in shapes} == {13}  # mode 20 is clustered: left out
    assert len(shapes) == 3 and len(shapes[0]["derivative"]) == 54
    target = tmp_path / "s.png"
    assert main(["sensitivity", str(MILL), "--modes", "2,3,13", "--plot", str(target)]) == 0
    assert target.stat().st_size > 10_000


@pytest.mark.parametrize(("args", "message"), [
    (["--parameters", "stage_9.face_width"], "not a design parameter"),
    (["--parameters", "face_width"], "ambiguous"),
    (["--modes", "99"], "mode 99 does not exist"),
])
def test_bad_requests_exit_2_with_one_message(capsys, args, message):
    assert main(["sensitivity", str(MILL), *args]) == 2
    err = capsys.readouterr().err
    assert err.startswith("torvib: error:") and message in err
    assert len(err.strip().splitlines()) == 1


@pytest.mark.parametrize("args", [["--modes", "x"], ["--modes", "0"], ["--step", "-1"],
                                  ["--method", "backward"]])
def test_malformed_options_are_usage_errors(capsys, args):
    with pytest.raises(SystemExit) as exit_info:
        main(["sensitivity", str(MILL), *args])
    assert exit_info.value.code == 2


def test_subprocess_exit_status():
    bad = subprocess.run([sys.executable, "-m", "torvib", "sensitivity", str(MILL),
                          "--parameters", "nope"], capture_output=True, text=True, check=False)
    assert bad.returncode == 2 and "'nope' is not a design parameter" in bad.stderr
    good = subprocess.run([sys.executable, "-m", "torvib", "sensitivity", str(MILL),
                           "--modes", "2", "--top", "1"], capture_output=True, text=True,
                          check=False)
    assert good.returncode == 0 and "mode 2: 54.929 Hz" in good.stdout
