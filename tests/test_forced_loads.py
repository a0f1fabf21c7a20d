"""The loads of the forced response and their combination, against a dense solve written here.

The reference builds K, H, C and M of a geared pair by hand (theory.md section 4: the mesh
block k_G g^2 [[r_p^2, s r_p r_w], [s r_p r_w, r_w^2]], g = cos(alpha) cos(beta); dynamics.md
section 1: H = sum eta_e K_e), solves Z(omega) x = F with NumPy for every excitation on its
own, and forms the element torques from x by the element laws (dynamics.md section 2): none of
torvib's assembly, loads, torque rows or combination is used. The tolerance 1e-9 is far above
the round-off of either solve (cond(Z) of these 4-DOF systems is below 1e6) and far below the
defects it guards (a missing (1 + i eta) of the transmission error's load changes the input
shaft's torque by 0.5 %, a flipped sign of the mesh row's correction the mesh torque by more
than 100 %, adding distinct frequencies as complex amplitudes the sum by tens of %).

Mutation check (run by hand when the tests were written, each mutant in turn in the source):
- the TE load without (1 + i eta) (forced/_loads.py, the fault issue 20 found): fails
  ``test_te_load_carries_the_mesh_loss_factor`` and the solver tests (input 38.533 against
  38.725 N m here; 42.696 against 42.909 N m on test_response's geared pair with eta 0.1);
- the mesh row's correction with its sign flipped (``row_correction=+k ...``): fails
  ``test_te_load_carries_the_mesh_loss_factor`` (the mesh torque), the solver tests and
  ``test_distinct_frequencies_add_as_amplitudes_equal_ones_as_phasors`` (test_response.py
  alone lets it live);
- distinct frequencies summed as complex amplitudes (``np.abs(grouped.sum(-1))`` in
  Engine.combine): fails ``test_distinct_frequencies_add_as_amplitudes_equal_ones_as_phasors``;
- one line's excitations added as amplitudes (``np.abs(torques).sum(-1)``): fails it too.
"""

import math

import numpy as np
import pytest

import torvib

G = math.cos(math.radians(20)) * math.cos(math.radians(10))   # cos(alpha) cos(beta)
K_G, R_P, R_W = 2e9, 0.1, 0.4                                   # N/m, m, m (external: s = +1)
ETA_G, ETA_IN, ETA_OUT = 0.1, 0.02, 0.0                          # loss factors
J = np.array([20.0, 0.5, 8.0, 300.0])                           # motor, pinion, wheel, load
K_IN, K_OUT, C_LOAD = 2e6, 3e7, 500.0                           # N m/rad, N m/rad, N m s/rad
SPEED = 900.0                                                   # rpm of motor and pinion
F_MESH = 20 * SPEED / 60                                        # Hz, 20 pinion teeth


def geared(loads: str) -> torvib.Model:
    return torvib.loads(f"""
name: geared pair with losses
disks:
  motor: {{inertia: {J[0]} kg*m^2}}
  pinion: {{inertia: {J[1]} kg*m^2}}
  wheel: {{inertia: {J[2]} kg*m^2}}
  load: {{inertia: {J[3]} kg*m^2, damping: {C_LOAD} N*m*s/rad}}
springs:
  input: {{between: [motor, pinion], stiffness: {K_IN} N*m/rad, loss_factor: {ETA_IN}}}
  output: {{between: [wheel, load], stiffness: {K_OUT} N*m/rad}}
gear_meshes:
  g:
    pinion: {{at: pinion, teeth: 20, radius: {R_P * 1e3} mm}}
    wheel: {{at: wheel, teeth: 80, radius: {R_W * 1e3} mm}}
    mesh_stiffness: {K_G} N/m
    pressure_angle: 20 deg
    helix_angle: 10 deg
    loss_factor: {ETA_G}
operation: {{driver: motor, speed: {SPEED} rpm}}
loads:
{loads}
""")


def _matrices():
    """(K, H, C, M) over (motor, pinion, wheel, load), by hand."""
    def pair(k, a, b):
        out = np.zeros((4, 4))
        out[np.ix_([a, b], [a, b])] = k * np.array([[1.0, -1.0], [-1.0, 1.0]])
        return out

    c = K_G * G**2
    mesh = np.zeros((4, 4))
    mesh[np.ix_([1, 2], [1, 2])] = c * np.array([[R_P**2, R_P * R_W], [R_P * R_W, R_W**2]])
    k_in, k_out = pair(K_IN, 0, 1), pair(K_OUT, 2, 3)
    damping = np.zeros((4, 4))
    damping[3, 3] = C_LOAD
    return (k_in + k_out + mesh, ETA_IN * k_in + ETA_OUT * k_out + ETA_G * mesh, damping,
            np.diag(J))


def _torques(f_hz, load, e=0.0):
    """Element torques (input, output, mesh pinion torque) [N m, complex] of Z x = load at
    f_hz; e the transmission error [m, complex] in the mesh deformation."""
    k, h, c, m = _matrices()
    w = 2 * math.pi * f_hz
    x = np.linalg.solve(k + 1j * h + 1j * w * c - w**2 * m, load)
    delta = G * (R_P * x[1] + R_W * x[2]) - e          # mesh deformation along its stiffness
    return (K_IN * (1 + 1j * ETA_IN) * (x[1] - x[0]),
            K_OUT * (1 + 1j * ETA_OUT) * (x[3] - x[2]),
            G * R_P * K_G * (1 + 1j * ETA_G) * delta)


def _te(e):
    """The load of a transmission error e [m]: k_G (1 + i eta) e g (r_p, s r_w), from the
    complex mesh force k_G (1 + i eta) delta, delta = g (r_p phi_p + s r_w phi_w) - e."""
    load = np.zeros(4, dtype=complex)
    load[[1, 2]] = K_G * (1 + 1j * ETA_G) * e * G * np.array([R_P, R_W])
    return load


def test_te_load_carries_the_mesh_loss_factor():
    e = 5e-6
    result = torvib.response(geared("  te: {mesh: g, transmission_error: [5 um]}"))
    t_in, t_out, t_mesh = _torques(F_MESH, _te(e), e)
    assert result.element("input").max_torque_amplitude == pytest.approx(abs(t_in), rel=1e-9)
    assert result.element("output").max_torque_amplitude == pytest.approx(abs(t_out),
                                                                           rel=1e-9)
    assert result.element("g").max_torque_amplitude == pytest.approx(abs(t_mesh), rel=1e-9)
    # the mesh force is the tooth force |k_G (1 + i eta) delta|
    assert result.element("g").max_force_amplitude == pytest.approx(abs(t_mesh) / (G * R_P),
                                                                    rel=1e-9)
    # the defect's size: the load without (1 + i eta) gives another input torque
    wrong = _torques(F_MESH, _te(e) / (1 + 1j * ETA_G), e)[0]
    assert abs(abs(wrong) / abs(t_in) - 1) > 1e-3


@pytest.mark.parametrize("method", ["dense", "sparse", "state space", "modal"])
def test_te_load_is_the_same_for_every_solver(method):
    # (the modal basis is complete here: 4 modes of 4 DOFs)
    result = torvib.response(geared("  te: {mesh: g, transmission_error: [5 um]}"),
                             method=method)
    t_in, _, t_mesh = _torques(F_MESH, _te(5e-6), 5e-6)
    assert result.element("input").max_torque_amplitude == pytest.approx(abs(t_in), rel=1e-9)
    assert result.element("g").max_torque_amplitude == pytest.approx(abs(t_mesh), rel=1e-9)


def test_distinct_frequencies_add_as_amplitudes_equal_ones_as_phasors():
    # TE harmonics 1 and 2 (300 and 600 Hz) and a motor torque at order 20 of the motor's
    # speed (the line of TE harmonic 1: the pinion turns with the motor) at 60 deg: the
    # torque on TE harmonic 1's line is the phasor sum T_1 + T_3, the amplitude the sum
    # |T_1 + T_3| + |T_2| over the two frequencies (dynamics.md section 3)
    model = geared("  te: {mesh: g, transmission_error: [5 um, 2 um]}\n"
                   "  ripple: {at: motor, order: 20, torque: 3 kN*m, phase: 60 deg}")
    result = torvib.response(model)
    motor = np.zeros(4, dtype=complex)
    motor[0] = 3e3 * np.exp(1j * math.radians(60))
    t1 = _torques(F_MESH, _te(5e-6), 5e-6)
    t2 = _torques(2 * F_MESH, _te(2e-6), 2e-6)
    t3 = _torques(F_MESH, motor)
    for index, name in enumerate(("input", "output", "g")):
        one, two, three = t1[index], t2[index], t3[index]
        expected = abs(one + three) + abs(two)
        element = result.element(name)
        assert element.max_torque_amplitude == pytest.approx(expected, rel=1e-9)
        # phases matter: the other combinations differ by far more than the tolerance
        assert abs(abs(one + two + three) / expected - 1) > 1e-3
        assert abs((abs(one) + abs(two) + abs(three)) / expected - 1) > 1e-3
        # each excitation's own share, as the contributions report it
        shares = {(c.load, c.harmonic): c.torque_amplitude for c in element.contributions}
        assert shares[("te", 1)] == pytest.approx(abs(one), rel=1e-9)
        assert shares[("te", 2)] == pytest.approx(abs(two), rel=1e-9)
        assert shares[("ripple", 1)] == pytest.approx(abs(three), rel=1e-9)
        # the waveform Re((T_1 + T_3) e^{i theta} + T_2 e^{2 i theta}), sampled at 200,001
        # points: the sampled maximum is below the peak by at most (d theta)^2 / 8 times
        # max |T''| <= 4 expected (d theta = 2 pi / 200,000)
        theta = np.linspace(0, 2 * np.pi, 200_001)
        wave = np.abs(((one + three) * np.exp(1j * theta) + two * np.exp(2j * theta)).real)
        bound = (2 * np.pi / 200_000) ** 2 / 8 * 4 * expected
        assert wave.max() - 1e-9 * expected <= element.max_torque_peak <= wave.max() + bound
