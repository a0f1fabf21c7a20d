"""The examples against an independent dense assembly written from theory.md alone.

The reference below loops over elements and fills dense matrices entry by entry, sharing no
code with torvib.assembly; its node numbering is its own. Agreement of all eigenvalues to
round-off checks element matrices, node references, disks spread over nodes, springs, mesh
signs and ground meshes together.
"""

import numpy as np
import pytest
import scipy.linalg
from numpy.testing import assert_allclose

import torvib

from .conftest import EXAMPLES


def reference_index(model) -> dict[str, int]:
    """Node reference -> row of the reference matrices (stations and rigid bodies too)."""
    index, n = {}, 0
    for name, shaft in model.shafts.items():
        for k in range(shaft.n_elements + 1):
            index[f"{name}.{k}"], n = n, n + 1
        for station, k in shaft.stations.items():
            index[f"{name}.{station}"] = index[f"{name}.{k}"]
    for name, disk in model.disks.items():
        if disk.at is None:
            index[name], n = n, n + 1
    return index


def reference_matrices(model):
    index, n = {}, 0
    for name, shaft in model.shafts.items():
        for k in range(shaft.n_elements + 1):
            index[f"{name}.{k}"], n = n, n + 1
        for station, k in shaft.stations.items():
            index[f"{name}.{station}"] = index[f"{name}.{k}"]
    for name, disk in model.disks.items():
        if disk.at is None:
            index[name], n = n, n + 1
    k_mat, m_mat = np.zeros((n, n)), np.zeros((n, n))
    for name, shaft in model.shafts.items():
        g = model.materials[shaft.material].shear_modulus
        rho = model.materials[shaft.material].density
        node = 0
        for s in shaft.sections:
            jp = np.pi * (s.outer_diameter**4 - s.inner_diameter**4) / 32
            le = s.length / s.elements
            for _ in range(s.elements):
                i, j = index[f"{name}.{node}"], index[f"{name}.{node + 1}"]
                for (a, b), kk, mm in (((i, i), 1, 2), ((j, j), 1, 2), ((i, j), -1, 1),
                                       ((j, i), -1, 1)):
                    k_mat[a, b] += kk * g * jp / le
                    m_mat[a, b] += mm * rho * jp * le / 6
                node += 1
    for name, disk in model.disks.items():
        at = disk.at or (name,)
        for ref in at:
            m_mat[index[ref], index[ref]] += disk.inertia / len(at)
    for spring in model.springs.values():
        a, b = spring.between
        if b == "ground":
            k_mat[index[a], index[a]] += spring.stiffness
        else:
            i, j = index[a], index[b]
            k_mat[i, i] += spring.stiffness
            k_mat[j, j] += spring.stiffness
            k_mat[i, j] -= spring.stiffness
            k_mat[j, i] -= spring.stiffness
    for mesh in model.gear_meshes.values():
        beta, alpha = mesh.helix_angle, mesh.pressure_angle
        r = [g.radius if g.radius else mesh.normal_module * g.teeth / (2 * np.cos(beta))
             for g in (mesh.pinion, mesh.wheel)]
        k_g = mesh.mesh_stiffness or mesh.stiffness_per_width * mesh.face_width
        c = k_g * np.cos(alpha) ** 2 * np.cos(beta) ** 2
        s = 1 if mesh.kind == "external" else -1
        if not mesh.pinion.ground:
            p = index[mesh.pinion.at]
            k_mat[p, p] += c * r[0] ** 2
        if not mesh.wheel.ground:
            w = index[mesh.wheel.at]
            k_mat[w, w] += c * r[1] ** 2
        if not mesh.pinion.ground and not mesh.wheel.ground:
            k_mat[p, w] += s * c * r[0] * r[1]
            k_mat[w, p] += s * c * r[0] * r[1]
    return k_mat, m_mat


def geared_cases():
    """Models the examples lack: internal meshes between two nodes, a pinion on the ground,
    an internal mesh with its ring (wheel) on the ground, stations and spread disks."""
    from torvib import Disk, Gear, GearMesh, Material, Model, Section, Shaft, Spring

    steel = {"steel": Material(shear_modulus=80e9, density=7800.0)}
    shaft = Shaft("steel", (Section(0.4, 0.08, elements=3), Section(0.3, 0.06, elements=2)),
                  {"gear": 4})
    sun_ring = Model(
        name="internal mesh between two shafts", materials=steel,
        shafts={"a": shaft, "b": shaft},
        disks={"motor": Disk(2.0), "ring": Disk(5.0, ("b.gear", "b.5"))},
        springs={"coupling": Spring(("motor", "a.0"), 2e5)},
        gear_meshes={"inner": GearMesh(pinion=Gear(18, "a.gear"), wheel=Gear(60, "b.gear"),
                                       kind="internal", normal_module=0.004,
                                       helix_angle=0.2, mesh_stiffness=8e8)})
    pinion_ground = Model(
        name="pinion on the ground", materials=steel, shafts={"a": shaft},
        disks={"motor": Disk(1.5), "wheel": Disk(3.0)},
        springs={"coupling": Spring(("motor", "a.0"), 3e5),
                 "quill": Spring(("a.5", "wheel"), 5e5)},
        gear_meshes={"fixed": GearMesh(pinion=Gear(17, ground=True), wheel=Gear(51, "wheel"),
                                       normal_module=0.005, mesh_stiffness=6e8)})
    ring_ground = Model(
        name="internal mesh, ring on the ground", materials=steel, shafts={"a": shaft},
        disks={"motor": Disk(1.0), "planet": Disk(0.2, ("a.gear",))},
        springs={"coupling": Spring(("motor", "a.0"), 1e5)},
        gear_meshes={
            "ring": GearMesh(pinion=Gear(20, "a.5", radius=0.05),
                             wheel=Gear(80, ground=True, radius=0.2), kind="internal",
                             stiffness_per_width=18e9, face_width=0.04),
            "pair": GearMesh(pinion=Gear(20, "a.gear"), wheel=Gear(30, "motor"),
                             kind="internal", normal_module=0.003, mesh_stiffness=4e8)})
    return [sun_ring, pinion_ground, ring_ground]


def _compare(model):
    k_ref, m_ref = reference_matrices(model)
    # Entry by entry, in torvib's DOF order: the eigenvalues alone would not see the sign of a
    # mesh in a train without loops (flipping a branch's angles absorbs it).
    system = torvib.assemble(model)
    order = [reference_index(model)[label] for label in system.dof_labels]
    k, m = system.dense()
    scale = np.abs(k_ref).max()
    assert_allclose(k, k_ref[np.ix_(order, order)], rtol=1e-12, atol=1e-14 * scale)
    assert_allclose(m, m_ref[np.ix_(order, order)], rtol=1e-12, atol=1e-14 * np.abs(m_ref).max())
    reference = scipy.linalg.eigh(k_ref, m_ref, eigvals_only=True)
    modes = torvib.modal(torvib.assemble(model))
    scale = reference.max()
    assert_allclose(modes.eigenvalues, reference, rtol=1e-10, atol=1e-12 * scale)
    assert_allclose(np.trace(m_ref), modes.system.mass.diagonal().sum(), rtol=1e-14)
    return modes


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*.*")), ids=lambda p: p.name)
def test_examples_match_the_reference_assembly(path):
    _compare(torvib.load(path))


@pytest.mark.parametrize("model", geared_cases(), ids=lambda m: m.name)
def test_internal_and_grounded_meshes_match_the_reference_assembly(model):
    modes = _compare(model)
    # every case is tied to the frame or has one free part
    assert modes.system.n_rigid == (1 if model.name.startswith("internal mesh between")
                                    else 0)
