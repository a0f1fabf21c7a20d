"""dK/dp and dM/dp by a plan cached per layout and parameter list (the common, fast path).

What the derivative matrices of one layout and parameter list share is worked out once: the
triplets each parameter touches and which closed form (:mod:`._elements`) gives their
derivatives. A call then only reads the values (of the system and the parameters), evaluates
the closed forms for all parameters at once and fills the plan's sparse pattern, reused while
the same entries are nonzero.
"""

from __future__ import annotations

from collections import OrderedDict
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..fe._assembly import System
from ..model._parameters import Parameter
from ._elements import (
    element_terms,
    mesh_fields,
    mesh_log_derivatives,
    parameter_site,
    section_log_derivatives,
)
from ._triplets import by_parameter, element_index, mesh_triplets, pair_triplets

_PLANS: OrderedDict = OrderedDict()
_PLANS_SIZE = 16

_K_INVERSE, _M_INVERSE, _SECTION = 0, 1, 2
"""How a (parameter, element) pair's d ln k_e/dp and d ln m_e/dp follow from the values:
(1/p, 0) for a shear modulus or a spring, (0, 1/p) for a density or a disk, and
:func:`section_log_derivatives` of the section's values for a section's length or
diameters."""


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
    mesh_fields: dict  # the formula of each mesh parameter (:func:`mesh_fields`)
    mesh_of_entry: np.ndarray  # index into the mesh parameters of each mesh entry
    mesh_wheel_row: np.ndarray  # 1 where the entry's row is the wheel, else 0
    mesh_wheel_col: np.ndarray
    sparsity: dict  # "k"/"m" -> (nonzero mask, order of the kept entries, indptr)


@dataclass
class _Draft:
    """A plan's entries as they are gathered, parameter by parameter."""

    pair_param: list[int] = field(default_factory=list)
    element: list[int] = field(default_factory=list)
    code: list[int] = field(default_factory=list)
    sections: list[tuple[int, str, int, str]] = field(default_factory=list)
    meshes: list[tuple[int, str, str]] = field(default_factory=list)  # (parameter, mesh, field)
    mesh_entry: list[int] = field(default_factory=list)
    mesh_triplet: list[int] = field(default_factory=list)
    wheel_row: list[bool] = field(default_factory=list)
    wheel_col: list[bool] = field(default_factory=list)


def _plan(system: System, chosen: tuple[Parameter, ...]) -> _Plan:
    """The (cached) plan of :func:`planned_derivatives`.

    Keyed on the layout object (the topology: element names, triplet spans, mesh nodes,
    which shafts are of which material) and the parameter paths, which is all the plan
    holds; every value is read from the system and the parameters on each call.
    """
    key = (system.layout, tuple(p.path for p in chosen))
    hit = _PLANS.get(key)
    if hit is not None:
        _PLANS.move_to_end(key)
        return hit
    plan = _PLANS[key] = _build(system, _draft(system, chosen))
    if len(_PLANS) > _PLANS_SIZE:
        _PLANS.popitem(last=False)
    return plan


def _draft(system: System, chosen: tuple[Parameter, ...]) -> _Draft:
    """The pairs and mesh entries of every parameter: which triplets, which closed form."""
    index = element_index(system)
    draft = _Draft()
    mesh_layout: dict = {}  # name -> mesh_triplets, shared by the mesh's parameters
    for j, parameter in enumerate(chosen):
        site = parameter_site(parameter.path)
        if site.group == "gear_meshes":
            if site.name not in mesh_layout:
                mesh_layout[site.name] = mesh_triplets(system, index, site.name)
            span, rows, cols, _ = mesh_layout[site.name]
            draft.mesh_entry.extend([len(draft.meshes)] * len(span))
            draft.mesh_triplet.extend(span)
            draft.wheel_row.extend(rows)
            draft.wheel_col.extend(cols)
            draft.meshes.append((j, site.name, site.field))
            continue
        if site.group == "shafts":
            assert site.section is not None  # a shaft parameter is a section's
            kind = _SECTION
            draft.sections.append((len(draft.pair_param), site.name, site.section, site.field))
        elif site.group == "materials":
            kind = _K_INVERSE if site.field == "shear_modulus" else _M_INVERSE
        else:
            kind = _M_INVERSE if site.group == "disks" else _K_INVERSE
        for name, _, _ in element_terms(system.model, parameter):
            draft.pair_param.append(j)
            draft.element.append(index[name])
            draft.code.append(kind)
    return draft


def _build(system: System, draft: _Draft) -> _Plan:
    """The plan's index arrays from its draft."""
    layout = system.layout
    pair_param = np.asarray(draft.pair_param, dtype=np.intp)
    code = np.asarray(draft.code, dtype=np.intp)

    def expand(span: Any, extra_triplets: list[int], extra_rows: list[int]):
        n, triplet = pair_triplets(span, draft.element)
        return (n, np.concatenate([triplet, np.asarray(extra_triplets, dtype=np.intp)]),
                np.concatenate([np.repeat(pair_param, n),
                                np.asarray(extra_rows, dtype=np.intp)]))

    k_counts, k_triplets, k_rows = expand(
        layout.k.span, draft.mesh_triplet, [draft.meshes[q][0] for q in draft.mesh_entry])
    m_counts, m_triplets, m_rows = expand(layout.m.span, [], [])
    return _Plan(pair_param, np.flatnonzero(code == _K_INVERSE),
                 np.flatnonzero(code == _M_INVERSE), tuple(draft.sections), k_counts,
                 m_counts, k_triplets, m_triplets, k_rows, m_rows,
                 mesh_fields(tuple(draft.meshes)),
                 np.asarray(draft.mesh_entry, dtype=np.intp),
                 np.asarray(draft.wheel_row, dtype=np.intp),
                 np.asarray(draft.wheel_col, dtype=np.intp), {})


def _section_log_derivatives(system: System, sections: tuple):
    """(pairs, d ln k_e/dp, d ln m_e/dp) of the section parameters of a plan."""
    shafts = system.model.shafts
    g_k, g_m = [], []
    for _, shaft, index, name in sections:
        k, m = section_log_derivatives(shafts[shaft].sections[index], name)
        g_k.append(k)
        g_m.append(m)
    return np.array([s[0] for s in sections], dtype=np.intp), g_k, g_m


def _sparse(plan: _Plan, which: str, data: np.ndarray, rows: np.ndarray, n_params: int,
            n_triplets: int):
    """CSR ``P x N`` from entries (row, triplet, derivative), zeros left out."""
    from scipy.sparse import csr_matrix

    nonzero = data != 0.0
    known = plan.sparsity.get(which)
    if known is None or not np.array_equal(known[0], nonzero):
        keep, indptr = by_parameter(nonzero, rows, n_params)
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


def planned_derivatives(system: System, chosen: tuple[Parameter, ...]) -> tuple[Any, Any]:
    """(dK/dp, dM/dp) as ``P x N_K`` and ``P x N_M`` CSR matrices, by the cached plan.

    For models without parameter groups and gear blanks (:func:`parameter_derivatives`).
    """
    plan = _plan(system, chosen)
    values = np.array([p.value for p in chosen], dtype=float)
    g_k, g_m = np.zeros(len(plan.pair_param)), np.zeros(len(plan.pair_param))
    g_k[plan.k_inverse] = 1.0 / values[plan.pair_param[plan.k_inverse]]
    g_m[plan.m_inverse] = 1.0 / values[plan.pair_param[plan.m_inverse]]
    if plan.sections:
        pairs, g_k[pairs], g_m[pairs] = _section_log_derivatives(system, plan.sections)
    # a mesh entry (a, b) is s_ab c r_a r_b: d ln = d ln c + d ln r_a + d ln r_b
    # (theory.md section 4)
    d_c, d_r = mesh_log_derivatives(system.model, plan.mesh_fields, values)
    e = plan.mesh_of_entry
    n_pairs_k = len(plan.k_triplets) - len(e)
    mesh = system.k_values[plan.k_triplets[n_pairs_k:]] * (
        (d_c[e] + d_r[e, plan.mesh_wheel_row]) + d_r[e, plan.mesh_wheel_col])
    k_data = np.concatenate([system.k_values[plan.k_triplets[:n_pairs_k]]
                             * np.repeat(g_k, plan.k_counts), mesh])
    m_data = system.m_values[plan.m_triplets] * np.repeat(g_m, plan.m_counts)
    n = len(chosen)
    return (_sparse(plan, "k", k_data, plan.k_rows, n, len(system.k_values)),
            _sparse(plan, "m", m_data, plan.m_rows, n, len(system.m_values)))
