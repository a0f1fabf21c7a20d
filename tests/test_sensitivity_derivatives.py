"""Element-level dK/dp, dM/dp (closed forms in derivatives.py) against the complex step of
the element functions, and the blocks each parameter touches."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

import torvib
from torvib.fe._elements import coefficients
from torvib.model._parameters import with_values
from torvib.sensitivities._derivatives import parameter_derivatives

from .conftest import EXAMPLES
from .test_sensitivity_models import random_geared_chain

MODELS = [pytest.param(lambda p=p: torvib.load(p), id=p.name)
          for p in sorted(EXAMPLES.glob("*.*"))]
MODELS += [pytest.param(lambda s=s, g=g: random_geared_chain(s, grounded=g),
                        id=f"chain-{s}-{'grounded' if g else 'free'}")
           for s in range(4) for g in (True, False)]


def complex_step_values(system, parameter):
    """Triplet derivatives by the complex step of the element functions (elements.py via
    assembly.coefficients): exact to round-off, independent of the closed forms."""
    h = 1e-30 * (abs(parameter.value) or 1.0)
    model = with_values(system.model, {parameter.path: parameter.value + 1j * h})
    k_coef, m_coef = coefficients(model, system.layout)
    k = system.layout.k
    m = system.layout.m
    return ((k_coef[k.coefficient] * k.pattern).imag / h,
            (m_coef[m.coefficient] * m.pattern).imag / h)


@pytest.mark.parametrize("build", MODELS)
def test_closed_form_derivatives_match_the_complex_step(build):
    system = torvib.assemble(build())
    derivs = parameter_derivatives(system)
    assert len(derivs.parameters) > 10
    for j, parameter in enumerate(derivs.parameters):
        dk, dm = complex_step_values(system, parameter)
        scale = abs(parameter.value) or 1.0
        assert_allclose(derivs.stiffness[j].toarray().ravel() * scale, dk * scale,
                        atol=1e-14 * np.abs(system.k_values).max(), err_msg=parameter.path)
        assert_allclose(derivs.mass[j].toarray().ravel() * scale, dm * scale,
                        atol=1e-14 * np.abs(system.m_values).max(), err_msg=parameter.path)


def test_each_parameter_touches_only_its_blocks(mill_model):
    system = torvib.assemble(mill_model)
    derivs = parameter_derivatives(system)
    row = {p.path: j for j, p in enumerate(derivs.parameters)}
    nnz_k = np.diff(derivs.stiffness.indptr)
    nnz_m = np.diff(derivs.mass.indptr)
    # a section of 4 elements: 4 two-node blocks (16 triplets) in K and in M
    j = row["shafts.input.sections.2.outer_diameter"]
    assert (nnz_k[j], nnz_m[j]) == (16, 16)
    # a disk spread over two nodes: two diagonal entries of M, nothing in K
    j = row["disks.coupling_gear_half.inertia"]
    assert (nnz_k[j], nnz_m[j]) == (0, 2)
    # the spring between two nodes: one 2x2 block of K
    assert (nnz_k[row["springs.pencoflex.stiffness"]], nnz_m[row["springs.pencoflex.stiffness"]]
            ) == (4, 0)
    # a mesh to the frame (girth gear): one diagonal entry; a mesh between nodes: a 2x2 block
    assert nnz_k[row["gear_meshes.girth_a.face_width"]] == 1
    assert nnz_k[row["gear_meshes.stage_1.face_width"]] == 4
    # the material: every triplet (4 per element) of every shaft section (all are steel)
    n_shaft = 4 * sum(s.n_elements for s in mill_model.shafts.values())
    assert nnz_k[row["materials.steel.shear_modulus"]] == n_shaft
    assert nnz_m[row["materials.steel.density"]] == n_shaft


def test_quadratic_forms_match_dense_matrices(mill_model, mill_modes):
    system = torvib.assemble(mill_model)
    derivs = parameter_derivatives(system)
    v = mill_modes.shapes[:, [1, 2, 12]]
    dk, dm = derivs.quadratic(v)
    dkv, dmv = derivs.times(v[:, 0])
    for j in (0, 5, 40, 60):
        k, m = derivs.matrices(j)
        assert_allclose(dk[j], np.einsum("ik,ij,jk->k", v, k.toarray(), v), rtol=1e-12,
                        atol=1e-12 * np.abs(dk).max())
        assert_allclose(dm[j], np.einsum("ik,ij,jk->k", v, m.toarray(), v), rtol=1e-12,
                        atol=1e-12 * np.abs(dm).max())
        assert_allclose(dkv[j], k @ v[:, 0], rtol=1e-12, atol=1e-12 * np.abs(dkv).max())
        assert_allclose(dmv[j], m @ v[:, 0], rtol=1e-12, atol=1e-12 * np.abs(dmv).max())


@pytest.mark.parametrize(("path", "site"), [
    ("shafts.input.sections.2.outer_diameter", ("shafts", "input", 2, "outer_diameter")),
    ("shafts.input.sections.10.length", ("shafts", "input", 10, "length")),
    ("materials.steel.shear_modulus", ("materials", "steel", None, "shear_modulus")),
    ("gear_meshes.stage_1.pinion.radius", ("gear_meshes", "stage_1", None, "pinion.radius")),
    ("disks.motor.inertia", ("disks", "motor", None, "inertia")),
])
def test_a_parameter_path_is_read_once_into_its_site(path, site):
    from torvib.sensitivities._elements import parameter_site

    found = parameter_site(path)
    assert (found.group, found.name, found.section, found.field) == site
    if found.group == "shafts":
        assert found.element.label == path.rpartition(".")[0].removeprefix("shafts.")
