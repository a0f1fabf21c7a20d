"""Files are sacred: no output overwrites the input or an existing file without --force,
every output path is checked before the work starts, writes are atomic; the command line
answers every expected failure with one line and exit 2 (130 for Ctrl-C)."""

from __future__ import annotations

import json
import os
import subprocess
import sys

import numpy as np
import pytest

from torvib.cli import main
from torvib.cli import modal as modal_command
from torvib.errors import ArgumentError
from torvib.model._reading._safe_io import write_atomic

from .conftest import EXAMPLES, MILL

COMPRESSOR = EXAMPLES / "compressor-train.toml"


@pytest.fixture
def model(tmp_path):
    path = tmp_path / "mine.yaml"
    path.write_bytes(MILL.read_bytes())
    return path


def one_error_line(capsys) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    errors = [line for line in err if line.startswith("torvib: error:")]
    assert len(errors) == 1, err
    assert "Traceback" not in "\n".join(err)
    return errors[0]


@pytest.mark.parametrize("argv", [
    ["modal", "{m}", "--json", "{m}"],
    ["modal", "{m}", "--plot", "{m}.png", "--json", "{m}.png"],
    ["resonance", "{m}", "--json", "{m}", "--force"],
    ["sensitivity", "{m}", "--json", "{m}", "--force"],
    ["tune", "{m}", "-o", "{m}", "--force", "--vary", "pencoflex.stiffness=1MN*m/rad:5MN*m/rad"],
])
def test_no_output_overwrites_the_input_model(model, capsys, argv):
    before = model.read_bytes()
    (model.parent / "mine.yaml.png").write_bytes(b"old")
    assert main([a.format(m=model) for a in argv]) == 2
    message = one_error_line(capsys)
    assert "input model" in message or "the file exists" in message or "also the file" in \
        message
    assert model.read_bytes() == before


def test_a_hard_link_or_symlink_to_the_input_is_the_input(model, capsys):
    os.link(model, model.parent / "hard.yaml")
    os.symlink(model, model.parent / "soft.yaml")
    before = model.read_bytes()
    for other in ("hard.yaml", "soft.yaml"):
        assert main(["modal", str(model), "--json", str(model.parent / other), "--force"]) == 2
        assert "is the input model" in one_error_line(capsys)
    assert model.read_bytes() == before


def test_an_existing_file_is_replaced_only_with_force(model, tmp_path, capsys):
    target = tmp_path / "out.json"
    target.write_text("keep me")
    target.chmod(0o640)
    assert main(["modal", str(model), "--json", str(target)]) == 2
    assert "add --force" in one_error_line(capsys)
    assert target.read_text() == "keep me"
    assert main(["modal", str(model), "--json", str(target), "--force"]) == 0
    assert json.loads(target.read_text())["model"].startswith("Cement mill")
    assert target.stat().st_mode & 0o777 == 0o640  # the replaced file keeps its permissions
    assert [p.name for p in tmp_path.iterdir() if p.name.startswith(".")] == []


@pytest.mark.parametrize(("option", "value", "fragment"), [
    ("--json", "", "an empty file name"),
    ("--plot", "", "an empty file name"),
    ("--json", "{d}", "is a directory"),
    ("--plot", "{d}", "is a directory"),
    ("--plot", "{d}/plot", "unknown file type"),
    ("--json", "{d}/missing/x.json", "does not exist"),
])
def test_plot_and_json_refuse_directories_and_empty_names(model, tmp_path, capsys, option,
                                                          value, fragment):
    folder = tmp_path / "figures"
    folder.mkdir()
    assert main(["modal", str(model), option, value.format(d=folder)]) == 2
    assert fragment in one_error_line(capsys)
    assert list(folder.iterdir()) == []
    assert not (tmp_path / "figures.png").exists()


@pytest.mark.parametrize(("option", "value", "fragment"), [
    ("-o", "tuned.txt", "unknown file type"),
    ("-o", "missing/tuned.yaml", "does not exist"),
    ("--json", "missing/t.json", "does not exist"),
    ("--plot", "t.json", "unknown file type"),
])
def test_bad_output_paths_fail_before_the_tuning_run(model, tmp_path, capsys, monkeypatch,
                                                     option, value, fragment):
    def no_work(*args, **kwargs):  # the tuning must not start
        raise AssertionError("tune ran before the outputs were checked")

    monkeypatch.setattr("torvib.tuning._tune.tune", no_work)
    monkeypatch.chdir(tmp_path)
    argv = ["tune", str(model), "--vary", "pencoflex.stiffness=1MN*m/rad:5MN*m/rad", option,
            value]
    assert main(argv) == 2
    assert fragment in one_error_line(capsys)


def test_unwritable_folder_is_refused_before_work(model, tmp_path, capsys):
    if os.geteuid() == 0:
        pytest.skip("root writes to any folder")
    folder = tmp_path / "locked"
    folder.mkdir()
    folder.chmod(0o500)
    assert main(["modal", str(model), "--json", str(folder / "x.json")]) == 2
    assert "not writable" in one_error_line(capsys)


def test_writes_are_atomic(tmp_path):
    target = tmp_path / "result.json"
    target.write_text("the old result")

    def fails_half_way(stream):
        stream.write("{ half")
        raise RuntimeError("disk pulled out")

    with pytest.raises(RuntimeError):
        write_atomic(target, fails_half_way)
    assert target.read_text() == "the old result"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["result.json"]  # no temporary left
    write_atomic(target, "new")
    assert target.read_text() == "new"


def test_ctrl_c_is_one_line_and_130(model, capsys, monkeypatch):
    def interrupted(args):
        raise KeyboardInterrupt

    monkeypatch.setattr(modal_command, "run_check", interrupted)
    assert main(["check", str(model)]) == 130
    assert capsys.readouterr().err == "torvib: interrupted\n"


@pytest.mark.parametrize("error", [
    np.linalg.LinAlgError("Matrix is not positive definite"),
    ArgumentError("n_modes must be 1 or more, not 0"),
    OSError(28, "No space left on device"),
])
def test_expected_failures_are_one_line_and_2(model, capsys, monkeypatch, error):
    def fails(args):
        raise error

    monkeypatch.setattr(modal_command, "run_check", fails)
    assert main(["check", str(model)]) == 2
    one_error_line(capsys)


def test_a_bug_keeps_its_traceback(model, monkeypatch):
    def bug(args):
        raise ZeroDivisionError("a bug in torvib")

    monkeypatch.setattr(modal_command, "run_check", bug)
    with pytest.raises(ZeroDivisionError):
        main(["check", str(model)])


def test_non_finite_results_are_written_as_null(model, tmp_path, monkeypatch):
    real = modal_command.modal_json

    def with_nan(modes):
        return {**real(modes), "odd": [float("nan"), float("inf"), 1.0]}

    monkeypatch.setattr(modal_command, "modal_json", with_nan)
    target = tmp_path / "m.json"
    assert main(["modal", str(model), "--json", str(target)]) == 0
    assert json.loads(target.read_text())["odd"] == [None, None, 1.0]


@pytest.mark.skipif(not os.path.exists("/dev/full"), reason="needs /dev/full")
def test_stdout_on_a_full_disk(model):
    with open("/dev/full", "w") as full:
        run = subprocess.run([sys.executable, "-m", "torvib", "check", str(model)],
                             stdout=full, stderr=subprocess.PIPE, text=True, timeout=60)
    assert run.returncode == 2
    assert run.stderr.count("\n") == 1 and run.stderr.startswith("torvib: error:"), run.stderr
    assert "No space left" in run.stderr
