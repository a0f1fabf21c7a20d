"""Eigenfrequency sensitivities: analytic (eq. 23-25) against independent computations,
closed forms and the invariants of theory.md section 7."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

import torvib
from torvib import Disk, Material, Model, Section, Shaft, Spring
from torvib.sensitivities._analytic import sensitivity
from torvib.sensitivities._compare import relative_difference, step_study

from .conftest import EXAMPLES
from .test_sensitivity_models import random_geared_chain

STIFFNESS_LIKE = ("shear_modulus", "stiffness", "stiffness_per_width", "mesh_stiffness")
INERTIA_LIKE = ("inertia", "density")


def modes_of(model, **options):
    return torvib.modal(torvib.assemble(model), **options)


CHAINS = [(seed, grounded) for seed in range(6) for grounded in (True, False)]


@pytest.fixture(scope="module")
def mill_analytic(mill_modes):
    return sensitivity(mill_modes)


def test_analytic_matches_the_complex_step_on_the_example(mill_modes, mill_analytic):
    # Independent: complex K(p + ih), M(p + ih) from the element functions, complex
    # eigenpairs by Newton's method (clusters: projected complex matrices); no eq. 23 used.
    numeric = sensitivity(mill_modes, method="complex-step")
    assert_allclose(numeric.relative, mill_analytic.relative, rtol=1e-8, atol=1e-11)


def test_analytic_matches_central_differences_on_the_example(mill_modes, mill_analytic):
    # Independent: re-assembly and re-solve at p +- 1e-4 p, modes paired by MAC. Error:
    # truncation O(1e-8) plus round-off of the eigenvalues (lowest mode: kappa eps / step).
    numeric = sensitivity(mill_modes, method="central", step=1e-4)
    simple = ~mill_analytic.clustered
    assert_allclose(numeric.relative[simple], mill_analytic.relative[simple], atol=1e-5)


@pytest.mark.parametrize(("seed", "grounded"), CHAINS)
def test_analytic_matches_complex_step_and_central_on_random_chains(seed, grounded):
    modes = modes_of(random_geared_chain(seed, grounded=grounded))
    analytic = sensitivity(modes)
    assert not analytic.clusters
    complex_step = sensitivity(modes, method="complex-step")
    assert_allclose(complex_step.relative, analytic.relative, rtol=1e-8, atol=1e-11)
    central = sensitivity(modes, method="central", step=1e-4)
    assert_allclose(central.relative, analytic.relative, atol=2e-6)


def _homogeneity_sums(result):
    fields = [p.field for p in result.parameters]
    stiffness = [j for j, f in enumerate(fields) if f in STIFFNESS_LIKE]
    inertia = [j for j, f in enumerate(fields) if f in INERTIA_LIKE]
    return result.relative[:, stiffness].sum(axis=1), result.relative[:, inertia].sum(axis=1)


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*.*")), ids=lambda p: p.name)
def test_homogeneity_sums_on_the_examples(path):
    # Invariant (theory.md 7): all stiffnesses (G, springs, c_gamma or k_G: face width is a
    # second factor of k_G and not counted) scaled by s scale f by sqrt(s); all inertias
    # (disks, density) by s scale f by 1/sqrt(s).
    result = sensitivity(modes_of(torvib.load(path)))
    keep = ~result.rigid & ~result.clustered
    stiffness, inertia = _homogeneity_sums(result)
    assert_allclose(stiffness[keep], 0.5, atol=1e-9)
    assert_allclose(inertia[keep], -0.5, atol=1e-9)
    assert_allclose(stiffness[result.rigid], 0.0, atol=0)


@pytest.mark.parametrize(("seed", "grounded"), CHAINS)
def test_homogeneity_sums_on_random_chains(seed, grounded):
    result = sensitivity(modes_of(random_geared_chain(seed, grounded=grounded)))
    stiffness, inertia = _homogeneity_sums(result)
    flexible = ~result.rigid
    assert_allclose(stiffness[flexible], 0.5, atol=1e-9)
    assert_allclose(inertia[flexible], -0.5, atol=1e-9)


def _element_shares(result, path: str):
    """Strain (+) or kinetic (-) energy shares / 2 of the elements a parameter scales."""
    modes = result.modes
    group, name, field = path.split(".")[0], path.split(".")[1], path.split(".")[-1]
    names = modes.element_names
    if group == "materials":
        model = modes.system.model
        shafts = [s for s, shaft in model.shafts.items() if shaft.material == name]
        touched = [i for i, e in enumerate(names) if e.split(".")[0] in shafts]
    else:
        touched = [names.index(name)]
    if field in ("inertia", "density"):
        return -0.5 * modes.kinetic_energy[:, touched].sum(axis=1)
    return 0.5 * modes.strain_energy[:, touched].sum(axis=1)


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*.*")), ids=lambda p: p.name)
def test_energy_share_identity(path):
    # Invariant (theory.md 7): a parameter that scales element stiffnesses linearly has
    # S = half their strain-energy share; one that scales inertias, minus half the kinetic
    # share. The shares come from modal.py's own element energies.
    result = sensitivity(modes_of(torvib.load(path)))
    keep = ~result.clustered & ~result.rigid
    checked = 0
    for j, p in enumerate(result.parameters):
        if p.field in STIFFNESS_LIKE + INERTIA_LIKE + ("face_width",):
            assert_allclose(result.relative[keep, j], _element_shares(result, p.path)[
                result.numbers[keep] - 1], atol=1e-12, err_msg=p.path)
            checked += 1
    assert checked >= 10


def test_face_width_and_stiffness_per_width_are_the_same_factor(mill_analytic):
    # k_G = c_gamma b: the relative sensitivities to both factors are equal (identity).
    names = mill_analytic.names
    for mesh in ("stage_1", "stage_2a", "girth_b"):
        b = names.index(f"gear_meshes.{mesh}.face_width")
        c = names.index(f"gear_meshes.{mesh}.stiffness_per_width")
        assert_allclose(mill_analytic.relative[:, b], mill_analytic.relative[:, c], atol=1e-14)


def test_helix_angle_cancels_with_radii_from_the_module(mill_analytic):
    # c r_p r_w = k_G cos^2(alpha) cos^2(beta) (m_n z / (2 cos beta))^2 does not depend on
    # beta (closed form): the helix angle moves no frequency when the radii follow the module.
    j = mill_analytic.names.index("gear_meshes.stage_1.helix_angle")
    assert_allclose(mill_analytic.derivatives[:, j], 0.0, atol=1e-12)


def two_inertias(j1=3.0, j2=7.0, k=4.0e5) -> Model:
    return Model(name="two inertias", disks={"a": Disk(inertia=j1), "b": Disk(inertia=j2)},
                 springs={"k": Spring(between=("a", "b"), stiffness=k)})


def test_two_inertias_closed_form():
    # f = sqrt(k (J1 + J2) / (J1 J2)) / (2 pi) (theory.md 7): df/dk = f / (2k),
    # S_J1 = -J2 / (2 (J1 + J2)), S_J2 = -J1 / (2 (J1 + J2)).
    j1, j2, k = 3.0, 7.0, 4.0e5
    result = sensitivity(modes_of(two_inertias(j1, j2, k)))
    f = np.sqrt(k * (j1 + j2) / (j1 * j2)) / (2 * np.pi)
    row = result.row(2)
    names = result.names
    assert_allclose(result.derivatives[row, names.index("springs.k.stiffness")], f / (2 * k),
                    rtol=1e-13)
    assert_allclose(result.relative[row, names.index("disks.a.inertia")], -j2 / (2 * (j1 + j2)),
                    rtol=1e-13)
    assert_allclose(result.relative[row, names.index("disks.b.inertia")], -j1 / (2 * (j1 + j2)),
                    rtol=1e-13)
    # mode 1 is the rigid-body rotation: its frequency stays 0, every derivative is 0
    assert result.rigid[0]
    assert np.all(result.derivatives[0] == 0.0) and np.all(result.relative[0] == 0.0)


@pytest.mark.parametrize("inner", [0.0, 0.04])
def test_uniform_free_shaft_scaling(inner):
    # Closed forms by scaling: with N elements fixed, k_e ~ G Jp / L and m_e ~ rho Jp L, so
    # lambda ~ G / (rho L^2): S_L = -1, S_G = 1/2, S_rho = -1/2; Jp cancels: S_D = S_d = 0.
    model = Model(name="free shaft", materials={"m": Material(80e9, 7800.0)},
                  shafts={"s": Shaft(material="m", sections=(
                      Section(length=2.0, outer_diameter=0.1, inner_diameter=inner,
                              elements=12),))})
    result = sensitivity(modes_of(model))
    flexible = ~result.rigid
    expected = {"shafts.s.sections.0.length": -1.0, "materials.m.shear_modulus": 0.5,
                "materials.m.density": -0.5, "shafts.s.sections.0.outer_diameter": 0.0,
                "shafts.s.sections.0.inner_diameter": 0.0}
    for name, value in expected.items():
        if name in result.names:
            assert_allclose(result.relative[flexible, result.names.index(name)], value,
                            atol=1e-9, err_msg=name)


def test_rigid_body_modes_of_a_free_geared_train():
    # The compressor train is free: mode 1 turns rigidly through the gear mesh; its
    # frequency stays 0 for every parameter value, in every method.
    modes = modes_of(torvib.load(EXAMPLES / "compressor-train.toml"))
    assert modes.rigid[0]
    for method in ("analytic", "central", "complex-step"):
        result = sensitivity(modes, method=method, numbers=[1, 2])
        assert np.all(result.derivatives[0] == 0.0), method


def test_finite_differences_follow_a_mode_that_swaps_order():
    # Two uncoupled oscillators, f1 = 0.97 f2. A forward step of +20 % on k1 moves f1 above
    # f2; MAC pairing compares mode 1 with itself, so the forward difference is the closed
    # form (sqrt(1 + h) - 1) / h of f ~ sqrt(k1), and mode 2 does not move.
    k1, k2, j = 0.97**2 * 1e6, 1e6, 1.0
    model = Model(name="two oscillators", disks={"a": Disk(inertia=j), "b": Disk(inertia=j)},
                  springs={"k1": Spring(between=("a", "ground"), stiffness=k1),
                           "k2": Spring(between=("b", "ground"), stiffness=k2)})
    h = 0.2
    result = sensitivity(modes_of(model), parameters=["k1.stiffness"], method="forward",
                         step=h)
    assert not result.clusters
    assert_allclose(result.relative[:, 0], [(np.sqrt(1 + h) - 1) / h, 0.0], atol=1e-12)


def test_step_study_shows_the_orders_of_truncation(mill_modes):
    # Truncation error: O(step) forward, O(step^2) central and complex step; the complex
    # step has no subtraction, so it stays at round-off down to the smallest steps.
    study = step_study(mill_modes, number=13, parameter="stage_1.face_width")
    assert_allclose(study.steps, 10.0 ** -np.arange(1, 13))
    forward, central = study.error("forward"), study.error("central")
    complex_step = study.error("complex-step")
    assert 5 < forward[1] / forward[2] < 20
    assert 50 < central[1] / central[2] < 200
    assert 50 < complex_step[1] / complex_step[2] < 200
    assert np.all(complex_step[6:] < 1e-10)
    # round-off takes over for small steps (the step dilemma of eq. 18)
    assert forward[-1] > 100 * forward.min() and central[-1] > 100 * central.min()


def test_result_arrays_and_selection(mill_modes, mill_analytic):
    result = sensitivity(mill_modes, numbers=[13, 3], parameters=["stage_1.face_width",
                                                                  "pencoflex.stiffness"])
    assert result.numbers.tolist() == [13, 3]
    assert result.names == ("gear_meshes.stage_1.face_width", "springs.pencoflex.stiffness")
    full = [mill_analytic.names.index(n) for n in result.names]
    assert_allclose(result.derivatives, mill_analytic.derivatives[np.ix_([12, 2], full)],
                    rtol=1e-14)
    # d lambda / dp = 8 pi^2 f df/dp (eq. 24) and S = (p / f) df/dp (eq. 25)
    f = result.frequencies_hz[:, None]
    assert_allclose(result.eigenvalue_derivatives, 8 * np.pi**2 * f * result.derivatives)
    assert_allclose(result.relative, result.derivatives * result.values / f)
    order = mill_analytic.ranked(13)
    # largest first; values equal to 1e-9 of the largest (twins such as girth_a/girth_b,
    # equal but for round-off) are ordered by name instead (issue 12: determinism)
    ranked = np.abs(mill_analytic.relative[12, order])
    assert np.all(np.diff(ranked) <= 1e-9 * ranked[0])


def test_bad_requests(mill_modes):
    # Bad arguments to a library call are ArgumentErrors (ValueErrors), not model errors.
    with pytest.raises(torvib.ArgumentError, match="not a design parameter"):
        sensitivity(mill_modes, parameters=["stage_9.face_width"])
    with pytest.raises(torvib.ArgumentError, match="ambiguous"):
        sensitivity(mill_modes, parameters=["face_width"])
    with pytest.raises(torvib.ArgumentError, match="numbered 1..54"):
        sensitivity(mill_modes, numbers=[55])
    with pytest.raises(torvib.ArgumentError, match="method"):
        sensitivity(mill_modes, method="backward")
    with pytest.raises(torvib.ArgumentError, match="step"):
        sensitivity(mill_modes, method="forward", step=0.0)
    with pytest.raises(torvib.ArgumentError, match="not in this result"):
        sensitivity(mill_modes, numbers=[3]).row(4)
    assert issubclass(torvib.ArgumentError, ValueError)
    assert not issubclass(torvib.ArgumentError, torvib.ModelError)


def test_partial_solution_leaves_out_its_highest_mode(mill_model):
    modes = torvib.modal(torvib.assemble(mill_model), n_modes=10)
    assert sensitivity(modes).numbers.tolist() == list(range(1, 10))
    with pytest.raises(torvib.ArgumentError, match="highest of the 10 modes"):
        sensitivity(modes, numbers=[10])
    # modes 20 and 21 are a cluster (gap 2e-5): with 21 modes it may go on above
    modes = torvib.modal(torvib.assemble(mill_model), n_modes=21)
    with pytest.raises(torvib.ArgumentError, match="cluster of modes 20, 21 reaches"):
        sensitivity(modes, numbers=[20])


def test_relative_difference_floor():
    assert_allclose(relative_difference(np.array([1.1, 1e-9]), np.array([1.0, 0.0])),
                    [0.1, 1e-3])


def test_scaled_steps_keep_the_default_where_round_off_is_small(mill_modes):
    """A stiff spring's frequency derivative is well above round-off at the default step;
    a helix angle whose radii follow the module has S = 0, so its difference is round-off
    alone and is taken again at a larger step of the grid (docs/sensitivity.md)."""
    from torvib.sensitivities._steps import STEP_GRID

    analytic = sensitivity(mill_modes, numbers=[1, 2, 3],
                           parameters=["pencoflex.stiffness", "stage_1.helix_angle"])
    for method, default in (("central", 1e-4), ("forward", 1e-6)):
        result = torvib.scaled_steps(analytic, method=method)
        assert result.method == method and result.default_step == default
        assert result.names == analytic.names
        np.testing.assert_array_equal(result.numbers, analytic.numbers)
        assert result.steps[0] == default and result.steps[1] in STEP_GRID
        assert result.enlarged.tolist() == [False, True]
        assert not result.below_round_off[:, 0].any()  # (a zero S may stay below it)
        # the stiffness at the default step is exactly what sensitivity() gives there
        plain = sensitivity(mill_modes, numbers=[1, 2, 3], parameters=["pencoflex.stiffness"],
                            method=method)
        np.testing.assert_array_equal(result.relative[:, 0], plain.relative[:, 0])
    assert_allclose(result.relative[:, 0], analytic.relative[:, 0], rtol=1e-3)


def test_scaled_steps_refuse_other_methods_and_numerical_references(mill_modes):
    analytic = sensitivity(mill_modes, numbers=[1], parameters=["pencoflex.stiffness"])
    with pytest.raises(torvib.ArgumentError, match="method must be one of forward, central"):
        torvib.scaled_steps(analytic, method="complex-step")
    numeric = sensitivity(mill_modes, numbers=[1], parameters=["pencoflex.stiffness"],
                          method="central")
    with pytest.raises(torvib.ArgumentError, match="must be analytic"):
        torvib.scaled_steps(numeric)
