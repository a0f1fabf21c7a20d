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
        p = index[mesh.pinion.at]
        k_mat[p, p] += c * r[0] ** 2
        if not mesh.wheel.ground:
            w = index[mesh.wheel.at]
            k_mat[w, w] += c * r[1] ** 2
            k_mat[p, w] += s * c * r[0] * r[1]
            k_mat[w, p] += s * c * r[0] * r[1]
    return k_mat, m_mat


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*.*")), ids=lambda p: p.name)
def test_examples_match_the_reference_assembly(path):
    model = torvib.load(path)
    k_ref, m_ref = reference_matrices(model)
    reference = scipy.linalg.eigh(k_ref, m_ref, eigvals_only=True)
    modes = torvib.modal(torvib.assemble(model))
    scale = reference.max()
    assert_allclose(modes.eigenvalues, reference, rtol=1e-10, atol=1e-12 * scale)
    assert_allclose(np.trace(m_ref), modes.system.mass.diagonal().sum(), rtol=1e-14)
