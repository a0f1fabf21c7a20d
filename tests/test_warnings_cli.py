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
