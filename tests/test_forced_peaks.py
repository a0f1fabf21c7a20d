"""The refined maxima of a sweep: every local maximum of every element's amplitude is searched
(dynamics.md section 3), against a sampling of 20,001 speeds.

The random damped chains come from a seeded generator (numpy's default_rng with a fixed seed
per case): the same models on every run and machine. The reference is the element amplitudes
evaluated at 20,001 evenly spaced speeds (the engine's own evaluation at given speeds, no
refinement); the refined maximum is itself such a value at some speed, so it can only fall
below the sampled maximum if a peak was missed, and it must be the amplitude at the speed
reported. Tolerances: 1e-9 relative for the lower bound (the search stops within 2e-9 of the
speed of a peak, which costs a relative (2e-9)^2 / (2 zeta^2) of a smooth peak of damping
ratio zeta and 2e-9 times the relative slope of a kink at a table's breakpoint: nothing at
this precision; the bound holds the round-off of two evaluations of one amplitude); 1e-12
for the value at the reported speed (one evaluation against another of the same speed, in
another batch).
"""

import numpy as np
import pytest

import torvib
from torvib.forced._engine import Engine

SAMPLES = 20_001


def random_chain(seed: int) -> tuple[torvib.Model, tuple[float, float, int]]:
    """A damped chain of 3 to 7 disks on springs (tied to the frame or free) with 1 to 3
    torque loads at orders of the driver's speed, a coarse sweep of 3 to 9 speeds over a
    range that crosses its lowest modes."""
    rng = np.random.default_rng(seed)
    n = int(rng.integers(3, 8))
    disks = {f"d{i}": float(rng.uniform(0.5, 50.0)) for i in range(n)}
    lines = [f"name: chain {seed}", "disks:"]
    lines += [f"  {name}: {{inertia: {j!r} kg*m^2}}" for name, j in disks.items()]
    lines.append("springs:")
    for i in range(n - 1):
        loss = f", loss_factor: {rng.uniform(0, 0.2):.4f}" if rng.random() < 0.5 else ""
        k = 10 ** rng.uniform(4.5, 6.5)
        lines.append(f"  k{i}: {{between: [d{i}, d{i + 1}], stiffness: {k!r} N*m/rad{loss}}}")
    if rng.random() < 0.7:
        lines.append(f"  base: {{between: [d{n - 1}, ground], stiffness: "
                     f"{10 ** rng.uniform(4.5, 6.5)!r} N*m/rad}}")
    if rng.random() < 0.5:
        a, b = sorted(rng.choice(n, 2, replace=False))
        lines.append(f"dampers: {{c: {{between: [d{a}, d{b}], coefficient: "
                     f"{rng.uniform(1, 200):.3f} N*m*s/rad}}}}")
    lines.append(f"damping: {{modal: {rng.uniform(0.005, 0.3):.4f}}}")
    system = torvib.assemble(torvib.loads("\n".join(lines)))
    f_n = torvib.modal(system).frequencies_hz
    f_n = f_n[f_n > 0]
    orders = rng.choice([1.0, 2.0, 3.0, 4.5, 6.0], int(rng.integers(1, 4)), replace=False)
    low = float(60 * f_n[0] / orders.max() * rng.uniform(0.2, 0.9))
    high = float(60 * f_n[min(2, len(f_n) - 1)] / orders.min() * rng.uniform(1.1, 2.0))
    lines.append(f"operation: {{driver: d0, speed: {{min: {low!r} rpm, max: {high!r} rpm}}}}")
    lines.append("loads:")
    for index, order in enumerate(orders.tolist()):
        at = f"d{int(rng.integers(0, n))}"
        kind = rng.integers(0, 3)
        if kind == 0:
            torque = f"{rng.uniform(10, 1000):.2f} N*m"
        elif kind == 1:
            torque = (f"{{value: {rng.uniform(10, 1000):.2f} N*m, at_speed: {high!r} rpm, "
                      f"exponent: 2}}")
        else:
            values = ", ".join(f"{v:.2f} N*m" for v in rng.uniform(0, 1000, 3))
            torque = f"{{speeds: [0 rpm, {0.5 * high!r} rpm, {high!r} rpm], values: [{values}]}}"
        phase = rng.uniform(0, 360)
        lines.append(f"  t{index}: {{at: {at}, order: {order}, torque: {torque}, "
                     f"phase: {phase:.1f} deg}}")
    return torvib.loads("\n".join(lines)), (low, high, int(rng.integers(3, 10)))


def _sampled(model, low, high):
    """Every element's maximum amplitude over SAMPLES evenly spaced speeds (no refinement)."""
    engine = Engine(torvib.assemble(model))
    speeds = np.linspace(low, high, SAMPLES)
    amplitude, _ = engine.combine(engine.torques(speeds))
    per_element = engine.per_element(amplitude)
    return per_element.max(axis=1), speeds[per_element.argmax(axis=1)]


@pytest.mark.parametrize("seed", range(24))
def test_refined_maxima_of_random_damped_chains_against_dense_sampling(seed):
    model, (low, high, count) = random_chain(seed)
    result = torvib.response(model, speeds_rpm=(low, high, count))
    assert result.refined
    sampled, where = _sampled(model, low, high)
    engine = Engine(torvib.assemble(model))
    at = engine.amplitudes(np.array([e.speed_at_max_rpm for e in result.elements]))
    for e, element in enumerate(result.elements):
        value = element.max_torque_amplitude
        assert value >= sampled[e] * (1 - 1e-9), (element.name, where[e],
                                                  element.speed_at_max_rpm)
        assert value == pytest.approx(at[e, e], rel=1e-12, abs=0), element.name
        assert low <= element.speed_at_max_rpm <= high


def test_a_torque_table_hump_between_the_grid_speeds_is_found_at_its_breakpoint():
    # A fixed-frequency torque (no crossing) whose table is zero but for a hump of 1 kN*m at
    # 500 rpm: the grid's speeds (100, 733, 1367, 2000 rpm) all see 0. The maximum is the
    # breakpoint's, of the closed form for one inertia on a spring with modal damping zeta:
    # |k x| = T / sqrt((1 - r^2)^2 + (2 zeta r)^2), r = f / f_n (dynamics.md section 2)
    j, k, zeta, f = 2.0, 8.0e5, 0.02, 50.0
    model = torvib.loads(f"""
name: hump
damping: {{modal: {zeta}}}
disks: {{j: {{inertia: {j} kg*m^2}}}}
springs: {{k: {{between: [j, ground], stiffness: {k} N*m/rad}}}}
operation: {{driver: j, speed: {{min: 100 rpm, max: 2000 rpm}}}}
loads:
  t:
    at: j
    frequency: {f} Hz
    torque: {{speeds: [0 rpm, 400 rpm, 500 rpm, 600 rpm], values: [0 N*m, 0 N*m, 1 kN*m, 0 N*m]}}
""")
    r = (2 * np.pi * f) / np.sqrt(k / j)
    expected = 1e3 / np.sqrt((1 - r**2) ** 2 + (2 * zeta * r) ** 2)
    result = torvib.response(model, speeds_rpm=(100, 2000, 4))
    spring = result.element("k")
    assert np.all(spring.torque_amplitude == 0)
    assert spring.max_torque_amplitude == pytest.approx(expected, rel=1e-9)
    assert spring.speed_at_max_rpm == pytest.approx(500.0, rel=1e-12)
