"""Figures (issue 11): geometry of every figure family, not file sizes.

Each figure is checked with matplotlib's renderer: no two texts overlap, nothing reaches
beyond the figure, the number of panels is the number asked for. The layout helpers are
checked against closed forms (a two-inertia node) and invariants (a rigid rotation of a
geared train refers to one constant angle).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import torvib
from tests.conftest import EXAMPLES, MILL
from tests.figure_checks import assert_clean, drawn_texts
from torvib.plot import (
    campbell_diagram,
    frequency_chart,
    mode_shape_pages,
    mode_shapes,
    sensitivity_pages,
    tuning_chart,
)
from torvib.plot._train import power_path, referred, shape_nodes
from torvib.report import train_drawing

CONVEYOR = EXAMPLES / "variable-speed-conveyor.yaml"
COMPRESSOR = EXAMPLES / "compressor-train.toml"

MARINE = """
name: marine shafting, engine listed last
materials: {steel: {shear_modulus: 80 GPa, density: 7850 kg/m^3}}
shafts:
  propeller_shaft: {material: steel, sections: [{length: 4 m, outer_diameter: 300 mm, elements: 4}]}
  intermediate: {material: steel, sections: [{length: 2 m, outer_diameter: 250 mm, elements: 2}]}
disks:
  propeller: {at: propeller_shaft.FAR, inertia: 3000 kg*m^2}
  engine: {inertia: 5000 kg*m^2}
springs:
  flywheel_coupling: {between: [engine, intermediate.0], stiffness: 20 MN*m/rad}
  flange: {between: [intermediate.2, propeller_shaft.NEAR], stiffness: 1000 MN*m/rad}
dampers:
  water: {between: [propeller_shaft.FAR, ground], coefficient: 50 kN*m*s/rad}
operation: {driver: engine, speed: 100 rpm}
"""


@pytest.fixture(autouse=True)
def _close_figures():
    yield
    import matplotlib.pyplot as plt

    plt.close("all")


@pytest.fixture(scope="module")
def mill_check():
    return torvib.resonance(torvib.load(MILL))


@pytest.fixture(scope="module")
def conveyor_check():
    return torvib.resonance(torvib.load(CONVEYOR))


def _panels(fig, prefix: str) -> list[str]:
    return [ax.get_label() for ax in fig.axes if ax.get_label().startswith(prefix)]


# ------------------------------------------------------------------------ power path


@pytest.mark.parametrize(("near", "far", "flipped"), [(0, 4, False), (4, 0, True)])
def test_power_path_starts_at_the_driver(near, far, flipped):
    # The engine is listed after the propeller shaft (the marine model of the issue): the
    # path must still start at the driver and run engine -> intermediate -> propeller,
    # each shaft turned so that it is entered at its near end.
    model = torvib.loads(MARINE.replace("NEAR", str(near)).replace("FAR", str(far)))
    system = torvib.assemble(model)
    train = power_path(system)
    assert [p.name for p in train.parts] == ["engine", "intermediate", "propeller_shaft"]
    x = train.x_of()
    engine, propeller = system.nodes.index["engine"], system.nodes.index[f"propeller_shaft.{far}"]
    assert x[engine] == 0.0 and x[propeller] == pytest.approx(train.length)
    assert train.parts[2].flipped is flipped
    # shafts keep their lengths along the axis
    for part in train.parts:
        assert np.ptp(part.x) == pytest.approx(float(part.local[-1]))


def test_power_split_branches_share_one_stretch():
    system = torvib.assemble(torvib.load(MILL))
    train = power_path(system)
    by_name = {p.name: p for p in train.parts}
    assert train.parts[0].name == "motor"
    a, b = by_name["output_a"], by_name["output_b"]
    assert a.branch != b.branch
    assert np.min(a.x) == pytest.approx(np.min(b.x))  # stacked over the same stretch


def test_rigid_rotation_of_a_geared_train_refers_to_one_angle():
    # Invariant: in a rigid-body rotation every node turns by phi_driver * n_i / n_ref, so
    # the referred angle phi_i n_ref / n_i is the same everywhere (the compressor train is
    # free: its mode 1 is that rotation).
    system = torvib.assemble(torvib.load(COMPRESSOR))
    modes = torvib.modal(system)
    speeds = torvib.kinematics(system)
    assert modes.rigid[0]
    raw = modes.shapes[:, 0]
    assert np.ptp(raw) > 0.5 * np.max(np.abs(raw))  # raw angles jump at the mesh
    y = referred(raw, speeds.ratio)
    assert np.ptp(y) < 1e-12 * np.max(np.abs(y))


def test_node_of_two_inertias_divides_the_spring_inversely_to_the_inertias():
    # Closed form: in the flexible mode of J1 - k - J2 the angles are in the ratio
    # phi_2 / phi_1 = -J1 / J2, so the node lies J2 / (J1 + J2) of the way from J1.
    j1, j2 = 2.0, 6.0
    model = torvib.Model(name="two", disks={"a": torvib.Disk(j1), "b": torvib.Disk(j2)},
                         springs={"k": torvib.Spring(("a", "b"), 1e5)},
                         operation=torvib.Operation("a", 60.0))
    system = torvib.assemble(model)
    modes = torvib.modal(system)
    train = power_path(system)
    x = train.x_of()
    nodes = shape_nodes(train, modes.shapes[:, 1])
    assert len(nodes) == 1
    fraction = (nodes[0] - x[0]) / (x[1] - x[0])
    assert fraction == pytest.approx(j2 / (j1 + j2), rel=1e-9)


# ------------------------------------------------------------------------ mode shapes


def test_mode_shape_pages_draw_every_requested_mode():
    system = torvib.assemble(torvib.load(CONVEYOR))
    modes = torvib.modal(system)
    numbers = [2, 3, 4, 5, 6]
    pages = mode_shape_pages(modes, numbers=numbers, speeds=torvib.kinematics(system),
                             per_page=3)
    assert len(pages) == 2
    panels = [label for fig in pages for label in _panels(fig, "mode panel")]
    assert panels == [f"mode panel {n}" for n in numbers]
    for fig in pages:
        assert_clean(fig)
    texts = [t.get_text() for t in drawn_texts(pages[0])]
    # stations, disks, springs and meshes are named; titles carry the dominant element
    for name in ("tyre_coupling (spring)", "stage_1 (mesh)", "pulley", "input.pinion"):
        assert name in texts
    assert any(t.startswith("mode 2: ") and "strain energy: " in t for t in texts)


def test_mode_shapes_say_which_modes_they_leave_for_further_pages(mill_modes):
    fig = mode_shapes(mill_modes, max_panels=3)
    assert len(_panels(fig, "mode panel")) == 3
    assert "further pages" in fig._suptitle.get_text()
    assert_clean(fig)


def test_referred_rigid_mode_draws_flat(mill_modes):
    system = torvib.assemble(torvib.load(COMPRESSOR))
    modes = torvib.modal(system)
    fig = mode_shapes(modes, numbers=[1], speeds=torvib.kinematics(system))
    ax = next(a for a in fig.axes if a.get_label() == "mode panel 1")
    ys = np.concatenate([line.get_ydata() for line in ax.lines if len(line.get_xdata())
                         and line.get_linestyle() in ("-", "None")])
    ys = ys[np.abs(ys) > 0.5]  # the curves, not the zero line
    assert np.allclose(np.abs(ys), 1.0)


def test_bad_mode_numbers_are_refused(mill_modes):
    with pytest.raises(ValueError, match="do not exist"):
        mode_shapes(mill_modes, numbers=[999])


# ------------------------------------------------------------------------ resonance


def test_frequency_chart_is_clean_and_explains_every_line(mill_check):
    fig = frequency_chart(mill_check)
    assert_clean(fig)
    legend = [t.get_text() for t in fig.legends[0].get_texts()]
    assert "gear-mesh frequency and harmonics" in legend
    assert "running-speed order" in legend
    assert any(t.startswith("margin band") for t in legend)
    assert fig.axes[0].get_yscale() == "log"  # 3 Hz .. 1.5 kHz: chosen automatically
    texts = [t.get_text() for t in drawn_texts(fig)]
    for c in mill_check.violations:
        assert f"{100 * c.margin:+.1f} %" in texts
    # mode 2 lies within the margin of the 50 Hz line too (+9.9 %): named beside it
    assert "line 1x +9.9 %" in texts
    assert len([t for t in fig.axes[0].get_yticklabels() if t.get_text()]) >= 5
    linear = frequency_chart(mill_check, yscale="linear")
    assert linear.axes[0].get_yscale() == "linear"
    assert_clean(linear)


def test_campbell_diagram_splits_the_axis_for_low_frequencies(conveyor_check):
    fig = campbell_diagram(conveyor_check)
    assert len(fig.axes) == 2  # low content (running orders, 50 Hz) gets its own panel
    assert_clean(fig)
    legend = [t.get_text() for t in fig.legends[0].get_texts()]
    assert "fixed frequency (line)" in legend and "operating speed range" in legend
    texts = [t.get_text() for t in drawn_texts(fig)]
    in_range = [h for h in torvib.crossings(conveyor_check) if h.in_range]
    for h in in_range:
        assert any(t.startswith(f"{h.mode}: ") for t in texts)
    single = campbell_diagram(conveyor_check, yaxis="linear")
    assert len(single.axes) == 1
    assert_clean(single)


def test_campbell_with_a_cut_off_and_a_speed_range_lays_out(mill_model):
    # The case: with --max-frequency the rotated names were drawn over the title.
    result = torvib.resonance(mill_model, max_frequency_hz=300.0,
                              speed_range_rpm=(600.0, 1000.0))
    for axis in ("auto", "log"):
        fig = campbell_diagram(result, yaxis=axis, max_speed_rpm=1200.0)
        assert_clean(fig)
        title = fig._suptitle.get_window_extent(fig.canvas.get_renderer())
        for text in drawn_texts(fig):
            if text is not fig._suptitle:
                box = text.get_window_extent(fig.canvas.get_renderer())
                assert box.y1 <= title.y0 + 0.5 or box.x0 >= title.x1 or box.x1 <= title.x0


# ------------------------------------------------------------------------ sensitivity, tuning


def test_sensitivity_pages_leave_no_mode_out(mill_modes):
    numbers = [2, 3, 5, 6, 12]
    result = torvib.sensitivity(mill_modes, numbers=numbers)
    pages = sensitivity_pages(result, top=4, per_page=3, shared_scale=True)
    panels = [label for fig in pages for label in _panels(fig, "sensitivity panel")]
    assert panels == [f"sensitivity panel {n}" for n in numbers]
    limits = {ax.get_xlim() for fig in pages for ax in fig.axes
              if ax.get_label().startswith("sensitivity panel")}
    assert len(limits) == 1  # one shared scale over every page
    for fig in pages:
        assert_clean(fig)
        legend = [t.get_text() for t in fig.legends[0].get_texts()]
        assert len(legend) == 2
        for ax in fig.axes:
            if ax.get_label().startswith("sensitivity panel"):
                bars = len(ax.patches)
                values = [t for t in ax.texts if t.get_text()[:1] in "+-"]
                assert bars == 4 and len(values) == bars  # a value on every bar


def test_tuning_chart_puts_before_and_after_side_by_side():
    j1, j2, f_exc = 2.0, 3.0, 100.0
    k_start = (2 * math.pi * 1.05 * f_exc) ** 2 * j1 * j2 / (j1 + j2)
    model = torvib.Model(
        name="two inertias", disks={"a": torvib.Disk(j1), "b": torvib.Disk(j2)},
        springs={"k": torvib.Spring(("a", "b"), k_start)},
        operation=torvib.Operation("a", 60.0),
        resonance=torvib.ResonanceSpec(frequencies={"exc": torvib.Excitation(f_exc)}))
    tuning = torvib.tune(model, vary={"springs.k.stiffness": torvib.Variable(0.5 * k_start,
                                                                              2 * k_start)})
    fig = tuning_chart(tuning)
    assert_clean(fig)
    ax = fig.axes[0]
    stars = [line for line in ax.lines if line.get_marker() == "*"]
    circles = [line for line in ax.lines if line.get_marker() == "o"]
    assert stars and circles
    assert stars[0].get_xdata()[0] < 2 < circles[0].get_xdata()[0]  # offset, not on top
    low, high = ax.get_ylim()
    for line in stars + circles:  # nothing sits on the frame
        y = line.get_ydata()[0]
        assert low * 1.2 < y < high / 1.2


# ------------------------------------------------------------------------ drawing


@pytest.mark.parametrize("path", [*sorted(EXAMPLES.glob("*.*")), "marine"],
                         ids=lambda p: getattr(p, "name", p))
def test_train_drawing_names_every_element(path):
    model = (torvib.loads(MARINE.replace("NEAR", "0").replace("FAR", "4")) if path == "marine"
             else torvib.load(path))
    fig = train_drawing(model)
    assert_clean(fig)
    texts = " ".join(t.get_text() for t in drawn_texts(fig))
    for name in [*model.disks, *model.springs, *model.gear_meshes, *model.dampers]:
        assert name in texts
    for name in model.shafts:
        assert f"shaft {name}" in texts


def test_draw_command_writes_every_format(tmp_path, capsys):
    from torvib.cli.main import main

    for suffix, magic in ((".svg", b"<?xml"), (".png", b"\x89PNG"), (".pdf", b"%PDF")):
        target = tmp_path / f"train{suffix}"
        assert main(["draw", str(COMPRESSOR), "-o", str(target)]) == 0
        assert target.read_bytes().startswith(magic)
    assert main(["draw", str(COMPRESSOR), "-o", str(tmp_path / "train.jpg")]) == 2
    assert "unknown file type '.jpg' for the drawing" in capsys.readouterr().err


def test_modal_plot_pages_are_checked_like_the_first(tmp_path, capsys):
    from torvib.cli.main import main

    target = tmp_path / "modes.png"
    args = ["modal", str(COMPRESSOR), "--plot", str(target), "--plot-modes", "2-4",
            "--per-page", "2"]
    assert main(args) == 0
    assert "3 modes on 2 page(s)" in capsys.readouterr().err
    assert (tmp_path / "modes-2.png").read_bytes().startswith(b"\x89PNG")
    target.unlink()  # page 2 is still there: it is replaced only with --force
    assert main(args) == 2
    assert "modes-2.png: the file exists" in capsys.readouterr().err
    assert main([*args, "--force"]) == 0


def test_resonance_plot_takes_the_frequency_axis(tmp_path, capsys):
    from torvib.cli.main import main

    target = tmp_path / "campbell.png"
    assert main(["resonance", str(CONVEYOR), "--plot", str(target), "--frequency-axis",
                 "log"]) == 0
    assert target.read_bytes().startswith(b"\x89PNG")
    capsys.readouterr()
    with pytest.raises(SystemExit):
        main(["resonance", str(CONVEYOR), "--frequency-axis", "cubic"])
    assert "invalid choice" in capsys.readouterr().err
