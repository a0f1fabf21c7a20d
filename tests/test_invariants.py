"""Invariants that hold for every model (theory.md sections 5 and 7)."""

import dataclasses

import numpy as np
import pytest
from numpy.testing import assert_allclose

import torvib
from torvib import Disk, Material, Model, Section, Shaft, Spring
from torvib.analysis._modal import SPARSE_DEFAULT_MODES
from torvib.model._geometry import polar_moment


def total_inertia(model: Model) -> float:
    """Independent sum: every disk's J plus rho Jp L of every shaft section."""
    total = sum(d.inertia for d in model.disks.values())
    for shaft in model.shafts.values():
        rho = model.materials[shaft.material].density
        total += sum(rho * polar_moment(s.outer_diameter, s.inner_diameter) * s.length
                     for s in shaft.sections)
    return total


def random_chain(seed: int, n_sections: int = 6) -> Model:
    """A free chain: rigid motor, spring, then a shaft of random hollow sections."""
    rng = np.random.default_rng(seed)
    sections = []
    for _ in range(n_sections):
        outer = rng.uniform(0.05, 0.3)
        sections.append(Section(length=rng.uniform(0.1, 0.8), outer_diameter=outer,
                                inner_diameter=rng.uniform(0, 0.8) * outer,
                                elements=int(rng.integers(1, 6))))
    n = sum(s.elements for s in sections)
    return Model(
        name=f"random chain {seed}",
        materials={"m": Material(shear_modulus=rng.uniform(70e9, 85e9),
                                 density=rng.uniform(7000, 8000))},
        shafts={"s": Shaft(material="m", sections=tuple(sections))},
        disks={"motor": Disk(inertia=rng.uniform(10, 500)),
               "hub": Disk(inertia=rng.uniform(1, 50), at=("s.0", "s.1")),
               "end": Disk(inertia=rng.uniform(1, 50), at=(f"s.{n}",))},
        springs={"coupling": Spring(between=("motor", "s.0"),
                                    stiffness=rng.uniform(1e5, 1e7))},
    )


@pytest.mark.parametrize("seed", range(5))
def test_total_inertia_and_free_stiffness(seed):
    model = random_chain(seed)
    system = torvib.assemble(model)
    ones = np.ones(system.n_dof)
    # 1^T M 1 is the total inertia; K 1 = 0 for a train free of the frame (no meshes here).
    assert_allclose(ones @ system.mass @ ones, total_inertia(model), rtol=1e-13)
    assert_allclose(system.stiffness @ ones, 0.0, atol=1e-6 * abs(system.stiffness).max())
    assert system.n_rigid == 1


def test_total_inertia_of_the_example(mill_model):
    system = torvib.assemble(mill_model)
    ones = np.ones(system.n_dof)
    assert_allclose(ones @ system.mass @ ones, total_inertia(mill_model), rtol=1e-13)


@pytest.mark.parametrize("seed", range(5))
def test_modes_are_mass_orthonormal_and_diagonalise_k(seed):
    modes = torvib.modal(torvib.assemble(random_chain(seed)))
    v, system = modes.shapes, modes.system
    assert_allclose(v.T @ system.mass @ v, np.eye(v.shape[1]), atol=1e-10)
    scale = modes.eigenvalues.max()
    assert_allclose(v.T @ system.stiffness @ v, np.diag(modes.eigenvalues), atol=1e-9 * scale)


def test_example_modes_are_mass_orthonormal(mill_modes):
    v, system = mill_modes.shapes, mill_modes.system
    assert_allclose(v.T @ system.mass @ v, np.eye(v.shape[1]), atol=1e-10)
    # Energy shares of each mode add up to one (strain: v^T K v = lambda).
    assert_allclose(mill_modes.strain_energy.sum(axis=1), 1.0, rtol=1e-9)
    assert_allclose(mill_modes.kinetic_energy.sum(axis=1), 1.0, rtol=1e-12)
    assert np.all(mill_modes.strain_energy >= -1e-12)


def reversed_model(model: Model) -> Model:
    """The same drivetrain with every element list in reverse order."""
    def rev(d):
        return dict(reversed(list(d.items())))
    return dataclasses.replace(model, materials=rev(model.materials), shafts=rev(model.shafts),
                               disks=rev(model.disks), springs=rev(model.springs),
                               gear_meshes=rev(model.gear_meshes))


def test_order_of_elements_does_not_matter(mill_model, mill_modes):
    other = torvib.modal(torvib.assemble(reversed_model(mill_model)))
    assert other.system.dof_labels != mill_modes.system.dof_labels
    # Round-off only, and it is the lowest mode's: a dense solver gets lambda to about
    # eps * lambda_max, so f_1 to the conditioning estimate (eps / 2) lambda_max / lambda_1
    # (7e-10 on the mill). Over 40 random DOF orderings f_1 spreads by up to 1.3e-9 with
    # scipy's sygvd and 0.9e-9 with torvib's small-model path: twice the estimate bounds it.
    assert_allclose(other.frequencies_hz, mill_modes.frequencies_hz,
                    rtol=2 * mill_modes.conditioning.error)
    # Energy shares follow the elements, not their positions in the lists.
    for name in ("pencoflex", "stage_1", "motor"):
        a = mill_modes.strain_energy[:, mill_modes.element_names.index(name)]
        b = other.strain_energy[:, other.element_names.index(name)]
        # near-repeated pairs may mix; compare the well-separated lowest 13 modes
        assert_allclose(a[:13], b[:13], atol=1e-8)


def test_rigid_modes_one_per_free_part():
    # Two trains side by side, neither tied to the frame: two rigid-body modes.
    model = Model(name="two parts",
                  disks={"a": Disk(inertia=1.0), "b": Disk(inertia=2.0),
                         "c": Disk(inertia=3.0), "d": Disk(inertia=4.0)},
                  springs={"ab": Spring(between=("a", "b"), stiffness=1e4),
                           "cd": Spring(between=("c", "d"), stiffness=2e4)})
    modes = torvib.modal(torvib.assemble(model))
    assert modes.rigid.tolist() == [True, True, False, False]
    assert_allclose(modes.shapes.T @ modes.system.mass @ modes.shapes, np.eye(4), atol=1e-12)
    # Tie one part to the frame: one rigid mode left.
    tied = dataclasses.replace(model, springs={**model.springs, "anchor": Spring(
        between=("c", "ground"), stiffness=5e3)})
    assert torvib.modal(torvib.assemble(tied)).rigid.tolist() == [True, False, False, False]


def long_chain(n: int, *, free: bool) -> Model:
    springs = {} if free else {"anchor": Spring(between=("s.0", "ground"), stiffness=1e9)}
    return Model(name="chain", materials={"m": Material(shear_modulus=8e10, density=7850)},
                 shafts={"s": Shaft(material="m", sections=(
                     Section(length=5.0, outer_diameter=0.2, elements=n),))},
                 springs=springs)


@pytest.mark.parametrize("free", [True, False])
def test_sparse_shift_invert_agrees_with_dense(free):
    system = torvib.assemble(long_chain(1200, free=free))
    dense = torvib.modal(system, n_modes=12, solver="dense")
    sparse = torvib.modal(system, n_modes=12, solver="sparse")
    assert dense.solver == "dense" and sparse.solver == "sparse"
    assert_allclose(sparse.frequencies_hz, dense.frequencies_hz, rtol=1e-9)
    assert sparse.rigid.tolist() == dense.rigid.tolist()
    assert sparse.rigid[0] == free
    # Shapes agree up to round-off (signs are fixed by the convention: peak positive).
    assert_allclose(np.abs(sparse.shapes.T @ system.mass @ dense.shapes), np.eye(12), atol=1e-7)


def test_solver_is_chosen_by_size():
    small = torvib.modal(torvib.assemble(long_chain(50, free=False)))
    large = torvib.modal(torvib.assemble(long_chain(3000, free=False)))
    assert small.solver == "dense" and len(small.eigenvalues) == 51
    assert large.solver == "sparse" and len(large.eigenvalues) == SPARSE_DEFAULT_MODES


def test_the_sparse_solver_repeats_itself(mill_model):
    # Invariant: the same model gives the same digits on every run (ARPACK's own start
    # vector is random; torvib seeds it), and agrees with the dense solve to round-off.
    import torvib

    system = torvib.assemble(mill_model)
    first = torvib.modal(system, n_modes=12, solver="sparse")
    again = torvib.modal(system, n_modes=12, solver="sparse")
    np.testing.assert_array_equal(first.frequencies_hz, again.frequencies_hz)
    np.testing.assert_array_equal(first.shapes, again.shapes)
    dense = torvib.modal(system, solver="dense").frequencies_hz
    # Both solvers have an absolute eigenvalue error of about n eps lambda_max, so f_i keeps
    # a relative error of about (n eps / 2) lambda_max / lambda_i (analysis/_conditioning).
    bound = len(dense) * np.finfo(float).eps * (dense[-1] / dense[:12]) ** 2
    assert np.all(np.abs(first.frequencies_hz / dense[:12] - 1) <= bound)
