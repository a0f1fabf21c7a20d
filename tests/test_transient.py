"""Transient runs against closed forms, an independent integration and invariants."""

import math
from pathlib import Path

import numpy as np
import pytest
from numpy.testing import assert_allclose

import torvib
from torvib.transients import cycles, damage, turning_points
from torvib.transients._sources import RPM


def two_inertias(transient: str, *, j1=2.0, j2=3.0, k=1.0e5, extra="",
                 top="") -> torvib.Model:
    return torvib.loads(f"""
name: two inertias
{top}
disks:
  a: {{inertia: {j1}}}
  b: {{inertia: {j2}}}
springs:
  s: {{between: [a, b], stiffness: {k}{extra}}}
operation: {{driver: a, speed: 300 rpm}}
transient:
{transient}
""")


STEP_FORMS = {
    "event": "  events:\n    step: {at: a, start: 0 s, torque: 100 N*m}",
    "table motor": "  motor: {kind: table, time: [0 s, 1 s], torque: [100 N*m, 100 N*m]}",
}


@pytest.mark.parametrize("form", list(STEP_FORMS))
def test_torque_step_on_two_inertias_from_rest(form):
    # dynamics.md 5: shaft torque T0 J2/(J1+J2) (1 - cos wt), peak 2 T0 J2/(J1+J2),
    # w^2 = k (J1 + J2) / (J1 J2); undamped. The step as an event or as a motor's table.
    j1, j2, k, t0 = 2.0, 3.0, 1.0e5, 100.0
    model = two_inertias(f"""
  duration: 0.2 s
  output_step: 0.5 ms
{STEP_FORMS[form]}
""", j1=j1, j2=j2, k=k)
    run = torvib.transient(model)
    omega = math.sqrt(k * (j1 + j2) / (j1 * j2))
    exact = t0 * j2 / (j1 + j2) * (1 - np.cos(omega * run.times))
    assert_allclose(run.torque("s"), exact, atol=2e-4 * t0)
    peak = run.element("s")
    assert peak.max_torque == pytest.approx(2 * t0 * j2 / (j1 + j2), rel=1e-4)
    # the peak lies at an odd multiple of half a period
    half = math.pi / omega
    assert abs((peak.time_of_max_s / half) % 2 - 1) < 1e-3
    assert run.stopped_by == "duration" and run.final_time_s == pytest.approx(0.2)
    assert peak.reversals == 0


def _reference_start(model, duration):
    """An independent integration in physical coordinates (Radau, tight tolerances) of the
    same start-up: M phi'' + K phi = T_motor(t, phi_1, phi_1') - resisting(phi_3')."""
    from scipy.integrate import solve_ivp

    system = torvib.assemble(model)
    k, m = system.dense()
    spec = model.transient
    motor = spec.motor
    w_line = 2 * np.pi * motor.line_frequency_hz
    w_sync = w_line / motor.pole_pairs
    n = system.n_dof

    def torque(t, phi, w):
        s = 1 - w[0] / w_sync
        avg = np.interp(s, [0, 1], [motor.average_torque.torque[1],
                                    motor.average_torque.torque[0]])
        pul = np.interp(s, [0, 1], [motor.pulsating_torque.torque[1],
                                    motor.pulsating_torque.torque[0]])
        out = np.zeros(n)
        out[0] = avg + pul * np.sin(2 * (w_line * t - motor.pole_pairs * phi[0]))
        return out

    flexibility = np.linalg.solve(m, k)  # M^-1 K and M^-1 e_1, fine for 3 DOF in a test
    unit = np.linalg.solve(m, np.eye(n)[:, 0])

    def rhs(t, y):
        phi, w = y[:n], y[n:]
        return np.concatenate([w, unit * torque(t, phi, w)[0] - flexibility @ phi])

    times = np.linspace(0, duration, 12501)
    sol = solve_ivp(rhs, (0, duration), np.zeros(2 * n), method="DOP853", t_eval=times,
                    rtol=1e-10, atol=1e-12)
    phi = sol.y[:n].T
    return times, phi, k


def test_resonance_passage_against_a_fine_reference_integration():
    # A synchronous motor (5 Hz line, 1 pole pair: 300 rpm) runs up through the 4.5 Hz mode
    # of a three-inertia train whose stiff third mode (~700 Hz) is truncated by the default
    # cutoff and enters quasi-statically. Peak torques agree with a direct integration of
    # all DOFs in physical coordinates to 0.1 % (the issue's accuracy target).
    model = torvib.loads("""
name: passage
disks:
  motor: {inertia: 1.0}
  load: {inertia: 2.0}
  tip: {inertia: 0.01}
springs:
  shaft: {between: [motor, load], stiffness: 600}
  stub: {between: [load, tip], stiffness: 2.0e5}
operation: {driver: motor, speed: 300 rpm}
transient:
  duration: 2.5 s
  output_step: 1 ms
  motor:
    kind: synchronous
    line_frequency: 5 Hz
    pole_pairs: 1
    average_torque: {slip: [1, 0], torque: [25 N*m, 30 N*m]}
    pulsating_torque: {slip: [1, 0], torque: [10 N*m, 2 N*m]}
""")
    run = torvib.transient(model)
    assert run.modes_integrated == 2 < run.modes_total  # the stiff mode is quasi-static
    times, phi, _ = _reference_start(model, 2.5)
    labels = run.dof_labels
    i_m, i_l, i_t = (labels.index(x) for x in ("motor", "load", "tip"))
    reference = {"shaft": 600 * (phi[:, i_m] - phi[:, i_l]),
                 "stub": 2.0e5 * (phi[:, i_l] - phi[:, i_t])}
    for name, history in reference.items():
        peak = run.element(name)
        assert peak.max_torque == pytest.approx(history.max(), rel=1e-3)
        assert peak.min_torque == pytest.approx(history.min(), abs=1e-3 * history.max())
    # the passage: the largest torque comes after the pulsation 2 s f_line crossed the mode
    f1 = torvib.modal(torvib.assemble(model)).frequencies_hz[1]
    crossing_rpm = 300 * (1 - f1 / (2 * 5.0))
    assert run.element("shaft").speed_at_max_rpm > crossing_rpm - 5


def test_energy_balance_in_physical_terms():
    # Work in = kinetic + strain + dissipated, every term from the run's histories: node
    # speeds (kinetic, work of the step, dissipation c (w_a - w_b)^2) and the elastic part of
    # the spring torque (strain (T - c dDelta)^2 / 2k). Viscous spring damping and 3 % modal
    # damping together.
    c, k, t0 = 40.0, 1.0e5, 100.0
    model = two_inertias("""
  duration: 0.3 s
  output_step: 0.05 ms
  events:
    step: {at: a, start: 0 s, torque: 100 N*m}
""", k=k, extra=f", damping: {c}", top="damping: {modal: 3 %}")
    run = torvib.transient(model)
    w = run.node_speeds_rpm * RPM
    wa, wb = w[:, 0], w[:, 1]
    t = run.times
    work = np.trapezoid(t0 * wa, t)
    kinetic = 0.5 * (2.0 * wa[-1] ** 2 + 3.0 * wb[-1] ** 2)
    modal = run.energy["dissipated_j"] - np.trapezoid(c * (wa - wb) ** 2, t)
    assert modal > 0  # the modal damping dissipates too
    elastic = run.torque("s")[-1] - c * (wa[-1] - wb[-1])
    strain = elastic**2 / (2 * k)
    dissipated = run.energy["dissipated_j"]
    assert work == pytest.approx(kinetic + strain + dissipated, rel=1e-5)
    assert abs(run.energy["balance_error"]) < 1e-7


def test_running_start_without_event_stays_static():
    # A free train running at its synchronous speed with a quadratic load: the static state
    # (motor torque = load torque x speed ratio) is an equilibrium, so nothing moves.
    model = torvib.loads("""
name: running
disks:
  motor: {inertia: 40}
  hub: {inertia: 2}
  compressor: {inertia: 25}
springs:
  coupling: {between: [motor, hub], stiffness: 2 MN*m/rad}
  shaft: {between: [hub, compressor], stiffness: 5 MN*m/rad}
operation: {driver: motor, speed: 1800 rpm}
transient:
  start: running
  duration: 0.5 s
  motor:
    kind: synchronous
    line_frequency: 60 Hz
    pole_pairs: 2
    average_torque: {slip: [1, 0], torque: [5 kN*m, 6 kN*m]}
    synchronous_stiffness: 50 kN*m/rad
  resisting:
    load: {at: compressor, torque: {value: 3 kN*m, at_speed: 1800 rpm, exponent: 2}}
""")
    # to the integrator's error bound: 3 rtol at the default, 1e-8 at rtol 1e-10
    for rtol, bound in ((None, 3e-5), (1e-10, 1e-8)):
        run = torvib.transient(model, rtol=rtol)
        for name in ("coupling", "shaft"):
            assert_allclose(run.torque(name), 3000.0, rtol=bound)
        assert_allclose(run.node_speeds_rpm, 1800.0, rtol=bound)


ASTM = [-2, 1, -3, 5, -1, 3, -4, 4, -2]  # ASTM E1049-85, section 5.4.4 (Fig. 6)


def test_rainflow_counts_the_astm_example():
    # ASTM E1049 Table 4: range 3: 0.5, 4: 1.5, 6: 0.5, 8: 1.0, 9: 0.5 cycles.
    counted = cycles(np.array(ASTM, dtype=float), refine=False)
    by_range: dict[float, float] = {}
    for rng, _, count in counted:
        by_range[rng] = by_range.get(rng, 0.0) + count
    assert by_range == {3.0: 0.5, 4.0: 1.5, 6.0: 0.5, 8.0: 1.0, 9.0: 0.5}


def test_miner_on_a_synthetic_history_with_a_known_count():
    # 50 full cycles of amplitude 120 MPa about a mean of 150 MPa, sampled 20 times per
    # cycle: rainflow finds 50 cycles of range 240 MPa (one counted as two halves at the
    # ends); Goodman: tau_eq = 120 / (1 - 150/750) = 150 MPa; Basquin: N = 1e6 (200/150)^8;
    # Miner: D = 50 / N.
    from torvib.model import Fatigue

    t = np.arange(50 * 20 + 1) / 20.0
    stress = 150e6 + 120e6 * np.sin(2 * np.pi * t + 0.3)
    counted = cycles(stress)
    full = np.abs(counted[:, 0] - 240e6) < 1e6
    assert_allclose(counted[full, 0], 240e6, rtol=2e-3)  # the refined extrema
    assert counted[full, 2].sum() == pytest.approx(49.5, abs=0.51)
    # what is left are the two half cycles from the ends of the record to the first peaks
    assert counted[~full, 2].sum() == 1.0 and np.all(counted[~full, 0] < 240e6)
    curve = Fatigue(stress_amplitude=200e6, cycles=1e6, exponent=8, ultimate_strength=750e6)
    life = 1e6 * (200.0 / 150.0) ** 8
    # the end half cycles (amplitudes below 80 MPa) add less than 1e-4 of the damage
    assert damage(counted, curve) == pytest.approx(counted[full, 2].sum() / life, rel=2e-3)
    # the turning points of a sampled sine are refined to its true extrema
    points = turning_points(stress)
    assert_allclose(np.max(points), 270e6, rtol=2e-3)


def test_synchronous_speed_and_slip_bookkeeping():
    # n_sync = 60 f / p; the air-gap pulsation phase psi = 2 (omega_line t - p phi) turns at
    # 2 s omega_line; 'until' stops the run at its share of n_sync.
    model = torvib.loads("""
name: slip
disks:
  motor: {inertia: 0.5}
  load: {inertia: 0.5}
springs:
  shaft: {between: [motor, load], stiffness: 2.0e4}
operation: {driver: motor, speed: 1500 rpm}
transient:
  duration: 5 s
  until: {speed: 90 %}
  motor:
    kind: synchronous
    line_frequency: 50 Hz
    pole_pairs: 2
    average_torque: {slip: [1, 0], torque: [400 N*m, 300 N*m]}
    pulsating_torque: {slip: [1, 0], torque: [100 N*m, 0 N*m]}
""")
    motor = model.transient.motor
    assert motor.synchronous_rpm == 1500.0
    run = torvib.transient(model)
    assert run.stopped_by == "until"
    assert run.driver_speed_rpm[-1] == pytest.approx(0.9 * 1500.0, rel=1e-6)
    assert run.time_to_until_s == pytest.approx(run.final_time_s)
    from torvib.transients._sources import build_sources

    sources = build_sources(model.transient, model, lambda r, p: 0, driver=0,
                            ratio=np.array([1.0, 1.0]), reference_rpm=1500.0)
    omega = 0.25 * 1500 * RPM  # slip 0.75
    t = np.linspace(0, 0.2, 4001)
    torque = np.array([sources.motor_torque(x, omega * x, omega) for x in t])
    average = 300 + 100 * 0.75
    pulsating = 100 * 0.75
    assert_allclose(torque.mean(), average, rtol=2e-3)
    assert_allclose(torque.max(), average + pulsating, rtol=1e-4)
    # 2 s f_line = 75 Hz: 15 periods in 0.2 s, i.e. 15 upward crossings of the average
    up = np.count_nonzero((torque[:-1] < average) & (torque[1:] >= average))
    assert up == 15


@pytest.mark.parametrize("load, omega", [
    ("{at: b, order: 2, torque: 50 N*m}", 2 * 300 * RPM),   # follows the node's angle
    ("{at: b, frequency: 20 Hz, torque: 50 N*m, phase: 30 deg}", 2 * np.pi * 20.0),
])
def test_forced_response_loads_in_the_time_domain(load, omega):
    # A free pair coasting at 300 rpm with a harmonic torque F on J2: the relative twist
    # obeys mu x'' + c x' + k x = -J1/(J1 + J2) F cos(omega t), mu = J1 J2 / (J1 + J2), so
    # the steady spring torque amplitude is J1/(J1+J2) F / sqrt((1 - r^2)^2 + (2 zeta r)^2)
    # (modal damping zeta on the one flexible mode). Transients have decayed after 3 s.
    j1, j2, k, zeta, force = 2.0, 3.0, 1.0e4, 0.05, 50.0
    model = two_inertias("""
  start: running
  duration: 3 s
  output_step: 0.2 ms
""", j1=j1, j2=j2, k=k, top=f"damping: {{modal: {zeta}}}\nloads:\n  pulse: {load}")
    run = torvib.transient(model)
    assert run.loads == ("pulse",)
    omega_n = math.sqrt(k * (j1 + j2) / (j1 * j2))
    r = omega / omega_n
    expected = j1 / (j1 + j2) * force / math.sqrt((1 - r * r) ** 2 + (2 * zeta * r) ** 2)
    last = run.times > 3.0 - 2 * 2 * np.pi / omega  # two periods
    torque = run.torque("s")[last]
    assert (torque.max() - torque.min()) / 2 == pytest.approx(expected, rel=2e-3)
    assert abs(torque.mean()) < 1e-2 * expected
    # it keeps coasting; the harmonic torque swings the whole train by F / (omega J) rad/s
    assert_allclose(run.driver_speed_rpm, 300.0, rtol=2e-2)
    # 'loads: []' leaves the load out: nothing then moves the coasting pair
    quiet = torvib.model_from_dict({
        "name": "quiet", "disks": {"a": {"inertia": j1}, "b": {"inertia": j2}},
        "springs": {"s": {"between": ["a", "b"], "stiffness": k}},
        "operation": {"driver": "a", "speed": 300},
        "loads": {"pulse": {"at": "b", "frequency": 20.0, "torque": 50.0}},
        "transient": {"start": "running", "duration": 0.1, "loads": []}})
    assert np.max(np.abs(torvib.transient(quiet).torque("s"))) < 1e-9


def test_sparse_reduction_agrees_with_dense(monkeypatch):
    # Large models take the sparse path (lowest modes by shift-invert Lanczos, residual
    # flexibility by a sparse solve); on a model both paths can do, they agree.
    import torvib.transients._reduce as reduce_module

    model = torvib.model_from_dict({
        "name": "chain",
        "materials": {"steel": {"shear_modulus": 80e9, "density": 7850}},
        "shafts": {"s": {"material": "steel", "sections": [
            {"length": 6.0, "outer_diameter": 0.2, "elements": 120}]}},
        "disks": {"motor": {"inertia": 50.0}, "load": {"at": "s.120", "inertia": 80.0}},
        "springs": {"coupling": {"between": ["motor", "s.0"], "stiffness": 2e6}},
        "damping": {"modal": 0.02},
        "operation": {"driver": "motor", "speed": 1000},
        "transient": {"duration": 0.08, "output_step": 2e-4,
                      "events": {"step": {"at": "motor", "start": 0, "torque": 5e3}}}})
    dense = torvib.transient(model)
    monkeypatch.setattr(reduce_module, "DENSE_LIMIT", 50)
    sparse = torvib.transient(model)
    assert sparse.modes_integrated == dense.modes_integrated
    for a, b in zip(dense.elements, sparse.elements, strict=True):
        assert b.max_torque == pytest.approx(a.max_torque, rel=1e-6)
        assert b.min_torque == pytest.approx(a.min_torque, abs=1e-6 * a.peak_torque)


def test_a_trip_removes_the_motor_torque():
    # Driven by a constant table torque, tripped at 0.1 s: from then on the train coasts
    # against its quadratic load, so its angular momentum J1 w1 + J2 w2 only falls, and the
    # shaft torque settles to the inertial share J1/(J1 + J2) T_load of the load.
    model = two_inertias("""
  duration: 0.6 s
  motor: {kind: table, time: [0 s, 1 s], torque: [2 kN*m, 2 kN*m]}
  resisting:
    load: {at: b, torque: {value: 500 N*m, at_speed: 300 rpm, exponent: 2}}
  events:
    off: {kind: trip, start: 0.1 s}
""", top="damping: {modal: 10 %}")
    run = torvib.transient(model)
    after = run.times > 0.1
    momentum = run.node_speeds_rpm[after] @ np.array([2.0, 3.0])
    assert np.all(np.diff(momentum) < 0)
    n_b = run.node_speeds_rpm[-1, 1]
    load = 500 * (n_b / 300) ** 2
    # positive in the driving sense: the motor's inertia now drives the braked load
    assert run.torque("s")[-1] == pytest.approx(2.0 / 5.0 * load, rel=2e-2)


ISSUE = Path(__file__).resolve().parent / "data" / "issue-10-transient.yaml"


def test_the_issue_section_loads_as_written():
    # The transient section and the fatigue entry of the issue, verbatim (tests/data), on a
    # small train with the nodes they name.
    model = torvib.loads(ISSUE.read_text())
    spec = model.transient
    assert spec.motor.synchronous_rpm == 1800.0
    assert spec.until_speed == pytest.approx(0.98)
    assert spec.events["fault"].amplitudes == (6.0, -3.0)
    assert spec.events["step"].torque == -26.5e3
    assert spec.resisting["compressor"].torque.exponent == 2.0
    assert model.materials["steel"].fatigue.cycles == 1e6
    run = torvib.transient(model, duration=0.05)  # the first 50 ms: the fault's peak
    assert run.element("coupling").max_torque > 53.05e3


def test_a_synchronous_start_past_pull_in_warns():
    # The asynchronous-start torque holds up to pull-in; running on past n_sync (no
    # 'until') gives a result the model cannot vouch for, and the run says so.
    model = torvib.loads("""
name: past pull-in
disks:
  motor: {inertia: 0.5}
  load: {inertia: 0.5}
springs:
  shaft: {between: [motor, load], stiffness: 2.0e4}
operation: {driver: motor, speed: 1500 rpm}
transient:
  duration: 1.5 s
  motor:
    kind: synchronous
    line_frequency: 50 Hz
    pole_pairs: 2
    average_torque: {slip: [1, 0], torque: [400 N*m, 300 N*m]}
""")
    with pytest.warns(torvib.ModelWarning, match="past its synchronous speed"):
        torvib.transient(model)


def test_transient_results_and_specs_are_frozen():
    import dataclasses

    from torvib.model._frozen import FrozenDict

    model = torvib.load(Path(__file__).resolve().parents[1] / "examples" /
                        "synchronous-compressor.yaml")
    hash(model)  # the transient section and its cases hash by value
    assert isinstance(model.transient.cases, FrozenDict)
    run = torvib.transient(model, case="load_step", duration=0.05)
    for obj in (run, run.elements[0], run.checks[0], model.transient):
        with pytest.raises(dataclasses.FrozenInstanceError):
            setattr(obj, dataclasses.fields(obj)[0].name, None)
        assert obj == obj
        hash(obj)
        for f in dataclasses.fields(obj):
            value = getattr(obj, f.name)
            assert not isinstance(value, list | set)
            assert not isinstance(value, dict) or isinstance(value, FrozenDict)


def test_turning_ground_gears_equal_a_wheel_on_a_rigid_body():
    # 'ground_gears' puts the gears on the ground onto one rigid node of the given inertia:
    # the same run as a model whose wheel sits on such a disk in the first place.
    common = """
disks:
  motor: {inertia: 2.0}
  pinion: {inertia: 0.1}
springs:
  shaft: {between: [motor, pinion], stiffness: 2.0e5}
operation: {driver: motor, speed: 1000 rpm}
"""
    mesh = """
gear_meshes:
  girth:
    pinion: {at: pinion, teeth: 20}
    wheel: {WHEEL, teeth: 200}
    normal_module: 10 mm
    mesh_stiffness: 2 GN/m
"""
    run = """
transient:
  duration: 0.3 s
  GROUND
  motor: {kind: table, time: [0 s, 1 s], torque: [300 N*m, 300 N*m]}
  resisting:
    mill: {at: mill, torque: {value: 1 kN*m, at_speed: 100 rpm, exponent: 2}}
"""
    turning = torvib.loads("name: turning" + common
                           + mesh.replace("WHEEL", "ground: true")
                           + run.replace("GROUND", "ground_gears: {name: mill, inertia: 400}"))
    wheel = torvib.loads("name: wheel" + common.replace(
        "  pinion: {inertia: 0.1}", "  pinion: {inertia: 0.1}\n  mill: {inertia: 400}")
        + mesh.replace("WHEEL", "at: mill") + run.replace("  GROUND\n", ""))
    a, b = torvib.transient(turning), torvib.transient(wheel)
    assert a.dof_labels == b.dof_labels
    for x, y in zip(a.elements, b.elements, strict=True):
        assert x.name == y.name
        assert x.max_torque == pytest.approx(y.max_torque, rel=1e-9)
    assert_allclose(a.node_speeds_rpm, b.node_speeds_rpm, rtol=1e-9, atol=1e-9)
    # the modal model of the first keeps its girth gear on the frame
    assert torvib.assemble(turning).n_rigid == 0


def test_the_implicit_integrator_agrees():
    # Radau IIA (implicit) for a stiff reduced model: the same closed-form step peak.
    model = two_inertias("""
  duration: 0.05 s
  output_step: 0.2 ms
  integrator: Radau
  modes_up_to: 10 kHz
  events:
    step: {at: a, start: 0 s, torque: 100 N*m}
""")
    run = torvib.transient(model)
    assert "Radau" in run.method
    assert run.element("s").max_torque == pytest.approx(2 * 100 * 3 / 5, rel=1e-4)


def test_miner_on_a_steep_curve_without_overflow_warnings():
    # N = N_ref (tau_ref / tau_a)^m with m = 2000: a cycle at half the reference amplitude
    # lives 2^2000 N_ref (beyond any float: no damage), one at 1.5 times it 1.5^-2000 N_ref
    # (below any float: infinite damage); numpy warned of the overflow (an error here)
    from torvib.model import Fatigue

    curve = Fatigue(stress_amplitude=200e6, cycles=1e6, exponent=2000, ultimate_strength=750e6)
    below = np.array([[200e6, 0.0, 1.0]])  # range 200 MPa: amplitude 100 MPa, mean 0
    assert damage(below, curve) == 0.0
    assert damage(np.vstack([below, [[600e6, 0.0, 0.5]]]), curve) == math.inf
    # and on a usual curve, the closed form: 0.5 (150 / 200)^8 / 1e6
    usual = Fatigue(stress_amplitude=200e6, cycles=1e6, exponent=8, ultimate_strength=750e6)
    assert damage(np.array([[300e6, 0.0, 0.5]]), usual) == pytest.approx(
        0.5 * 0.75**8 / 1e6, rel=1e-12)
