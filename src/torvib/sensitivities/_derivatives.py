"""Element-level parameter derivatives dK/dp and dM/dp (theory.md 2-4, paper eq. 23).

A design parameter touches a few elements only: a section's diameter one shaft section, a
material every section made of it, a face width one gear mesh. Every triplet of the assembly
(:mod:`torvib.fe._assembly`) is one of its element's coefficients times a fixed pattern, so the
derivative of a triplet's value is the value times a logarithmic derivative,

    d(value_t)/dp = value_t * d ln(coefficient)/dp,

given below in closed form for each kind of element (helix angle and normal module act on
the mesh through the pitch radii too: chain rule). The derivatives of all parameters are kept
in one sparse ``parameter x triplet`` matrix for K and one for M. Then v^T (dK/dp_j) v for all
parameters and all modes is one sparse product with the triplet products V[rows] * V[cols]:
no full matrix is rebuilt per parameter.
"""

from __future__ import annotations

from collections import OrderedDict
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import numpy as np

from ..analysis._modal import Modes
from ..fe._assembly import System
from ..model._blanks import log_derivatives
from ..model._parameters import GROUPS, Parameter, group_members, parameters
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
    stiffness: Any  # scipy.sparse.csr_matrix (imported on use)
    mass: Any  # scipy.sparse.csr_matrix
    stiffness_rows: np.ndarray
    stiffness_cols: np.ndarray
    mass_rows: np.ndarray
    mass_cols: np.ndarray
    n_dof: int

    def quadratic(self, a: np.ndarray,
                  b: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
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

    def times(self, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(dK/dp_j) v and (dM/dp_j) v for every parameter: two ``P x n_dof`` arrays."""
        return (_times(self.stiffness, self.stiffness_rows, self.stiffness_cols, v, self.n_dof),
                _times(self.mass, self.mass_rows, self.mass_cols, v, self.n_dof))

    def matrices(self, j: int) -> tuple[csr_matrix, csr_matrix]:
        """dK/dp_j and dM/dp_j as sparse ``n_dof x n_dof`` matrices (for checks and tests)."""
        from scipy.sparse import csr_matrix

        shape = (self.n_dof, self.n_dof)
        k = self.stiffness[[j]].toarray().ravel()
        m = self.mass[[j]].toarray().ravel()
        return (csr_matrix((k, (self.stiffness_rows, self.stiffness_cols)), shape=shape),
                csr_matrix((m, (self.mass_rows, self.mass_cols)), shape=shape))


def frequency_derivatives(modes: Modes, dlam: np.ndarray) -> np.ndarray:
    """d f / d p = (d lambda / d p) / (8 pi^2 f) (paper eq. 24) of every mode row of ``dlam``
    (``n_modes x P``); exactly 0 for rigid-body modes (their frequency stays 0)."""
    f = modes.frequencies_hz
    with np.errstate(divide="ignore", invalid="ignore"):
        return np.where(modes.rigid[:, None], 0.0, dlam / (8.0 * np.pi**2 * f[:, None]))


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


_PLANS: OrderedDict = OrderedDict()
_PLANS_SIZE = 16

_K_INVERSE, _M_INVERSE, _SECTION = 0, 1, 2
"""How a (parameter, element) pair's d ln k_e/dp and d ln m_e/dp follow from the values:
(1/p, 0) for a shear modulus or a spring, (0, 1/p) for a density or a disk, and
:func:`_section_terms` of the section's values for a section's length or diameters."""


@dataclass(eq=False)
class _Plan:
    """What the derivative matrices of one layout and parameter list share: the triplets each
    parameter touches and how their derivatives are computed; the sparsity of the last
    matrices built (reused while the same entries are nonzero)."""

    pair_param: np.ndarray  # parameter of each (parameter, element) pair
    k_inverse: np.ndarray  # pairs with d ln k_e/dp = 1/p
    m_inverse: np.ndarray  # pairs with d ln m_e/dp = 1/p
    sections: tuple  # (pair, shaft, section index, field) of section parameters
    k_counts: np.ndarray  # K triplets of each pair
    m_counts: np.ndarray
    k_triplets: np.ndarray  # pair entries' triplets, then the mesh entries'
    m_triplets: np.ndarray
    k_rows: np.ndarray  # parameter of each entry
    m_rows: np.ndarray
    mesh_fields: dict  # the formula of each mesh parameter (:func:`_mesh_fields`)
    mesh_of_entry: np.ndarray  # index into ``meshes`` of each mesh entry
    mesh_wheel_row: np.ndarray  # 1 where the entry's row is the wheel, else 0
    mesh_wheel_col: np.ndarray
    sparsity: dict  # "k"/"m" -> (nonzero mask, order of the kept entries, indptr)


def _plan(system: System, chosen: tuple[Parameter, ...]) -> _Plan:
    """The (cached) plan of :func:`parameter_derivatives`.

    Keyed on the layout object (the topology: element names, triplet spans, mesh nodes,
    which shafts are of which material) and the parameter paths, which is all the plan
    holds; every value is read from the system and the parameters on each call.
    """
    key = (system.layout, tuple(p.path for p in chosen))
    hit = _PLANS.get(key)
    if hit is not None:
        _PLANS.move_to_end(key)
        return hit
    model, layout = system.model, system.layout
    index = {name: e for e, name in enumerate(layout.names)}
    pair_param: list[Any] = []
    element: list[Any] = []
    code: list[Any] = []
    sections: list[Any] = []
    meshes: list[Any] = []
    mesh_entry: list[Any] = []
    mesh_triplet: list[Any] = []
    wheel_row: list[Any] = []
    wheel_col: list[Any] = []
    mesh_layout: dict = {}  # name -> _mesh_triplets, shared by the mesh's parameters
    for j, parameter in enumerate(chosen):
        group, _, rest = parameter.path.partition(".")
        if group == "gear_meshes":
            name, _, field = rest.partition(".")
            if name not in mesh_layout:
                mesh_layout[name] = _mesh_triplets(system, index, name)
            span, rows, cols, _ = mesh_layout[name]
            mesh_entry.extend([len(meshes)] * len(span))
            mesh_triplet.extend(span)
            wheel_row.extend(rows)
            wheel_col.extend(cols)
            meshes.append((j, name, field))
            continue
        field = parameter.field
        if group == "shafts":
            kind = _SECTION
            shaft, _, tail = rest.partition(".sections.")
            sections.append((len(pair_param), shaft, int(tail.partition(".")[0]), field))
        elif group == "materials":
            kind = _K_INVERSE if field == "shear_modulus" else _M_INVERSE
        else:
            kind = _M_INVERSE if group == "disks" else _K_INVERSE
        for name, _, _ in _terms(model, parameter):
            pair_param.append(j)
            element.append(index[name])
            code.append(kind)
    pair_param_a = np.asarray(pair_param, dtype=np.intp)
    code_a = np.asarray(code, dtype=np.intp)

    def expand(span, extra_triplets, extra_rows):
        spans = np.asarray(span, dtype=np.intp).reshape(-1, 2)[np.asarray(element,
                                                                         dtype=np.intp)]
        starts, n = spans[:, 0], spans[:, 1] - spans[:, 0]
        # pair i covers the triplets starts[i] .. starts[i] + n[i] - 1
        triplet = np.repeat(starts - (np.cumsum(n) - n), n) + np.arange(int(n.sum()))
        return (n, np.concatenate([triplet, np.asarray(extra_triplets, dtype=np.intp)]),
                np.concatenate([np.repeat(pair_param_a, n),
                                np.asarray(extra_rows, dtype=np.intp)]))

    k_counts, k_triplets, k_rows = expand(
        layout.k.span, mesh_triplet, [meshes[q][0] for q in mesh_entry])
    m_counts, m_triplets, m_rows = expand(layout.m.span, [], [])
    plan = _Plan(pair_param_a, np.flatnonzero(code_a == _K_INVERSE),
                 np.flatnonzero(code_a == _M_INVERSE), tuple(sections), k_counts, m_counts,
                 k_triplets, m_triplets, k_rows, m_rows, _mesh_fields(tuple(meshes)),
                 np.asarray(mesh_entry, dtype=np.intp), np.asarray(wheel_row, dtype=np.intp),
                 np.asarray(wheel_col, dtype=np.intp), {})
    _PLANS[key] = plan
    if len(_PLANS) > _PLANS_SIZE:
        _PLANS.popitem(last=False)
    return plan


def _section_log_derivatives(model: Model, sections: tuple):
    """(pairs, d ln k_e/dp, d ln m_e/dp) of section parameters (``sections``: (pair, shaft,
    section index, field)), exactly as :func:`_section_terms` gives them one by one."""
    g_k, g_m = [], []
    for _, shaft, index, field in sections:
        section = model.shafts[shaft].sections[index]
        if field == "length":
            g_k.append(-1.0 / section.length)
            g_m.append(1.0 / section.length)
            continue
        big, small = section.outer_diameter, section.inner_diameter
        g = (4.0 * big**3 if field == "outer_diameter" else -4.0 * small**3) / (
            big**4 - small**4)
        g_k.append(g)
        g_m.append(g)
    return np.array([s[0] for s in sections], dtype=np.intp), g_k, g_m


def _mesh_fields(meshes: tuple) -> dict:
    """Which formula of :func:`_mesh_log_derivatives` each mesh parameter takes (``meshes``:
    (parameter, mesh, field)), as index and mask arrays."""
    field = np.array([f for _, _, f in meshes], dtype=str)
    return {"param": np.array([j for j, _, _ in meshes], dtype=np.intp),
            "names": tuple(name for _, name, _ in meshes),
            "angle": (field == "helix_angle") | (field == "pressure_angle"),
            "helix": field == "helix_angle",
            "pinion": field == "pinion.radius", "wheel": field == "wheel.radius",
            "module": field == "normal_module",
            "linear": ~np.isin(field, ["helix_angle", "pressure_angle", "pinion.radius",
                                       "wheel.radius", "normal_module"])}


def _mesh_log_derivatives_of(model: Model, fields: dict, values: np.ndarray):
    """(d ln c, [d ln r_p, d ln r_w]) of every mesh parameter, exactly as
    :func:`_mesh_log_derivatives` gives them one by one."""
    n = len(fields["param"])
    d_c, d_r = np.zeros(n), np.zeros((n, 2))
    if not n:
        return d_c, d_r
    value = values[fields["param"]]
    gears = [model.gear_meshes[name] for name in fields["names"]]
    # a pitch radius follows the module (and the helix angle) where no radius is given
    module = np.array([[m.pinion.radius is None, m.wheel.radius is None] for m in gears])
    angle, linear = fields["angle"], fields["linear"]
    tan = np.tan(value[angle])
    d_c[angle] = -2.0 * tan
    d_c[linear] = 1.0 / value[linear]
    for role, column in (("pinion", 0), ("wheel", 1)):
        d_r[fields[role], column] = 1.0 / value[fields[role]]
        on_module = fields["module"] & module[:, column]
        d_r[on_module, column] = 1.0 / value[on_module]
        d_r[fields["helix"] & module[:, column], column] = np.tan(
            value[fields["helix"] & module[:, column]])
    return d_c, d_r


def _sparse(plan: _Plan, which: str, data: np.ndarray, rows: np.ndarray, n_params: int,
            n_triplets: int):
    """CSR ``P x N`` from entries (row, triplet, derivative), zeros left out."""
    from scipy.sparse import csr_matrix

    nonzero = data != 0.0
    known = plan.sparsity.get(which)
    if known is None or not np.array_equal(known[0], nonzero):
        keep = np.flatnonzero(nonzero)
        # CSR straight from entries sorted by parameter (no duplicates: distinct triplets)
        keep = keep[np.argsort(rows[keep], kind="stable")]
        indptr = np.concatenate([[0], np.cumsum(np.bincount(rows[keep], minlength=n_params))])
        triplets = (plan.k_triplets if which == "k" else plan.m_triplets)[keep]
        # the index type scipy would choose (it scans int64 indices to downcast them)
        small = max(n_triplets, len(keep)) < np.iinfo(np.int32).max
        index_type = np.int32 if small else np.int64
        known = plan.sparsity[which] = (nonzero, keep, triplets.astype(index_type),
                                        indptr.astype(index_type))
    _, keep, triplets, indptr = known
    # copies: a matrix may sort its indices in place, and the plan's must stay as they are
    return csr_matrix((data[keep], triplets.copy(), indptr.copy()),
                      shape=(n_params, n_triplets))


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
    from scipy.sparse import csr_matrix

    return csr_matrix((data[keep], triplet[keep], indptr), shape=(n_params, len(values)))


def parameter_derivatives(system: System,
                          chosen: Sequence[Parameter] | None = None) -> ParameterDerivatives:
    """dK/dp and dM/dp of an assembled model for the chosen parameters (default all).

    Parameters
    ----------
    system
        The assembled model; its ``model`` gives the parameter values.
    chosen
        Parameters from :func:`torvib.parameters` (full paths).

    Returns
    -------
    ParameterDerivatives
        Exact derivatives of every triplet value (theory.md 2-4 differentiated in closed
        form); element blocks that a parameter does not touch are left out.
    """
    model = system.model
    chosen = tuple(parameters(model) if chosen is None else chosen)
    if model.gear_blanks or any(p.path.startswith(GROUPS + ".") for p in chosen):
        return _general(system, chosen)
    return _planned(system, chosen)


def _planned(system: System, chosen: tuple[Parameter, ...]) -> ParameterDerivatives:
    """:func:`parameter_derivatives` by the plan cached per layout and parameter set."""
    model, layout = system.model, system.layout
    plan = _plan(system, chosen)
    values = np.array([p.value for p in chosen], dtype=float)
    g_k, g_m = np.zeros(len(plan.pair_param)), np.zeros(len(plan.pair_param))
    g_k[plan.k_inverse] = 1.0 / values[plan.pair_param[plan.k_inverse]]
    g_m[plan.m_inverse] = 1.0 / values[plan.pair_param[plan.m_inverse]]
    if plan.sections:
        pairs, g_k[pairs], g_m[pairs] = _section_log_derivatives(model, plan.sections)
    # a mesh entry (a, b) is s_ab c r_a r_b: d ln = d ln c + d ln r_a + d ln r_b (theory.md 4)
    d_c, d_r = _mesh_log_derivatives_of(model, plan.mesh_fields, values)
    e = plan.mesh_of_entry
    mesh = system.k_values[plan.k_triplets[len(plan.k_triplets) - len(e):]] * (
        (d_c[e] + d_r[e, plan.mesh_wheel_row]) + d_r[e, plan.mesh_wheel_col])
    n_pairs_k = len(plan.k_triplets) - len(e)
    k_data = np.concatenate([system.k_values[plan.k_triplets[:n_pairs_k]]
                             * np.repeat(g_k, plan.k_counts), mesh])
    m_data = system.m_values[plan.m_triplets] * np.repeat(g_m, plan.m_counts)
    n = len(chosen)
    k, m = layout.k, layout.m
    return ParameterDerivatives(
        parameters=chosen,
        stiffness=_sparse(plan, "k", k_data, plan.k_rows, n, len(system.k_values)),
        mass=_sparse(plan, "m", m_data, plan.m_rows, n, len(system.m_values)),
        stiffness_rows=k.rows, stiffness_cols=k.cols, mass_rows=m.rows, mass_cols=m.cols,
        n_dof=system.n_dof)


def _general(system: System, chosen: tuple[Parameter, ...]) -> ParameterDerivatives:
    """:func:`parameter_derivatives` parameter by parameter, for parameter groups and gear
    blanks (``inertia: auto``), whose derivatives reach elements the plan does not know."""
    model, layout = system.model, system.layout
    index = {name: e for e, name in enumerate(layout.names)}
    param, element, g_k, g_m = [], [], [], []
    mesh: tuple[list[int], list[int], list[float]] = ([], [], [])
    meshes: dict = {}  # name -> _mesh_triplets, shared by the mesh's parameters
    for j, chosen_parameter in enumerate(chosen):
        # a parameter group scales its members alike: d/dv = sum_i (p_i / v) d/dp_i
        for parameter, weight in group_members(model, chosen_parameter):
            if parameter.path.startswith("gear_meshes."):
                name = parameter.path.split(".")[1]
                if name not in meshes:
                    meshes[name] = _mesh_triplets(system, index, name)
                mesh[0].extend([j] * len(meshes[name][0]))
                mesh[1].extend(meshes[name][0])
                mesh[2].extend(weight * np.asarray(_mesh_entries(model, parameter,
                                                                 meshes[name])))
                for disk, g in log_derivatives(model, parameter.path, parameter.value):
                    param.append(j)  # a gear blank's inertia moves with the geometry
                    element.append(index[disk])
                    g_k.append(0.0)
                    g_m.append(weight * g)
                continue
            terms = list(_terms(model, parameter))
            if model.gear_blanks and parameter.path.startswith("materials."):
                terms += [(disk, 0.0, g) for disk, g in
                          log_derivatives(model, parameter.path, parameter.value)]
            for name, d_k, d_m in terms:
                param.append(j)
                element.append(index[name])
                g_k.append(weight * d_k)
                g_m.append(weight * d_m)
    n = len(chosen)
    k, m = layout.k, layout.m
    return ParameterDerivatives(
        parameters=chosen,
        stiffness=_expand(param, element, g_k, k.span, system.k_values, mesh, n),
        mass=_expand(param, element, g_m, m.span, system.m_values, ([], [], []), n),
        stiffness_rows=k.rows, stiffness_cols=k.cols, mass_rows=m.rows, mass_cols=m.cols,
        n_dof=system.n_dof)
