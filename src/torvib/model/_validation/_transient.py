"""Checks of the ``transient`` section (and of its cases), the materials' S-N curves and the
springs' peak torque ratings: the values a transient run reads."""

from __future__ import annotations

import math

from ...errors import ModelError
from .._nodes import Nodes
from .._reading import _limits as limits
from .._types import Fatigue, Model, SlipTable, SpeedTorque, TransientSpec
from ._values import check_positive


def check_transient_values(model: Model, nodes: Nodes) -> None:
    """The materials' ``allowable_transient_shear_stress`` and ``fatigue``, the springs'
    ``rated_torque`` and the ``transient`` section, in that order."""
    for name, material in model.materials.items():
        check_positive(material.allowable_transient_shear_stress,
                       f"materials.{name}.allowable_transient_shear_stress",
                       "allowable transient shear stress")
        if material.fatigue is not None:
            check_fatigue(material.fatigue, f"materials.{name}.fatigue")
    for name, spring in model.springs.items():
        check_positive(spring.rated_torque, f"springs.{name}.rated_torque", "rated torque")
    if model.transient is not None:
        check_transient(model.transient, model, nodes)


def check_fatigue(spec: Fatigue, path: str) -> None:
    """An S-N curve: positive values, the ultimate strength above the reference amplitude."""
    check_positive(spec.stress_amplitude, f"{path}.stress_amplitude", "stress amplitude")
    check_positive(spec.cycles, f"{path}.cycles", "cycles")
    check_positive(spec.exponent, f"{path}.exponent", "exponent")
    check_positive(spec.ultimate_strength, f"{path}.ultimate_strength", "ultimate strength")
    if spec.ultimate_strength <= spec.stress_amplitude:
        raise ModelError(f"the ultimate strength {spec.ultimate_strength / 1e6:g} MPa must be "
                         f"above the reference stress amplitude "
                         f"{spec.stress_amplitude / 1e6:g} MPa",
                         path=f"{path}.ultimate_strength")


def check_samples(duration: float, step: float, *, path: str) -> None:
    """Refuse a run whose output would hold more than :data:`limits.MAX_TRANSIENT_SAMPLES`
    samples (``duration`` and ``step`` in s): its arrays would exhaust the memory before an
    answer."""
    count = duration / step
    if not count <= limits.MAX_TRANSIENT_SAMPLES:
        raise ModelError(
            f"a run of {duration:g} s sampled every {step:g} s would keep {count:.3g} output "
            f"samples, more than torvib keeps ({limits.MAX_TRANSIENT_SAMPLES:,}): shorten the "
            f"duration or give a longer 'output_step'", path=path)


def check_transient(spec: TransientSpec, model: Model, nodes: Nodes,
                    p: str = "transient") -> None:
    """Check the transient section's values and references (and those of its cases).

    A node reference is one of ``nodes`` or the ground gears' node, where defined.
    """
    _run_settings(spec, p)
    _ground_gears(spec, model, nodes, p)
    op = model.operation
    if spec.start == "running" and (op is None or op.speed_rpm is None):
        raise ModelError("a 'running' start needs operation.speed (the steady speed)",
                         path=f"{p}.start")
    _motor(spec, model, nodes, p)
    _until(spec, model, p)
    for name, res in spec.resisting.items():
        rp = f"{p}.resisting.{name}"
        _node(spec, nodes, res.at, f"{rp}.at")
        _resisting_torque(res.torque, f"{rp}.torque")
    _events(spec, nodes, p)
    for i, name in enumerate(spec.loads or ()):
        if name not in model.loads:
            known = ", ".join(model.loads) or "none defined"
            raise ModelError(f"no load '{name}' in the 'loads' section (loads: {known})",
                             path=f"{p}.loads.{i}")
    for name, case in spec.cases.items():
        check_transient(case, model, nodes, f"transient.cases.{name}")


def _node(spec: TransientSpec, nodes: Nodes, ref: str, path: str) -> None:
    """A node of the model, or the ground gears' node of the run."""
    if spec.ground_gears is None or ref != spec.ground_gears.name:
        nodes.resolve(ref, path=path)


def _run_settings(spec: TransientSpec, p: str) -> None:
    """Duration, end speed, output step, tolerance, mode range, events and safety."""
    if not spec.duration > 0 or not math.isfinite(spec.duration):
        raise ModelError(f"duration must be positive, got {spec.duration:g} s",
                         path=f"{p}.duration")
    if spec.until_speed is not None and not 0 < spec.until_speed <= 1.5:
        raise ModelError(f"until speed must be a share in (0, 150 %] of the driver's "
                         f"synchronous (or rated) speed, got {spec.until_speed:g}",
                         path=f"{p}.until.speed")
    check_positive(spec.output_step, f"{p}.output_step", "output step")
    if spec.output_step is not None and spec.output_step > spec.duration:
        raise ModelError(f"output step {spec.output_step:g} s is longer than the duration "
                         f"{spec.duration:g} s", path=f"{p}.output_step")
    if spec.output_step is not None:
        check_samples(spec.duration, spec.output_step, path=f"{p}.duration")
    if spec.rtol is not None and not 1e-12 <= spec.rtol <= 1e-2:
        raise ModelError(f"rtol must lie in [1e-12, 1e-2], got {spec.rtol:g}", path=f"{p}.rtol")
    check_positive(spec.modes_up_to_hz, f"{p}.modes_up_to", "frequency")
    check_positive(spec.events_required, f"{p}.events_required", "number of events")
    check_positive(spec.fatigue_safety, f"{p}.fatigue_safety", "safety factor")


def _ground_gears(spec: TransientSpec, model: Model, nodes: Nodes, p: str) -> None:
    """The ground gears' body: a positive inertia, gears on the ground to turn, a new name."""
    if spec.ground_gears is None:
        return
    gp = f"{p}.ground_gears"
    check_positive(spec.ground_gears.inertia, f"{gp}.inertia", "inertia")
    if not any(g.ground for m in model.gear_meshes.values() for g in (m.pinion, m.wheel)):
        raise ModelError("the model has no gear on the ground (ground: true) to turn",
                         path=gp)
    try:
        nodes.resolve(spec.ground_gears.name, path=f"{gp}.name")
    except ModelError:
        pass
    else:
        raise ModelError(f"'{spec.ground_gears.name}' already names a node of the model",
                         path=f"{gp}.name")


def _motor(spec: TransientSpec, model: Model, nodes: Nodes, p: str) -> None:
    """The motor's node, its time table or its torque-slip tables and synchronous terms."""
    motor = spec.motor
    if motor is None:
        return
    mp = f"{p}.motor"
    if motor.at is not None:
        _node(spec, nodes, motor.at, f"{mp}.at")
    elif model.operation is None:
        raise ModelError("the motor needs a node: give 'at' or operation.driver",
                         path=f"{mp}.at")
    if motor.times is not None:
        if any(b <= a for a, b in zip(motor.times, motor.times[1:], strict=False)):
            raise ModelError("times must increase", path=f"{mp}.time")
    if motor.average_torque is not None:
        check_positive(motor.line_frequency_hz, f"{mp}.line_frequency", "line frequency")
        _slip_table(motor.average_torque, f"{mp}.average_torque")
        check_positive(motor.synchronous_stiffness, f"{mp}.synchronous_stiffness",
                       "synchronous stiffness", allow_zero=True)
        check_positive(motor.synchronous_damping, f"{mp}.synchronous_damping",
                       "synchronous damping", allow_zero=True)
        if motor.pulsating_torque is not None:
            _slip_table(motor.pulsating_torque, f"{mp}.pulsating_torque")


def _until(spec: TransientSpec, model: Model, p: str) -> None:
    """``until`` needs the speed it is a share of: a motor's, or operation.speed."""
    if spec.until_speed is None:
        return
    if spec.motor is None:
        raise ModelError("'until' needs a motor (its synchronous or rated speed)",
                         path=f"{p}.until")
    if spec.motor.kind == "table" and model.operation is None:
        raise ModelError("'until' with a table motor needs operation.speed (the rated speed)",
                         path=f"{p}.until")


def _events(spec: TransientSpec, nodes: Nodes, p: str) -> None:
    """Each event's start (within the run: an event after its end would never act, and the
    run's checks would pass on a train it never loaded), node and the values of its kind (a
    trip needs a motor)."""
    for name, event in spec.events.items():
        ep = f"{p}.events.{name}"
        check_positive(event.start, f"{ep}.start", "start time", allow_zero=True)
        if event.start >= spec.duration:
            raise ModelError(f"the event starts at {event.start:g} s, at or after the end of "
                             f"the run ({spec.duration:g} s): it would never act; start it "
                             f"earlier or give a longer 'duration'", path=f"{ep}.start")
        if event.kind == "trip":
            if spec.motor is None:
                raise ModelError("a trip switches the motor off: the run has no motor",
                                 path=ep)
            continue
        assert event.at is not None
        _node(spec, nodes, event.at, f"{ep}.at")
        if event.kind == "ramp":
            check_positive(event.rise, f"{ep}.rise", "rise time")
        if event.kind == "short_circuit":
            check_positive(event.line_frequency_hz, f"{ep}.line_frequency", "line frequency")
            check_positive(event.time_constant, f"{ep}.time_constant", "time constant")
            check_positive(event.base, f"{ep}.base", "base torque")


def _resisting_torque(torque: SpeedTorque, path: str) -> None:
    """A resisting torque: not negative; a table's speeds rising."""
    if torque.speeds_rpm is not None:
        if any(b <= a for a, b in zip(torque.speeds_rpm, torque.speeds_rpm[1:], strict=False)):
            raise ModelError("speeds must increase", path=f"{path}.speeds")
        for i, n in enumerate(torque.speeds_rpm):
            check_positive(n, f"{path}.speeds.{i}", "speed", allow_zero=True)
        for i, v in enumerate(torque.values or ()):
            check_positive(v, f"{path}.values.{i}", "resisting torque", allow_zero=True)
        return
    check_positive(torque.value, f"{path}.value" if torque.at_speed_rpm is not None else path,
                   "resisting torque", allow_zero=True)
    check_positive(torque.at_speed_rpm, f"{path}.at_speed", "speed")
    check_positive(torque.exponent, f"{path}.exponent", "exponent", allow_zero=True)


def _slip_table(table: SlipTable, path: str) -> None:
    """A torque-slip table: slips in 0..1, none twice."""
    for i, s in enumerate(table.slip):
        if not 0.0 <= s <= 1.0:
            raise ModelError(f"a slip lies in 0..1 (1 at standstill, 0 at synchronous speed), "
                             f"got {s:g}", path=f"{path}.slip.{i}")
    if len(set(table.slip)) != len(table.slip):
        raise ModelError("a slip is listed twice", path=f"{path}.slip")
