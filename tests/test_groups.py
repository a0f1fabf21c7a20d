"""Parameter groups: one design variable that scales every member alike (issue 12, item 10)."""

from __future__ import annotations

import pytest
from numpy.testing import assert_allclose

import torvib
from torvib.cli import main
from torvib.model._parameters import parameters, with_values

TEXT = """
name: crank train
disks:
  flywheel: {inertia: 12 kg*m^2}
  crank_a: {inertia: 0.8 kg*m^2}
  crank_b: {inertia: 0.8 kg*m^2}
  crank_c: {inertia: 0.9 kg*m^2}
  load: {inertia: 30 kg*m^2}
springs:
  crank_1: {between: [flywheel, crank_a], stiffness: 4 MN*m/rad}
  crank_2: {between: [crank_a, crank_b], stiffness: 4 MN*m/rad}
  crank_3: {between: [crank_b, crank_c], stiffness: 5 MN*m/rad}
  shaft: {between: [crank_c, load], stiffness: 0.6 MN*m/rad}
operation: {driver: flywheel, speed: 600 rpm}
resonance:
  frequencies: {exc: 200 Hz}   # mode 3 (193 Hz) inside the 10 % band
parameter_groups:
  crank_springs: "springs.crank_*.stiffness"
  crank_inertias: [crank_a.inertia, disks.crank_b.inertia, crank_c.inertia]
"""


@pytest.fixture(scope="module")
def model():
    return torvib.loads(TEXT)


def test_groups_are_resolved_and_listed(model):
    assert model.parameter_groups["crank_springs"] == (
        "springs.crank_1.stiffness", "springs.crank_2.stiffness", "springs.crank_3.stiffness")
    paths = [p.path for p in parameters(model)]
    assert "parameter_groups.crank_springs" in paths
    # a group's value is its first member's; setting it scales every member alike
    scaled = with_values(model, {"parameter_groups.crank_springs": 6e6})
    assert [scaled.springs[n].stiffness for n in ("crank_1", "crank_2", "crank_3")] == \
        pytest.approx([6e6, 6e6, 7.5e6])


def test_group_derivative_is_the_weighted_sum_of_the_members(model):
    # d f / d v = sum_i (p_i / v) d f / d p_i (chain rule: p_i = v p_i0 / v0); relative
    # sensitivity = the sum of the members' relative sensitivities.
    modes = torvib.modal(torvib.assemble(model))
    for group in ("crank_springs", "crank_inertias"):
        members = model.parameter_groups[group]
        result = torvib.sensitivity(modes, parameters=[*members, f"parameter_groups.{group}"])
        v = result.values[-1]
        expected = sum(result.values[i] / v * result.derivatives[:, i]
                       for i in range(len(members)))
        assert_allclose(result.derivatives[:, -1], expected, rtol=1e-12, atol=1e-15)
        assert_allclose(result.relative[:, -1], result.relative[:, :-1].sum(axis=1),
                        rtol=1e-12, atol=1e-15)
        # and an independent central difference of the group itself
        numeric = torvib.sensitivity(modes, parameters=[f"parameter_groups.{group}"],
                                     method="central")
        assert_allclose(numeric.relative[1:, 0], result.relative[1:, -1], rtol=1e-5,
                        atol=1e-8)


def test_tuning_a_group_moves_every_member(tmp_path, capsys):
    path = tmp_path / "m.yaml"
    path.write_text(TEXT)
    target = tmp_path / "tuned.yaml"
    code = main(["tune", str(path), "--quiet", "--vary",
                 "crank_springs=1MN*m/rad:20MN*m/rad", "-o", str(target)])
    assert code == 0
    tuned = torvib.load(target)
    k1, k2, k3 = (tuned.springs[n].stiffness for n in ("crank_1", "crank_2", "crank_3"))
    assert k1 == pytest.approx(k2) and k3 / k1 == pytest.approx(5 / 4, rel=1e-5)
    assert k1 != pytest.approx(4e6)


def test_bad_groups():
    with pytest.raises(torvib.ModelError, match="matches no parameter"):
        torvib.loads(TEXT.replace('"springs.crank_*.stiffness"', '"springs.nope_*.stiffness"'))
    with pytest.raises(torvib.ModelError, match="must be of one kind"):
        torvib.loads(TEXT.replace('"springs.crank_*.stiffness"', '"*.crank_*.*"'))
