"""The ``transient`` section: the run's start, duration and integrator, the motor, resisting
torques, events, the ground gears and further cases of the same train."""

from __future__ import annotations

import dataclasses

from ...errors import ModelError
from .. import _units as units
from .._reading import _limits as limits
from .._reading._readers import (
    Path,
    as_mapping,
    check_keys,
    describe,
    dotted,
    finite_at,
    node_at,
    quantities_at,
    quantity_at,
    speed_torque,
    whole_at,
)
from .._types import (
    EVENT_KINDS,
    MOTOR_KINDS,
    GroundGears,
    Motor,
    ResistingTorque,
    SlipTable,
    TransientEvent,
    TransientSpec,
)


def transient(data: dict) -> TransientSpec | None:
    """The section of the top-level ``data`` (None where the model has none)."""
    if data.get("transient") is None:
        return None
    return _section(data["transient"], ("transient",))


def _slip_table(data, path: Path) -> SlipTable:
    data = as_mapping(data, path, what="a table {slip: [...], torque: [...]}")
    check_keys(data, path, required=("slip", "torque"))
    slip = quantities_at(data, "slip", units.FRACTION, path, least=2)
    torque = quantities_at(data, "torque", units.TORQUE, path, least=2)
    if len(slip) != len(torque):
        raise ModelError(f"{len(slip)} slips but {len(torque)} torques: the table needs one "
                         f"torque per slip", path=dotted((*path, "torque")))
    return SlipTable(slip=slip, torque=torque)


def _motor(data, path: Path) -> Motor:
    data = as_mapping(data, path)
    kind = data.get("kind", "synchronous")
    if kind not in MOTOR_KINDS:
        raise ModelError(f"kind must be one of {', '.join(MOTOR_KINDS)}, got {kind!r}",
                         path=dotted((*path, "kind")))
    if kind == "table":
        return _table_motor(data, path)
    required = ("line_frequency", "pole_pairs", "average_torque")
    optional = ("kind", "at") + (("pulsating_torque", "synchronous_stiffness",
                                  "synchronous_damping") if kind == "synchronous" else ())
    check_keys(data, path, required=required, optional=optional)
    # a whole number within a plausible range, compared before any conversion
    pairs = whole_at(data, "pole_pairs", path)
    return Motor(
        kind=kind, at=node_at(data, "at", path) if "at" in data else None,
        line_frequency_hz=quantity_at(data, "line_frequency", units.FREQUENCY, path),
        pole_pairs=pairs,
        average_torque=_slip_table(data["average_torque"], (*path, "average_torque")),
        pulsating_torque=_slip_table(data["pulsating_torque"], (*path, "pulsating_torque"))
        if "pulsating_torque" in data else None,
        synchronous_stiffness=quantity_at(data, "synchronous_stiffness",
                                          units.TORSIONAL_STIFFNESS, path, 0.0),
        synchronous_damping=quantity_at(data, "synchronous_damping", units.DAMPING, path, 0.0))


def _table_motor(data: dict, path: Path) -> Motor:
    """A motor given as a torque over time: ``{kind: table, time: [...], torque: [...]}``."""
    check_keys(data, path, required=("kind", "time", "torque"), optional=("at",))
    times = quantities_at(data, "time", units.TIME, path, least=2)
    torques = quantities_at(data, "torque", units.TORQUE, path, least=2)
    if len(times) != len(torques):
        raise ModelError(f"{len(times)} times but {len(torques)} torques",
                         path=dotted((*path, "torque")))
    return Motor(kind="table", at=node_at(data, "at", path) if "at" in data else None,
                 times=times, torques=torques)


def _resisting(data, path: Path) -> ResistingTorque:
    data = as_mapping(data, path, what="{at: NODE, torque: ...}")
    check_keys(data, path, required=("at", "torque"))
    return ResistingTorque(at=node_at(data, "at", path),
                           torque=speed_torque(data["torque"], (*path, "torque")))


def _event(data, path: Path) -> TransientEvent:
    data = as_mapping(data, path, what="an event {at, start, torque} or {kind: short_circuit, "
                      "...}")
    kind = data.get("kind", "ramp" if "rise" in data else "step")
    if kind not in EVENT_KINDS:
        raise ModelError(f"kind must be one of {', '.join(EVENT_KINDS)}, got {kind!r}",
                         path=dotted((*path, "kind")))
    common = ("kind", "start")
    if kind == "trip":
        check_keys(data, path, required=("start",), optional=common)
        return TransientEvent(kind=kind, start=quantity_at(data, "start", units.TIME, path))
    if kind == "short_circuit":
        check_keys(data, path, required=("at", "start", "line_frequency", "amplitudes",
                                         "time_constant", "base"), optional=common)
        # harmonics h of the line frequency; a fault has a few (1 and 2 in practice)
        amplitudes = quantities_at(data, "amplitudes", units.FRACTION, path,
                                   most=limits.MAX_HARMONICS)
        return TransientEvent(
            kind=kind, start=quantity_at(data, "start", units.TIME, path),
            at=node_at(data, "at", path),
            line_frequency_hz=quantity_at(data, "line_frequency", units.FREQUENCY, path),
            amplitudes=amplitudes,
            time_constant=quantity_at(data, "time_constant", units.TIME, path),
            base=quantity_at(data, "base", units.TORQUE, path))
    required = ("at", "start", "torque") + (("rise",) if kind == "ramp" else ())
    check_keys(data, path, required=required, optional=common)
    return TransientEvent(kind=kind, start=quantity_at(data, "start", units.TIME, path),
                          at=node_at(data, "at", path),
                          torque=quantity_at(data, "torque", units.TORQUE, path),
                          rise=quantity_at(data, "rise", units.TIME, path))


def _named(data: dict, key: str, path: Path, build) -> dict:
    """As :func:`~torvib.model._reading._readers.by_name`, with any key taken as its text
    (an event named ``on``, which YAML reads as true, is "True")."""
    if data.get(key) is None:
        return {}
    section = as_mapping(data[key], (*path, key), what=f"a mapping of {key} by name")
    return {str(name): build(item, (*path, key, name)) for name, item in section.items()}


TRANSIENT_KEYS = ("start", "duration", "until", "motor", "resisting", "events", "output_step",
                  "rtol", "modes_up_to", "ground_gears", "events_required", "fatigue_safety",
                  "loads", "integrator", "cases")


def _section(data: object, path: Path) -> TransientSpec:
    """The section's own run, and its ``cases``.

    ``cases`` maps names to further runs of the same train: each case is the section with
    the case's keys replacing the section's own (a key given as null is removed).
    """
    data = as_mapping(data, path)
    check_keys(data, path, optional=TRANSIENT_KEYS)
    base = {k: v for k, v in data.items() if k != "cases"}
    # the section first: a bad value of its own is reported where it stands, not under the
    # first case that inherits it
    section = _run(base, path)
    cases = {}
    if data.get("cases") is not None:
        raw = as_mapping(data["cases"], (*path, "cases"), what="a mapping of cases by name")
        for name, item in raw.items():
            where = (*path, "cases", name)
            item = as_mapping(item, where, what="a mapping of the keys this case changes")
            if "cases" in item:
                raise ModelError("a case cannot hold cases", path=dotted((*where, "cases")))
            merged = {**base, **item}
            merged = {k: v for k, v in merged.items() if v is not None}
            cases[str(name)] = _run(merged, where)
    return dataclasses.replace(section, cases=cases)


def _run(data: dict, path: Path) -> TransientSpec:
    """One run: the section's keys, or a case's merged with them."""
    check_keys(data, path, optional=TRANSIENT_KEYS)
    start = data.get("start", "rest")
    if start not in ("rest", "running"):
        raise ModelError(f"start must be 'rest' or 'running', got {describe(start)}",
                         path=dotted((*path, "start")))
    until = _until(data, path)
    ground = _ground_gears(data, path)
    loads = _load_names(data, path)
    integrator = data.get("integrator", "DOP853")
    if integrator not in ("DOP853", "Radau"):
        raise ModelError(f"integrator must be 'DOP853' (explicit) or 'Radau' (implicit), got "
                         f"{describe(integrator)}", path=dotted((*path, "integrator")))
    return TransientSpec(
        integrator=integrator,
        loads=loads,
        start=start,
        duration=quantity_at(data, "duration", units.TIME, path, TransientSpec.duration),
        until_speed=until,
        motor=_motor(data["motor"], (*path, "motor")) if data.get("motor") is not None
        else None,
        resisting=_named(data, "resisting", path, _resisting),
        events=_named(data, "events", path, _event),
        output_step=quantity_at(data, "output_step", units.TIME, path),
        rtol=finite_at(data, "rtol", path),
        modes_up_to_hz=quantity_at(data, "modes_up_to", units.FREQUENCY, path),
        ground_gears=ground,
        events_required=finite_at(data, "events_required", path),
        fatigue_safety=finite_at(data, "fatigue_safety", path, 1.0),
    )


def _until(data: dict, path: Path) -> float | None:
    """``until: {speed: 98 %}``: the share of the driver's speed that ends the run."""
    if data.get("until") is None:
        return None
    raw = as_mapping(data["until"], (*path, "until"), what="{speed: 98 %}")
    check_keys(raw, (*path, "until"), required=("speed",))
    return quantity_at(raw, "speed", units.FRACTION, (*path, "until"))


def _ground_gears(data: dict, path: Path) -> GroundGears | None:
    """``ground_gears: {inertia, name}``: the gears on the ground turning as one body."""
    if data.get("ground_gears") is None:
        return None
    where = (*path, "ground_gears")
    raw = as_mapping(data["ground_gears"], where, what="{inertia: ..., name: ...}")
    check_keys(raw, where, required=("inertia",), optional=("name",))
    name = raw.get("name", "ground_gears")
    if not isinstance(name, str) or not name.strip() or "." in name:
        raise ModelError(f"expected a name without '.', got {describe(name)}",
                         path=dotted((*where, "name")))
    return GroundGears(inertia=quantity_at(raw, "inertia", units.INERTIA, where),
                       name=name.strip())


def _load_names(data: dict, path: Path) -> tuple[str, ...] | None:
    """``loads: [NAME, ...]``: the loads of the ``loads`` section applied in the run."""
    if "loads" not in data:
        return None
    raw = data["loads"]
    if not isinstance(raw, list) or any(not isinstance(x, str) for x in raw):
        raise ModelError(f"expected a list of load names (of the 'loads' section), got "
                         f"{describe(raw)}", path=dotted((*path, "loads")))
    return tuple(raw)
