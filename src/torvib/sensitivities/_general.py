"""dK/dp and dM/dp parameter by parameter: for parameter groups and gear blanks.

A parameter group scales its members alike (d/dv = sum_i (p_i / v) d/dp_i), and a gear
blank's inertia (``inertia: auto``) follows its gear's geometry and material
(:func:`torvib.model._blanks.log_derivatives`): their derivatives reach elements that the
cached plan of :mod:`._planned` does not know, so they are gathered here one by one.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ..fe._assembly import System
from ..model._blanks import log_derivatives
from ..model._parameters import Parameter, group_members
from ..model._types import Model
from ._elements import element_terms, mesh_fields, mesh_log_derivatives, parameter_site
from ._triplets import by_parameter, element_index, mesh_triplets, pair_triplets


def _mesh_entries(model: Model, parameter: Parameter, triplets) -> list[float]:
    """Derivatives of a mesh's triplets: entry (a, b) is s_ab c r_a r_b, so its d ln is
    d ln c + d ln r_a + d ln r_b (theory.md section 4)."""
    site = parameter_site(parameter.path)
    fields = mesh_fields(((0, site.name, site.field),))
    d_c_all, d_r_all = mesh_log_derivatives(model, fields, np.array([parameter.value]))
    d_c, d_r = float(d_c_all[0]), (float(d_r_all[0, 0]), float(d_r_all[0, 1]))
    _, wheel_row, wheel_col, values = triplets
    return [v * (d_c + d_r[r] + d_r[c]) for r, c, v in zip(wheel_row, wheel_col, values,
                                                             strict=True)]


def _expand(param, element, log_derivative, span, values, extra, n_params):
    """The sparse P x N matrix value_t * g over the triplets t of each (parameter, element),
    plus ``extra`` = (parameters, triplets, derivatives) given entry by entry."""
    from scipy.sparse import csr_matrix

    n, triplet = pair_triplets(span, element)
    data = np.concatenate([values[triplet] * np.repeat(np.asarray(log_derivative, float), n),
                           np.asarray(extra[2], dtype=float)])
    rows = np.concatenate([np.repeat(np.asarray(param, dtype=np.intp), n),
                           np.asarray(extra[0], dtype=np.intp)])
    triplet = np.concatenate([triplet, np.asarray(extra[1], dtype=np.intp)])
    keep, indptr = by_parameter(data != 0.0, rows, n_params)
    return csr_matrix((data[keep], triplet[keep], indptr), shape=(n_params, len(values)))


def general_derivatives(system: System, chosen: tuple[Parameter, ...]) -> tuple[Any, Any]:
    """(dK/dp, dM/dp) as ``P x N_K`` and ``P x N_M`` CSR matrices, parameter by parameter
    (:func:`parameter_derivatives` of a model with parameter groups or gear blanks)."""
    model, layout = system.model, system.layout
    index = element_index(system)
    param: list[int] = []
    element: list[int] = []
    g_k: list[float] = []
    g_m: list[float] = []
    mesh: tuple[list[int], list[int], list[float]] = ([], [], [])
    meshes: dict = {}  # name -> mesh_triplets, shared by the mesh's parameters

    def add(j: int, name: str, d_k: float, d_m: float) -> None:
        param.append(j)
        element.append(index[name])
        g_k.append(d_k)
        g_m.append(d_m)

    for j, chosen_parameter in enumerate(chosen):
        # a parameter group scales its members alike: d/dv = sum_i (p_i / v) d/dp_i
        for parameter, weight in group_members(model, chosen_parameter):
            site = parameter_site(parameter.path)
            if site.group == "gear_meshes":
                if site.name not in meshes:
                    meshes[site.name] = mesh_triplets(system, index, site.name)
                span = meshes[site.name][0]
                mesh[0].extend([j] * len(span))
                mesh[1].extend(span)
                mesh[2].extend(weight * np.asarray(_mesh_entries(model, parameter,
                                                                 meshes[site.name])))
                # a gear blank's inertia moves with the geometry
                for disk, g in log_derivatives(model, parameter.path, parameter.value):
                    add(j, disk, 0.0, weight * g)
                continue
            terms = element_terms(model, parameter)
            if model.gear_blanks and site.group == "materials":
                terms += [(disk, 0.0, g) for disk, g in
                          log_derivatives(model, parameter.path, parameter.value)]
            for name, d_k, d_m in terms:
                add(j, name, weight * d_k, weight * d_m)
    n = len(chosen)
    return (_expand(param, element, g_k, layout.k.span, system.k_values, mesh, n),
            _expand(param, element, g_m, layout.m.span, system.m_values, ([], [], []), n))
