"""Separation-margin check: margins, band edges, speed ranges, parameter ranges, examples."""

from __future__ import annotations

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

import torvib
from torvib.analysis._bands import frequency_bands
from torvib.analysis._campbell import crossings
from torvib.analysis._margins import passes, separation_margin
from torvib.analysis._resonance import check
from torvib.model._load import from_data
from torvib.model._parameters import with_values

from .conftest import EXAMPLES, MILL

CONVEYOR = EXAMPLES / "variable-speed-conveyor.yaml"


def two_inertia_hz(k: float, j1: float, j2: float) -> float:
    """Closed form (theory.md section 7): f = sqrt(k (J1 + J2) / (J1 J2)) / (2 pi)."""
    return math.sqrt(k * (j1 + j2) / (j1 * j2)) / (2 * math.pi)


def two_inertia(*, k=1e6, j1=2.0, j2=3.0, speed="1000 rpm", **resonance):
    """A free motor-coupling-load model: one rigid-body mode and one flexible mode."""
    resonance.setdefault("running_orders", [])
    return from_data({
        "name": "two inertias",
        "disks": {"motor": {"inertia": j1}, "load": {"inertia": j2}},
        "springs": {"coupling": {"between": ["motor", "load"], "stiffness": k}},
        "operation": {"driver": "motor", "speed": speed},
        "resonance": resonance,
    })


# --- the margin and its edges -------------------------------------------------------------

def test_margin_is_signed_relative_to_the_excitation():
    # Hand computation: (f_n - f_e) / f_e.
    assert separation_margin(130.0, 130.0, 100.0, 100.0) == pytest.approx(0.30)
    assert separation_margin(80.0, 80.0, 100.0, 100.0) == pytest.approx(-0.20)
    # Against a band [90, 100]: measured from the nearer edge, 0 inside.
    assert separation_margin(120.0, 120.0, 90.0, 100.0) == pytest.approx(0.20)
    assert separation_margin(72.0, 72.0, 90.0, 100.0) == pytest.approx(-0.20)
    assert separation_margin(95.0, 95.0, 90.0, 100.0) == 0.0
    # A mode band [85, 92] overlapping the excitation band: 0.
    assert separation_margin(85.0, 92.0, 90.0, 100.0) == 0.0
    # A mode band [111, 115] above [90, 100]: from its low edge to the band's top.
    assert separation_margin(111.0, 115.0, 90.0, 100.0) == pytest.approx(0.11)


def test_exactly_ten_percent_fails_as_documented():
    # f_n = 110 and 90 Hz lie exactly on the edges of [100 (1 - 0.1), 100 (1 + 0.1)]: the
    # closed band holds its edges, so they fail. 10/100 rounds to the double nearest 0.1,
    # the same as the margin 0.1 itself: the comparison is exact.
    edges = separation_margin(np.array([110.0, 90.0]), np.array([110.0, 90.0]), 100.0, 100.0)
    assert list(edges) == [0.1, -0.1]
    assert not passes(edges, 0.1).any()
    # One step further out passes.
    outside = separation_margin(np.array([110.0 + 1e-9, 90.0 - 1e-9]),
                                np.array([110.0 + 1e-9, 90.0 - 1e-9]), 100.0, 100.0)
    assert passes(outside, 0.1).all()
    # Band edges: [50, 100] Hz band, 10 %: 110 Hz and 45 Hz are on the edges and fail.
    band = separation_margin(np.array([110.0, 45.0]), np.array([110.0, 45.0]), 50.0, 100.0)
    assert list(band) == [0.1, -0.1]
    assert not passes(band, 0.1).any()


def test_edge_judged_the_same_through_the_whole_check():
    model = two_inertia(frequencies={"line": "100 Hz"})
    modes = torvib.modal(torvib.assemble(model))
    exc = torvib.excitations(modes.system)
    f_n = two_inertia_hz(1e6, 2.0, 3.0)  # 116.2 Hz, closed form
    assert_allclose(modes.frequencies_hz[1], f_n, rtol=1e-10)
    margin = (modes.frequencies_hz[1] - 100.0) / 100.0
    # Exactly m: on the edge, fails, and is not lost to the default cut-off (1 + m) 100 Hz,
    # which the mode sits on.
    assert not check(modes, exc, margin=margin).checks[0].ok
    # A hair less margin required: passes (and the default cut-off would then leave it out).
    smaller = np.nextafter(margin, 0.0)
    assert check(modes, exc, margin=smaller, max_frequency_hz=1e3).checks[0].ok
    assert check(modes, exc, margin=smaller).left_out[-1].reason == "above the cut-off"


def test_rigid_body_modes_are_never_checked():
    result = torvib.resonance(two_inertia(frequencies={"line": "150 Hz"}))
    assert [(x.mode, x.reason) for x in result.left_out] == [(1, "rigid-body mode")]
    assert [c.mode for c in result.checks] == [2]


def test_nearest_excitation_margin_and_verdict():
    result = torvib.resonance(two_inertia(frequencies={"a": "100 Hz", "b": "150 Hz"}))
    f_n = two_inertia_hz(1e6, 2.0, 3.0)  # 145.3 Hz: 3.1 % below 150 Hz, 45 % above 100 Hz
    (c,) = result.checks
    assert c.nearest_excitation == "b"
    assert c.excitation_hz == 150.0
    assert_allclose(c.margin, (f_n - 150.0) / 150.0, rtol=1e-9)
    assert c.margin < 0 and not c.ok
    assert_allclose(result.margins[0], [(f_n - 100) / 100, (f_n - 150) / 150], rtol=1e-9)
    assert result.violations == (c,) and not result.ok


# --- cut-off ---------------------------------------------------------------------------

def test_default_cut_off_leaves_out_only_modes_that_pass():
    result = torvib.resonance(torvib.load(MILL))
    # (1 + m) x the highest excitation: the third stage_1 harmonic, 3 x 27 x 990 / 60.
    assert_allclose(result.max_frequency_hz, 1.1 * 3 * 27 * 990 / 60, rtol=1e-9)
    assert result.max_frequency_default
    above = [x for x in result.left_out if x.reason == "above the cut-off"]
    assert [x.mode for x in above] == list(range(14, 55))
    # Invariant: a mode above (1 + m) f_max keeps the margin from every excitation.
    f = np.array([x.frequency_hz for x in above])
    exc = result.excitations
    assert passes(separation_margin(f[:, None], f[:, None], exc.low_hz, exc.high_hz),
                  0.1).all()


def test_explicit_cut_off():
    result = torvib.resonance(torvib.load(MILL), max_frequency_hz=500.0)
    assert [c.mode for c in result.checks] == [1, 2, 3, 4, 5, 6]
    assert not result.max_frequency_default


# --- speed ranges --------------------------------------------------------------------------

def test_speed_range_sweeping_an_order_through_a_mode_is_caught():
    f_n = two_inertia_hz(1e6, 2.0, 3.0)
    crossing_rpm = 60 * f_n / 8  # an 8th order of the motor speed meets the mode here
    orders = {"blades": {"of": "motor", "order": 8}}
    # At the bottom of the range the line is at half the mode's frequency: far away.
    low = torvib.resonance(two_inertia(orders=orders), speed_rpm=0.5 * crossing_rpm)
    assert low.ok
    swept = torvib.resonance(two_inertia(orders=orders),
                             speed_range_rpm=(0.5 * crossing_rpm, 1.5 * crossing_rpm))
    (c,) = swept.checks
    assert not c.ok and c.margin == 0.0
    assert_allclose(c.excitation_hz, f_n, rtol=1e-9)  # the line passes through the mode
    (hit,) = crossings(swept)
    assert hit.in_range
    assert_allclose(hit.speed_rpm, crossing_rpm, rtol=1e-9)


def test_range_just_short_of_the_mode_keeps_the_margin_outside_it():
    f_n = two_inertia_hz(1e6, 2.0, 3.0)
    crossing_rpm = 60 * f_n / 8
    model = two_inertia(orders={"blades": {"of": "motor", "order": 8}})
    # Top of the range where the line is 20 % below the mode: passes; 5 % below: fails.
    # (The explicit cut-off keeps the passing mode in the table.)
    ok = torvib.resonance(model, speed_range_rpm=(100.0, crossing_rpm / 1.2),
                          max_frequency_hz=1000.0)
    near = torvib.resonance(model, speed_range_rpm=(100.0, crossing_rpm / 1.05))
    assert_allclose(ok.checks[0].margin, 0.2, rtol=1e-9)
    assert ok.ok and not near.ok
    assert not any(h.in_range for h in crossings(near))


# --- parameter ranges ----------------------------------------------------------------------

def test_coupling_stiffness_range_widens_the_band_to_the_exact_corners():
    k_lo, k_hi = 0.85e6, 1.3e6
    model = two_inertia(frequencies={"line": "125 Hz"},
                        ranges={"coupling.stiffness": [k_lo, k_hi]})
    result = torvib.resonance(model)
    (c,) = result.checks
    # Closed form at each corner (theory.md section 7), not a first-order extrapolation.
    low, high = two_inertia_hz(k_lo, 2, 3), two_inertia_hz(k_hi, 2, 3)
    assert_allclose([c.low_hz, c.high_hz], [low, high], rtol=1e-10)
    assert_allclose(c.frequency_hz, two_inertia_hz(1e6, 2, 3), rtol=1e-10)
    assert result.bands.n_analyses == 2
    # Nominal 145.3 Hz keeps 16 % from 125 Hz; the soft corner, 134.0 Hz, does not.
    assert torvib.resonance(model, ranges={}).ok
    assert not c.ok
    assert_allclose(c.margin, (low - 125.0) / 125.0, rtol=1e-9)


def test_bands_follow_modes_by_shape_at_every_corner():
    # Two ranges: 4 corners; each corner's frequencies checked against a separate analysis of
    # that corner model (the same solver: this checks the corners and their bookkeeping).
    model = torvib.load(MILL)
    modes = torvib.modal(torvib.assemble(model))
    ranges = {"springs.pencoflex.stiffness": (2.0e6, 3.0e6),
              "disks.motor.inertia": (380.0, 460.0)}
    bands = frequency_bands(modes, ranges)
    assert bands.n_analyses == 4
    for values, row in zip(bands.corners, bands.corner_hz, strict=True):
        corner = torvib.modal(torvib.assemble(with_values(model, values)))
        # No veering between the first modes here: order and shape pairing agree.
        assert_allclose(row[:10], corner.frequencies_hz[:10], rtol=1e-10)
    assert (bands.low_hz <= bands.nominal_hz + 1e-9).all()
    assert (bands.high_hz >= bands.nominal_hz - 1e-9).all()
    # Stiffer coupling, lighter motor: the coupling mode 2 is highest at that corner.
    assert bands.high_hz[1] == bands.corner_hz[
        bands.corners.index({"springs.pencoflex.stiffness": 3.0e6,
                             "disks.motor.inertia": 380.0}), 1]


def test_too_many_ranges_are_refused():
    model = torvib.load(MILL)
    modes = torvib.modal(torvib.assemble(model))
    names = ["disks.motor.inertia", "disks.coupling_motor_half.inertia",
             "disks.coupling_gear_half.inertia", "disks.aux_coupling.inertia",
             "disks.wheel_2.inertia", "disks.pinion_3.inertia", "disks.wheel_3a.inertia",
             "disks.wheel_3b.inertia", "disks.pinion_a.inertia"]
    ranges = {name: (1.0, 2.0) for name in names}
    with pytest.raises(torvib.ModelError, match=r"2\^9 = 512"):
        frequency_bands(modes, ranges)


# --- reuse for tuning ------------------------------------------------------------------------

def test_check_reuses_excitations_on_a_modified_model():
    model = torvib.load(MILL)
    full = torvib.resonance(model)
    system = torvib.assemble(model)
    exc = torvib.excitations(system)
    cheap = check(torvib.modal(system), exc)
    assert [(c.mode, c.margin, c.ok) for c in cheap.checks] == \
        [(c.mode, c.margin, c.ok) for c in full.checks]
    # A wider stage_1 face width stiffens the mesh: the excitations stay, the modes move.
    wider = with_values(model, {"gear_meshes.stage_1.face_width": 0.26})
    after = check(torvib.modal(torvib.assemble(wider)), exc)
    assert after.excitations is exc
    assert after.check_of(13).frequency_hz > full.check_of(13).frequency_hz
    assert after.check_of(54) is None


def test_bad_margin_argument_is_an_argument_error():
    with pytest.raises(torvib.ArgumentError, match="separation margin"):
        torvib.resonance(torvib.load(MILL), margin=1.5)
    with pytest.raises(torvib.ArgumentError, match="cut-off"):
        torvib.resonance(torvib.load(MILL), max_frequency_hz=-1.0)


def test_bad_margin_in_the_model_is_a_model_error_at_its_key_path():
    import dataclasses

    model = torvib.load(MILL)
    bad = dataclasses.replace(model, resonance=dataclasses.replace(model.resonance,
                                                                   separation_margin=1.5))
    with pytest.raises(torvib.ModelError, match="separation margin") as info:
        torvib.resonance(bad)
    assert info.value.path == "resonance.separation_margin"


# --- examples --------------------------------------------------------------------------------

def test_mill_example_violations_at_990_rpm():
    result = torvib.resonance(torvib.load(MILL))
    assert [c.mode for c in result.violations] == [2, 3, 5, 6, 12, 13]
    c13 = result.check_of(13)
    assert c13.nearest_excitation == "stage_1 mesh x3"
    # Hand computation: 3 x 27 teeth x 990 rpm / 60 = 1336.5 Hz; margin f_13 / 1336.5 - 1,
    # about +1.5 % (issue 4, the example's stage_1-mesh mode).
    assert_allclose(c13.margin, c13.frequency_hz / 1336.5 - 1, rtol=1e-9)
    assert_allclose(c13.margin, 0.0153, atol=5e-4)
    assert result.check_of(2).margin < 0  # the coupling mode lies below the girth mesh
    assert result.complete and not result.ok


def test_conveyor_example():
    model = torvib.load(CONVEYOR)
    result = torvib.resonance(model)
    assert result.excitations.speed_range_rpm == (1200.0, 1500.0)
    assert [(x.mode, x.reason) for x in result.left_out][0] == (1, "rigid-body mode")
    assert [c.mode for c in result.violations] == [4, 7]
    # Mode 7 is swept by the stage_1 mesh line, f = 19 n / 60: crossing at 60 f_7 / 19.
    c7 = result.check_of(7)
    assert c7.margin == 0.0 and c7.nearest_excitation == "stage_1 mesh x1"
    (hit,) = [h for h in crossings(result) if h.mode == 7 and h.in_range]
    assert_allclose(hit.speed_rpm, 60 * c7.frequency_hz / 19, rtol=1e-9)
    # Mode 4 keeps the margin at the nominal coupling stiffness; its band over the tyre
    # coupling's range does not.
    assert torvib.resonance(model, ranges={}).check_of(4).ok
    assert result.check_of(4).low_hz < 55.0 < result.check_of(4).frequency_hz
    labels = {line.name for line in result.excitations}
    assert {"lagging", "line x1", "line x2", "output 1x"} <= labels
