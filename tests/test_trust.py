"""No silently wrong model (issue 12): the silently-wrong cases of the issue now warn or fail,
unit strings are strict, loose parts are named."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

import torvib
from torvib import (
    Disk,
    Excitation,
    Model,
    ModelError,
    ModelWarning,
    Operation,
    ResonanceSpec,
    Spring,
)
from torvib.cli import main
from torvib.model import _units as units
from torvib.model._types import Variable

from .conftest import MILL

MILL_TEXT = MILL.read_text()


def _load(tmp_path, text: str, name: str = "m.yaml"):
    path = tmp_path / name
    path.write_text(text)
    return torvib.load(path), path


def _mill(tmp_path, old: str, new: str, count: int = 1):
    assert MILL_TEXT.count(old) >= count, old
    return _load(tmp_path, MILL_TEXT.replace(old, new, count))


# --- the six silently-wrong cases --------------------------------------------------------

def test_case1_plain_module_in_metres_warns_with_the_plausible_reading(tmp_path):
    with pytest.warns(ModelWarning) as record:
        _, path = _mill(tmp_path, "normal_module: 10 mm", "normal_module: 10")
    (w,) = [r.message for r in record]
    assert w.path == "gear_meshes.stage_1.normal_module"
    assert w.source == str(path) and w.line == MILL_TEXT.splitlines().index(
        "    normal_module: 10 mm") + 1
    assert "normal_module: 10 is 10 m" in w.message and "did you mean 10 mm?" in w.message


def test_case2_tuning_bounds_must_hold_the_start_value(tmp_path, capsys):
    # 150:320 as plain numbers are metres; the start value is 0.19 m.
    code = main(["tune", str(MILL), "--quiet",
                 "--vary", "gear_meshes.stage_1.face_width=150:320"])
    err = capsys.readouterr().err
    assert code == 2
    assert "do not contain the start value 190 mm" in err
    assert "did you mean 150mm:320mm?" in err
    model = torvib.load(MILL)
    with pytest.raises(torvib.ArgumentError, match="do not contain the start value"):
        torvib.tune(model, vary={"stage_1.face_width": Variable(150.0, 320.0)})


def test_case2_a_mode_is_cleared_only_with_an_unambiguous_pairing(monkeypatch):
    # Two inertias on a spring, one fixed excitation: tuning clears mode 2 (test_tuning's
    # closed form). With the pairing made ambiguous (MAC 0.5 < MAC_CLEARED), the same tuned
    # model must not count as cleared.
    from torvib.tuning import _tune, _verdict

    j1, j2, f_exc = 2.0, 3.0, 100.0
    k = (2 * math.pi * 1.05 * f_exc) ** 2 * j1 * j2 / (j1 + j2)
    model = Model(name="two", disks={"a": Disk(inertia=j1), "b": Disk(inertia=j2)},
                  springs={"k": Spring(between=("a", "b"), stiffness=k)},
                  operation=Operation(driver="a", speed_rpm=60.0),
                  resonance=ResonanceSpec(frequencies={"exc": Excitation(f_exc)}))
    vary = {"springs.k.stiffness": Variable(0.5 * k, 2 * k)}
    assert _tune.tune(model, vary=vary).feasible
    real = _verdict.paired_mac

    def ambiguous(a, b):
        index, quality = real(a, b)
        return index, np.minimum(quality, 0.5)

    monkeypatch.setattr(_verdict, "paired_mac", ambiguous)
    result = _tune.tune(model, vary=vary)
    assert not result.feasible
    (left,) = result.uncleared
    assert "ambiguous" in left.reason and "0.8" in left.reason


def test_case3_shaft_in_metres_warns_for_length_and_diameter(tmp_path):
    with pytest.warns(ModelWarning) as record:
        _mill(tmp_path, "{length: 550 mm, outer_diameter: 190 mm, elements: 4}",
              "{length: 8000, outer_diameter: 400, elements: 4}")
    messages = {r.message.path: r.message.message for r in record}
    assert "did you mean 8000 mm?" in messages["shafts.input.sections.1.length"]
    assert "did you mean 400 mm?" in messages["shafts.input.sections.1.outer_diameter"]


def test_case4_plain_stiffness_per_width_warns(tmp_path):
    with pytest.warns(ModelWarning) as record:
        _mill(tmp_path, "stiffness_per_width: 20 N/(mm*um)", "stiffness_per_width: 20")
    (w,) = [r.message for r in record]
    assert w.message == ("stiffness_per_width: 20 is 20 N/m^2 (drivetrains use 3 .. 40 "
                         "N/(mm*um)); did you mean 20 N/(mm*um)?")


def test_case5_a_disk_without_at_is_named_as_a_loose_part(tmp_path):
    with pytest.warns(ModelWarning) as record:
        model, _ = _mill(tmp_path, "  pinion_b: {inertia: 28 kg*m^2}\n",
                         "  pinion_b: {inertia: 28 kg*m^2}\n  propeller: {inertia: 5 kg*m^2}\n")
    (w,) = [r.message for r in record]
    assert w.path == "disks.propeller" and w.line is not None
    assert w.message.startswith("disk 'propeller' is not connected to the driver 'motor'")
    assert "rigid-body mode" in w.message


def test_an_undriven_mesh_gets_no_line_and_no_nan(tmp_path):
    # a - b driven; c and d mesh with each other but nothing joins them to a or b.
    text = """
name: loose mesh
disks: {a: {inertia: 2}, b: {inertia: 3}, c: {inertia: 1}, d: {inertia: 1}}
springs: {k: {between: [a, b], stiffness: 4e5}}
gear_meshes:
  m:
    pinion: {at: c, teeth: 20, radius: 50 mm}
    wheel: {at: d, teeth: 40, radius: 100 mm}
    mesh_stiffness: 1 GN/m
operation: {driver: a, speed: 600 rpm}
"""
    with pytest.warns(ModelWarning, match=r"disk 'c' and disk 'd' \(with gear mesh m\) are "
                                          r"not connected to the driver 'a'"):
        model, _ = _load(tmp_path, text)
    lines = torvib.excitations(torvib.assemble(model))
    assert not any("m mesh" in name for name in lines.names)
    assert np.all(np.isfinite(lines.low_hz)) and np.all(np.isfinite(lines.high_hz))


def test_examples_load_without_warnings():
    from .conftest import EXAMPLES

    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for path in sorted(EXAMPLES.iterdir()):
            torvib.load(path)


# --- strict unit strings -----------------------------------------------------------------

@pytest.mark.parametrize(
    ("value", "kind", "message"),
    [
        ("190,5 mm", units.LENGTH, "decimal comma: write a decimal point, e.g. '190.5 mm'"),
        ("1,5 m", units.LENGTH, "decimal comma"),
        ("1..2 mm", units.LENGTH, "holds '..'"),
        ("mm", units.LENGTH, "has no number"),
        ("rpm", units.SPEED, "has no number"),
        ("10 %", units.ANGLE, "'%' is a fraction, not an angle"),
        ("2*3 mm", units.LENGTH, "which is no unit"),
        ("0.5 MNm/rad", units.TORSIONAL_STIFFNESS, "did you mean '0.5 MN*m/rad'?"),
        ("5 kgm^2", units.INERTIA, "did you mean '5 kg*m^2'?"),
    ],
)
def test_strict_unit_strings(value, kind, message):
    with pytest.raises(ModelError, match=message.replace("*", r"\*").replace("(", r"\(")
                       .replace(")", r"\)").replace("?", r"\?").replace("^", r"\^")):
        units.parse(value, kind, path="x")


def test_implausible_prefix_warns_with_the_likely_prefix(tmp_path):
    # 190 Mm (1.9e8 m) lies beyond the magnitudes torvib reads at all: refused outright.
    with pytest.raises(ModelError, match="'190 Mm' is too large to be physical"):
        _mill(tmp_path, "outer_diameter: 190 mm", "outer_diameter: 190 Mm")
    # 0.19 km (190 m) is within them but no shaft diameter: a warning
    with pytest.warns(ModelWarning, match=r"'0.19 km' is 190 m \(drivetrains use 3 mm"):
        _mill(tmp_path, "outer_diameter: 190 mm", "outer_diameter: 0.19 km")


def test_decimal_comma_in_a_flow_mapping_is_named(tmp_path):
    # YAML reads {inertia: 1,4 kg*m^2} as inertia 1 and a key '4 kg*m^2'
    with pytest.raises(ModelError, match="decimal comma"):
        _mill(tmp_path, "aux_coupling: {at: [input.13, input.14], inertia: 4 kg*m^2}",
              "aux_coupling: {at: [input.13, input.14], inertia: 1,4 kg*m^2}")


def test_units_explicit_refuses_plain_numbers(tmp_path):
    text = "units: explicit\n" + MILL_TEXT
    model, _ = _load(tmp_path, text)  # every value of the mill carries its unit
    assert model.name.startswith("Cement mill")
    with pytest.raises(ModelError, match="'units: explicit'") as info:
        _load(tmp_path, text.replace("normal_module: 10 mm", "normal_module: 0.01"))
    assert info.value.path == "gear_meshes.stage_1.normal_module" and info.value.line
    with pytest.raises(ModelError, match="units must be 'explicit'"):
        _load(tmp_path, "units: metric\n" + MILL_TEXT)


# --- references ----------------------------------------------------------------------------

def test_a_disk_at_one_node_can_be_named_as_that_node(tmp_path):
    # wheel_2 sits at intermediate.wheel: a spring to 'wheel_2' is a spring to that node.
    base, _ = _load(tmp_path, MILL_TEXT)
    text = MILL_TEXT.replace(
        "  motor_shaft:", "  extra: {between: [wheel_2, ground], stiffness: 1 MN*m/rad}\n"
        "  motor_shaft:")
    named, _ = _load(tmp_path, text)
    by_node, _ = _load(tmp_path, text.replace("[wheel_2, ground]", "[intermediate.wheel, ground]"))
    f_named = torvib.modal(torvib.assemble(named)).frequencies_hz
    f_node = torvib.modal(torvib.assemble(by_node)).frequencies_hz
    np.testing.assert_array_equal(f_named, f_node)
    assert not np.allclose(f_named, torvib.modal(torvib.assemble(base)).frequencies_hz)


def test_ground_near_miss_is_suggested(tmp_path):
    with pytest.raises(ModelError, match="the rigid frame is written 'ground'"):
        _mill(tmp_path, "between: [motor, coupling_motor_half]", "between: [motor, Ground]")
