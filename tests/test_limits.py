"""Limits before work: whole numbers, magnitude ranges, DOF, harmonics, excitation lines and
the eigen-solver's memory are checked before anything is allocated; echoed values are cut."""

from __future__ import annotations

import pytest

import torvib
from torvib import ModelError
from torvib.analysis._modal import DENSE_MAX, max_modes
from torvib.model._reading import _limits as limits

BASE = """name: limits
materials: {{steel: {{shear_modulus: 80 GPa, density: 7850 kg/m^3}}}}
shafts:
  s: {{material: steel, sections: [{{length: {length}, outer_diameter: 100 mm, elements: {n}}}]}}
springs:
  k: {{between: [s.0, ground], stiffness: 1 MN*m/rad}}
resonance: {{mesh_harmonics: {h}}}
"""


def load(length="1 m", n=4, h=3):
    return torvib.loads(BASE.format(length=length, n=n, h=h))


@pytest.mark.parametrize(("value", "message"), [
    (".nan", "expected a whole number"), (".inf", "expected a whole number"),
    ("2.5", "expected a whole number"), ("1.0e+20", "at most 10000"),
    ("1" + "0" * 400, "at most 10000"), ("0", "1 or more"), ("'4'", "expected a whole number"),
])
def test_whole_number_fields(value, message):
    with pytest.raises(ModelError, match=message) as info:
        load(n=value)
    assert info.value.path == "shafts.s.sections.0.elements"


@pytest.mark.parametrize(("length", "message"), [
    ("1e-300 mm", "too small to be physical"), ("1e300 mm", "too large to be physical"),
    ("1" + "0" * 400, "beyond the range"), ("'10 ** 400 mm'", "a power of a number"),
    ("'1e999 mm'", "finite"), (".nan", "finite"),
])
def test_magnitudes_are_range_checked_before_conversion(length, message):
    with pytest.raises(ModelError, match=message) as info:
        load(length=length)
    assert info.value.path == "shafts.s.sections.0.length"


def test_degrees_of_freedom_are_counted_before_numbering():
    sections = ", ".join(["{length: 1 m, outer_diameter: 100 mm, elements: 10000}"] * 11)
    text = BASE.format(length="1 m", n=1, h=3).replace(
        "sections: [{length: 1 m, outer_diameter: 100 mm, elements: 1}]",
        f"sections: [{sections}]")
    with pytest.raises(ModelError, match="110001 degrees of freedom; at most 100000"):
        torvib.loads(text)


def test_harmonics_and_excitation_lines():
    with pytest.raises(ModelError, match="at most 100") as info:
        load(h=101)
    assert info.value.path == "resonance.mesh_harmonics"
    lines = "\n".join(f"    f{i}: {{frequency: {i + 1} Hz, harmonics: 100}}" for i in range(51))
    text = BASE.format(length="1 m", n=4, h=3).replace(
        "resonance: {mesh_harmonics: 3}", f"resonance:\n  frequencies:\n{lines}")
    with pytest.raises(ModelError, match="up to 5102 excitation lines; at most 5000"):
        torvib.loads(text)  # 51 x 100 fixed lines + 1 body x 2 running orders


def test_the_eigen_solver_memory_is_bounded_before_allocating():
    # Lanczos vectors n x (2k + 1) x 8 bytes within 1 GB: k = (1e9 / (8 n) - 1) // 2, and
    # at most 500 modes
    assert max_modes(100_000) == 500
    assert max_modes(400_000) == (1e9 / 3.2e6 - 1) // 2 == 155
    assert max_modes(DENSE_MAX) == DENSE_MAX
    system = torvib.assemble(load(n=DENSE_MAX + 500))
    with pytest.raises(ModelError, match="at most .* modes of it are computed"):
        torvib.modal(system, n_modes=system.n_dof - 10)


def test_echoed_values_are_cut():
    huge = "x" * 900
    text = short = limits.short([huge] * 1000)
    assert len(short) < 300  # 4 items of 60 characters at most
    with pytest.raises(ModelError) as info:
        torvib.loads(f"name: [{', '.join([huge] * 50)}]\n")
    assert len(str(info.value)) < 300
    assert text.startswith("['xxx")


HUGE = "1" + "0" * 400  # an integer beyond the largest float (1.8e308)


@pytest.mark.parametrize(("old", "new", "path"), [
    # each integer read as a float is range-checked before float() (OverflowError before)
    ("resonance: {mesh_harmonics: 3}",
     "operation: {driver: s.0, speed: 1000 rpm}\n"
     f"loads:\n  l: {{at: s.4, torque: 1 kN*m, order: {HUGE}}}",
     "loads.l.order"),
    ("resonance: {mesh_harmonics: 3}",
     f"transient: {{duration: 1 s, rtol: {HUGE}, events: {{e: {{at: s.0, start: 0 s, "
     f"torque: 1 N*m}}}}}}",
     "transient.rtol"),
    ("resonance: {mesh_harmonics: 3}", f"damping: {{modal: {{modes: {{{HUGE}: 2 %}}}}}}",
     f"damping.modal.modes.{HUGE}"),
])
def test_integers_beyond_any_float_are_refused_before_conversion(old, new, path):
    text = BASE.format(length="1 m", n=4, h=3).replace(old, new)
    with pytest.raises(ModelError) as info:
        torvib.loads(text, source="m.yaml")
    assert info.value.path == path
    assert info.value.line is not None
    assert "beyond the range" in info.value.message or "at most 100000" in info.value.message


def test_a_gear_rim_beyond_any_float_is_refused():
    text = BASE.format(length="1 m", n=4, h=3).replace("resonance: {mesh_harmonics: 3}", f"""\
disks:
  b: {{inertia: 1 kg*m^2}}
gear_meshes:
  g:
    pinion: {{at: s.4, teeth: 20, radius: 50 mm, inertia: auto, rim: {HUGE}}}
    wheel: {{at: b, teeth: 40, radius: 100 mm}}
    mesh_stiffness: 1 GN/m""")
    with pytest.raises(ModelError, match="beyond the range") as info:
        torvib.loads(text)
    assert info.value.path == "gear_meshes.g.pinion.rim"


def test_the_element_limit_agrees_with_the_dof_limit():
    # 20,000 elements in one section are 20,001 DOF, well inside the 100,000-DOF limit (a
    # 10,000-element limit of its own refused them); the DOF limit alone bounds a section
    assert limits.MAX_SECTION_ELEMENTS == limits.MAX_DOF
    model = load(n=20_000)
    assert torvib.validate(model).n_dof == 20_001
    with pytest.raises(ModelError, match="100001 degrees of freedom; at most 100000") as info:
        load(n=100_000)
    assert info.value.path == "shafts.s.sections"
    with pytest.raises(ModelError, match="at most 100000") as info:
        load(n=100_001)
    assert info.value.path == "shafts.s.sections.0.elements"


@pytest.mark.parametrize(("value", "refused"), [
    ("1e9 Hz", True), ("10.001 kHz", True), ("10 kHz", False), ("600 Hz", False),
])
def test_modes_up_to_has_a_plausible_range(value, refused):
    # the mill's 6 s start: 7 s with modes up to 1 kHz, 90 s with all 55 up to 17 kHz;
    # above 10 kHz (200 x a 50 Hz line) a cut-off adds time and nothing else
    text = BASE.format(length="1 m", n=4, h=3).replace(
        "resonance: {mesh_harmonics: 3}",
        f"transient: {{duration: 1 s, modes_up_to: {value}, events: {{e: {{at: s.0, "
        f"start: 0 s, torque: 1 N*m}}}}}}")
    if not refused:
        assert torvib.loads(text).transient.modes_up_to_hz <= 10e3
        return
    with pytest.raises(ModelError, match="at most 10000 Hz") as info:
        torvib.loads(text, source="m.yaml")
    assert info.value.path == "transient.modes_up_to" and info.value.line == 7
