"""Gears from geometry: inertia: auto (issue 12, item 11)."""

from __future__ import annotations

import math

import pytest
from numpy.testing import assert_allclose

import torvib
from torvib.model._parameters import with_values

from .conftest import MILL

AUTO = MILL.read_text().replace(
    "    pinion: {at: input.pinion, teeth: 27}\n    wheel: {at: intermediate.wheel, teeth: 83}",
    "    pinion: {at: input.pinion, teeth: 27, inertia: auto}\n"
    "    wheel: {at: intermediate.wheel, teeth: 83, inertia: auto, rim: 0.4}")


@pytest.fixture(scope="module")
def model():
    return torvib.loads(AUTO)


def test_blank_inertia_is_pi_rho_b_r4_over_2(model):
    # J = rim pi rho b r^4 / 2, r = m_n z / (2 cos beta): stage 1, m_n 10 mm, beta 10 deg,
    # b 190 mm, steel 7850 kg/m^3
    r_p = 0.010 * 27 / (2 * math.cos(math.radians(10)))
    r_w = 0.010 * 83 / (2 * math.cos(math.radians(10)))
    assert model.disks["stage_1_pinion"].inertia == pytest.approx(
        math.pi * 7850 * 0.190 * r_p**4 / 2, rel=1e-12)
    assert model.disks["stage_1_wheel"].inertia == pytest.approx(
        0.4 * math.pi * 7850 * 0.190 * r_w**4 / 2, rel=1e-12)
    assert model.disks["stage_1_pinion"].at == ("input.pinion",)
    # the blank follows the geometry: twice the face width, twice the inertia
    wider = with_values(model, {"gear_meshes.stage_1.face_width": 0.380})
    assert wider.disks["stage_1_wheel"].inertia == pytest.approx(
        2 * model.disks["stage_1_wheel"].inertia, rel=1e-12)
    assert "disks.stage_1_pinion.inertia" not in [p.path for p in torvib.parameters(model)]


def test_sensitivity_includes_the_blank_inertia(model):
    # analytic (with d ln J / dp = 4/m_n, 1/b, 4 tan beta, 1/rho) against central
    # differences of the whole model, blanks recomputed at every step
    modes = torvib.modal(torvib.assemble(model))
    names = ["gear_meshes.stage_1.normal_module", "gear_meshes.stage_1.face_width",
             "gear_meshes.stage_1.helix_angle", "materials.steel.density"]
    analytic = torvib.sensitivity(modes, parameters=names)
    central = torvib.sensitivity(modes, parameters=names, method="central")
    simple = ~analytic.clustered  # the twin output shafts' repeated modes aside
    assert simple.sum() > 20
    assert_allclose(central.relative[simple], analytic.relative[simple], rtol=1e-4, atol=1e-5)
    fixed = torvib.sensitivity(torvib.modal(torvib.assemble(torvib.load(MILL))),
                               parameters=names[:1])
    # the blanks' inertia grows as m_n^4: mode 13 of the fixed-disk model is no longer the
    # same number, but some mode's sensitivity to the module must change
    assert not math.isclose(analytic.relative[:, 0].sum(), fixed.relative[:, 0].sum())


def test_bad_blanks():
    with pytest.raises(torvib.ModelError, match="a gear's inertia is 'auto'"):
        torvib.loads(AUTO.replace("inertia: auto}", "inertia: 5}", 1))
    with pytest.raises(torvib.ModelError, match="rim factor"):
        torvib.loads(AUTO.replace("rim: 0.4", "rim: 1.5"))
