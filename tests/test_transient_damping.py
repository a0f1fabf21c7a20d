"""The damping of a transient run (issue 20): it acts on the vibration, not on the rotation
of the train, and a per-mode ratio reaches the mode it names, also where ground gears turn.
Every expected value is computed here: closed forms, or numpy's eigen-solution of matrices
written out by hand."""

import itertools
import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

import torvib

J1, J2, K, T0 = 2.0, 3.0, 1.0e5, 100.0
OMEGA = math.sqrt(K * (J1 + J2) / (J1 * J2))


def _damped_step(t, zeta, omega, static):
    """x'' + 2 zeta omega x' + omega^2 x = omega^2 static from rest: static (1 - e^(-zeta
    omega t) (cos(omega_d t) + zeta omega / omega_d sin(omega_d t)))."""
    wd = omega * math.sqrt(1 - zeta * zeta)
    decay = np.exp(-zeta * omega * t)
    return static * (1 - decay * (np.cos(wd * t) + zeta * omega / wd * np.sin(wd * t)))


# Each damping: disk b's keys, the model's damping section, b's damping c to the frame and
# 2 zeta omega of the twist x = phi_a - phi_b where damping acts on the vibration alone. A
# torque -c (phi_b' - v) at b, v = (J1 phi_a' + J2 phi_b') / (J1 + J2) the rigid-body speed,
# gives x'' + c J1 / (J2 (J1 + J2)) x' + omega^2 x = T / J1 (as phi_b' - v = -J1 x' / (J1 +
# J2)); Rayleigh's -a M (phi' - v) gives x'' + a x' + ... The twist alone obeys them.
FORMS = {
    "disk damping": ("  b: {inertia: 3.0, damping: 60}", "", 60.0, 60 * J1 / (J2 * (J1 + J2))),
    "rayleigh mass": ("  b: {inertia: 3.0}", "damping: {rayleigh: {mass: 8}}", 0.0, 8.0),
}


@pytest.mark.parametrize("form", list(FORMS))
def test_absolute_damping_acts_on_the_vibration_alone(form):
    # A step T0 on a free pair from rest: the shaft torque is the damped step response of
    # the twist, whatever the train's rotation. Acting on the full speed, the disk's damping
    # (or a M) braked the rotation too, and the shaft carried that braking torque as well.
    disk_b, top, c, two_zeta_omega = FORMS[form]
    model = torvib.loads(f"""
name: pair
{top}
disks:
  a: {{inertia: {J1}}}
{disk_b}
springs:
  s: {{between: [a, b], stiffness: {K}}}
operation: {{driver: a, speed: 300 rpm}}
transient:
  duration: 0.3 s
  output_step: 0.5 ms
  events:
    step: {{at: a, start: 0 s, torque: {T0} N*m}}
""")
    run = torvib.transient(model)
    zeta = two_zeta_omega / (2 * OMEGA)
    exact = _damped_step(run.times, zeta, OMEGA, T0 * J2 / (J1 + J2))
    # the default rtol 1e-5 holds the history to some 1e-4 of its peak (test_transient.py)
    assert_allclose(run.torque("s"), exact, atol=2e-4 * T0)
    # the rotation is not braked: the momentum J1 w_a + J2 w_b grows as T0 t, less the
    # integral of b's damping torque, c (phi_b - phi_rigid) = -c J1 x / (J1 + J2): bounded,
    # where on the full speed it was c phi_b, growing with the rotation
    momentum = run.node_speeds_rpm @ np.array([J1, J2]) * np.pi / 30
    expected = T0 * run.times + c * J1 / (J1 + J2) * exact / K
    assert_allclose(momentum, expected, atol=1e-4 * T0 * 0.3)


def test_a_propeller_runs_up_to_where_its_law_balances_the_motor():
    # A constant motor torque Tm against a propeller's law T = Tr (n / nr)^2 (`resisting`):
    # the train settles where Tm = Tr (n / nr)^2, n* = nr sqrt(Tm / Tr) = 150 rpm here,
    # whatever the propeller's damping to the water (disk damping, on the vibration alone).
    # On the full speed, 50 N*m*s/rad held the run-up at 5 rpm. The approach to n* goes as
    # exp(-t / tau), tau = J / (dT/domega) = 0.5 / (2 Tm / omega*) = 0.16 s: 3 s are 19 tau.
    model = torvib.loads("""
name: propeller
disks:
  motor: {inertia: 0.1}
  propeller: {inertia: 0.4, damping: 50 N*m*s/rad}
springs:
  shaft: {between: [motor, propeller], stiffness: 1.0e4}
operation: {driver: motor, speed: 300 rpm}
transient:
  duration: 3 s
  motor: {kind: table, time: [0 s, 1 s], torque: [25 N*m, 25 N*m]}
  resisting:
    water: {at: propeller, torque: {value: 100 N*m, at_speed: 300 rpm, exponent: 2}}
""")
    run = torvib.transient(model)
    steady = 300 * math.sqrt(25 / 100)
    # exp(-19) of the 150 rpm approach, and the integrator's rtol 1e-5
    assert run.driver_speed_rpm[-1] == pytest.approx(steady, rel=1e-4)
    assert run.node_speeds_rpm[-1, 1] == pytest.approx(steady, rel=1e-4)
    assert run.torque("shaft")[-1] == pytest.approx(25.0, rel=1e-4)  # the motor's torque


def test_a_ratio_per_mode_reaches_the_mode_it_numbers():
    # Mode 2 of a free pair is its flexible mode (mode 1 is the rigid-body mode: numbers as
    # torvib modal gives them). Its 5 % reached no mode (the run numbered the flexible modes
    # from 1), and the pair rang undamped.
    model = torvib.loads(f"""
name: pair
damping: {{modal: {{modes: {{2: 5 %}}}}}}
disks:
  a: {{inertia: {J1}}}
  b: {{inertia: {J2}}}
springs:
  s: {{between: [a, b], stiffness: {K}}}
operation: {{driver: a, speed: 300 rpm}}
transient:
  duration: 0.3 s
  output_step: 0.5 ms
  events:
    step: {{at: a, start: 0 s, torque: {T0} N*m}}
""")
    run = torvib.transient(model)
    exact = _damped_step(run.times, 0.05, OMEGA, T0 * J2 / (J1 + J2))
    assert_allclose(run.torque("s"), exact, atol=2e-4 * T0)


# A motor on a shaft to a pinion that meshes with a girth gear on the frame (the model), and
# the run turning that gear on a light body of its own (ground_gears, 1 kg*m^2).
JM, JP, JW, KS, KG = 2.0, 0.1, 1.0, 2.0e5, 2.0e9
RP, RW = 0.1, 1.0  # 10 mm module, 20 and 200 teeth, no helix: r = m z / 2
G2 = math.cos(math.radians(20.0)) ** 2  # cos^2 of the pressure angle (theory.md section 4)
GIRTH = f"""
name: girth
damping: {{modal: {{default: 2 %, modes: {{1: 10 %, 2: 1 %}}}}}}
disks:
  motor: {{inertia: {JM}}}
  pinion: {{inertia: {JP}}}
springs:
  shaft: {{between: [motor, pinion], stiffness: {KS}}}
gear_meshes:
  girth:
    pinion: {{at: pinion, teeth: 20}}
    wheel: {{ground: true, teeth: 200}}
    normal_module: 10 mm
    mesh_stiffness: {KG} N/m
operation: {{driver: motor, speed: 1000 rpm}}
transient:
  duration: 0.05 s
  output_step: 0.1 ms
  modes_up_to: 10 kHz
  ground_gears: {{name: mill, inertia: {JW}}}
  events:
    step: {{at: motor, start: 0 s, torque: {T0} N*m}}
"""


def _modes(mass, stiffness):
    """Eigenvalues and mass-normalised shapes (numpy: M^-1/2 K M^-1/2, M diagonal)."""
    root = 1 / np.sqrt(np.diag(mass))
    values, vectors = np.linalg.eigh(root[:, None] * stiffness * root[None, :])
    return np.maximum(values, 0.0), root[:, None] * vectors


def test_ratios_per_mode_follow_the_modes_when_ground_gears_turn():
    # The model's modes (motor, pinion; the girth gear on the frame): 1 the motor on the
    # shaft (50 Hz), 2 the pinion between shaft and mesh (2.1 kHz). The run's (motor,
    # pinion, mill): a rigid-body mode, the motor against pinion and mill (220 Hz) and the
    # pinion against the mill (7 kHz). Paired by shape (MAC on the model's DOFs, the best
    # assignment), the 7 kHz mode is the model's mode 2 (1 %); the 220 Hz mode is none of
    # the model's (the light gear set the pinion free) and takes the default 2 %. By index,
    # it took mode 1's 10 %, and the 7 kHz mode mode 2's.
    k_mesh = KG * G2
    own_m, own_k = np.diag([JM, JP]), np.array([[KS, -KS], [-KS, KS + k_mesh * RP**2]])
    run_m = np.diag([JM, JP, JW])
    run_k = np.array([[KS, -KS, 0.0],
                      [-KS, KS + k_mesh * RP**2, k_mesh * RP * RW],
                      [0.0, k_mesh * RP * RW, k_mesh * RW**2]])
    own_values, own = _modes(own_m, own_k)
    run_values, shapes = _modes(run_m, run_k)
    flexible = run_values > 1e-6 * run_values.max()

    def mac(a, b):
        return (a @ own_m @ b) ** 2 / ((a @ own_m @ a) * (b @ own_m @ b))

    table = np.array([[mac(own[:, i], shapes[:2, j]) for j in np.flatnonzero(flexible)]
                      for i in range(2)])
    best = max(itertools.permutations(range(2)), key=lambda p: table[0, p[0]] + table[1, p[1]])
    ratio = {1: 0.10, 2: 0.01}
    zeta = np.zeros(3)
    for i, j in enumerate(best):  # own mode i + 1 is run flexible mode j, where alike
        zeta[np.flatnonzero(flexible)[j]] = ratio[i + 1] if table[i, j] >= 0.5 else 0.02
    assert sorted(zeta[flexible]) == [0.01, 0.02]  # the case the test is about
    with pytest.warns(torvib.ModelWarning, match="has the shape of the model's mode 1"):
        run = torvib.transient(torvib.loads(GIRTH))
    # the shaft torque by modal superposition of the run's modes: each flexible mode a damped
    # step response to its share phi_motor T0 of the step, the rigid one turning as a whole
    omega = np.sqrt(run_values)
    twist = np.zeros_like(run.times)
    for j in np.flatnonzero(flexible):
        static = shapes[0, j] * T0 / run_values[j]
        twist += (shapes[0, j] - shapes[1, j]) * _damped_step(run.times, zeta[j], omega[j],
                                                              static)
    assert_allclose(run.torque("shaft"), KS * twist, atol=2e-4 * T0)
