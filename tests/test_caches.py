"""Caches keyed on exactly what the cached value depends on.

The layout of a model (triplet rows, columns, bodies) is cached per layout and reused by every
model with the same topology; a value that depends on parameters (node positions along a
shaft) must not come from that cache. The expected numbers are the example's section lengths
(1650 mm for the input shaft: 200 + 550 + 400 + 500 mm) with one length changed by hand.
"""

import numpy as np
import pytest
from numpy.testing import assert_allclose

import torvib
from torvib.cli import main
from torvib.model._writer import write_model

from .conftest import MILL

PATH = "shafts.input.sections.1.length"


def expected_input_positions(length_1: float) -> np.ndarray:
    # sections of 200 mm (2 elements), L1 (4), 400 mm (4), 500 mm (4)
    steps = np.concatenate([np.full(2, 0.1), np.full(4, length_1 / 4), np.full(4, 0.1),
                            np.full(4, 0.125)])
    return np.concatenate([[0.0], np.cumsum(steps)])


def test_positions_follow_a_changed_section_length(mill_model):
    before = torvib.assemble(mill_model)  # fills the layout cache
    assert_allclose(before.positions["input"], expected_input_positions(0.55), rtol=1e-14)
    changed = torvib.with_values(mill_model, {PATH: 5.0})
    after = torvib.assemble(changed)
    assert after.layout is before.layout  # same topology: the layout is shared ...
    assert_allclose(after.positions["input"], expected_input_positions(5.0), rtol=1e-14)
    assert after.positions["input"][-1] == pytest.approx(6.1)  # ... the positions are not
    assert_allclose(before.positions["input"][-1], 1.65, rtol=1e-14)


def test_check_command_reports_the_changed_length(tmp_path, capsys):
    assert main(["check", str(MILL)]) == 0
    assert "shaft input: 15 nodes, 1650 mm" in capsys.readouterr().out
    changed = tmp_path / "long.yaml"
    write_model(MILL, {PATH: 5.0}, changed)
    assert main(["check", str(changed)]) == 0
    assert "shaft input: 15 nodes, 6100 mm" in capsys.readouterr().out


def test_mode_shape_plot_uses_the_changed_positions(mill_model):
    import matplotlib.pyplot as plt

    from torvib.plot import mode_shapes

    torvib.modal(torvib.assemble(mill_model))
    modes = torvib.modal(torvib.assemble(torvib.with_values(mill_model, {PATH: 5.0})))
    figure = mode_shapes(modes, numbers=[2])
    try:
        # the input shaft's line (its 15 nodes), drawn along the power path after the motor
        # and its coupling: its positions from where it starts are the changed ones
        line = next(x for x in figure.axes[0].lines if len(x.get_xdata()) == 15)
        x = np.asarray(line.get_xdata())
        assert_allclose(x - x[0], expected_input_positions(5.0), rtol=1e-14, atol=1e-14)
    finally:
        plt.close(figure)


def test_validation_cache_tells_one_from_one_point_oh(mill_model):
    # The layout checks are remembered per layout key; 1.0 elements must not pass because
    # a model with 1 element per section was checked before (1 == 1.0 in Python).
    import dataclasses

    torvib.validate(mill_model)
    shaft = mill_model.shafts["input"]
    sections = (dataclasses.replace(shaft.sections[0], elements=2.0), *shaft.sections[1:])
    bad = dataclasses.replace(mill_model, shafts={
        **mill_model.shafts, "input": dataclasses.replace(shaft, sections=sections)})
    with pytest.raises(torvib.ModelError, match="whole number") as info:
        torvib.validate(bad)
    assert info.value.path == "shafts.input.sections.0.elements"
