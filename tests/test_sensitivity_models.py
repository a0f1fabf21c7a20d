"""Models for the sensitivity tests: seeded random geared chains, two identical branches."""

import numpy as np

import torvib
from torvib import Disk, Gear, GearMesh, Material, Model, Section, Shaft, Spring


def _sections(rng, count: int) -> tuple[Section, ...]:
    out = []
    for _ in range(count):
        outer = rng.uniform(0.08, 0.3)
        inner = rng.uniform(0.2, 0.7) * outer if rng.random() < 0.5 else 0.0
        out.append(Section(length=rng.uniform(0.2, 0.8), outer_diameter=outer,
                           inner_diameter=inner, elements=int(rng.integers(1, 4))))
    return tuple(out)


def random_geared_chain(seed: int, *, grounded: bool = True) -> Model:
    """Motor -> spring -> shaft a (material 'steel') -> gear stage -> shaft b ('alloy').

    Every kind of parameter occurs: hollow and solid sections, two materials, a disk spread
    over two nodes, a mesh with radii from the module and a helix angle (external or
    internal), and, where ``grounded``, a mesh to the frame with explicit radii and a given
    mesh stiffness; otherwise the train is free (one rigid-body mode).
    """
    rng = np.random.default_rng(seed)
    a, b = _sections(rng, 3), _sections(rng, 2)
    na, nb = sum(s.elements for s in a), sum(s.elements for s in b)
    z_p, z_w = int(rng.integers(17, 30)), int(rng.integers(40, 90))
    meshes = {"stage": GearMesh(
        pinion=Gear(teeth=z_p, at=f"a.{na}"), wheel=Gear(teeth=z_w, at="b.0"),
        kind="internal" if seed % 3 == 2 else "external",
        normal_module=rng.uniform(0.004, 0.012), pressure_angle=rng.uniform(0.3, 0.4),
        helix_angle=rng.uniform(0.1, 0.3), stiffness_per_width=rng.uniform(14e9, 22e9),
        face_width=rng.uniform(0.05, 0.3))}
    if grounded:
        z_g, r_g = int(rng.integers(15, 25)), rng.uniform(0.05, 0.15)
        meshes["girth"] = GearMesh(
            pinion=Gear(teeth=z_g, at=f"b.{nb}", radius=r_g),
            wheel=Gear(teeth=10 * z_g, ground=True, radius=10 * r_g),
            helix_angle=rng.uniform(0.0, 0.2), mesh_stiffness=rng.uniform(1e9, 5e9))
    return Model(
        name=f"random geared chain {seed}",
        materials={"steel": Material(shear_modulus=rng.uniform(75e9, 85e9),
                                     density=rng.uniform(7700, 7900)),
                   "alloy": Material(shear_modulus=rng.uniform(25e9, 45e9),
                                     density=rng.uniform(2500, 4500))},
        shafts={"a": Shaft(material="steel", sections=a),
                "b": Shaft(material="alloy", sections=b)},
        disks={"motor": Disk(inertia=rng.uniform(50, 400)),
               "hub": Disk(inertia=rng.uniform(1, 20), at=("a.0", "a.1")),
               "pinion": Disk(inertia=rng.uniform(0.5, 5), at=(f"a.{na}",)),
               "wheel": Disk(inertia=rng.uniform(5, 60), at=("b.0",)),
               "end": Disk(inertia=rng.uniform(2, 40), at=(f"b.{nb}",))},
        springs={"coupling": Spring(between=("motor", "a.0"),
                                    stiffness=rng.uniform(1e6, 1e7))},
        gear_meshes=meshes,
    )


def identical_branches(j1: float = 3.0, j2: float = 5.0, k: float = 2.0e5) -> Model:
    """Two identical, uncoupled free branches J1 -- k -- J2: every eigenvalue is repeated.

    Closed form (theory.md 7): two rigid-body modes and lambda = k (J1 + J2) / (J1 J2) twice.
    """
    disks, springs = {}, {}
    for branch in ("a", "b"):
        disks[f"first_{branch}"] = Disk(inertia=j1)
        disks[f"second_{branch}"] = Disk(inertia=j2)
        springs[f"spring_{branch}"] = Spring(between=(f"first_{branch}", f"second_{branch}"),
                                             stiffness=k)
    return Model(name="two identical branches", disks=disks, springs=springs)


def test_the_random_chains_are_valid_and_mixed():
    for seed in range(6):
        for grounded in (True, False):
            modes = torvib.modal(torvib.assemble(random_geared_chain(seed, grounded=grounded)))
            assert modes.rigid.sum() == (0 if grounded else 1)


def test_identical_branches_have_repeated_eigenvalues():
    modes = torvib.modal(torvib.assemble(identical_branches()))
    # closed form k (J1 + J2) / (J1 J2) for both flexible modes
    np.testing.assert_allclose(modes.eigenvalues[2:], 2.0e5 * 8.0 / 15.0, rtol=1e-13)
    assert modes.rigid.tolist() == [True, True, False, False]
