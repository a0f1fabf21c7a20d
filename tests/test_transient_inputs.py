"""What a transient run refuses before it integrates: loads it cannot apply, and inputs that
are out of any plausible scale for the run (issue 20)."""

import math

import pytest

import torvib

UNDRIVEN = """
name: undriven
disks:
  a: {inertia: 2.0}
  b: {inertia: 3.0}
  c: {inertia: 1.0}
springs:
  s: {between: [a, b], stiffness: 1.0e5}
  mount: {between: [c, ground], stiffness: 1.0e5}
operation: {driver: a, speed: 300 rpm}
loads:
  pulse: {at: c, LOAD}
transient:
  start: running
  duration: 0.1 s
"""


@pytest.mark.parametrize("load", ["order: 2, torque: 10 kN*m",
                                  "frequency: 20 Hz, torque: {value: 10 kN*m, at_speed: "
                                  "300 rpm, exponent: 2}"])
def test_a_speed_bound_load_on_an_undriven_disk_is_refused_as_by_the_response(load):
    # Disk c hangs on the frame by its own spring: the driver does not turn it, so it has no
    # running speed for an order (or for a speed-dependent amplitude). The forced response
    # refuses the load; the run applied it as a constant 10 kN*m step (cos(2 x 0)), and the
    # mount carried twice that. Both now refuse it with the same message and key.
    with pytest.warns(torvib.ModelWarning, match="not connected to the driver"):
        model = torvib.loads(UNDRIVEN.replace("LOAD", load))
    with pytest.raises(torvib.ModelError) as response:
        torvib.response(model)
    with pytest.raises(torvib.ModelError) as run:
        torvib.transient(model)
    assert run.value.path == response.value.path == "loads.pulse"
    assert run.value.message == response.value.message
    assert "is not turned by the driver" in run.value.message


def test_a_constant_fixed_frequency_load_on_an_undriven_disk_still_acts():
    # a fixed frequency and a constant amplitude need no speed: the disk on its mount is a
    # one-DOF oscillator driven at 20 Hz, whose mount torque amplitude is k F / |k - J w^2|
    # once its free vibration has gone (here: undamped, so free and forced parts add up to
    # at most twice the steady amplitude)
    with pytest.warns(torvib.ModelWarning, match="not connected to the driver"):
        model = torvib.loads(UNDRIVEN.replace("LOAD", "frequency: 20 Hz, torque: 1 kN*m"))
    run = torvib.transient(model)
    w = 2 * math.pi * 20.0
    steady = 1.0e5 * 1e3 / abs(1.0e5 - 1.0 * w * w)
    assert steady < run.element("mount").peak_torque <= 2 * steady * (1 + 1e-3)


STALL = """
name: stall
disks:
  a: {inertia: 2.0}
  b: {inertia: 3.0}
springs:
  s: {between: [a, b], stiffness: 1.0e5}
operation: {driver: a, speed: 300 rpm}
transient:
  duration: 0.2 s
  motor: {kind: table, time: [0 s, 1 s], torque: [100 N*m, 100 N*m]}
  resisting:
    brake: {at: b, torque: TORQUE}
"""


def test_a_resisting_torque_within_ten_times_the_rated_one_stalls_the_train():
    # 950 N*m against 100 N*m: the train cannot start, and the run says so by its speeds:
    # b creeps where the smoothed sign balances the motor, 950 n / band = 100, n = band /
    # 9.5 (band 0.1 % of 300 rpm); 1050 N*m, 10.5 times the motor's torque, is refused
    run = torvib.transient(torvib.loads(STALL.replace("TORQUE", "950 N*m")))
    band = 1e-3 * 300
    assert abs(run.node_speeds_rpm[-1, 1]) < band
    with pytest.raises(torvib.ModelError, match="10.5 times the driver's rated torque") as info:
        torvib.transient(torvib.loads(STALL.replace("TORQUE", "1050 N*m")))
    assert info.value.path == "transient.resisting.brake.torque"
