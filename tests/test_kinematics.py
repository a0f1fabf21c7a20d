"""Speeds through the meshes and mesh frequencies (theory.md section 4)."""

import pytest
from numpy.testing import assert_allclose

import torvib
from torvib import Disk, Gear, GearMesh, Model, Operation, Spring


def two_stage(kind2: str = "external") -> Model:
    return Model(
        name="two-stage",
        disks={"motor": Disk(inertia=10.0), "p1": Disk(inertia=1.0), "w1": Disk(inertia=5.0),
               "p2": Disk(inertia=2.0), "w2": Disk(inertia=50.0)},
        springs={"coupling": Spring(between=("motor", "p1"), stiffness=1e6),
                 "shaft2": Spring(between=("w1", "p2"), stiffness=5e6)},
        gear_meshes={
            "stage_1": GearMesh(pinion=Gear(teeth=21, at="p1"), wheel=Gear(teeth=84, at="w1"),
                                normal_module=0.005, mesh_stiffness=1e9),
            "stage_2": GearMesh(pinion=Gear(teeth=19, at="p2"),
                                wheel=Gear(teeth=95, at="w2"), kind=kind2,
                                normal_module=0.008, mesh_stiffness=2e9),
        },
        operation=Operation(driver="motor", speed_rpm=1500.0))


def test_speeds_and_mesh_frequencies_through_two_stages():
    speeds = torvib.kinematics(torvib.assemble(two_stage()))
    # Hand computation: n_w1 = -1500 * 21/84 = -375 rpm; n_w2 = +375 * 19/95 = +75 rpm.
    # f_z1 = 21 * 1500 / 60 = 525 Hz; f_z2 = 19 * 375 / 60 = 118.75 Hz.
    labels = torvib.assemble(two_stage()).dof_labels
    rpm = dict(zip(labels, speeds.speed_rpm(), strict=True))
    assert_allclose([rpm["motor"], rpm["p1"], rpm["w1"], rpm["p2"], rpm["w2"]],
                    [1500, 1500, -375, -375, 75], rtol=1e-14)
    assert_allclose(list(speeds.mesh_frequency_hz().values()), [525.0, 118.75], rtol=1e-14)
    # Speeds scale with the driver's speed (Campbell diagrams rest on this).
    assert_allclose(speeds.mesh_frequency_hz(750.0)["stage_2"], 118.75 / 2, rtol=1e-14)


def test_internal_mesh_keeps_the_sense_of_rotation():
    speeds = torvib.kinematics(torvib.assemble(two_stage("internal")))
    assert_allclose(speeds.gear_speed_rpm("stage_2.wheel"), -375 * 19 / 95, rtol=1e-14)


def test_ground_wheel_turns_with_the_mill(mill_model):
    speeds = torvib.kinematics(torvib.assemble(mill_model))
    # Hand computation from the example's teeth: 990 * (27/83) * (23/41) * (19/228) rpm,
    # with the sense flipping at each of the three external meshes.
    mill_rpm = -990 * 27 / 83 * 23 / 41 * 19 / 228
    assert_allclose(speeds.gear_speed_rpm("girth_a.wheel"), mill_rpm, rtol=1e-14)
    assert_allclose(speeds.mesh_frequency_hz()["stage_1"], 27 * 990 / 60, rtol=1e-14)
    assert_allclose(speeds.mesh_frequency_hz()["girth_b"], 228 * abs(mill_rpm) / 60,
                    rtol=1e-14)


def test_a_locked_loop_is_reported():
    # Two meshes between the same pair of bodies with different ratios lock the train.
    model = two_stage()
    locked = Model(**{**model.__dict__, "gear_meshes": {
        **model.gear_meshes,
        "extra": GearMesh(pinion=Gear(teeth=20, at="p1"), wheel=Gear(teeth=70, at="w1"),
                          normal_module=0.005, mesh_stiffness=1e9)}})
    with pytest.raises(torvib.ModelError, match="closed loop") as info:
        torvib.kinematics(torvib.assemble(locked))
    assert info.value.path.startswith("gear_meshes.")
