"""One error model: ModelError (with a key path) for a model, ArgumentError for arguments.

The command line turns both into one line on stderr and exit status 2; anything else is a bug
in torvib and keeps its traceback.
"""

import dataclasses

import pytest

import torvib
from torvib.cli import main

from .conftest import MILL


def test_bad_arguments_to_library_calls(mill_model, mill_modes):
    system = mill_modes.system
    with pytest.raises(torvib.ArgumentError, match="solver"):
        torvib.modal(system, solver="fast")
    with pytest.raises(torvib.ArgumentError, match="n_modes"):
        torvib.modal(system, n_modes=0)
    with pytest.raises(torvib.ArgumentError, match="speed must be positive"):
        torvib.excitations(system, speed_rpm=-5.0)
    with pytest.raises(torvib.ArgumentError, match="min < max"):
        torvib.excitations(system, speed_range_rpm=(900.0, 600.0))
    with pytest.raises(torvib.ArgumentError, match="no excitation line is called 'x'"):
        torvib.excitations(system).line("x")
    with pytest.raises(torvib.ArgumentError, match="cluster tolerance"):
        torvib.find_clusters(mill_modes, tol=-1.0)
    with pytest.raises(torvib.ArgumentError, match="rigid-body mode|not a design"):
        torvib.shape_sensitivity(mill_modes, 2, parameters=["nothing.here"])
    with pytest.raises(torvib.ArgumentError, match="not a design parameter"):
        torvib.resolve(mill_model, "nothing.here")


def test_a_name_in_the_model_is_a_model_error_with_its_key_path(mill_model):
    with pytest.raises(torvib.ModelError, match="not a design parameter") as info:
        torvib.resolve(mill_model, "nothing.here", path="resonance.ranges.nothing.here")
    assert info.value.path == "resonance.ranges.nothing.here"


def test_tuning_arguments_and_tuning_section(mill_model):
    with pytest.raises(torvib.ArgumentError, match="mode 54 is not checked"):
        torvib.tune(mill_model, modes=[54], vary={
            "stage_1.face_width": torvib.Variable(low=0.15, high=0.32)})
    with pytest.raises(torvib.ArgumentError,
                       match="vary stage_1.face_width.low: low bound 0.32 must be below"):
        torvib.tune(mill_model, modes=[13], vary={
            "stage_1.face_width": torvib.Variable(low=0.32, high=0.15)})
    spec = torvib.TuningSpec(vary={"gear_meshes.stage_1.face_width":
                                   torvib.Variable(low=0.15, high=0.32)}, modes=(54,))
    in_file = dataclasses.replace(mill_model, tuning=spec)
    with pytest.raises(torvib.ModelError, match="mode 54 is not checked") as info:
        torvib.tune(in_file)
    assert info.value.path == "tuning.modes"


@pytest.mark.parametrize(("args", "message"), [
    (["resonance", str(MILL), "--speed=-5rpm"], "speed must be positive"),
    (["sensitivity", str(MILL), "--modes", "99"], "mode 99 does not exist"),
    (["tune", str(MILL), "--vary", "nothing=1:2"], "--vary nothing=1:2: 'nothing' is not"),
    (["tune", str(MILL), "--weight", "nothing=2", "--vary", "stage_1.face_width=0.15:0.32"],
     "--weight nothing=2: 'nothing' is not"),
    (["modal", str(MILL), "--json", "/nonexistent-folder/x.json"], "does not exist"),
])
def test_cli_turns_argument_errors_into_exit_2(capsys, args, message):
    assert main(args) == 2
    err = capsys.readouterr().err
    assert err.startswith("torvib: error: ") and message in err
    assert len(err.strip().splitlines()) == 1 and "Traceback" not in err


def test_cli_turns_model_errors_into_exit_2(tmp_path, capsys):
    bad = tmp_path / "bad.yaml"
    bad.write_text(MILL.read_text().replace("length: 550 mm", "length: 550 kg"))
    assert main(["check", str(bad)]) == 2
    err = capsys.readouterr().err
    assert "key 'shafts.input.sections.1.length'" in err
    assert len(err.strip().splitlines()) == 1


def test_anything_else_is_a_bug_and_keeps_its_traceback(monkeypatch):
    from torvib.cli import modal as modal_command

    def broken(_args):
        raise RuntimeError("a bug")

    monkeypatch.setattr(modal_command, "run_check", broken)
    with pytest.raises(RuntimeError, match="a bug"):
        main(["check", str(MILL)])
