"""The ``transient`` section of a model file: its dataclasses, parsing and checks.

A transient run (dynamics.md 5) starts from rest or from the steady running state and
integrates the equations of motion under a driving motor, resisting torques and events.
Everything here is SI (speeds in rpm, as everywhere in the model); nothing computes.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from typing import TYPE_CHECKING

from ..errors import ModelError
from . import _limits as limits
from . import _units as units
from ._reading import as_mapping as _mapping
from ._reading import check_keys as _keys
from ._reading import describe as _describe
from ._reading import dotted as _dotted
from ._reading import quantity_at as _value
from ._types import (
    EVENT_KINDS,
    MOTOR_KINDS,
    Fatigue,
    GroundGears,
    Motor,
    ResistingTorque,
    SlipTable,
    SpeedTorque,
    TransientEvent,
    TransientSpec,
)

if TYPE_CHECKING:
    from ._types import Model

TORQUE = units.TORQUE
TIME = units.TIME
STRESS = units.STRESS

# --- parsing -----------------------------------------------------------------------------

def _number(data: dict, key: str, path, default=None):
    if key not in data:
        return default
    value = data[key]
    if isinstance(value, str):  # YAML 1.1 reads 1e6 as text
        try:
            value = float(value)
        except ValueError:
            pass
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
        raise ModelError(f"expected a number, got {_describe(value)}",
                         path=_dotted((*path, key)))
    return float(value)


def _node(data: dict, key: str, path) -> str:
    value = data[key]
    if isinstance(value, bool) or not isinstance(value, str) or not value.strip():
        raise ModelError(f"expected a node reference such as 'input.8' or 'motor', got "
                         f"{_describe(value)}", path=_dotted((*path, key)))
    return value.strip()


def _list(data: dict, key: str, kind, path, *, least: int = 1,
          most: int | None = None) -> tuple[float, ...]:
    raw = data[key]
    if not isinstance(raw, list) or len(raw) < least:
        raise ModelError(f"expected a list of {least} or more values, got {_describe(raw)}",
                         path=_dotted((*path, key)))
    if most is not None and len(raw) > most:
        raise ModelError(f"{len(raw)} values: at most {most} are read here",
                         path=_dotted((*path, key)))
    return tuple(limits.quantity(v, kind, path=_dotted((*path, key, i)))
                 for i, v in enumerate(raw))


def fatigue(data: object, path: tuple) -> Fatigue:
    """A material's ``fatigue`` mapping."""
    data = _mapping(data, path, what="{stress_amplitude, cycles, exponent, ultimate_strength}")
    _keys(data, path, required=("stress_amplitude", "cycles", "exponent", "ultimate_strength"))
    return Fatigue(stress_amplitude=_value(data, "stress_amplitude", STRESS, path),
                   cycles=_number(data, "cycles", path),
                   exponent=_number(data, "exponent", path),
                   ultimate_strength=_value(data, "ultimate_strength", STRESS, path))


def _slip_table(data, path) -> SlipTable:
    data = _mapping(data, path, what="a table {slip: [...], torque: [...]}")
    _keys(data, path, required=("slip", "torque"))
    slip = _list(data, "slip", units.FRACTION, path, least=2)
    torque = _list(data, "torque", TORQUE, path, least=2)
    if len(slip) != len(torque):
        raise ModelError(f"{len(slip)} slips but {len(torque)} torques: the table needs one "
                         f"torque per slip", path=_dotted((*path, "torque")))
    return SlipTable(slip=slip, torque=torque)


def _motor(data, path) -> Motor:
    data = _mapping(data, path)
    kind = data.get("kind", "synchronous")
    if kind not in MOTOR_KINDS:
        raise ModelError(f"kind must be one of {', '.join(MOTOR_KINDS)}, got {kind!r}",
                         path=_dotted((*path, "kind")))
    if kind == "table":
        _keys(data, path, required=("kind", "time", "torque"), optional=("at",))
        times = _list(data, "time", TIME, path, least=2)
        torques = _list(data, "torque", TORQUE, path, least=2)
        if len(times) != len(torques):
            raise ModelError(f"{len(times)} times but {len(torques)} torques",
                             path=_dotted((*path, "torque")))
        return Motor(kind=kind, at=_node(data, "at", path) if "at" in data else None,
                     times=times, torques=torques)
    required = ("line_frequency", "pole_pairs", "average_torque")
    optional = ("kind", "at") + (("pulsating_torque", "synchronous_stiffness",
                                  "synchronous_damping") if kind == "synchronous" else ())
    _keys(data, path, required=required, optional=optional)
    pairs = data["pole_pairs"]
    if isinstance(pairs, bool) or not isinstance(pairs, int) or pairs < 1:
        raise ModelError(f"pole_pairs must be a whole number of 1 or more, got "
                         f"{_describe(pairs)}", path=_dotted((*path, "pole_pairs")))
    return Motor(
        kind=kind, at=_node(data, "at", path) if "at" in data else None,
        line_frequency_hz=_value(data, "line_frequency", units.FREQUENCY, path),
        pole_pairs=pairs,
        average_torque=_slip_table(data["average_torque"], (*path, "average_torque")),
        pulsating_torque=_slip_table(data["pulsating_torque"], (*path, "pulsating_torque"))
        if "pulsating_torque" in data else None,
        synchronous_stiffness=_value(data, "synchronous_stiffness", units.TORSIONAL_STIFFNESS,
                                     path, 0.0),
        synchronous_damping=_value(data, "synchronous_damping", units.DAMPING, path, 0.0))


def _resisting(data, path) -> ResistingTorque:
    data = _mapping(data, path, what="{at: NODE, torque: ...}")
    _keys(data, path, required=("at", "torque"))
    from ._parse import speed_torque

    return ResistingTorque(at=_node(data, "at", path), torque=speed_torque(data["torque"],
                                                                     (*path, "torque")))


def _event(data, path) -> TransientEvent:
    data = _mapping(data, path, what="an event {at, start, torque} or {kind: short_circuit, "
                    "...}")
    kind = data.get("kind", "ramp" if "rise" in data else "step")
    if kind not in EVENT_KINDS:
        raise ModelError(f"kind must be one of {', '.join(EVENT_KINDS)}, got {kind!r}",
                         path=_dotted((*path, "kind")))
    common = ("kind", "start")
    if kind == "trip":
        _keys(data, path, required=("start",), optional=common)
        return TransientEvent(kind=kind, start=_value(data, "start", TIME, path))
    if kind == "short_circuit":
        _keys(data, path, required=("at", "start", "line_frequency", "amplitudes",
                                    "time_constant", "base"), optional=common)
        # harmonics h of the line frequency; a fault has a few (1 and 2 in practice)
        amplitudes = _list(data, "amplitudes", units.FRACTION, path,
                           most=limits.MAX_HARMONICS)
        return TransientEvent(kind=kind, start=_value(data, "start", TIME, path),
                     at=_node(data, "at", path),
                     line_frequency_hz=_value(data, "line_frequency", units.FREQUENCY, path),
                     amplitudes=amplitudes,
                     time_constant=_value(data, "time_constant", TIME, path),
                     base=_value(data, "base", TORQUE, path))
    _keys(data, path, required=("at", "start", "torque") + (("rise",) if kind == "ramp" else ()),
          optional=common)
    return TransientEvent(kind=kind, start=_value(data, "start", TIME, path),
                          at=_node(data, "at", path), torque=_value(data, "torque", TORQUE, path),
                          rise=_value(data, "rise", TIME, path))


def _named(data: dict, key: str, path, build) -> dict:
    if data.get(key) is None:
        return {}
    section = _mapping(data[key], (*path, key), what=f"a mapping of {key} by name")
    return {str(name): build(item, (*path, key, name)) for name, item in section.items()}


TRANSIENT_KEYS = ("start", "duration", "until", "motor", "resisting", "events", "output_step",
                  "rtol", "modes_up_to", "ground_gears", "events_required", "fatigue_safety",
                  "loads", "integrator", "cases")


def transient(data: object, path: tuple = ("transient",)) -> TransientSpec:
    """Parse the ``transient`` section.

    ``cases`` maps names to further runs of the same train: each case is the section with
    the case's keys replacing the section's own (a key given as null is removed).
    """
    data = _mapping(data, path)
    _keys(data, path, optional=TRANSIENT_KEYS)
    base = {k: v for k, v in data.items() if k != "cases"}
    # the section first: a bad value of its own is reported where it stands, not under the
    # first case that inherits it
    section = _single(base, path)
    cases = {}
    if data.get("cases") is not None:
        raw = _mapping(data["cases"], (*path, "cases"), what="a mapping of cases by name")
        for name, item in raw.items():
            where = (*path, "cases", name)
            item = _mapping(item, where, what="a mapping of the keys this case changes")
            if "cases" in item:
                raise ModelError("a case cannot hold cases", path=_dotted((*where, "cases")))
            merged = {**base, **item}
            merged = {k: v for k, v in merged.items() if v is not None}
            cases[str(name)] = _single(merged, where)
    return dataclasses.replace(section, cases=cases)


def _single(data: dict, path) -> TransientSpec:
    _keys(data, path, optional=TRANSIENT_KEYS)
    start = data.get("start", "rest")
    if start not in ("rest", "running"):
        raise ModelError(f"start must be 'rest' or 'running', got {_describe(start)}",
                         path=_dotted((*path, "start")))
    until = None
    if data.get("until") is not None:
        raw = _mapping(data["until"], (*path, "until"), what="{speed: 98 %}")
        _keys(raw, (*path, "until"), required=("speed",))
        until = _value(raw, "speed", units.FRACTION, (*path, "until"))
    ground = None
    if data.get("ground_gears") is not None:
        where = (*path, "ground_gears")
        raw = _mapping(data["ground_gears"], where, what="{inertia: ..., name: ...}")
        _keys(raw, where, required=("inertia",), optional=("name",))
        name = raw.get("name", "ground_gears")
        if not isinstance(name, str) or not name.strip() or "." in name:
            raise ModelError(f"expected a name without '.', got {_describe(name)}",
                             path=_dotted((*where, "name")))
        ground = GroundGears(inertia=_value(raw, "inertia", units.INERTIA, where),
                             name=name.strip())
    loads = None
    if "loads" in data:
        raw = data["loads"]
        if not isinstance(raw, list) or any(not isinstance(x, str) for x in raw):
            raise ModelError(f"expected a list of load names (of the 'loads' section), got "
                             f"{_describe(raw)}", path=_dotted((*path, "loads")))
        loads = tuple(raw)
    integrator = data.get("integrator", "DOP853")
    if integrator not in ("DOP853", "Radau"):
        raise ModelError(f"integrator must be 'DOP853' (explicit) or 'Radau' (implicit), got "
                         f"{_describe(integrator)}", path=_dotted((*path, "integrator")))
    return TransientSpec(
        integrator=integrator,
        loads=loads,
        start=start,
        duration=_value(data, "duration", TIME, path, TransientSpec.duration),
        until_speed=until,
        motor=_motor(data["motor"], (*path, "motor")) if data.get("motor") is not None
        else None,
        resisting=_named(data, "resisting", path, _resisting),
        events=_named(data, "events", path, _event),
        output_step=_value(data, "output_step", TIME, path),
        rtol=_number(data, "rtol", path),
        modes_up_to_hz=_value(data, "modes_up_to", units.FREQUENCY, path),
        ground_gears=ground,
        events_required=_number(data, "events_required", path),
        fatigue_safety=_number(data, "fatigue_safety", path, 1.0),
    )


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
