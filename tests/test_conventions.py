"""Conventions pinned by tests: the mode-shape sign, the merging of equal excitation lines,
and speeds across an internal mesh with a gear on the ground (theory.md 4 and 8)."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

import torvib
from torvib import Disk, Gear, GearMesh, Model, Operation, Spring

# --- mode-shape sign: the largest entry of every shape is positive (theory.md 8) ----------


def _largest_entries(modes):
    shapes = modes.shapes
    return shapes[np.argmax(np.abs(shapes), axis=0), np.arange(shapes.shape[1])]


def test_largest_entry_of_every_mode_shape_is_positive(mill_modes):
    assert np.all(_largest_entries(mill_modes) > 0)
    # the convention is not an accident of the solver: some shapes had to be flipped (their
    # first entry is negative while their largest is positive)
    assert np.any(mill_modes.shapes[0] < 0)


def test_sign_convention_holds_for_rigid_modes_and_the_sparse_solver():
    free = Model(name="free pair", disks={"a": Disk(1.0), "b": Disk(3.0), "c": Disk(2.0)},
                 springs={"ab": Spring(("a", "b"), 1e4), "bc": Spring(("b", "c"), 2e4)})
    modes = torvib.modal(torvib.assemble(free))
    assert modes.rigid.tolist() == [True, False, False]
    assert np.all(_largest_entries(modes) > 0)
    chain = Model(name="chain", disks={f"d{i}": Disk(1.0 + 0.01 * i) for i in range(400)},
                  springs={f"k{i}": Spring((f"d{i}", f"d{i + 1}") if i < 399
                                           else ("d399", "ground"), 1e5) for i in range(400)})
    sparse = torvib.modal(torvib.assemble(chain), n_modes=6)
    assert sparse.solver == "sparse"
    assert np.all(_largest_entries(sparse) > 0)


# --- merging of equal excitation lines ---------------------------------------------------

def merging_model() -> Model:
    """m3 and m4 have 23-tooth pinions at the motor's speed: m4's on the motor, m3's behind
    two meshes whose ratios (-11/18)(-18/11) give 1.0000000000000002 in floating point, not 1.
    m6's pinion turns at 1000/999 of the motor speed (0.1 % faster)."""
    def mesh(zp, at_p, zw, at_w, module=0.005):
        return GearMesh(pinion=Gear(zp, at_p), wheel=Gear(zw, at_w), normal_module=module,
                        mesh_stiffness=1e9)

    return Model(
        name="equal and close lines",
        disks={name: Disk(1.0) for name in ("motor", "x", "y", "w3", "w4", "z", "w6")},
        gear_meshes={"m1": mesh(11, "motor", 18, "x"), "m2": mesh(18, "x", 11, "y"),
                     "m3": mesh(23, "y", 40, "w3"), "m4": mesh(23, "motor", 40, "w4"),
                     "m5": mesh(1000, "motor", 999, "z", module=0.0005),
                     "m6": mesh(23, "z", 40, "w6")},
        springs={"mount": Spring(("w6", "ground"), 1e5)},
        operation=Operation(driver="motor", speed_rpm=1000.0))


def test_equal_lines_merge_and_close_lines_do_not():
    system = torvib.assemble(merging_model())
    speeds = torvib.kinematics(system)
    y = speeds.gear_speed_rpm("m3.pinion")
    assert y != 1000.0 and y == pytest.approx(1000.0, rel=1e-15)  # equal up to rounding
    exc = torvib.excitations(system)
    names = exc.names
    # m3 and m4: one physical frequency 23 * 1000 / 60 Hz, one line naming both meshes
    assert "m3/m4 mesh x1" in names
    assert_allclose(exc.line("m3/m4 mesh x1").high_hz, 23 * 1000 / 60, rtol=1e-15)
    assert exc.line("m3/m4 mesh x1").sources == ("m3", "m4")
    # m6 is 0.1 % above: a line of its own (close is not equal)
    assert "m6 mesh x1" in names
    assert_allclose(exc.line("m6 mesh x1").high_hz, 23 * 1000 / 999 * 1000 / 60, rtol=1e-14)
    # running lines: the motor and y turn at one speed (rounding apart), z does not
    assert "motor/y 1x" in names and "z 1x" in names


# --- speeds across an internal mesh with a gear on the ground -----------------------------

def ring_model(*, ring_on_ground: bool) -> Model:
    """A 20-tooth pinion in an 80-tooth ring (internal mesh), one of them on the frame."""
    if ring_on_ground:
        pinion, wheel = Gear(20, "pinion"), Gear(80, ground=True)
    else:
        pinion, wheel = Gear(20, ground=True), Gear(80, "ring")
    driven = "pinion" if ring_on_ground else "ring"
    return Model(
        name="internal mesh, one gear on the frame",
        disks={"motor": Disk(2.0), driven: Disk(1.0)},
        springs={"shaft": Spring(("motor", driven), 1e5)},
        gear_meshes={"inner": GearMesh(pinion=pinion, wheel=wheel, kind="internal",
                                       normal_module=0.004, mesh_stiffness=5e8)},
        operation=Operation(driver="motor", speed_rpm=1200.0))


def test_ring_on_the_ground_turns_with_the_pinion_in_the_same_sense():
    speeds = torvib.kinematics(torvib.assemble(ring_model(ring_on_ground=True)))
    # Hand computation: n_w = -s n_p z_p / z_w with s = -1: +1200 * 20 / 80 = +300 rpm.
    assert_allclose(speeds.gear_speed_rpm("inner.pinion"), 1200.0, rtol=1e-15)
    assert_allclose(speeds.gear_speed_rpm("inner.wheel"), 300.0, rtol=1e-15)
    # f_z = z_p |n_p| / 60 = 20 * 1200 / 60 = 400 Hz
    assert_allclose(speeds.mesh_frequency_hz()["inner"], 400.0, rtol=1e-15)


def test_pinion_on_the_ground_follows_the_driven_ring():
    speeds = torvib.kinematics(torvib.assemble(ring_model(ring_on_ground=False)))
    # Hand computation: n_p = n_w z_w / (-s z_p) = +1200 * 80 / 20 = +4800 rpm (same sense);
    # f_z = 20 * 4800 / 60 = 1600 Hz.
    assert_allclose(speeds.gear_speed_rpm("inner.wheel"), 1200.0, rtol=1e-15)
    assert_allclose(speeds.gear_speed_rpm("inner.pinion"), 4800.0, rtol=1e-15)
    assert_allclose(speeds.mesh_frequency_hz()["inner"], 1600.0, rtol=1e-15)


def test_energy_shares_rank_largest_first_and_twins_by_name():
    # the modal table's order: largest share first; shares equal to 1e-9 of the largest (twin
    # branches, equal but for round-off) by name, so that every run lists them alike
    from torvib.analysis._modal import ranked_by_share

    names = ["girth_b", "pinion", "girth_a", "motor", "zero"]
    shares = [0.3 + 1e-13, 0.1, 0.3, 0.3 - 2e-3, 0.0]
    assert ranked_by_share(shares, names) == [2, 0, 3, 1, 4]
    assert ranked_by_share([0.0, 0.0], ["b", "a"]) == [1, 0]  # all zero: by name
    assert ranked_by_share([], []) == []
