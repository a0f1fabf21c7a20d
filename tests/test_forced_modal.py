"""Modal superposition on a truncated basis with static correction (dynamics.md section 2).

The references: dense K, M, C, H of the model (its element triplets) and NumPy's solve of
Z(omega) x = F; the undamped modes from SciPy's eigh(K, M); the uncorrected superposition
Phi (Phi^T Z Phi)^-1 Phi^T F and the closed form of the correction's error, all written here.
"""

import math

import numpy as np
import pytest
import scipy.linalg

import torvib
from torvib.fe import damping_matrices

KEPT = 4          # modes kept: 7.8, 14.5, 78 and 1048 Hz of the grounded chain
NODE = "s.4"


def chain(*, free: bool, classical: bool, loads: str = "") -> torvib.Model:
    """A motor on a coupling, an 8-element shaft with a disk in its middle and a load at its
    end (10 DOF); ``free``: no spring to the frame (one rigid-body mode); ``classical``:
    Rayleigh damping alone, else also a loss factor on the shaft and a damper at the load
    (non-classical: the damping couples the modes); ``loads``: an operation and loads."""
    ground = "" if free else "  g: {between: [s.0, ground], stiffness: 5e5 N*m/rad}\n"
    loss = "" if classical else ", loss_factor: 0.004"
    damper = "" if classical else "dampers: {d: {between: [s.8, ground], coefficient: 30}}\n"
    return torvib.loads(f"""
name: chain
damping: {{rayleigh: {{mass: 0.5 1/s, stiffness: 2e-5 s}}}}
materials:
  steel: {{shear_modulus: 80 GPa, density: 7850 kg/m^3{loss}}}
shafts:
  s:
    material: steel
    sections: [{{length: 2 m, outer_diameter: 100 mm, elements: 8}}]
disks:
  m: {{inertia: 30 kg*m^2}}
  l: {{inertia: 80 kg*m^2, at: s.8}}
  c: {{inertia: 5 kg*m^2, at: s.4}}
springs:
  k: {{between: [m, s.0], stiffness: 3e5 N*m/rad}}
{ground}{damper}{loads}""")


def _reference(system, f_hz):
    """(dense x of a unit torque at NODE, uncorrected superposition on KEPT modes, the
    matrices (K, M, C, H), the modes (lambda, Phi)) at f_hz, written here."""
    k, m = system.dense()
    c, h = damping_matrices(system).dense()
    lam, phi = scipy.linalg.eigh(k, m)
    w = 2 * math.pi * f_hz
    z = k + 1j * h + 1j * w * c - w * w * m
    load = np.zeros(len(z))
    load[system.nodes.resolve(NODE, path="")] = 1.0
    kept = phi[:, :KEPT]
    plain = kept @ np.linalg.solve(kept.T @ z @ kept, kept.T @ load)
    return np.linalg.solve(z, load), plain, (k, m, c, h), (lam, phi)


def _twists(system, x):
    """The twists of the 8 shaft elements and of the coupling (their torques over k)."""
    at = [system.dof_labels.index(label) for label in ("m", *(f"s.{i}" for i in range(9)))]
    return np.diff(x[at])


def _modal(system, f_hz):
    return torvib.frf(system, NODE, [f_hz], method="modal", n_modes=KEPT)


@pytest.mark.parametrize("free", [False, True])
def test_classical_damping_the_error_is_that_of_the_static_answer_alone(free):
    # Rayleigh damping is classical: every mode answers on its own, phi_j (phi_j^T F) /
    # (lambda_j - omega^2 + i omega c_j), c_j = a + b lambda_j. The kept modes are then exact
    # and the correction's error is the closed form sum over the modes left out of
    # phi_j (phi_j^T F) (1 / lambda_j - 1 / (lambda_j - omega^2 + i omega c_j)); the
    # uncorrected superposition misses each whole term
    system = torvib.assemble(chain(free=free, classical=True))
    a, b = 0.5, 2e-5
    for f in (0.5, 3.0, 20.0, 100.0, 300.0):
        exact, plain, _, (lam, phi) = _reference(system, f)
        got = _modal(system, f).receptance[:, 0]
        w = 2 * math.pi * f
        left, values = phi[:, KEPT:], lam[KEPT:]
        share = left[system.dof_labels.index(NODE)]              # phi_j^T F, unit torque
        error = left @ (share * (1 / values - 1 / (values - w * w + 1j * w * (a + b * values))))
        # round-off of the two solves: cond(Z) eps ||x||, cond(Z) below 1e7 here
        assert np.linalg.norm(got - exact - error) <= 1e-9 * np.linalg.norm(exact)
        # far better than without: the left-out share drops by about (omega / Omega_j)^2
        assert np.linalg.norm(got - exact) <= 0.1 * np.linalg.norm(plain - exact)


@pytest.mark.parametrize("free", [False, True])
def test_non_classical_damping_static_correction_far_better_well_below_resonance(free):
    # A loss factor on the shaft alone and a damper at the load couple the modes through
    # Phi^T H Phi and Phi^T C Phi. The modes left out answer statically to the load and to
    # the damping forces of the computed modes' motion; what stays out is their own inertia
    # and damping (an error of about (omega / Omega_j)^2 of their share, Omega_5 = 2 pi
    # 1,640 Hz) and their action back on the computed modes. Measured when written: the
    # errors of the twists (element torques) and of the receptance are 0.4 % to 1.7 % of the
    # uncorrected ones up to 100 Hz, 4 % to 5 % at 300 Hz (the plain x_k + G_res F, without
    # the damping forces, left 20 % to 50 % of them at 1 Hz to 100 Hz); the bounds here are
    # twice those.
    system = torvib.assemble(chain(free=free, classical=False))
    for f, ratio in ((1.0, 0.035), (5.0, 0.035), (20.0, 0.035), (100.0, 0.035),
                     (300.0, 0.11)):
        exact, plain, _, _ = _reference(system, f)
        got = _modal(system, f).receptance[:, 0]
        twist, twist_plain, twist_exact = (_twists(system, x) for x in (got, plain, exact))
        err = np.max(np.abs(twist - twist_exact) / np.abs(twist_exact))
        err_plain = np.max(np.abs(twist_plain - twist_exact) / np.abs(twist_exact))
        assert err <= ratio * err_plain
        assert np.linalg.norm(got - exact) <= ratio * np.linalg.norm(plain - exact)


def test_a_response_with_few_modes_against_the_direct_solve():
    # the element torques of a sweep over the three lowest modes (order 2 of 60 to 3,000
    # rpm: 2 Hz to 100 Hz), far below the modes left out: modal on 4 of 10 modes against the
    # dense LU. Measured when written, the worst relative error over the elements and speeds:
    # 1.8e-5 (the bound here 1e-4, from the twists above: 1e-4 at most up to 100 Hz); the
    # plain x_k + G_res F 7.1e-4, the uncorrected superposition 6.6e-3. The maxima lie at
    # the computed modes' resonances, where those dominate: 8e-6 with or without correction
    model = chain(free=False, classical=False, loads="""
operation: {driver: m, speed: {min: 60 rpm, max: 3000 rpm}}
loads:
  t: {at: s.4, order: 2, torque: 1 kN*m}
""")
    speeds = (60.0, 3000.0, 25)
    dense = torvib.response(model, speeds_rpm=speeds, method="dense")
    modal = torvib.response(model, speeds_rpm=speeds, method="modal", n_modes=KEPT)
    assert "static correction" in modal.solver
    for a, d in zip(modal.elements, dense.elements, strict=True):
        assert a.torque_amplitude == pytest.approx(d.torque_amplitude, rel=1e-4)
        assert a.max_torque_amplitude == pytest.approx(d.max_torque_amplitude, rel=1e-4)


def test_the_solver_text_names_the_static_correction():
    system = torvib.assemble(chain(free=False, classical=False))
    assert _modal(system, 10.0).solver == (
        "modal superposition on 4 of 10 modes, static correction of the 6 left out (their "
        "residual flexibility: exact far below their resonances)")
    full = torvib.frf(system, NODE, [10.0], method="modal")
    assert full.solver == "modal superposition on 10 of 10 modes (the full basis: exact)"


@pytest.mark.parametrize("free", [False, True])
def test_the_sparse_static_solve_gives_the_dense_ones_answer(free, monkeypatch):
    # above DENSE_STATIC DOF the static solve is a sparse LU: forced here on the 10-DOF chain,
    # it must give the dense LU's receptance to round-off (cond(K) eps, cond(K) < 1e7)
    from torvib.forced import _residual

    system = torvib.assemble(chain(free=free, classical=False))
    f = [1.0, 50.0, 300.0]
    dense = torvib.frf(system, NODE, f, method="modal", n_modes=KEPT).receptance
    monkeypatch.setattr(_residual, "DENSE_STATIC", 0)
    sparse = torvib.frf(system, NODE, f, method="modal", n_modes=KEPT).receptance
    assert np.abs(sparse - dense).max() <= 1e-9 * np.abs(dense).max()
