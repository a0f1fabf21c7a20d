"""Every message locates its cause: file, line and key path, also for the errors found after
loading (a locked loop, an order of a node the driver does not turn, a node without inertia,
a corner of resonance.ranges)."""

from __future__ import annotations

import pytest

import torvib
from torvib import ModelError, ModelWarning
from torvib.cli import main

from .conftest import EXAMPLES, MILL

CONVEYOR = EXAMPLES / "variable-speed-conveyor.yaml"

LOOP = """  loop:
    pinion: {at: input.pinion, teeth: 27}
    wheel: {at: intermediate.wheel, teeth: 84}
    normal_module: 10 mm
    face_width: 190 mm
    stiffness_per_width: 20 N/(mm*um)
"""


def line_of(path, fragment: str) -> int:
    return next(i for i, line in enumerate(path.read_text().splitlines(), 1) if fragment in line)


@pytest.fixture
def locked(tmp_path):
    # stage_1 again beside itself with one tooth more: 27/84 against 27/83 closes no loop
    path = tmp_path / "locked.yaml"
    path.write_text(MILL.read_text().replace("  girth_b:\n", LOOP + "  girth_b:\n"))
    return path


@pytest.mark.parametrize("command", ["check", "modal", "resonance", "sensitivity"])
def test_a_locked_loop_is_refused_by_every_command(locked, capsys, command):
    assert main([command, str(locked)]) == 2
    err = capsys.readouterr().err
    assert err.startswith(f"torvib: error: {locked}:{line_of(locked, '  loop:')}, key "
                          f"'gear_meshes.loop': the gear meshes form a closed loop")
    assert "the train is locked" in err


def test_a_locked_loop_without_operation_is_refused(locked):
    text = locked.read_text()
    start = text.index("operation:")
    locked.write_text(text[:start] + text[text.index("resonance:"):])
    with pytest.raises(ModelError, match="closed loop"):
        torvib.assemble(torvib.load(locked))


def test_an_order_of_an_undriven_node_names_file_and_line(tmp_path):
    path = tmp_path / "loose.yaml"
    text = CONVEYOR.read_text()
    # the pulley loses its shaft: the 'lagging' order of the pulley has no speed
    assert text.count("  pulley_shaft: {between: [output.coupling, pulley]") == 1
    path.write_text(text.replace("  pulley_shaft: {between: [output.coupling, pulley], "
                                 "stiffness: 14 MN*m/rad}\n", ""))
    with pytest.warns(ModelWarning, match="not connected to the driver"):
        model = torvib.load(path)
    with pytest.raises(ModelError, match="not turned by the driver") as info:
        torvib.resonance(model)
    assert info.value.source == str(path)
    assert info.value.path == "resonance.orders.lagging.of"
    assert info.value.line == line_of(path, "lagging: {of: pulley")


def test_a_node_without_inertia_names_its_shaft():
    # a density so small that rho Jp l_e / 6 underflows to 0 (a Python-built model: files
    # refuse such a density before, see test_limits)
    from torvib.model import Material, Model, Section, Shaft, Spring

    model = Model(name="underflow", materials={"m": Material(8e10, 1e-320)},
                  shafts={"s": Shaft("m", (Section(1.0, 0.1),))},
                  springs={"k": Spring(("s.0", "ground"), 1e6)})
    with pytest.raises(ModelError, match="node 's.0' has no inertia") as info:
        torvib.assemble(model)
    assert info.value.path == "shafts.s"


def test_a_bad_corner_of_the_ranges_names_the_range_and_its_line(tmp_path):
    path = tmp_path / "ranges.yaml"
    path.write_text(MILL.read_text().replace(
                        "  separation_margin: 10 %",
                        "  separation_margin: 10 %\n  ranges:\n"
                        "    input.sections.0.outer_diameter: [100 mm, 400 mm]\n"
                        "    aux_coupling.inertia: [1 kg*m^2, 5 kg*m^2]").replace(
                        "{length: 200 mm, outer_diameter: 160 mm, elements: 2}",
                        "{length: 200 mm, outer_diameter: 160 mm, inner_diameter: 120 mm, "
                        "elements: 2}"))
    with pytest.raises(ModelError) as info:
        torvib.resonance(torvib.load(path))
    error = info.value
    assert error.source == str(path)
    assert error.path == "resonance.ranges.shafts.input.sections.0.outer_diameter"
    assert error.line == line_of(path, "input.sections.0.outer_diameter: [100 mm")
    assert "shafts.input.sections.0.outer_diameter = 100 mm" in error.message
    assert "must be smaller than the outer diameter" in error.message


def test_a_unicode_digit_in_a_key_path(tmp_path):
    path = tmp_path / "digit.yaml"
    path.write_text(MILL.read_text().replace("stations: {wheel: 3, pinion: 9}",
                                             'stations: {wheel: 3, pinion: 9, "²": 0}'))
    with pytest.raises(ModelError, match="cannot be a station name") as info:
        torvib.load(path)
    assert info.value.line == line_of(path, '"²": 0')
