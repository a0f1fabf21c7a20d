"""Repeated and close eigenvalues: clusters, eigenspace derivatives, rotated shapes."""

import numpy as np
import pytest
from numpy.testing import assert_allclose

import torvib
from torvib.sensitivities._analytic import sensitivity
from torvib.sensitivities._clusters import clusters

from .test_sensitivity_models import identical_branches

J1, J2, K = 3.0, 5.0, 2.0e5


@pytest.fixture(scope="module")
def branch_modes():
    return torvib.modal(torvib.assemble(identical_branches(J1, J2, K)))


def test_identical_branches_form_one_cluster(branch_modes):
    assert clusters(branch_modes) == ((3, 4),)
    result = sensitivity(branch_modes)
    assert result.clustered.tolist() == [False, False, True, True]
    assert [c.numbers for c in result.clusters] == [(3, 4)]


def test_directional_derivatives_of_the_repeated_eigenvalue(branch_modes):
    # Independent computation: a parameter of branch a leaves branch b's eigenvalue where
    # it is and moves branch a's like a lone two-inertia system, f = sqrt(k (J1 + J2) /
    # (J1 J2)) / (2 pi) (closed form, theory.md 7): S_k = 1/2, S_J1 = -J2 / (2 (J1 + J2)).
    # So the repeated eigenvalue splits with slopes {0, S}: the lower mode (3) takes the
    # smaller slope as p increases.
    result = sensitivity(branch_modes)
    s_j1, s_j2 = -J2 / (2 * (J1 + J2)), -J1 / (2 * (J1 + J2))
    for branch in ("a", "b"):
        expected = {f"springs.spring_{branch}.stiffness": [0.0, 0.5],
                    f"disks.first_{branch}.inertia": [s_j1, 0.0],
                    f"disks.second_{branch}.inertia": [s_j2, 0.0]}
        for name, value in expected.items():
            assert_allclose(result.relative[2:, result.names.index(name)], value, atol=1e-12,
                            err_msg=name)


def test_rotated_shapes_localise_in_the_changed_branch(branch_modes):
    result = sensitivity(branch_modes)
    j = result.names.index("springs.spring_a.stiffness")
    shapes = result.rotated_shapes(3, j)
    system = branch_modes.system
    labels = system.dof_labels
    on_b = [labels.index("first_b"), labels.index("second_b")]
    on_a = [labels.index("first_a"), labels.index("second_a")]
    # the moving branch (second column, slope 1/2) is branch a alone; the other is branch b
    assert_allclose(shapes[on_b, 1], 0.0, atol=1e-12)
    assert_allclose(shapes[on_a, 0], 0.0, atol=1e-12)
    # still mass-normalised eigenvectors of the repeated eigenvalue
    lam = branch_modes.eigenvalues[2]
    assert_allclose(shapes.T @ system.mass @ shapes, np.eye(2), atol=1e-12)
    assert_allclose(system.stiffness @ shapes, lam * (system.mass @ shapes),
                    atol=1e-9 * lam)


@pytest.mark.parametrize(("method", "step", "atol"), [("forward", 1e-6, 1e-5),
                                                     ("central", 1e-4, 1e-8),
                                                     ("complex-step", 1e-20, 1e-12)])
def test_numerical_methods_follow_the_split_branches(branch_modes, method, step, atol):
    # Independent: re-solves at p +- Delta p with the cluster's frequencies sorted (forward,
    # central) or the complex step of the matrices projected on the eigenspace.
    analytic = sensitivity(branch_modes)
    numeric = sensitivity(branch_modes, method=method, step=step)
    assert_allclose(numeric.relative, analytic.relative, atol=atol)


def test_clusters_of_the_example_follow_the_gap_rule(mill_modes):
    found = clusters(mill_modes)
    f = mill_modes.frequencies_hz
    inside = {n for c in found for n in c}
    for number in range(1, len(f)):
        close = f[number] - f[number - 1] <= 1e-3 * f[number]
        together = any(number in c and number + 1 in c for c in found)
        assert close == together, number
    # the output branches' pairs are clusters; 14/15 (gap 0.6 %) is not
    assert {(20, 21), (22, 23), (30, 31)} <= set(found)
    assert 14 not in inside and 15 not in inside
    assert clusters(mill_modes, tol=0.01)[0] == (14, 15)


def test_cluster_derivatives_keep_the_trace_and_symmetric_parameters(mill_modes):
    # Invariants: the sum of a cluster's derivatives is trace D, the same in any basis and
    # equal to the sum of the simple-formula values; a parameter that keeps the two branches
    # identical (the shared steel) leaves D diagonal in the symmetric/antisymmetric modes,
    # so its eigenspace derivatives are the simple ones (in ascending order).
    numbers = [20, 21, 30, 31]
    cluster = sensitivity(mill_modes, numbers=numbers)
    simple = sensitivity(mill_modes, numbers=numbers, cluster_tol=0.0)
    assert not simple.clusters
    scale = np.abs(simple.eigenvalue_derivatives).max(axis=0)
    scale[scale == 0] = 1.0  # helix angles with radii from the module: derivative 0
    for rows in ([0, 1], [2, 3]):
        assert_allclose(cluster.eigenvalue_derivatives[rows].sum(axis=0) / scale,
                        simple.eigenvalue_derivatives[rows].sum(axis=0) / scale, atol=1e-9)
        for name in ("materials.steel.shear_modulus", "materials.steel.density"):
            j = cluster.names.index(name)
            assert_allclose(cluster.eigenvalue_derivatives[rows, j],
                            np.sort(simple.eigenvalue_derivatives[rows, j]),
                            atol=1e-9 * scale[j])


def test_near_repeated_pair_follows_the_eigenspace_derivative_for_design_steps(mill_modes):
    # Modes 20/21 are 2e-5 apart. A 1 % longer output_a section localises one mode in
    # branch a: the re-solved frequencies (independent, forward step 1e-2) follow the
    # eigenspace derivatives {S, 0} (truncation O(step)), not the simple formula, which
    # splits S half and half and holds only for changes far below the gap.
    p = ["shafts.output_a.sections.1.length"]
    cluster = sensitivity(mill_modes, numbers=[20, 21], parameters=p)
    simple = sensitivity(mill_modes, numbers=[20, 21], parameters=p, cluster_tol=0.0)
    resolved = sensitivity(mill_modes, numbers=[20, 21], parameters=p, method="forward",
                           step=1e-2)
    assert_allclose(resolved.relative, cluster.relative, atol=0.01)
    assert np.abs(resolved.relative - simple.relative).max() > 0.3


def test_eigenspace_derivatives_match_a_dense_construction(mill_modes):
    # Independent: D_j built from the dense dK/dp_j, dM/dp_j of each parameter and solved by
    # numpy.linalg.eigvalsh, for a pair (closed-form 2 x 2 path) and the triple 41-43.
    from torvib.sensitivities._derivatives import parameter_derivatives

    result = sensitivity(mill_modes, numbers=[20, 21, 41, 42, 43])
    derivs = parameter_derivatives(mill_modes.system, result.parameters)
    lam, shapes = mill_modes.eigenvalues, mill_modes.shapes
    for members in ([19, 20], [40, 41, 42]):
        v, pair = shapes[:, members], lam[members]
        rows = [result.row(i + 1) for i in members]
        for j in (0, 17, 30, 45, 60):
            dk, dm = (x.toarray() for x in derivs.matrices(j))
            d = v.T @ dk @ v - 0.5 * np.add.outer(pair, pair) * (v.T @ dm @ v)
            assert_allclose(result.eigenvalue_derivatives[rows, j], np.linalg.eigvalsh(d),
                            rtol=1e-9, atol=1e-12 * np.abs(d).max())
