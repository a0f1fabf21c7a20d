"""Excitation lines: mesh frequencies, running orders, user orders and frequencies, and the
electrical lines of a motor fed from the grid."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest
import scipy.linalg
from numpy.testing import assert_allclose

import torvib
from torvib.model._load import from_data

from .conftest import MILL
from .test_reference_assembly import reference_matrices


def two_stage(speed="1500 rpm", **resonance):
    """Motor -> input shaft -> 20/60 -> intermediate -> 15/45 -> output (hand-checkable)."""
    shaft = {"material": "steel", "sections": [{"length": 0.3, "outer_diameter": 0.08}]}
    return from_data({
        "name": "two-stage train",
        "materials": {"steel": {"shear_modulus": 80e9, "density": 7850}},
        "shafts": {"input": shaft, "intermediate": shaft, "output": shaft},
        "disks": {"motor": {"inertia": 2.0}, "load": {"at": "output.1", "inertia": 50.0}},
        "springs": {"coupling": {"between": ["motor", "input.0"], "stiffness": 1e5}},
        "gear_meshes": {
            "s1": {"pinion": {"at": "input.1", "teeth": 20, "radius": 0.05},
                   "wheel": {"at": "intermediate.0", "teeth": 60, "radius": 0.15},
                   "mesh_stiffness": 1e9},
            "s2": {"pinion": {"at": "intermediate.1", "teeth": 15, "radius": 0.06},
                   "wheel": {"at": "output.0", "teeth": 45, "radius": 0.18},
                   "mesh_stiffness": 1e9},
        },
        "operation": {"driver": "motor", "speed": speed},
        "resonance": resonance,
    })


def lines_of(model, **kwargs) -> dict[str, torvib.ExcitationLine]:
    return {line.name: line for line in torvib.excitations(torvib.assemble(model), **kwargs)}


def test_mesh_frequencies_through_a_two_stage_train():
    lines = lines_of(two_stage())
    # Hand computation: f_z1 = 20 teeth x 1500 rpm / 60 = 500 Hz; the intermediate shaft
    # turns at 1500 x 20/60 = 500 rpm, so f_z2 = 15 x 500 / 60 = 125 Hz; harmonics h f_z.
    expected = {"s1 mesh x1": 500.0, "s1 mesh x2": 1000.0, "s1 mesh x3": 1500.0,
                "s2 mesh x1": 125.0, "s2 mesh x2": 250.0, "s2 mesh x3": 375.0}
    for name, f in expected.items():
        assert_allclose(lines[name].high_hz, f, rtol=1e-12)
        assert lines[name].low_hz == lines[name].high_hz
        assert lines[name].kind == "mesh"


def test_running_orders_of_every_body():
    lines = lines_of(two_stage())
    # Hand computation: motor and input shaft (joined by the coupling spring) at 1500 rpm =
    # 25 Hz; intermediate 500 rpm = 8.333 Hz; output 500 x 15/45 = 166.67 rpm = 2.778 Hz.
    expected = {"motor/input 1x": 25.0, "motor/input 2x": 50.0,
                "intermediate 1x": 500 / 60, "intermediate 2x": 1000 / 60,
                "output 1x": 500 / 3 / 60, "output 2x": 1000 / 3 / 60}
    for name, f in expected.items():
        assert_allclose(lines[name].high_hz, f, rtol=1e-12)
        assert lines[name].kind == "running"
    assert len(lines) == 12


def test_speed_range_turns_lines_into_bands():
    lines = lines_of(two_stage(speed={"min": "1000 rpm", "max": "1500 rpm"}))
    # Hand computation: 20 x 1000 / 60 = 333.33 Hz at the bottom of the range.
    assert_allclose([lines["s1 mesh x1"].low_hz, lines["s1 mesh x1"].high_hz],
                    [1000 / 3, 500.0], rtol=1e-12)
    # The line itself: f = 20 n / 60 [Hz], slope 1/3 Hz per rpm.
    assert_allclose(lines["s1 mesh x1"].hz_per_rpm, 1 / 3, rtol=1e-12)


def test_speed_arguments_override_the_model():
    fixed = lines_of(two_stage(speed={"min": "1000 rpm", "max": "1500 rpm"}), speed_rpm=1200.0)
    assert fixed["s1 mesh x1"].low_hz == fixed["s1 mesh x1"].high_hz
    assert_allclose(fixed["s1 mesh x1"].high_hz, 400.0, rtol=1e-12)  # 20 x 1200 / 60
    ranged = lines_of(two_stage(), speed_range_rpm=(600.0, 1200.0))
    assert_allclose([ranged["s2 mesh x1"].low_hz, ranged["s2 mesh x1"].high_hz],
                    [50.0, 100.0], rtol=1e-12)  # 15 x (600..1200) x 20/60 / 60


def test_user_frequencies_and_orders():
    model = two_stage(frequencies={"line": {"frequency": "50 Hz", "harmonics": 2},
                                   "hum": "60 Hz"},
                      orders={"blades": {"of": "output.1", "order": 7},
                              "teeth": {"of": "s2.wheel", "order": 45}})
    lines = lines_of(model)
    assert lines["line x1"].high_hz == 50.0
    assert lines["line x2"].high_hz == 100.0
    assert lines["hum"].high_hz == 60.0
    assert lines["line x2"].hz_per_rpm == 0.0
    # Hand computation: output at 166.67 rpm; 7 x 166.67 / 60 = 19.44 Hz.
    assert_allclose(lines["blades"].high_hz, 7 * 500 / 3 / 60, rtol=1e-12)
    # The 45 teeth of the s2 wheel passing once a turn = the s2 mesh frequency, 125 Hz.
    assert_allclose(lines["teeth"].high_hz, 125.0, rtol=1e-12)


def test_identical_meshes_and_bodies_give_one_line():
    lines = lines_of(torvib.load(MILL))
    # The power split: stage_2a and stage_2b have the same teeth on the same shaft, the two
    # output shafts turn at one speed, so each frequency is one line named for both.
    # Hand computation: 990 rpm x 27/83 = 322.05 rpm; 23 teeth x 322.05 / 60 = 123.45 Hz.
    assert_allclose(lines["stage_2a/stage_2b mesh x1"].high_hz, 990 * 27 / 83 * 23 / 60,
                    rtol=1e-9)
    assert lines["stage_2a/stage_2b mesh x1"].sources == ("stage_2a", "stage_2b")
    assert_allclose(lines["output_a/output_b 1x"].high_hz, 990 * 27 / 83 * 23 / 41 / 60,
                    rtol=1e-9)
    assert_allclose(lines["girth_a/girth_b mesh x1"].high_hz,
                    19 * 990 * 27 / 83 * 23 / 41 / 60, rtol=1e-9)
    assert not any(name.startswith("stage_2a mesh") for name in lines)
    # 3 mesh groups x 3 harmonics + 3 speed groups x 2 running orders + 1x and 2x of the
    # 50 Hz line (the motor runs direct on line: operation.line_frequency).
    assert len(lines) == 17


def test_order_of_a_ground_gear():
    model = torvib.load(MILL)
    spec = model.resonance
    lifters = torvib.Order(of="girth_a.wheel", order=12.0)
    model = dataclasses.replace(model, resonance=dataclasses.replace(
        spec, orders={"lifters": lifters}))
    lines = lines_of(model)
    # Hand computation: the mill (girth wheel, 228 teeth) turns at
    # 990 x 27/83 x 23/41 x 19/228 rpm; 12 lifters pass per turn.
    assert_allclose(lines["lifters"].high_hz, 12 * 990 * 27 / 83 * 23 / 41 * 19 / 228 / 60,
                    rtol=1e-9)


def test_bad_resonance_sections_name_the_key():
    with pytest.raises(torvib.ModelError, match="both a frequency and an order"):
        two_stage(frequencies={"x": "50 Hz"}, orders={"x": {"of": "motor", "order": 2}})
    with pytest.raises(torvib.ModelError, match="listed twice"):
        two_stage(running_orders=[1, 1])
    with pytest.raises(torvib.ModelError, match="resonance.orders.o.of"):
        two_stage(orders={"o": {"of": "nowhere", "order": 2}})
    with pytest.raises(torvib.ModelError, match="frequency"):
        two_stage(frequencies={"line": "50 kg"})


def _in_resonance(extra: str) -> str:
    """The mill example with ``extra`` keys added to its resonance section (which is not the
    last section of the file)."""
    text = MILL.read_text()
    anchor = "  separation_margin: 10 %\n"
    assert text.count(anchor) == 1
    return text.replace(anchor, anchor + extra)


def test_order_lists_harmonics_vfd_and_frequency_lists():
    # Lines from the definitions: order o of a node turning at n rpm is o n / 60 Hz; a VFD of
    # p poles feeds n p / 120 Hz, and its harmonic h is an order h p / 2 of the speed.
    text = _in_resonance("""  orders:
    crank: {of: motor, order: [0.5, 1, 1.5]}
    half: {of: motor, order: 0.5, harmonics: 4}
    vfd: {of: motor, poles: 4, harmonics: [6, 12]}
  frequencies:
    switching: {frequency: [300 Hz, 600 Hz]}
""")
    lines = torvib.excitations(torvib.assemble(torvib.loads(text)))
    n = 990.0
    got = {line.name: line.high_hz for line in lines if line.kind in ("order", "frequency")}
    assert got == pytest.approx({
        "crank 0.5x": 0.5 * n / 60, "crank 1x": n / 60, "crank 1.5x": 1.5 * n / 60,
        "half 0.5x": 0.5 * n / 60, "half 1x": n / 60, "half 1.5x": 1.5 * n / 60,
        "half 2x": 2 * n / 60, "vfd x6": 6 * n * 4 / 120, "vfd x12": 12 * n * 4 / 120,
        "switching 300 Hz": 300.0, "switching 600 Hz": 600.0})
    with pytest.raises(torvib.ModelError, match="give 'order'"):
        torvib.loads(_in_resonance("  orders:\n    x: {of: motor}\n"))
    with pytest.raises(torvib.ModelError, match="poles must be an even"):
        torvib.loads(_in_resonance("  orders:\n    x: {of: motor, poles: 3}\n"))


def test_line_frequency_gives_electrical_lines_at_1x_and_2x():
    # operation.line_frequency: fixed lines at 1x and 2x the line frequency, after every
    # other line (the indices of the others are those of a model without it)
    plain = lines_of(two_stage())
    model = two_stage()
    model = dataclasses.replace(model, operation=dataclasses.replace(model.operation,
                                                                     line_frequency_hz=60.0))
    lines = lines_of(model)
    assert list(lines)[:len(plain)] == list(plain)
    assert list(lines)[len(plain):] == ["line 1x", "line 2x"]
    for name, f in (("line 1x", 60.0), ("line 2x", 120.0)):
        line = lines[name]
        assert (line.kind, line.fixed_hz, line.low_hz, line.high_hz) == ("electrical", f, f, f)
        assert line.hz_per_rpm == 0.0 and line.sources == ("operation.line_frequency",)
    # fixed over a speed range too
    assert lines_of(model, speed_range_rpm=(600, 1500))["line 2x"].low_hz == 120.0


def test_the_mill_mode_2_lies_within_the_margin_of_the_50_hz_line():
    # The mill's motor runs direct on line from 50 Hz (the example says so). Its mode 2,
    # from an independent dense assembly (test_reference_assembly) and scipy's eigh, lies
    # (f2 - 50) / 50 = +9.86 % above the line: inside the 10 % margin, a real finding that
    # the check must show beside the nearer girth mesh (-4.0 %).
    model = torvib.load(MILL)
    assert model.operation.line_frequency_hz == 50.0
    k, m = reference_matrices(model)
    f2 = float(np.sqrt(scipy.linalg.eigh(k, m, eigvals_only=True)[1]) / (2 * np.pi))
    expected = (f2 - 50.0) / 50.0
    assert 0.09 < expected < 0.1
    result = torvib.resonance(model)
    hits = dict(result.violated_by(2))
    assert list(hits) == ["girth_a/girth_b mesh x1", "line 1x"]  # nearest first
    assert hits["line 1x"] == pytest.approx(expected, rel=1e-9)  # eigenvalues to 1e-10
    assert result.check_of(2).nearest_excitation == "girth_a/girth_b mesh x1"
    # a mode that keeps the margin is violated by nothing
    assert result.check_of(1).ok and result.violated_by(1) == ()


@pytest.mark.parametrize(("value", "fragment"), [
    ("-50 Hz", "line frequency must be positive"), ("50 kg", "not a frequency"),
])
def test_bad_line_frequencies_name_the_key(tmp_path, value, fragment):
    path = tmp_path / "mill.yaml"
    path.write_text(MILL.read_text().replace("line_frequency: 50 Hz", f"line_frequency: {value}"))
    with pytest.raises(torvib.ModelError, match=fragment) as info:
        torvib.load(path)
    assert info.value.path == "operation.line_frequency" and info.value.line is not None


@pytest.mark.parametrize(("value", "hint"), [
    ("50 kHz", "did you mean '50 Hz'?"), ("5 Hz", "check the value and its unit"),
])
def test_an_implausible_line_frequency_is_warned(tmp_path, value, hint):
    # grids run at 50 or 60 Hz, railways at 16.7 Hz, aircraft at 400 Hz: 10 .. 500 Hz
    path = tmp_path / "mill.yaml"
    path.write_text(MILL.read_text().replace("line_frequency: 50 Hz", f"line_frequency: {value}"))
    with pytest.warns(torvib.ModelWarning, match="10 Hz .. 500 Hz") as record:
        torvib.load(path)
    (warning,) = [w.message for w in record if "line_frequency" in str(w.message)]
    assert warning.path == "operation.line_frequency" and hint in warning.message


def test_a_user_excitation_may_not_take_an_electrical_line_name():
    text = MILL.read_text().replace(
        "  separation_margin: 10 %\n",
        "  separation_margin: 10 %\n  frequencies: {line 2x: 100 Hz}\n")
    with pytest.raises(torvib.ModelError, match="names an electrical line") as info:
        torvib.loads(text)
    assert info.value.path == "resonance.frequencies.line 2x"
