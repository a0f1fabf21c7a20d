"""Rigid joints (``rigid: true`` on a spring: the nodes move as one, by a constraint T with
K_r = T^T K T, M_r = T^T M T) and the conditioning warning they are the remedy for."""

from __future__ import annotations

import math
import warnings

import numpy as np
import pytest

import torvib
from torvib import ModelError, ModelWarning

from .conftest import MILL

CHAIN = """name: three disks
disks: {{a: {{inertia: 1}}, b: {{inertia: {jb}}}, c: {{inertia: 1}}}}
springs:
  s1: {{between: [a, b], stiffness: 1e6}}
  s2: {{between: [b, c], {s2}}}
operation: {{driver: a, speed: 30 rpm}}
"""

# a -k- (b = c rigidly): omega^2 = k (1/J_a + 1/(J_b + J_c)) = 1.5e6 rad^2/s^2 (two disks)
EXACT_HZ = math.sqrt(1.5e6) / (2 * math.pi)


def modes_of(text, **kwargs):
    return torvib.modal(torvib.assemble(torvib.loads(text)), **kwargs)


def test_a_rigid_joint_gives_the_closed_form():
    modes = modes_of(CHAIN.format(jb=1, s2="rigid: true"))
    assert modes.system.n_dof == 3 and modes.system.n_free == 2
    assert modes.frequencies_hz[1] == pytest.approx(EXACT_HZ, rel=1e-12)
    shapes = modes.shapes
    assert np.allclose(shapes[1], shapes[2])  # b and c move as one, in every mode
    # mass-normalised on the full model: V^T M V = I
    assert np.allclose(shapes.T @ (modes.system.mass @ shapes), np.eye(2), atol=1e-12)


def caught(run):
    """(result, the texts of the ModelWarnings issued by ``run()``)."""
    with warnings.catch_warnings(record=True) as record:
        warnings.simplefilter("always")
        result = run()
    return result, [w.message for w in record if isinstance(w.message, ModelWarning)]


def test_a_huge_stiffness_instead_warns_and_names_the_remedy():
    # 1e22 N m/rad next to 1e6: the lowest flexible mode is lost in round-off
    modes, found = caught(lambda: modes_of(CHAIN.format(jb=1, s2="stiffness: 1e22")))
    assert any("write 'rigid: true' instead of its stiffness" in str(w) for w in found)
    assert modes.unresolved[1]
    _, found = caught(lambda: modes_of(CHAIN.format(jb=1, s2="stiffness: 1e21")))
    assert any("may be off by about" in str(w) for w in found)
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        modes = modes_of(CHAIN.format(jb=1, s2="stiffness: 1e12"))  # fine: no warning
    assert modes.conditioning.error < 1e-4


def test_a_near_massless_node_warns_and_is_not_checked_as_ok():
    text = CHAIN.format(jb="1e-18", s2="stiffness: 1e6")
    result, found = caught(lambda: torvib.resonance(torvib.loads(text)))
    warning = next(w for w in found if "almost no inertia" in str(w))
    assert warning.path == "disks.b.inertia"
    assert "1/k = 1/k_1 + 1/k_2" in warning.message
    assert [x.reason for x in result.left_out if x.mode == 2] == ["lost in round-off"]
    assert result.check_of(2) is None  # never "-100.0 %  ok"
    assert not result.complete and not result.ok


def test_the_mill_with_a_rigid_motor_shaft_equals_the_merged_model():
    # Independent model: motor and coupling_motor_half merged into one disk of 438 kg m^2.
    text = MILL.read_text()
    rigid = text.replace("motor_shaft: {between: [motor, coupling_motor_half], stiffness: "
                         "28 MN*m/rad}", "motor_shaft: {between: [motor, coupling_motor_half],"
                         " rigid: true}")
    merged = text.replace("  motor: {inertia: 420 kg*m^2}", "  motor: {inertia: 438 kg*m^2}"
                          ).replace("  coupling_motor_half: {inertia: 18 kg*m^2}\n", "").replace(
        "  motor_shaft: {between: [motor, coupling_motor_half], stiffness: 28 MN*m/rad}\n",
        "").replace("between: [coupling_motor_half, input.coupling]",
                    "between: [motor, input.coupling]")
    a, b = modes_of(rigid), modes_of(merged)
    assert a.system.n_free == b.system.n_dof == a.system.n_dof - 1
    assert np.allclose(a.frequencies_hz, b.frequencies_hz, rtol=1e-10, atol=1e-9)
    # the sparse solver on the constrained model agrees with the dense one
    sparse = modes_of(rigid, n_modes=8, solver="sparse")
    assert np.allclose(sparse.frequencies_hz, a.frequencies_hz[:8], rtol=1e-8, atol=1e-9)
    # the check and the kinematics see one body: the motor turns with the input shaft
    speeds = torvib.kinematics(a.system)
    assert speeds.speed_rpm()[a.system.nodes.index["coupling_motor_half"]] == pytest.approx(990)


def test_a_rigid_joint_to_the_ground():
    # a -k=4e6- b, b rigidly on the frame: f = sqrt(k / J_a) / (2 pi)
    text = ("name: g\ndisks: {a: {inertia: 1}, b: {inertia: 1}}\nsprings:\n"
            "  k: {between: [a, b], stiffness: 4e6}\n"
            "  fix: {between: [b, ground], rigid: true}\n")
    modes = modes_of(text)
    assert modes.system.n_free == 1 and modes.system.n_rigid == 0
    assert modes.frequencies_hz == pytest.approx([2e3 / (2 * math.pi)], rel=1e-12)
    assert modes.shapes[1, 0] == 0.0


def test_sensitivities_of_a_constrained_model():
    modes = modes_of(CHAIN.format(jb=1, s2="rigid: true"))
    analytic = torvib.sensitivity(modes)
    # f ~ sqrt(k (1/J_a + 1/(J_b + J_c))): S_k = 1/2, S_Ja = -1/3, S_Jb = S_Jc = -1/12
    expected = {"springs.s1.stiffness": 0.5, "disks.a.inertia": -1 / 3,
                "disks.b.inertia": -1 / 12, "disks.c.inertia": -1 / 12}
    for j, name in enumerate(analytic.names):
        assert analytic.relative[1, j] == pytest.approx(expected[name], rel=1e-10)
    complex_step = torvib.sensitivity(modes, method="complex-step")
    assert np.allclose(complex_step.relative, analytic.relative, atol=1e-10)


@pytest.mark.parametrize(("spec", "message"), [
    ("rigid: true, stiffness: 1", "not both"),
    ("rigid: 'yes'", "expected true or false"),
    ("rigid: false", r"missing key 'stiffness' \(or 'rigid: true'"),
])
def test_rigid_joint_input_errors(spec, message):
    with pytest.raises(ModelError, match=message):
        torvib.loads(CHAIN.format(jb=1, s2=spec))


def test_the_examples_are_well_conditioned(mill_modes):
    assert mill_modes.conditioning.error < 1e-8
    assert not mill_modes.unresolved.any()


def test_the_forced_response_refuses_rigid_joints_rather_than_ignoring_them():
    # the response solves the full matrices, where a rigid joint adds nothing: refuse
    model = torvib.loads(CHAIN.format(jb=1, s2="rigid: true"))
    with pytest.raises(ModelError, match="does not take rigid joints") as info:
        torvib.response(model)
    assert info.value.path == "springs.s2"
