"""Element-level parameter derivatives dK/dp and dM/dp (theory.md 2-4, paper eq. 23).

A design parameter touches a few elements only: a section's diameter one shaft section, a
material every section made of it, a face width one gear mesh. Every triplet of the assembly
(:mod:`torvib.assembly`) is one of its element's coefficients times a fixed pattern, so the
derivative of a triplet's value is the value times a logarithmic derivative,

    d(value_t)/dp = value_t * d ln(coefficient)/dp,

given below in closed form for each kind of element (helix angle and normal module act on
the mesh through the pitch radii too: chain rule). The derivatives of all parameters are kept
in one sparse ``parameter x triplet`` matrix for K and one for M. Then v^T (dK/dp_j) v for all
parameters and all modes is one sparse product with the triplet products V[rows] * V[cols]:
no full matrix is rebuilt per parameter.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..fe._assembly import System
from ..model._parameters import Parameter, parameters
from ..model._types import GearMesh, Model

if TYPE_CHECKING:  # scipy.sparse is imported on first use, not with torvib
    from scipy.sparse import csr_matrix


@dataclass(frozen=True, eq=False)
class ParameterDerivatives:
    """dK/dp_j and dM/dp_j of a model for a list of parameters, in triplet form.

    Attributes
    ----------
    parameters : tuple of Parameter
        The parameters p_j, one row each.
    stiffness, mass : scipy.sparse.csr_matrix
        ``P x N_K`` and ``P x N_M``: entry (j, t) is the derivative of the value of triplet t
        of K (of M) by p_j [N m/rad or kg m^2 per SI unit of p_j].
    stiffness_rows, stiffness_cols, mass_rows, mass_cols : numpy.ndarray
        DOF row and column of every triplet (all entries, both triangles).
    n_dof : int
    """

    parameters: tuple[Parameter, ...]
    stiffness: csr_matrix
    mass: csr_matrix
    stiffness_rows: np.ndarray
    stiffness_cols: np.ndarray
    mass_rows: np.ndarray
    mass_cols: np.ndarray
    n_dof: int

    def quadratic(self, a: np.ndarray, b: np.ndarray | None = None):
        """a_k^T (dK/dp_j) b_k and a_k^T (dM/dp_j) b_k for every column pair and parameter.

        Parameters
        ----------
        a, b : numpy.ndarray
            ``n_dof x k`` (``b`` defaults to ``a``).

        Returns
        -------
        (numpy.ndarray, numpy.ndarray)
            Two ``P x k`` arrays.
        """
        b = a if b is None else b
        dk = self.stiffness @ (a[self.stiffness_rows] * b[self.stiffness_cols])
        dm = self.mass @ (a[self.mass_rows] * b[self.mass_cols])
        return np.asarray(dk), np.asarray(dm)

    def times(self, v: np.ndarray):
        """(dK/dp_j) v and (dM/dp_j) v for every parameter: two ``P x n_dof`` arrays."""
        return (_times(self.stiffness, self.stiffness_rows, self.stiffness_cols, v, self.n_dof),
                _times(self.mass, self.mass_rows, self.mass_cols, v, self.n_dof))

    def matrices(self, j: int):
        """dK/dp_j and dM/dp_j as sparse ``n_dof x n_dof`` matrices (for checks and tests)."""
        from scipy.sparse import csr_matrix

        shape = (self.n_dof, self.n_dof)
        k = self.stiffness[[j]].toarray().ravel()
        m = self.mass[[j]].toarray().ravel()
        return (csr_matrix((k, (self.stiffness_rows, self.stiffness_cols)), shape=shape),
                csr_matrix((m, (self.mass_rows, self.mass_cols)), shape=shape))


def _times(derivative: csr_matrix, rows, cols, v, n_dof) -> np.ndarray:
    """Row j: sum over the triplets t of derivative[j, t] v[cols_t], gathered at rows_t."""
    from scipy.sparse import csr_matrix

    scatter = csr_matrix((np.ones(len(rows)), (np.arange(len(rows)), rows)),
                         shape=(len(rows), n_dof))
    return (derivative.multiply(v[cols][None, :]).tocsr() @ scatter).toarray()


# Logarithmic derivatives of the element coefficients (theory.md 2-4), as pairs (element
# name, d ln k_e/dp, d ln m_e/dp). A gear mesh's entries are c r_a r_b: a pitch radius enters
# them to different powers, so a mesh parameter is differentiated entry by entry.

def _section_terms(model: Model, shaft: str, index: int, field: str):
    section = model.shafts[shaft].sections[index]
    big, small = section.outer_diameter, section.inner_diameter
    if field == "length":
        # k_e = G Jp n / L, m_e = rho Jp L / (6 n)
        return [(f"{shaft}.sections.{index}", -1.0 / section.length, 1.0 / section.length)]
    if field == "outer_diameter":
        g = 4.0 * big**3 / (big**4 - small**4)  # d ln Jp / dD
    else:
        g = -4.0 * small**3 / (big**4 - small**4)  # d ln Jp / dd
    return [(f"{shaft}.sections.{index}", g, g)]


def _material_terms(model: Model, material: str, field: str, value: float):
    g_k, g_m = (1.0 / value, 0.0) if field == "shear_modulus" else (0.0, 1.0 / value)
    return [(f"{name}.sections.{i}", g_k, g_m)
            for name, shaft in model.shafts.items() if shaft.material == material
            for i in range(len(shaft.sections))]


def _mesh_log_derivatives(mesh: GearMesh, field: str, value: float):
    """(d ln c, d ln r_p, d ln r_w) for c = k_G cos^2(alpha) cos^2(beta) (theory.md 4)."""
    from_module = [g.radius is None for g in (mesh.pinion, mesh.wheel)]
    if field in ("pinion.radius", "wheel.radius"):
        return 0.0, [1.0 / value if field == "pinion.radius" else 0.0,
                     1.0 / value if field == "wheel.radius" else 0.0]
    if field == "normal_module":  # r = m_n z / (2 cos beta)
        return 0.0, [1.0 / value if f else 0.0 for f in from_module]
    if field == "helix_angle":  # d ln cos^2(beta) = -2 tan(beta); d ln r = tan(beta)
        t = np.tan(value)
        return -2.0 * t, [t if f else 0.0 for f in from_module]
    if field == "pressure_angle":
        return -2.0 * np.tan(value), [0.0, 0.0]
    # mesh_stiffness, or stiffness_per_width / face_width: k_G = c_gamma b is linear in each
    return 1.0 / value, [0.0, 0.0]


def _terms(model: Model, parameter: Parameter):
    """(element name, d ln k_e/dp, d ln m_e/dp) of a parameter not of a gear mesh."""
    group, _, rest = parameter.path.partition(".")
    if group == "materials":
        name, _, field = rest.partition(".")
        return _material_terms(model, name, field, parameter.value)
    if group == "shafts":
        shaft, _, rest = rest.partition(".sections.")
        index, _, field = rest.partition(".")
        return _section_terms(model, shaft, int(index), field)
    if group == "disks":
        return [(rest.partition(".")[0], 0.0, 1.0 / parameter.value)]
    return [(rest.partition(".")[0], 1.0 / parameter.value, 0.0)]  # springs


def _mesh_triplets(system: System, index: dict, name: str):
    """A mesh's K triplets: their range, whether row and column are the wheel, values."""
    layout = system.layout
    start, stop = layout.k.span[index[name]]
    pinion = layout.mesh_dofs[name][0]
    return (range(start, stop), (layout.k.rows[start:stop] != pinion).tolist(),
            (layout.k.cols[start:stop] != pinion).tolist(),
            system.k_values[start:stop].tolist())


def _mesh_entries(model: Model, parameter: Parameter, triplets):
    """Derivatives of a mesh's triplets: entry (a, b) is s_ab c r_a r_b, so its d ln is
    d ln c + d ln r_a + d ln r_b (theory.md 4)."""
    name, _, field = parameter.path.removeprefix("gear_meshes.").partition(".")
    d_c, d_r = _mesh_log_derivatives(model.gear_meshes[name], field, parameter.value)
    d_r = (float(d_r[0]), float(d_r[1]))
    _, wheel_row, wheel_col, values = triplets
    return [v * (d_c + d_r[r] + d_r[c]) for r, c, v in zip(wheel_row, wheel_col, values,
                                                             strict=True)]


def _expand(param, element, log_derivative, span, values, extra, n_params):
    """The sparse P x N matrix value_t * g over the triplets t of each (parameter, element),
    plus ``extra`` = (parameters, triplets, derivatives) given entry by entry."""
    from scipy.sparse import csr_matrix

    spans = np.asarray(span, dtype=np.intp).reshape(-1, 2)[np.asarray(element, dtype=np.intp)]
    starts, n = spans[:, 0], spans[:, 1] - spans[:, 0]
    # pair i covers the triplets starts[i] .. starts[i] + n[i] - 1
    triplet = np.repeat(starts - (np.cumsum(n) - n), n) + np.arange(int(n.sum()))
    data = np.concatenate([values[triplet] * np.repeat(np.asarray(log_derivative, float), n),
                           np.asarray(extra[2], dtype=float)])
    rows = np.concatenate([np.repeat(np.asarray(param, dtype=np.intp), n),
                           np.asarray(extra[0], dtype=np.intp)])
    triplet = np.concatenate([triplet, np.asarray(extra[1], dtype=np.intp)])
    keep = np.flatnonzero(data != 0.0)
    # CSR straight from entries sorted by parameter (no duplicates: distinct triplets)
    keep = keep[np.argsort(rows[keep], kind="stable")]
    indptr = np.concatenate([[0], np.cumsum(np.bincount(rows[keep], minlength=n_params))])
    return csr_matrix((data[keep], triplet[keep], indptr), shape=(n_params, len(values)))


def parameter_derivatives(system: System,
                          chosen: Sequence[Parameter] | None = None) -> ParameterDerivatives:
    """dK/dp and dM/dp of an assembled model for the chosen parameters (default all).

    Parameters
    ----------
    system
        The assembled model; its ``model`` gives the parameter values.
    chosen
        Parameters from :func:`torvib.parameters.parameters` (full paths).

    Returns
    -------
    ParameterDerivatives
        Exact derivatives of every triplet value (theory.md 2-4 differentiated in closed
        form); element blocks that a parameter does not touch are left out.
    """
    model, layout = system.model, system.layout
    chosen = tuple(parameters(model) if chosen is None else chosen)
    index = {name: e for e, name in enumerate(layout.names)}
    param, element, g_k, g_m = [], [], [], []
    mesh = ([], [], [])
    meshes: dict = {}  # name -> _mesh_triplets, shared by the mesh's parameters
    for j, parameter in enumerate(chosen):
        if parameter.path.startswith("gear_meshes."):
            name = parameter.path.split(".")[1]
            if name not in meshes:
                meshes[name] = _mesh_triplets(system, index, name)
            mesh[0].extend([j] * len(meshes[name][0]))
            mesh[1].extend(meshes[name][0])
            mesh[2].extend(_mesh_entries(model, parameter, meshes[name]))
            continue
        for name, d_k, d_m in _terms(model, parameter):
            param.append(j)
            element.append(index[name])
            g_k.append(d_k)
            g_m.append(d_m)
    n = len(chosen)
    k, m = layout.k, layout.m
    return ParameterDerivatives(
        parameters=chosen,
        stiffness=_expand(param, element, g_k, k.span, system.k_values, mesh, n),
        mass=_expand(param, element, g_m, m.span, system.m_values, ([], [], []), n),
        stiffness_rows=k.rows, stiffness_cols=k.cols, mass_rows=m.rows, mass_cols=m.cols,
        n_dof=system.n_dof)
