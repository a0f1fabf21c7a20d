"""Modal results against closed-form solutions (theory.md section 7)."""

import numpy as np
import pytest
import scipy.linalg
from numpy.testing import assert_allclose

import torvib
from torvib import Disk, Gear, GearMesh, Material, Model, Section, Shaft, Spring

STEEL = Material(shear_modulus=80.8e9, density=7850.0)
C = np.sqrt(STEEL.shear_modulus / STEEL.density)  # torsional wave speed [m/s]


def uniform_shaft(n_elements: int, length: float = 2.0, diameter: float = 0.1, **extra):
    return Model(name="uniform shaft", materials={"steel": STEEL},
                 shafts={"s": Shaft(material="steel", sections=(
                     Section(length=length, outer_diameter=diameter, elements=n_elements),))},
                 **extra)


def fixed_free_frequencies(n_elements: int, count: int) -> np.ndarray:
    # Fixed at node 0: drop its row and column (an exact constraint, not a stiff spring).
    system = torvib.assemble(uniform_shaft(n_elements))
    k = system.stiffness.toarray()[1:, 1:]
    m = system.mass.toarray()[1:, 1:]
    return np.sqrt(scipy.linalg.eigh(k, m, eigvals_only=True)[:count]) / (2 * np.pi)


def test_fixed_free_shaft_converges_at_second_order_from_above():
    # Closed form: f_n = (2n - 1) c / (4 L) for a uniform shaft fixed at one end.
    length = 2.0
    exact = (2 * np.arange(1, 4) - 1) * C / (4 * length)
    errors = []
    for n in (10, 20, 40, 80):
        f = fixed_free_frequencies(n, 3)
        assert np.all(f > exact), "consistent mass converges from above"
        errors.append((f - exact) / exact)
    errors = np.array(errors)
    orders = np.log2(errors[:-1] / errors[1:])
    # Linear elements with consistent mass: error ~ 1/N^2, so halving h quarters it.
    assert_allclose(orders, 2.0, atol=0.02)
    assert_allclose(errors[-1], 0.0, atol=1e-3)


def test_free_free_shaft_has_one_rigid_mode_and_second_order_convergence():
    # Closed form: f_n = n c / (2 L) for a free-free uniform shaft; f_0 = 0 (rigid body).
    length = 2.0
    exact = np.arange(1, 4) * C / (2 * length)
    errors = []
    for n in (10, 20, 40, 80):
        modes = torvib.modal(torvib.assemble(uniform_shaft(n, length)))
        assert modes.rigid.tolist()[:2] == [True, False]
        assert modes.frequencies_hz[0] == 0.0
        f = modes.frequencies_hz[1:4]
        assert np.all(f > exact)
        errors.append((f - exact) / exact)
    errors = np.array(errors)
    assert_allclose(np.log2(errors[:-1] / errors[1:]), 2.0, atol=0.02)


def test_stiff_ground_spring_approaches_fixed_end():
    # A spring to ground 1e6 times stiffer than the shaft approaches the exact fixed end.
    n = 40
    shaft_k = STEEL.shear_modulus * np.pi * 0.1**4 / 32 / 2.0
    model = uniform_shaft(n, springs={"anchor": Spring(between=("s.0", "ground"),
                                                       stiffness=1e6 * shaft_k)})
    modes = torvib.modal(torvib.assemble(model))
    assert not modes.rigid.any()
    assert_allclose(modes.frequencies_hz[:3], fixed_free_frequencies(n, 3), rtol=1e-5)


def two_inertias(j1: float, j2: float, k: float) -> Model:
    return Model(name="two inertias", disks={"a": Disk(inertia=j1), "b": Disk(inertia=j2)},
                 springs={"k": Spring(between=("a", "b"), stiffness=k)})


def test_two_inertias_on_a_spring():
    j1, j2, k = 420.0, 18.0, 2.5e6
    modes = torvib.modal(torvib.assemble(two_inertias(j1, j2, k)))
    # Closed form: f = sqrt(k (J1 + J2) / (J1 J2)) / (2 pi), plus one rigid-body mode.
    assert_allclose(modes.frequencies_hz, [0.0, np.sqrt(k * (j1 + j2) / (j1 * j2)) / (2 * np.pi)],
                    rtol=1e-13)
    assert modes.rigid.tolist() == [True, False]
    # All strain energy in the spring; kinetic shares J2/(J1+J2) for a, J1/(J1+J2) for b
    # (amplitude ratio phi_a / phi_b = -J2 / J1).
    names = list(modes.element_names)
    assert_allclose(modes.strain_energy[1, names.index("k")], 1.0, rtol=1e-13)
    assert_allclose(modes.kinetic_energy[1, names.index("a")], j2 / (j1 + j2), rtol=1e-12)
    assert_allclose(modes.kinetic_energy[1, names.index("b")], j1 / (j1 + j2), rtol=1e-12)
    # The rigid-body mode is the uniform rotation, mass-normalised: 1/sqrt(J1 + J2).
    assert_allclose(modes.shapes[:, 0], 1 / np.sqrt(j1 + j2), rtol=1e-13)


def geared_train(kind: str = "external", mesh_stiffness: float = 1e16) -> Model:
    """motor -k1- pinion | mesh | wheel -k2- load, all rigid bodies, train free."""
    return Model(
        name="geared pair",
        disks={"motor": Disk(inertia=30.0), "pinion": Disk(inertia=2.0),
               "wheel": Disk(inertia=40.0), "load": Disk(inertia=900.0)},
        springs={"k1": Spring(between=("motor", "pinion"), stiffness=4e5),
                 "k2": Spring(between=("wheel", "load"), stiffness=6e6)},
        gear_meshes={"mesh": GearMesh(pinion=Gear(teeth=20, at="pinion", radius=0.1),
                                      wheel=Gear(teeth=60 if kind == "external" else 80,
                                                 at="wheel",
                                                 radius=0.3 if kind == "external" else 0.4),
                                      kind=kind, mesh_stiffness=mesh_stiffness)})


def test_geared_pair_matches_its_reflected_equivalent():
    # theory.md 7: the wheel side reflected to the pinion: J / i^2, k / i^2, i = z_w / z_p.
    # With a rigid mesh, pinion and reflected wheel form one inertia.
    i = 3.0
    k = np.array([[4e5, -4e5, 0], [-4e5, 4e5 + 6e6 / i**2, -6e6 / i**2],
                  [0, -6e6 / i**2, 6e6 / i**2]])
    m = np.diag([30.0, 2.0 + 40.0 / i**2, 900.0 / i**2])
    reference = np.sqrt(np.maximum(scipy.linalg.eigh(k, m, eigvals_only=True), 0)) / (2 * np.pi)
    modes = torvib.modal(torvib.assemble(geared_train(mesh_stiffness=1e16)))
    assert modes.rigid.tolist() == [True, False, False, False]
    # The fourth mode is the mesh mode, far up; the others converge as k / k_mesh -> 0 (here
    # an error of about 1.4e-9). With a mesh 1e10 times stiffer than the springs, round-off
    # takes over: any dense solver gives lambda to about eps * lambda_max, which torvib reports
    # as the conditioning estimate (7e-7 here; reordering the DOFs moves the result by up to
    # 3.4e-7 with scipy's sygvd and 4.6e-7 with Cholesky + syevd): the result lies within it.
    assert modes.conditioning.error < 1e-6
    assert_allclose(modes.frequencies_hz[1:3], reference[1:3],
                    rtol=2e-9 + modes.conditioning.error)
    assert modes.frequencies_hz[3] > 100 * reference[2]


def test_internal_mesh_reverses_sense_but_not_frequencies():
    ext = torvib.assemble(geared_train("external", mesh_stiffness=5e8))
    internal_model = geared_train("internal", mesh_stiffness=5e8)
    inner = torvib.assemble(internal_model)
    p, w = ext.nodes.index["pinion"], ext.nodes.index["wheel"]
    # theory.md 4: off-diagonal s r_p r_w with s = +1 external, -1 internal.
    assert ext.stiffness[p, w] > 0
    assert inner.stiffness[p, w] < 0
    # Rigid-body motion: phi_w = -s r_p / r_w phi_p.
    r_ext, r_int = ext.rigid_shapes[:, 0], inner.rigid_shapes[:, 0]
    assert_allclose(r_ext[w] / r_ext[p], -0.1 / 0.3, rtol=1e-14)
    assert_allclose(r_int[w] / r_int[p], +0.1 / 0.4, rtol=1e-14)
    assert_allclose(ext.stiffness @ r_ext, 0.0, atol=1e-6)
    assert_allclose(inner.stiffness @ r_int, 0.0, atol=1e-6)
    # Same radii, opposite sense: changing the sign of phi_w maps one model onto the other,
    # so the eigenfrequencies are equal.
    same_radii = Model(**{**internal_model.__dict__, "gear_meshes": {"mesh": GearMesh(
        pinion=Gear(teeth=20, at="pinion", radius=0.1),
        wheel=Gear(teeth=60, at="wheel", radius=0.3), kind="internal", mesh_stiffness=5e8)}})
    assert_allclose(torvib.modal(torvib.assemble(same_radii)).frequencies_hz,
                    torvib.modal(ext).frequencies_hz, rtol=1e-12, atol=1e-9)


def test_pinion_on_ground_mesh():
    # One inertia held by a mesh with a grounded wheel: k_t = k_G cos^2(a) cos^2(b) r_p^2.
    alpha, beta, m_n, z, k_g, j = np.radians(20), np.radians(12), 0.022, 19, 9e9, 28.0
    r_p = m_n * z / (2 * np.cos(beta))
    model = Model(name="girth", disks={"p": Disk(inertia=j)}, gear_meshes={
        "girth": GearMesh(pinion=Gear(teeth=z, at="p"), wheel=Gear(teeth=228, ground=True),
                          normal_module=m_n, pressure_angle=alpha, helix_angle=beta,
                          mesh_stiffness=k_g)})
    modes = torvib.modal(torvib.assemble(model))
    k_t = k_g * np.cos(alpha) ** 2 * np.cos(beta) ** 2 * r_p**2
    assert_allclose(modes.frequencies_hz, [np.sqrt(k_t / j) / (2 * np.pi)], rtol=1e-14)
    assert not modes.rigid.any()


@pytest.mark.parametrize("n_elements", [3, 17])
def test_stiffness_per_width_times_face_width(n_elements):
    # k_G = c_gamma * b (ISO 6336): the two ways of giving the stiffness agree exactly.
    def model(**stiffness):
        return Model(name="m", disks={"p": Disk(inertia=1.0)}, gear_meshes={
            "g": GearMesh(pinion=Gear(teeth=20, at="p", radius=0.1),
                          wheel=Gear(teeth=40, ground=True, radius=0.2), **stiffness)})
    a = torvib.assemble(model(stiffness_per_width=2e10, face_width=0.01 * n_elements))
    b = torvib.assemble(model(mesh_stiffness=2e8 * n_elements))
    assert_allclose(a.stiffness.toarray(), b.stiffness.toarray(), rtol=1e-15)
