"""Odd command-line values are refused with one line and exit 2 (or, for --modes beyond the
model, a clear note); --compare chooses steps that suit each parameter."""

from __future__ import annotations

import json

import pytest

from torvib.cli import main

from .conftest import EXAMPLES, MILL

COMPRESSOR = EXAMPLES / "compressor-train.toml"
VARY = "springs.pencoflex.stiffness=1MN*m/rad:5MN*m/rad"


@pytest.mark.parametrize(("argv", "fragment"), [
    (["resonance", "{m}", "--speed", "1e999rpm"], "finite"),
    (["resonance", "{m}", "--speed", "1e12rpm"], "too large"),
    (["resonance", "{m}", "--speed-range", "0rpm:inf rpm"], "finite"),
    (["resonance", "{m}", "--max-frequency", "1e999Hz"], "finite"),
    (["resonance", "{m}", "--margin", "nan"], "finite"),
    (["sensitivity", "{m}", "--step", "inf"], "finite"),
    (["sensitivity", "{m}", "--step", "1e300"], "below 1"),
    (["sensitivity", "{m}", "--step", "nan"], "finite"),
    (["sensitivity", "{m}", "--parameters", ","], "expected parameter names"),
    (["sensitivity", "{m}", "--cluster-tol", "inf"], "finite"),
    (["tune", "{m}", "--vary", VARY, "--vary", VARY], "given twice"),
    (["tune", "{m}", "--vary", "springs.pencoflex.stiffness=1MN*m/rad:2MN*m/rad:5MN*m/rad"],
     "no multiple of the step"),
    (["tune", "{m}", "--vary", "gear_meshes.stage_1.face_width=150mm:160mm:1m"],
     "no multiple of the step"),
    (["tune", "{m}", "--vary", "springs.pencoflex.stiffness=5MN*m/rad:1MN*m/rad"], "LOW < HIGH"),
    (["tune", "{m}", "--vary", VARY, "--weight", "pencoflex.stiffness=inf"], "finite"),
    (["tune", "{m}", "--vary", VARY, "--weight", "pencoflex.stiffness=0"], "positive"),
    (["tune", "{m}", "--vary", VARY, "--modes", ","], "mode numbers from 1"),
    (["tune", "{m}", "--vary", VARY, "--modes", "0"], "mode numbers from 1"),
])
def test_odd_values_are_refused(argv, fragment, capsys, monkeypatch):
    def no_work(*args, **kwargs):
        raise AssertionError("the work started despite a bad option")

    if "=0" not in " ".join(argv):  # a weight of 0 is the tuning's own check
        monkeypatch.setattr("torvib.tuning._tune.tune", no_work)
    try:
        status = main([a.format(m=MILL) for a in argv])
    except SystemExit as exc:  # a usage error of argparse
        status = exc.code
    assert status == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert any(fragment in line for line in err), err
    assert all("Traceback" not in line for line in err)


def test_modes_beyond_the_model_get_a_note(capsys, tmp_path):
    target = tmp_path / "m.json"
    assert main(["modal", str(COMPRESSOR), "--modes", "999", "--json", str(target)]) == 0
    err = capsys.readouterr().err
    # 8 + 10 shaft nodes (7 and 9 elements) and the motor: 19 DOF
    assert "torvib: note: --modes 999: the model has only 19 modes" in err
    assert len(json.loads(target.read_text())["modes"]) == 19


def test_compare_steps_suit_an_ill_conditioned_parameter(tmp_path, capsys):
    # The compressor with a near-rigid disc coupling (1.6e12 N m/rad instead of 1.6e6): the
    # default central step 1e-4 gives noise; --compare chooses larger steps where the
    # conditioning asks for them and leaves out values below the round-off.
    stiff = tmp_path / "stiff.toml"
    stiff.write_text(COMPRESSOR.read_text().replace('stiffness = "1.6 MN*m/rad"',
                                                    'stiffness = "1.6e12 N*m/rad"'))
    target = tmp_path / "c.json"
    assert main(["sensitivity", str(stiff), "--compare", "--json", str(target)]) == 0
    data = json.loads(target.read_text())
    steps = data["central steps"]
    assert max(steps.values()) > 1e-4  # larger than the default for some parameter
    assert min(steps.values()) >= 1e-4
    rows = [r for r in data["compare"] if abs(r["analytic"]) >= 0.01 and not r["clustered"]]
    assert max(r["central difference"] for r in rows) < 1e-2
