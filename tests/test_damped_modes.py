"""Damped modes (torvib.damped_modes) against closed forms and an independent solution.

The independent solution is the generalised state-space problem in the physical DOFs,

    [[0, I], [-(K + i H), -C]] z = lambda [[I, 0], [0, M]] z

solved by QZ (scipy.linalg.eig with two matrices): torvib solves instead the standard problem
in the coordinates of the undamped modes. The invariant on top: every returned (lambda, x)
satisfies (lambda^2 M + lambda C + K + i H) x = 0 to round-off (its backward error).
"""

import dataclasses
import math

import numpy as np
import pytest
import scipy.linalg

import torvib
from torvib.analysis import modal_damping
from torvib.analysis._state_space import state_space
from torvib.fe import damping_matrices

EXAMPLE = "examples/mill-side-drive.yaml"


def _physical(modes):
    """Dense K, M, C (with modal damping), H of a model."""
    system = modes.system
    k, m = system.dense()
    c, h = damping_matrices(system).dense()
    if system.model.damping.has_modal:
        c = c + modal_damping(modes).matrix()
    return k, m, c, h


def _generalised_roots(k, m, c, h):
    """The roots with a positive imaginary part, by QZ on the physical state space."""
    n = k.shape[0]
    a = np.block([[np.zeros((n, n)), np.eye(n)], [-(k + 1j * h), -c]])
    b = np.block([[np.eye(n), np.zeros((n, n))], [np.zeros((n, n)), m]])
    values = scipy.linalg.eigvals(a, b)
    return np.sort_complex(values[np.isfinite(values) & (values.imag > 1e-6)])


def _backward_error(k, m, c, h, lam, x):
    norm = [np.linalg.norm(a, 2) for a in (k, m, c)]
    residual = (lam ** 2 * m + lam * c + k + 1j * h) @ x
    return np.linalg.norm(residual) / (
        (abs(lam) ** 2 * norm[1] + abs(lam) * norm[2] + norm[0]) * np.linalg.norm(x))


def _classical_chain():
    """Rayleigh, modal and one loss factor everywhere: damping the undamped modes diagonalise."""
    return torvib.loads("""
name: classical chain
damping: {modal: 2 %, rayleigh: {mass: 0.5 1/s, stiffness: 2e-5 s}}
materials:
  steel: {shear_modulus: 80 GPa, density: 7850 kg/m^3, loss_factor: 0.004}
shafts:
  s:
    material: steel
    sections: [{length: 2 m, outer_diameter: 150 mm, elements: 6}]
disks:
  a: {inertia: 40 kg*m^2, at: s.0}
  b: {inertia: 90 kg*m^2, at: s.6}
""")


@pytest.mark.parametrize("source", ["mill", "classical"])
def test_roots_equal_the_physical_state_space(source):
    model = torvib.load(EXAMPLE) if source == "mill" else _classical_chain()
    modes = torvib.modal(torvib.assemble(model))
    d = torvib.damped_modes(modes)
    k, m, c, h = _physical(modes)
    flexible = ~modes.rigid
    ours = np.sort_complex(d.eigenvalues[flexible])
    theirs = _generalised_roots(k, m, c, h)
    assert len(theirs) == flexible.sum()
    # QZ on the badly scaled physical pencil is good to ~1e-7 here (its backward error is
    # ~1e-8); the modal-coordinate solution to round-off (below)
    assert ours == pytest.approx(theirs, rel=1e-6)
    for i in np.flatnonzero(flexible):
        assert _backward_error(k, m, c, h, d.eigenvalues[i], d.shapes[:, i]) < 1e-12
    assert d.method == "state space"


def test_classical_damping_decouples_into_one_quadratic_a_mode():
    model = _classical_chain()
    modes = torvib.modal(torvib.assemble(model))
    matrices = damping_matrices(modes.system)
    assert state_space(modes, matrices, modal_damping(modes)).classical
    d = torvib.damped_modes(modes, matrices=matrices)
    # closed form of each mode (dynamics.md 1): 2 zeta omega = a + b omega^2 + 2 zeta_m omega
    # viscous, eta omega^2 hysteretic; lambda^2 + c_r lambda + omega^2 (1 + i eta) = 0
    omega = modes.omega[~modes.rigid]
    c_r = 0.5 + 2e-5 * omega ** 2 + 2 * 0.02 * omega
    k_r = omega ** 2 * (1 + 0.004j)
    lam = (-c_r + 1j * np.sqrt(4 * k_r - c_r ** 2)) / 2
    assert d.eigenvalues[~modes.rigid] == pytest.approx(lam, rel=1e-9)


def test_a_non_classical_model_is_not_taken_for_a_classical_one():
    modes = torvib.modal(torvib.assemble(torvib.load(EXAMPLE)))
    matrices = damping_matrices(modes.system)
    # the pencoflex coupling's damping is local
    assert not state_space(modes, matrices, modal_damping(modes)).classical


def test_single_inertia_on_a_damped_spring():
    # m x'' + c x' + k x = 0: lambda = -zeta omega_n + i omega_n sqrt(1 - zeta^2)
    j, k, c = 2.0, 8.0e5, 120.0
    model = torvib.loads(f"""
name: one
disks: {{j: {{inertia: {j}}}}}
springs: {{k: {{between: [j, ground], stiffness: {k}}}}}
dampers: {{c: {{between: [j, ground], coefficient: {c}}}}}
""")
    d = torvib.damped_modes(torvib.modal(torvib.assemble(model)))
    omega_n, zeta = math.sqrt(k / j), c / (2 * math.sqrt(k * j))
    assert d.damping_ratio[0] == pytest.approx(zeta, rel=1e-12)
    assert d.damped_frequency_hz[0] == pytest.approx(
        omega_n * math.sqrt(1 - zeta ** 2) / (2 * math.pi), rel=1e-12)


def test_a_few_modes_get_the_damped_modes_of_the_whole_model():
    # fewer modes than DOFs: the complete basis is computed, so the damped modes are exact,
    # the same as with every mode. Modal damping is built on the modes given (those left out
    # are undamped), so the comparison is on the model without it: the pencoflex coupling's
    # viscous and hysteretic damping, which couples the modes.
    model = torvib.load(EXAMPLE)
    model = dataclasses.replace(model, damping=torvib.Damping())
    system = torvib.assemble(model)
    few = torvib.damped_modes(torvib.modal(system, n_modes=12, solver="dense"))
    every = torvib.damped_modes(torvib.modal(system))
    assert few.method == every.method == "state space"
    assert np.isfinite(few.eigenvalues[1:]).all()
    assert few.eigenvalues[1:] == pytest.approx(every.eigenvalues[1:12], rel=1e-12)


def test_shapes_are_mass_normalised_with_a_real_largest_entry():
    modes = torvib.modal(torvib.assemble(torvib.load(EXAMPLE)))
    d = torvib.damped_modes(modes)
    _, m = modes.system.dense()
    x = d.shapes[:, ~modes.rigid]
    assert np.einsum("ij,ij->j", x.conj(), m @ x).real == pytest.approx(1.0, rel=1e-12)
    peaks = x[np.argmax(np.abs(x), axis=0), np.arange(x.shape[1])]
    assert np.all(peaks.real > 0) and np.abs(peaks.imag) == pytest.approx(0.0, abs=1e-15)
    assert np.all(d.pairing[~modes.rigid] > 0.99)
