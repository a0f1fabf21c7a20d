"""Mode-shape sensitivities (Nelson's method) against finite differences and their
defining equations."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

import torvib
from torvib.analysis._pairing import pair_modes
from torvib.model._parameters import with_values
from torvib.sensitivities._analytic import sensitivity
from torvib.sensitivities._derivatives import parameter_derivatives
from torvib.sensitivities._nelson import shape_sensitivity

from .test_sensitivity_models import random_geared_chain


def central_shape_difference(modes, number: int, parameter, step: float = 1e-5):
    """Independent: mass-normalised shapes re-solved at p +- Delta p, paired by MAC and
    signed like the reference shape."""
    model, reference = modes.system.model, modes.shapes[:, number - 1]
    delta = step * (abs(parameter.value) or 1.0)

    def shape(value):
        other = torvib.modal(torvib.assemble(with_values(model, {parameter.path: value}),
                                             check=False))
        v = other.shapes[:, pair_modes(modes, other)[number - 1]]
        return v * np.sign(v @ (modes.system.mass @ reference))

    return (shape(parameter.value + delta) - shape(parameter.value - delta)) / (2 * delta)


@pytest.mark.parametrize("number", [3, 13])
def test_nelson_matches_central_differences_on_the_example(mill_modes, number):
    result = shape_sensitivity(mill_modes, number)
    peak = np.abs(result.shape).max()
    for j, parameter in enumerate(result.parameters):
        numeric = central_shape_difference(mill_modes, number, parameter) * parameter.value
        # p dv/dp against the shape's own size: truncation O(step^2) and eigenvector
        # round-off / step
        assert_allclose(result.scaled[:, j], numeric, atol=1e-6 * peak, err_msg=parameter.path)


@pytest.mark.parametrize("seed", [0, 3])
def test_nelson_matches_central_differences_on_random_chains(seed):
    modes = torvib.modal(torvib.assemble(random_geared_chain(seed, grounded=seed == 0)))
    number = int(np.flatnonzero(~modes.rigid)[1]) + 1
    result = shape_sensitivity(modes, number)
    peak = np.abs(result.shape).max()
    for j, parameter in enumerate(result.parameters):
        numeric = central_shape_difference(modes, number, parameter) * (parameter.value or 1.0)
        assert_allclose(result.scaled[:, j], numeric, atol=1e-6 * peak, err_msg=parameter.path)


def test_nelson_satisfies_its_defining_equations(mill_modes):
    # (K - lambda M) dv = -(dK - lambda dM - dlambda M) v and 2 v^T M dv = -v^T dM v: the
    # derivative of the eigenproblem and of the mass normalisation.
    number = 13
    result = shape_sensitivity(mill_modes, number)
    system = mill_modes.system
    v, lam = result.shape, mill_modes.eigenvalues[number - 1]
    derivs = parameter_derivatives(system, result.parameters)
    k, m = system.stiffness, system.mass
    for j in range(len(result.parameters)):
        dk, dm = derivs.matrices(j)
        dv = result.derivatives[:, j]
        left = (k - lam * m) @ dv
        right = -((dk - lam * dm) @ v - result.eigenvalue_derivatives[j] * (m @ v))
        # round-off of the products: eps times |K - lambda M| |dv|
        bound = (abs(k) @ np.abs(dv) + lam * (abs(m) @ np.abs(dv))).max()
        assert_allclose(left, right, atol=1e-12 * bound)
        assert_allclose(2 * v @ (m @ dv), -(v @ (dm @ v)),
                        atol=1e-12 * (abs(v @ (dm @ v)) + np.abs(m @ dv).max()))
    # the eigenvalue derivatives are those of eq. 23
    assert_allclose(result.eigenvalue_derivatives,
                    sensitivity(mill_modes, numbers=[number]).eigenvalue_derivatives[0],
                    rtol=1e-12, atol=1e-12 * np.abs(result.eigenvalue_derivatives).max())


def test_nelson_refuses_rigid_and_clustered_modes(mill_modes):
    with pytest.raises(ValueError, match="cluster with modes 21"):
        shape_sensitivity(mill_modes, 20)
    modes = torvib.modal(torvib.assemble(random_geared_chain(1, grounded=False)))
    with pytest.raises(ValueError, match="rigid-body mode"):
        shape_sensitivity(modes, 1)


def test_shape_change_measure(mill_modes):
    result = shape_sensitivity(mill_modes, 3, parameters=["pencoflex.stiffness",
                                                          "input.sections.1.outer_diameter"])
    mass = mill_modes.system.mass
    for j in range(2):
        x = result.scaled[:, j]
        assert_allclose(result.change[j], np.sqrt(x @ (mass @ x)), rtol=1e-14)
