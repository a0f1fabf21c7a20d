"""Odd command-line values are refused with one line and exit 2 (or, for --modes beyond the
model, a clear note); --compare chooses steps that suit each parameter."""

from __future__ import annotations

import json

import pytest

import torvib
from torvib.cli import main

from .conftest import EXAMPLES, MILL

COMPRESSOR = EXAMPLES / "compressor-train.toml"
VARY = "springs.pencoflex.stiffness=1MN*m/rad:5MN*m/rad"


@pytest.mark.parametrize(("argv", "fragment"), [
    (["resonance", "{m}", "--speed", "1e999rpm"], "finite"),
    (["resonance", "{m}", "--speed", "1e12rpm"], "too large"),
    (["resonance", "{m}", "--speed-range", "0rpm:1e999rpm"], "finite"),
    (["resonance", "{m}", "--max-frequency", "1e999Hz"], "finite"),
    (["resonance", "{m}", "--margin", "nan"], "nan"),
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
    (["tune", "{m}", "--vary", VARY, "--modes", ","], "expected mode numbers"),
    (["tune", "{m}", "--vary", VARY, "--modes", "0"], "mode numbers start at 1"),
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
    # the count of nodes: every shaft's elements + 1, and a node per disk without 'at'
    model = torvib.load(COMPRESSOR)
    n = (sum(s.n_elements + 1 for s in model.shafts.values())
         + sum(1 for d in model.disks.values() if d.at is None))
    assert f"torvib: note: --modes 999: the model has only {n} modes" in err
    assert len(json.loads(target.read_text())["modes"]) == n


def _chain_file(tmp_path, n_dof: int):
    path = tmp_path / f"chain{n_dof}.yaml"
    path.write_text(f"""name: chain
materials: {{steel: {{shear_modulus: 80.8e9, density: 7850}}}}
shafts: {{s: {{material: steel, sections: [{{length: 10, outer_diameter: 0.2,
                                           elements: {n_dof - 1}}}]}}}}
disks: {{motor: {{at: s.0, inertia: 400}}, load: {{at: s.{n_dof - 1}, inertia: 50}}}}
""")
    return path


def test_a_large_model_gets_its_lowest_modes_and_a_note(capsys, tmp_path):
    from torvib.analysis._modal import SPARSE_DEFAULT_MODES
    from torvib.cli.modal import LIST_ALL_UP_TO

    big, small = _chain_file(tmp_path, LIST_ALL_UP_TO + 1), _chain_file(tmp_path, LIST_ALL_UP_TO)
    target = tmp_path / "m.json"
    assert main(["modal", str(big), "--json", str(target)]) == 0
    err = capsys.readouterr().err
    assert (f"note: the {SPARSE_DEFAULT_MODES} lowest of {LIST_ALL_UP_TO + 1} modes" in err
            and "--modes N for more" in err)
    big_modes = json.loads(target.read_text())["modes"]
    assert len(big_modes) == SPARSE_DEFAULT_MODES
    # the same lowest frequencies as the dense solution of every mode (an independent solver)
    assert main(["modal", str(big), "--modes", str(LIST_ALL_UP_TO + 1), "--json", str(target),
                 "--force"]) == 0
    assert "note" not in capsys.readouterr().err
    every = json.loads(target.read_text())["modes"]
    assert len(every) == LIST_ALL_UP_TO + 1
    for ours, dense in zip(big_modes[1:], every[1:SPARSE_DEFAULT_MODES], strict=True):
        assert ours["frequency_hz"] == pytest.approx(dense["frequency_hz"], rel=1e-9)
    assert main(["modal", str(small), "--json", str(target), "--force"]) == 0
    assert "note" not in capsys.readouterr().err
    assert len(json.loads(target.read_text())["modes"]) == LIST_ALL_UP_TO


def test_compare_steps_suit_an_ill_conditioned_parameter(tmp_path, capsys):
    # The compressor with a near-rigid disc coupling (1.6e12 N m/rad instead of 1.6e6): at
    # the default central step 1e-4 some values drown in round-off; --compare takes those
    # from a larger step and keeps the default elsewhere.
    stiff = tmp_path / "stiff.toml"
    stiff.write_text(COMPRESSOR.read_text().replace('stiffness = "1.6 MN*m/rad"',
                                                    'stiffness = "1.6e12 N*m/rad"'))
    chosen, fixed = tmp_path / "chosen.json", tmp_path / "fixed.json"
    assert main(["sensitivity", str(stiff), "--compare", "--top", "99", "--json",
                 str(chosen)]) == 0
    assert main(["sensitivity", str(stiff), "--compare", "--top", "99", "--step", "1e-4", "--json",
                 str(fixed)]) == 0
    capsys.readouterr()
    data = json.loads(chosen.read_text())
    assert max(data["central steps"].values()) > 1e-4
    assert min(data["central steps"].values()) == 1e-4
    rows = {(r["mode"], r["parameter"]): r for r in data["compare"] if not r["clustered"]}
    old = {(r["mode"], r["parameter"]): r for r in json.loads(fixed.read_text())["compare"]
           if not r["clustered"]}
    worst = max(r["central difference"] for r in rows.values())
    worst_old = max(r["central difference"] for r in old.values())
    assert worst < worst_old / 10, (worst, worst_old)
    for key, r in rows.items():  # no value that mattered got worse
        if abs(r["analytic"]) >= 0.01:
            assert r["central difference"] <= old[key]["central difference"] * 1.01 + 1e-12


def test_a_damping_entry_beyond_the_computed_modes_gets_a_note(tmp_path, capsys):
    # issue 20: `modal --modes 3` refused the entry for mode 13 (an error with no file or
    # line); the entry is right for a run of more modes: it gets a located note, and it
    # changes nothing of the three modes computed (the same run without the entry)
    text = MILL.read_text()
    assert text.count("damping: {modal: 1.5 %}") == 1
    path = tmp_path / "mill.yaml"
    path.write_text(text.replace("damping: {modal: 1.5 %}",
                                 "damping:\n  modal:\n    default: 1.5 %\n"
                                 "    modes: {13: 3 %}"))
    line = path.read_text().splitlines().index("    modes: {13: 3 %}") + 1
    few, plain = tmp_path / "few.json", tmp_path / "plain.json"
    assert main(["modal", str(path), "--modes", "3", "--json", str(few)]) == 0
    err = capsys.readouterr().err
    assert (f"torvib: warning: {path}:{line}, key 'damping.modal.modes.13': the damping "
            f"ratio of mode 13 is not used: only the 3 lowest modes were computed") in err
    assert "error" not in err
    data = json.loads(few.read_text())
    assert [w["path"] for w in data["warnings"]] == ["damping.modal.modes.13"]
    assert main(["modal", str(MILL), "--modes", "3", "--json", str(plain)]) == 0
    without = json.loads(plain.read_text())["modes"]
    assert len(data["modes"]) == len(without) == 3
    for ours, other in zip(data["modes"], without, strict=True):
        assert ours["damping_ratio"] == pytest.approx(other["damping_ratio"], rel=1e-12)


def test_a_damping_entry_for_a_rigid_body_mode_is_a_located_error(tmp_path, capsys):
    # the propeller drive turns freely: its mode 1 is a rigid-body rotation
    propeller = EXAMPLES / "propeller-drive.yaml"
    text = propeller.read_text()
    assert text.count("  modal: 1 %\n") == 1
    path = tmp_path / "propeller.yaml"
    path.write_text(text.replace("  modal: 1 %\n", "  modal: {default: 1 %, modes: {1: 5 %}}\n"))
    assert main(["modal", str(path)]) == 2
    err = capsys.readouterr().err
    assert f"torvib: error: {path}:8, key 'damping.modal.modes.1': mode 1 is a rigid-body" in err


@pytest.mark.parametrize(("written", "warned", "hint"), [
    ("60 %", True, ""), ("0.6", True, "did you mean '0.6 %'?"), ("99 %", True, ""),
    ("30 %", False, ""), ("1.5 %", False, ""),
])
def test_an_implausible_modal_damping_ratio_is_warned(tmp_path, written, warned, hint):
    # 50-99 % passed without a word; drivetrains show 0.5 % to some 10 %, up to about 30 %
    # in a mode that a torsional damper is tuned to
    path = tmp_path / "mill.yaml"
    path.write_text(MILL.read_text().replace("damping: {modal: 1.5 %}",
                                             f"damping: {{modal: {written}}}"))
    if not warned:
        torvib.load(path)
        return
    with pytest.warns(torvib.ModelWarning, match="implausible") as record:
        torvib.load(path)
    (warning,) = [w.message for w in record if "damping ratio" in str(w.message)]
    assert warning.path == "damping.modal" and warning.line is not None
    assert hint in warning.message
