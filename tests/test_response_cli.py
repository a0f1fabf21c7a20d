"""``torvib response`` and the damped ``torvib modal``: table, JSON contract, plots, exit
statuses; the examples' additions leave their modal and resonance results unchanged."""

from __future__ import annotations

import json

import numpy as np
import pytest

import torvib
from torvib.cli import main

from .conftest import EXAMPLES, MILL

PROPELLER = EXAMPLES / "propeller-drive.yaml"
ADDED = ["  power: 6 MW\n", ", allowable_shear_stress: 30 MPa",
         ",\n              relative_damping: 0.6, rated_vibratory_torque: 20 kN*m"]


def _undamped_mill(tmp_path):
    """The mill example without this issue's additions (damping, loads, limits, power)."""
    text = MILL.read_text()
    for piece in ADDED:
        assert text.count(piece) == 1, piece
        text = text.replace(piece, "")
    text = text[:text.index("\ndamping: {modal: 1.5 %}")] + text[text.index("\nresonance:"):]
    path = tmp_path / "mill.yaml"
    path.write_text(text)
    return path


def test_mill_additions_change_neither_modes_nor_resonance(tmp_path):
    plain = torvib.load(_undamped_mill(tmp_path))
    assert not plain.loads and not plain.damping.has_modal
    full = torvib.load(MILL)
    a, b = torvib.modal(torvib.assemble(plain)), torvib.modal(torvib.assemble(full))
    assert np.array_equal(a.frequencies_hz, b.frequencies_hz)
    ra, rb = torvib.resonance(plain), torvib.resonance(full)
    assert [(c.mode, c.ok, c.margin) for c in ra.checks] == [(c.mode, c.ok, c.margin)
                                                             for c in rb.checks]


def test_undamped_modal_output_unchanged(tmp_path, capsys):
    path = _undamped_mill(tmp_path)
    assert main(["modal", str(path), "--json", str(tmp_path / "m.json")]) == 0
    data = json.loads((tmp_path / "m.json").read_text())
    assert "damping_ratio" not in data["modes"][0] and "damped_modes" not in data
    assert "zeta" not in capsys.readouterr().out


def test_damped_modal_json(tmp_path):
    assert main(["modal", str(MILL), "--json", str(tmp_path / "m.json")]) == 0
    data = json.loads((tmp_path / "m.json").read_text())
    modes = data["modes"]
    # every mode keeps the modal 1.5 % (to 0.1 %: with a fixed viscous part 2 zeta omega, a
    # hysteretic stiffness raises |lambda| and so lowers zeta = -Re/|lambda| a little); the
    # coupling's relative damping (psi = 0.6, 34 % of mode 1's strain energy) adds about
    # eta / 2 x 34 % = 1.6 % to mode 1
    assert all(m["damping_ratio"] >= 0.015 * (1 - 1e-3) for m in modes)
    assert modes[0]["damping_ratio"] == pytest.approx(0.015 + 0.6 / (4 * np.pi) * 0.34,
                                                      rel=0.05)
    assert all(abs(m["damped_frequency_hz"] / m["frequency_hz"] - 1) < 0.01 for m in modes)
    assert data["damped_modes"] == "state space"


def test_mill_table_and_json(tmp_path, capsys):
    target = tmp_path / "r.json"
    assert main(["response", str(MILL), "--json", str(target), "--strict"]) == 0
    text = capsys.readouterr().out
    assert "state space" in text and "modal 1.5 %" in text
    assert "checks: 19 passed, 0 failed" in text
    data = json.loads(target.read_text())
    # the worst residual ||Z x - F|| / ||F|| of the solutions, within the solver's check
    assert 0 <= data["residual_max"] <= 1e-10
    assert f"  residual: {data['residual_max']:.1e} (largest ||Z x - F|| / ||F||)" in text
    assert data["speeds_rpm"] == [990.0]
    kinds = {e["kind"] for e in data["elements"]}
    assert kinds == {"shaft section", "spring", "gear mesh"}
    e = next(e for e in data["elements"] if e["name"] == "pencoflex")
    for key in ("torque_amplitude", "max_torque_amplitude", "speed_at_max_rpm", "torque_peak",
                "static_torque", "stress_amplitude", "max_stress_amplitude",
                "force_amplitude", "contributions"):
        assert key in e
    # static torque of the coupling: T = P / omega = 6 MW / (990 rpm)
    assert e["static_torque"] == pytest.approx(6e6 / (990 * np.pi / 30), rel=1e-9)
    c = e["contributions"][0]
    assert set(c) >= {"load", "harmonic", "frequency_hz", "torque_amplitude"}
    mesh = next(e for e in data["elements"] if e["name"] == "stage_1")
    assert mesh["force_amplitude"] is not None and mesh["stress_amplitude"] is None
    check = data["checks"][0]
    assert set(check) >= {"element", "criterion", "value", "limit", "ok"}


def test_strict_fails_on_a_violated_limit(tmp_path):
    path = tmp_path / "tight.yaml"
    path.write_text(MILL.read_text().replace("rated_vibratory_torque: 20 kN*m",
                                             "rated_vibratory_torque: 1 kN*m"))
    assert main(["response", str(path)]) == 0
    assert main(["response", str(path), "--strict"]) == 1


def test_variable_speed_example_plot_and_json(tmp_path, capsys):
    target, plot = tmp_path / "p.json", tmp_path / "p.png"
    assert main(["response", str(PROPELLER), "--speeds", "150:600:9", "--json", str(target),
                 "--plot", str(plot), "--top", "3"]) == 0
    data = json.loads(target.read_text())
    assert len(data["speeds_rpm"]) == 9 and data["refined"]
    coupling = next(e for e in data["elements"] if e["name"] == "flexible_coupling")
    # the blade-pass order crosses mode 2 in the range: the maximum lies there, between
    # grid speeds, and above every grid value
    crossing = next(c for c in data["crossings"] if c["excitation"] == "blade_pass")
    assert coupling["speed_at_max_rpm"] == pytest.approx(crossing["speed_rpm"], rel=0.01)
    assert coupling["max_torque_amplitude"] > max(coupling["torque_amplitude"])
    assert coupling["torque_peak"] is not None
    assert plot.stat().st_size > 10_000


def test_frf_json_and_plot(tmp_path):
    target, plot = tmp_path / "f.json", tmp_path / "f.png"
    assert main(["response", str(MILL), "--frf", "motor", "--frequencies", "1:300:50",
                 "--json", str(target), "--plot", str(plot)]) == 0
    data = json.loads(target.read_text())
    # the 50 frequencies of the grid and the damped natural frequencies within 1..300 Hz
    # (issue 20: the grid gets them added), one list, ascending
    natural = [m["frequency_hz"] for m in data["natural_frequencies"]]
    assert data["input"] == "motor" and len(natural) == 5
    assert data["frequencies_hz"] == sorted([*np.linspace(1, 300, 50), *natural])
    assert 0 <= data["residual_max"] <= 1e-10
    assert {"label", "receptance"} <= set(data["nodes"][0])
    assert {"name", "kind", "torque_per_unit_torque"} <= set(data["elements"][0])
    assert plot.stat().st_size > 10_000


@pytest.mark.parametrize("argv", [
    ["--speeds", "600:100:5"], ["--speeds", "a:b:c"], ["--frf", "motor"],
    ["--frf", "nonode", "--frequencies", "1:10:5"], ["--frf", "motor", "--frequencies", "0:10:5"],
])
def test_bad_options_exit_2(argv, capsys):
    assert main(["response", str(MILL), *argv]) == 2
    err = capsys.readouterr().err
    assert err.startswith("torvib: error:") and "Traceback" not in err


def test_check_shares_stay_short():
    # whole percent as before; an absurd share in three digits, not a 30-digit column
    from torvib.cli.response import _share

    assert _share(57.3, 100.0) == "57%"
    assert _share(1e30, 1.0) == "1e+32%"
