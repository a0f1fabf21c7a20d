"""Layout-level caches (issue 14): a cached value depends only on its key.

Each test warms a cache with one model, changes a value (or a field that changes the
structure), and checks the cached path against an independent answer: a closed form, or the
same function with every cache emptied.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import torvib
from torvib.model._parameters import _catalogue as catalogue
from torvib.model._parameters import parameters, with_values
from torvib.sensitivities import _clusters as clusters
from torvib.sensitivities import _derivatives as derivatives
from torvib.sensitivities import _planned as planned


def _cold(function, *args, **kwargs):
    """``function`` with the sensitivity caches emptied first (the uncached path)."""
    catalogue._CATALOGUES.clear()
    planned._PLANS.clear()
    clusters._bookkeeping.cache_clear()
    return function(*args, **kwargs)


def test_catalogue_reads_fresh_values(mill_model):
    before = parameters(mill_model)
    path = "shafts.input.sections.1.outer_diameter"
    changed = with_values(mill_model, {path: 0.2})
    after = {p.path: p for p in parameters(changed)}
    assert after[path].value == 0.2  # the value given, not the cached 0.19
    assert {p.path: p.value for p in parameters(mill_model)}[path] == 0.19
    assert parameters(changed) == _cold(parameters, changed)
    assert len(after) == len(before)


def test_catalogue_follows_fields_that_come_and_go(mill_model):
    """A hollow section adds its inner diameter; a given radius adds a parameter."""
    parameters(mill_model)
    hollow = with_values(mill_model, {"shafts.input.sections.1.inner_diameter": 0.05})
    paths = [p.path for p in parameters(hollow)]
    assert "shafts.input.sections.1.inner_diameter" in paths
    assert len(paths) == len(parameters(mill_model)) + 1
    assert parameters(hollow) == _cold(parameters, hollow)


def test_catalogue_tells_signed_zero_apart(mill_model):
    """Reuse is by the bits of a value: -0.0 and 0.0 are different parameter values."""
    zero = with_values(mill_model, {"gear_meshes.girth_a.helix_angle": 0.0})
    minus = with_values(mill_model, {"gear_meshes.girth_a.helix_angle": -0.0})
    parameters(zero)
    value = {p.path: p.value for p in parameters(minus)}["gear_meshes.girth_a.helix_angle"]
    assert math.copysign(1.0, value) == -1.0


def _dense(d):
    return d.stiffness.toarray(), d.mass.toarray()


def test_derivative_plan_gives_fresh_derivatives(mill_model):
    system = torvib.assemble(mill_model)
    derivatives.parameter_derivatives(system)  # warm the plan of this layout
    path = "shafts.input.sections.1.outer_diameter"
    changed = torvib.assemble(with_values(mill_model, {path: 0.2}))
    assert changed.layout is system.layout  # the same layout: the plan is reused
    warm = derivatives.parameter_derivatives(changed)
    cold = _cold(derivatives.parameter_derivatives, changed)
    for a, b in zip(_dense(warm), _dense(cold), strict=True):
        np.testing.assert_array_equal(a, b)
    # closed form (theory.md 2): d k_e / dD = k_e 4 D^3 / (D^4 - d^4), with the new D
    j = [p.path for p in warm.parameters].index(path)
    span = slice(*changed.layout.k.span[changed.layout.names.index("input.sections.1")])
    expected = changed.k_values[span] * 4 * 0.2**3 / 0.2**4
    np.testing.assert_allclose(warm.stiffness.toarray()[j, span], expected, rtol=1e-14)


def test_derivative_sparsity_follows_the_values(mill_model):
    """At a pressure angle of 0 (refused by validation, so assembled unchecked) its
    derivative, -2 tan(alpha) c (theory.md 4), is zero and left out of the sparse matrix;
    at 20 deg the same layout's entries appear."""
    path = "gear_meshes.stage_1.pressure_angle"
    flat = torvib.assemble(with_values(mill_model, {path: 0.0}), check=False)  # 0 refused
    zero = derivatives.parameter_derivatives(flat)
    j = [p.path for p in zero.parameters].index(path)
    assert zero.stiffness[j].nnz == 0
    system = torvib.assemble(mill_model)
    assert system.layout is flat.layout
    warm = derivatives.parameter_derivatives(system)
    assert warm.stiffness[j].nnz == 4  # the 2 x 2 mesh block
    cold = _cold(derivatives.parameter_derivatives, system)
    assert (warm.stiffness != cold.stiffness).nnz == 0
    np.testing.assert_array_equal(warm.stiffness.indptr, cold.stiffness.indptr)
    span = slice(*system.layout.k.span[system.layout.names.index("stage_1")])
    np.testing.assert_allclose(warm.stiffness.toarray()[j, span],
                               -2 * math.tan(math.radians(20)) * system.k_values[span],
                               rtol=1e-14)
    # and back: the flat model drops them again
    assert derivatives.parameter_derivatives(flat).stiffness[j].nnz == 0


def test_cluster_bookkeeping_is_keyed_on_members():
    a = (np.array([3, 4]), np.array([7, 8, 9]))
    b = (np.array([1, 2]), np.array([5, 6, 10]))
    first_a, second_a = clusters.cluster_pairs(a)
    first_b, second_b = clusters.cluster_pairs(b)
    np.testing.assert_array_equal(first_a, [3, 3, 4, 7, 7, 7, 8, 8, 9])
    np.testing.assert_array_equal(second_b, [1, 2, 2, 5, 6, 10, 6, 10, 10])
    assert not np.array_equal(first_a, first_b)
    with pytest.raises(ValueError):
        first_a[0] = 0  # shared between calls: read-only


def test_sensitivity_after_a_value_change_matches_the_cold_path(mill_model):
    torvib.sensitivity(torvib.modal(torvib.assemble(mill_model)))
    changed = with_values(mill_model, {"gear_meshes.stage_1.face_width": 0.25,
                                       "disks.motor.inertia": 500.0,
                                       "materials.steel.shear_modulus": 79e9})
    modes = torvib.modal(torvib.assemble(changed))
    warm = torvib.sensitivity(modes)
    cold = _cold(torvib.sensitivity, modes)
    np.testing.assert_array_equal(warm.derivatives, cold.derivatives)
    assert warm.parameters == cold.parameters
    assert [c.numbers for c in warm.clusters] == [c.numbers for c in cold.clusters]


def test_catalogue_follows_written_units_and_groups(mill_model):
    """The units a file wrote and the parameter groups ride on the cached catalogue: a model
    with other ones gets its own, not the remembered ones."""
    import dataclasses

    path = "shafts.input.sections.1.outer_diameter"
    shown = {p.path: p.display for p in parameters(mill_model)}
    assert shown[path] == "mm"  # as examples/mill-side-drive.yaml writes it
    other = dataclasses.replace(mill_model, written_units={path: "cm"})
    assert {p.path: p.display for p in parameters(other)}[path] == "cm"
    assert {p.path: p.display for p in parameters(mill_model)}[path] == "mm"
    grouped = dataclasses.replace(mill_model, parameter_groups={"outputs": (
        "shafts.output_a.sections.1.outer_diameter",
        "shafts.output_b.sections.1.outer_diameter")})
    assert parameters(grouped)[-1].path == "parameter_groups.outputs"
    assert "parameter_groups.outputs" not in {p.path for p in parameters(mill_model)}
    assert parameters(grouped) == _cold(parameters, grouped)
