"""Model warnings reach the user: on stderr and in every command's JSON."""

from __future__ import annotations

import json
import warnings

from torvib import ModelError, ModelWarning
from torvib.cli import common, main

from .conftest import MILL


def test_warning_text_locates_like_an_error():
    w = ModelWarning("normal_module: 10 is 10 m; did you mean 10 mm?",
                     path="gear_meshes.stage_1.normal_module", source="m.yaml", line=7)
    e = ModelError(w.message, path=w.path, source=w.source, line=w.line)
    assert str(w) == str(e) == ("m.yaml:7, key 'gear_meshes.stage_1.normal_module': "
                                "normal_module: 10 is 10 m; did you mean 10 mm?")
    assert w.as_dict()["line"] == 7


def test_cli_prints_and_lists_warnings(monkeypatch, tmp_path, capsys):
    # A command that issues one warning: it must appear on stderr and in the JSON.
    real = common.write_json

    def run_with_warning(data, target):
        warnings.warn(ModelWarning("a loose part", path="disks.x"), stacklevel=1)
        real(data, target)

    monkeypatch.setattr("torvib.cli.modal.write_json", run_with_warning)
    target = tmp_path / "m.json"
    assert main(["modal", str(MILL), "--json", str(target)]) == 0
    err = capsys.readouterr().err
    assert "torvib: warning: key 'disks.x': a loose part" in err
    assert json.loads(target.read_text())["warnings"] == [
        {"message": "a loose part", "path": "disks.x", "source": None, "line": None}]


def test_no_warning_gives_an_empty_list(tmp_path):
    target = tmp_path / "m.json"
    assert main(["modal", str(MILL), "--json", str(target)]) == 0
    assert json.loads(target.read_text())["warnings"] == []


def test_a_python_warning_is_passed_on_once(tmp_path):
    # A warning that is not the model's (numpy's RuntimeWarning, say) goes on to Python's
    # display. Passed on while the recording was still on, it was recorded again behind the
    # loop printing them: a loop without end that filled the memory (found by
    # benchmarks/fuzz.py --dynamics on a motor torque of 1e300 N*m). In a process of its own:
    # pytest's own recording of warnings would stand in for Python's display here.
    import subprocess
    import sys

    script = f"""
import warnings
import torvib.cli.modal as modal
real = modal.write_json
def write_json(data, target):
    warnings.warn("invalid value encountered in dot", RuntimeWarning, stacklevel=1)
    real(data, target)
modal.write_json = write_json
from torvib.cli import main
raise SystemExit(main(["modal", {str(MILL)!r}, "--json", {str(tmp_path / "m.json")!r}]))
"""
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          timeout=60)
    assert done.returncode == 0, done.stderr[-2000:]
    assert done.stderr.count("RuntimeWarning: invalid value encountered in dot") == 1
