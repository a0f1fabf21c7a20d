"""Every event shape of a transient run against its closed form, and the output samples of a
run whose events start a rounding error away from a sample (issue 20: any ramp crashed)."""

import math

import numpy as np
import pytest
from numpy.testing import assert_allclose

import torvib
from torvib.transients._integrator import Solver, equations, integrate, output_samples
from torvib.transients._sources import Sources, StepSource

J1, J2, K, T0 = 2.0, 3.0, 1.0e5, 100.0
OMEGA = math.sqrt(K * (J1 + J2) / (J1 * J2))
SHARE = T0 * J2 / (J1 + J2)  # the static shaft torque of T0 on J1: T0 J2 / (J1 + J2)
START = 0.013  # 13 x 1 ms is 0.013000000000000001: a sample a rounding error past the start
RISE = 0.007
LINE, TAU, AMPLITUDES = 60.0, 0.04, (1.5, -0.5)


def _ramp_part(x):
    """The response (x - sin(omega x) / omega) H(x) of the pair to a unit-slope ramp."""
    x = np.maximum(x, 0.0)
    return x - np.sin(OMEGA * x) / OMEGA


def _decaying_sine(x, lam):
    """Im of x(t) with x'' + omega^2 x = e^(lam t), x(0) = x'(0) = 0, from t = 0 on:
    [e^(lam t) - cos(omega t) - (lam / omega) sin(omega t)] / (lam^2 + omega^2)."""
    x = np.maximum(x, 0.0)
    out = (np.exp(lam * x) - np.cos(OMEGA * x) - lam / OMEGA * np.sin(OMEGA * x)) \
        / (lam * lam + OMEGA * OMEGA)
    return np.imag(out)


# Each shape: its transient keys, and the exact shaft torque of the undamped pair from rest.
# S'' + omega^2 S = (k / J1) T(t) (the relative twist times k), so that a torque T on J1
# gives S = T J2 / (J1 + J2) in the static limit; a step: 1 - cos, a ramp: the difference of
# two ramp responses, a short circuit: a sum of decaying sines (Duhamel's integral in closed
# form), a trip: the motor's step minus a step at the trip.
SHAPES = {
    "step": (f"  events:\n    e: {{at: a, start: {START} s, torque: {T0} N*m}}",
             lambda t: SHARE * (1 - np.cos(OMEGA * np.maximum(t - START, 0.0)))),
    "ramp": (f"  events:\n    e: {{at: a, start: {START} s, torque: {T0} N*m, "
             f"rise: {RISE * 1e3:g} ms}}",
             lambda t: SHARE * (_ramp_part(t - START) - _ramp_part(t - START - RISE)) / RISE),
    "short circuit": (
        f"  events:\n    e: {{at: a, start: {START} s, kind: short_circuit, "
        f"line_frequency: {LINE} Hz, amplitudes: {list(AMPLITUDES)}, "
        f"time_constant: {TAU * 1e3:g} ms, base: {T0} N*m}}",
        lambda t: K / J1 * T0 * sum(
            a * _decaying_sine(t - START, complex(-1 / TAU, h * 2 * np.pi * LINE))
            for h, a in enumerate(AMPLITUDES, start=1))),
    "trip": (f"  motor: {{kind: table, time: [0 s, 1 s], torque: [{T0} N*m, {T0} N*m]}}\n"
             f"  events:\n    off: {{kind: trip, start: {START} s}}",
             lambda t: SHARE * ((1 - np.cos(OMEGA * t))
                                - (1 - np.cos(OMEGA * np.maximum(t - START, 0.0))))),
}


def _pair(keys: str) -> torvib.Model:
    return torvib.loads(f"""
name: pair
disks:
  a: {{inertia: {J1}}}
  b: {{inertia: {J2}}}
springs:
  s: {{between: [a, b], stiffness: {K}}}
operation: {{driver: a, speed: 300 rpm}}
transient:
  duration: 0.1 s
  output_step: 1 ms
{keys}
""")


@pytest.mark.parametrize("shape", list(SHAPES))
def test_each_event_shape_against_its_closed_form(shape):
    keys, exact = SHAPES[shape]
    run = torvib.transient(_pair(keys))
    # one sample per output step, at its own time (a run crashed in the peak refinement, or
    # kept a sample twice, where an event started a rounding error away from a sample)
    assert_allclose(run.times, output_samples(0.1, 1e-3), rtol=0, atol=0)
    torque = run.torque("s")
    scale = np.max(np.abs(exact(np.linspace(0, 0.1, 200_001))))
    # the default rtol 1e-5 holds the history to some 1e-4 of its peak (the step test of
    # test_transient.py); the peaks are refined between samples to the same order
    assert_allclose(torque, exact(run.times), atol=2e-4 * scale)
    fine = np.linspace(0, 0.1, 2_000_001)  # the exact extremes to (5e-8 omega)^2 / 8
    peak = run.element("s")
    assert peak.max_torque == pytest.approx(np.max(exact(fine)), abs=2e-4 * scale)
    assert peak.min_torque == pytest.approx(np.min(exact(fine)), abs=2e-4 * scale)


def test_samples_beside_a_breakpoint_get_one_state_each():
    # Integrated in pieces between breakpoints, a sample a rounding error before or after
    # one was kept twice (the piece's end and the sample), so that a window of 41 points
    # gave 42 states: the broadcast error of any ramp. Here samples lie one ulp before and
    # after the ramp's end, one before the step, and one on the ramp's start exactly.
    ramp = StepSource(0, 0.013, 1.0, 0.001)
    sources = Sources(dofs=np.array([0]), reference_rpm=np.array([300.0]),
                      steps=(ramp, StepSource(0, 0.02, 1.0, 0.0)))
    end = ramp.start + ramp.rise  # 0.013999999999999999
    grid = np.concatenate([np.linspace(0.0, 0.013, 14),
                           [np.nextafter(end, 0.0), np.nextafter(end, 1.0),
                            np.nextafter(0.02, 0.0), 0.025, 0.03]])
    assert np.all(np.diff(grid) > 0) and 0.013 in grid
    values = np.array([0.0, 1.0])  # one rigid-body mode and one of 1 rad/s
    phi = np.array([[0.5, 0.5]])
    eq = equations(sources, phi, np.zeros((2, 2)), values)
    solver = Solver(method="DOP853", rtol=1e-10, atol=np.full(6, 1e-12))
    times, states, stop = integrate(eq, solver, 0.0, 0.03, np.zeros(6), grid)
    assert stop is None
    assert_allclose(times, grid, rtol=0, atol=0)
    assert states.shape == (len(grid), 6)
    # the rigid-body mode: q'' = 0.5 T(t), T the ramp from 0.013 to 0.014 s and the step at
    # 0.02 s, so at 0.03 s q' = 0.5 x the area under T: 0.5 (0.0005 + 0.016 + 0.01)
    assert states[-1, 2] == pytest.approx(0.5 * (0.0005 + 0.016 + 0.01), rel=1e-9)


def test_the_last_sample_is_the_end_of_the_run():
    # 0.7 s in steps of 0.1 s: 7 x 0.1 is 0.7000000000000001; the last sample is 0.7, the
    # time the run is integrated to (a sample past it would lie outside the run)
    times = output_samples(0.7, 0.1)
    assert len(times) == 8 and times[-1] == 0.7
    assert_allclose(output_samples(0.0105, 1e-3)[-2:], [0.01, 0.0105], rtol=0, atol=1e-18)
