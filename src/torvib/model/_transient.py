"""The ``transient`` section of a model file: its dataclasses, parsing and checks.

A transient run (dynamics.md 5) starts from rest or from the steady running state and
integrates the equations of motion under a driving motor, resisting torques and events.
Everything here is SI (speeds in rpm, as everywhere in the model); nothing computes.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from typing import TYPE_CHECKING

from ..errors import ModelError
from . import _units as units
from ._reading import _limits as limits
from ._types import (
    Fatigue,
    SlipTable,
    SpeedTorque,
    TransientSpec,
)

if TYPE_CHECKING:
    from ._types import Model

TORQUE = units.TORQUE
TIME = units.TIME
STRESS = units.STRESS

# --- checks ------------------------------------------------------------------------------

def _positive(value, path: str, what: str, *, allow_zero: bool = False) -> None:
    if value is None:
        return
    if not math.isfinite(value):
        raise ModelError(f"{what} must be a finite number, got {value!r}", path=path)
    if value < 0 or (value == 0 and not allow_zero):
        bound = "zero or more" if allow_zero else "positive"
        raise ModelError(f"{what} must be {bound}, got {value:g}", path=path)


def check_fatigue(spec: Fatigue, path: str) -> None:
    _positive(spec.stress_amplitude, f"{path}.stress_amplitude", "stress amplitude")
    _positive(spec.cycles, f"{path}.cycles", "cycles")
    _positive(spec.exponent, f"{path}.exponent", "exponent")
    _positive(spec.ultimate_strength, f"{path}.ultimate_strength", "ultimate strength")
    if spec.ultimate_strength <= spec.stress_amplitude:
        raise ModelError(f"the ultimate strength {spec.ultimate_strength / 1e6:g} MPa must be "
                         f"above the reference stress amplitude "
                         f"{spec.stress_amplitude / 1e6:g} MPa",
                         path=f"{path}.ultimate_strength")


def _check_speed_torque(torque: SpeedTorque, path: str) -> None:
    if torque.speeds_rpm is not None:
        if any(b <= a for a, b in zip(torque.speeds_rpm, torque.speeds_rpm[1:], strict=False)):
            raise ModelError("speeds must increase", path=f"{path}.speeds")
        for i, n in enumerate(torque.speeds_rpm):
            _positive(n, f"{path}.speeds.{i}", "speed", allow_zero=True)
        for i, v in enumerate(torque.values or ()):
            _positive(v, f"{path}.values.{i}", "resisting torque", allow_zero=True)
        return
    _positive(torque.value, f"{path}.value" if torque.at_speed_rpm is not None else path,
              "resisting torque", allow_zero=True)
    _positive(torque.at_speed_rpm, f"{path}.at_speed", "speed")
    _positive(torque.exponent, f"{path}.exponent", "exponent", allow_zero=True)


def _check_slip_table(table: SlipTable, path: str) -> None:
    for i, s in enumerate(table.slip):
        if not 0.0 <= s <= 1.0:
            raise ModelError(f"a slip lies in 0..1 (1 at standstill, 0 at synchronous speed), "
                             f"got {s:g}", path=f"{path}.slip.{i}")
    if len(set(table.slip)) != len(table.slip):
        raise ModelError("a slip is listed twice", path=f"{path}.slip")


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


def check_transient(spec: TransientSpec, model: Model, resolve: Callable[[str, str], int],
                    p: str = "transient") -> None:
    """Check the transient section's values and references (and those of its cases).

    ``resolve(ref, path)`` resolves a node reference of the model (raising ModelError);
    the ground gears' node, where defined, is accepted too.
    """
    extra = spec.ground_gears.name if spec.ground_gears is not None else None

    def node(ref: str, path: str) -> None:
        if ref != extra:
            resolve(ref, path)

    if not spec.duration > 0 or not math.isfinite(spec.duration):
        raise ModelError(f"duration must be positive, got {spec.duration:g} s",
                         path=f"{p}.duration")
    if spec.until_speed is not None and not 0 < spec.until_speed <= 1.5:
        raise ModelError(f"until speed must be a share in (0, 150 %] of the driver's "
                         f"synchronous (or rated) speed, got {spec.until_speed:g}",
                         path=f"{p}.until.speed")
    _positive(spec.output_step, f"{p}.output_step", "output step")
    if spec.output_step is not None and spec.output_step > spec.duration:
        raise ModelError(f"output step {spec.output_step:g} s is longer than the duration "
                         f"{spec.duration:g} s", path=f"{p}.output_step")
    if spec.output_step is not None:
        check_samples(spec.duration, spec.output_step, path=f"{p}.duration")
    if spec.rtol is not None and not 1e-12 <= spec.rtol <= 1e-2:
        raise ModelError(f"rtol must lie in [1e-12, 1e-2], got {spec.rtol:g}", path=f"{p}.rtol")
    _positive(spec.modes_up_to_hz, f"{p}.modes_up_to", "frequency")
    _positive(spec.events_required, f"{p}.events_required", "number of events")
    _positive(spec.fatigue_safety, f"{p}.fatigue_safety", "safety factor")
    if spec.ground_gears is not None:
        gp = f"{p}.ground_gears"
        _positive(spec.ground_gears.inertia, f"{gp}.inertia", "inertia")
        if not any(g.ground for m in model.gear_meshes.values() for g in (m.pinion, m.wheel)):
            raise ModelError("the model has no gear on the ground (ground: true) to turn",
                             path=gp)
        try:
            resolve(spec.ground_gears.name, f"{gp}.name")
        except ModelError:
            pass
        else:
            raise ModelError(f"'{spec.ground_gears.name}' already names a node of the model",
                             path=f"{gp}.name")
    op = model.operation
    if spec.start == "running" and (op is None or op.speed_rpm is None):
        raise ModelError("a 'running' start needs operation.speed (the steady speed)",
                         path=f"{p}.start")
    motor = spec.motor
    if motor is not None:
        mp = f"{p}.motor"
        if motor.at is not None:
            node(motor.at, f"{mp}.at")
        elif op is None:
            raise ModelError("the motor needs a node: give 'at' or operation.driver",
                             path=f"{mp}.at")
        if motor.times is not None:
            if any(b <= a for a, b in zip(motor.times, motor.times[1:], strict=False)):
                raise ModelError("times must increase", path=f"{mp}.time")
        if motor.average_torque is not None:
            _positive(motor.line_frequency_hz, f"{mp}.line_frequency", "line frequency")
            _check_slip_table(motor.average_torque, f"{mp}.average_torque")
            _positive(motor.synchronous_stiffness, f"{mp}.synchronous_stiffness",
                      "synchronous stiffness", allow_zero=True)
            _positive(motor.synchronous_damping, f"{mp}.synchronous_damping",
                      "synchronous damping", allow_zero=True)
            if motor.pulsating_torque is not None:
                _check_slip_table(motor.pulsating_torque, f"{mp}.pulsating_torque")
    if spec.until_speed is not None and motor is None:
        raise ModelError("'until' needs a motor (its synchronous or rated speed)",
                         path=f"{p}.until")
    if spec.until_speed is not None and motor is not None and motor.kind == "table" \
            and op is None:
        raise ModelError("'until' with a table motor needs operation.speed (the rated speed)",
                         path=f"{p}.until")
    for name, res in spec.resisting.items():
        rp = f"{p}.resisting.{name}"
        node(res.at, f"{rp}.at")
        _check_speed_torque(res.torque, f"{rp}.torque")
    for name, event in spec.events.items():
        ep = f"{p}.events.{name}"
        _positive(event.start, f"{ep}.start", "start time", allow_zero=True)
        if event.kind == "trip":
            if motor is None:
                raise ModelError("a trip switches the motor off: the run has no motor",
                                 path=ep)
            continue
        assert event.at is not None
        node(event.at, f"{ep}.at")
        if event.kind == "ramp":
            _positive(event.rise, f"{ep}.rise", "rise time")
        if event.kind == "short_circuit":
            _positive(event.line_frequency_hz, f"{ep}.line_frequency", "line frequency")
            _positive(event.time_constant, f"{ep}.time_constant", "time constant")
            _positive(event.base, f"{ep}.base", "base torque")
    for i, name in enumerate(spec.loads or ()):
        if name not in model.loads:
            known = ", ".join(model.loads) or "none defined"
            raise ModelError(f"no load '{name}' in the 'loads' section (loads: {known})",
                             path=f"{p}.loads.{i}")
    for name, case in spec.cases.items():
        check_transient(case, model, resolve, f"transient.cases.{name}")
