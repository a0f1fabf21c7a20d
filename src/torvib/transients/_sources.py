"""The torques acting in a transient run, as functions of time and of the nodes' motion.

Every source acts at one DOF (a "forced node"); the integrator evaluates all of them at once
from the angles and speeds of the forced nodes (dynamics.md 5). Each is a named record with
its node's position ``slot`` among the forced DOFs:

- the motor at its node: a synchronous motor's asynchronous start T_avg(s) + T_p(s) sin(psi),
  psi = 2 (omega_line t - p phi_motor) (so that dpsi/dt = 2 s omega_line); an induction
  motor's T_avg(s); a time table T(t); in a ``running`` start of a synchronous motor, the
  static torque plus the synchronous stiffness and damping against the rotating field;
- :class:`ResistingSource`: -sign(n) T(|n|) (the sign smoothed over a small band around
  standstill);
- events: :class:`StepSource` (steps and ramps), :class:`FaultSource` (short circuits
  T_base sum_h a_h exp(-t'/tau) sin(h omega_line t')), trips (the motor switched off);
- :class:`LoadSource`: the forced-response loads in the time domain: an order load
  T(n) cos(order phi_node + phase) follows the node's angle through a run-up, a
  fixed-frequency load T(n) cos(omega t + phase).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field

import numpy as np

from ..forced._loads import check_load_speed
from ..model._types import Model, Motor, SpeedTorque, TorqueLoad, TransientSpec
from ._laws import interpolation, slip_function, speed_function

RPM = np.pi / 30.0
"""rad/s per rpm."""

SIGN_BAND = 1e-3
"""Half-width of the smoothed sign of a resisting torque, as a share of the node's
reference speed: below it the torque grows linearly with speed (no stick-slip jump)."""


@dataclass(frozen=True, slots=True)
class ResistingSource:
    """A resisting torque -sign(n) T(|n|) at forced DOF ``slot``, its sign smoothed
    linearly over |n| < ``band_rpm`` [rpm]."""

    slot: int
    torque: SpeedTorque
    band_rpm: float
    law: Callable[[float], float] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "law", speed_function(self.torque))

    def opposing(self, n_rpm: float) -> float:
        """The magnitude [N m] it opposes the node's motion with at speed ``n_rpm``."""
        return self.law(n_rpm) * min(max(n_rpm / self.band_rpm, -1.0), 1.0)


@dataclass(frozen=True, slots=True)
class StepSource:
    """A torque ``torque`` [N m] at forced DOF ``slot`` from ``start`` [s], reached at once
    (``rise`` 0, a step) or linearly over ``rise`` [s] (a ramp)."""

    slot: int
    start: float
    torque: float
    rise: float

    def at(self, t: float) -> float:
        """Its torque [N m] at a time ``t`` >= ``start``."""
        return self.torque * (min((t - self.start) / self.rise, 1.0) if self.rise else 1.0)


@dataclass(frozen=True, slots=True)
class FaultSource:
    """A short circuit at forced DOF ``slot`` from ``start`` [s]: ``base`` [N m] times
    sum_h a_h sin(h omega_line t') decaying as exp(-t'/``time_constant``), t' = t - start,
    h = 1, 2, ... over ``amplitudes``; ``omega_line`` [rad/s]."""

    slot: int
    start: float
    base: float
    omega_line: float
    amplitudes: tuple[float, ...]
    time_constant: float

    def at(self, t: float) -> float:
        """Its torque [N m] at a time ``t`` >= ``start``."""
        tp = t - self.start
        decay = math.exp(-tp / self.time_constant)
        return self.base * decay * sum(a * math.sin((h + 1) * self.omega_line * tp)
                                       for h, a in enumerate(self.amplitudes))


@dataclass(frozen=True, slots=True)
class LoadSource:
    """A harmonic torque load of the model's ``loads`` section at forced DOF ``slot``."""

    slot: int
    load: TorqueLoad
    amplitude: Callable[[float], float] = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        object.__setattr__(self, "amplitude", speed_function(self.load.torque))

    def at(self, t: float, phi: float, omega: float) -> float:
        """Its torque [N m] at time ``t`` [s], node angle ``phi`` [rad], speed ``omega``
        [rad/s]."""
        load = self.load
        amplitude = self.amplitude(omega / RPM)
        if load.frequency_hz is not None:
            angle = 2 * math.pi * load.frequency_hz * t
        else:
            assert load.order is not None  # validation: a frequency or an order
            angle = load.order * phi
        return amplitude * math.cos(angle + load.phase)


@dataclass(frozen=True, eq=False)
class Sources:
    """All torques of a run, evaluated at the forced DOFs ``dofs``.

    ``reference_rpm`` per forced DOF is its speed when the driver turns at its reference
    speed (for the sign band); ``motor_slot`` the motor's position in ``dofs``.
    """

    dofs: np.ndarray
    reference_rpm: np.ndarray
    motor: Motor | None = None
    motor_slot: int | None = None
    synchronous_rpm: float | None = None
    resisting: tuple[ResistingSource, ...] = ()
    steps: tuple[StepSource, ...] = ()
    faults: tuple[FaultSource, ...] = ()
    loads: tuple[LoadSource, ...] = ()
    load_names: tuple[str, ...] = ()
    trip_time: float | None = None
    running: bool = False
    static_motor_torque: float = 0.0
    motor_angle0: float = 0.0
    _average: Callable[[float], float] | None = field(default=None, init=False)
    _pulsating: Callable[[float], float] | None = field(default=None, init=False)
    _table: Callable[[float], float] | None = field(default=None, init=False)

    def __post_init__(self) -> None:
        m = self.motor
        if m is not None and m.average_torque is not None:
            object.__setattr__(self, "_average", slip_function(m.average_torque))
            if m.pulsating_torque is not None:
                object.__setattr__(self, "_pulsating", slip_function(m.pulsating_torque))
        if m is not None and m.kind == "table":
            assert m.times is not None and m.torques is not None
            object.__setattr__(self, "_table", interpolation(list(m.times), list(m.torques)))

    @property
    def breakpoints(self) -> list[float]:
        """Times where a torque jumps or changes its law (the integrator restarts there)."""
        times = [s.start for s in self.steps] + [s.start + s.rise for s in self.steps if s.rise]
        times += [f.start for f in self.faults]
        if self.trip_time is not None:
            times.append(self.trip_time)
        if self.motor is not None and self.motor.times is not None:
            times += list(self.motor.times)
        return sorted(set(t for t in times if t > 0))

    def forcing_frequency_hz(self, max_driver_rpm: float) -> float:
        """The highest frequency [Hz] of the torques (0 where all are steps or smooth)."""
        f = 0.0
        m = self.motor
        if m is not None and m.kind == "synchronous" and m.pulsating_torque is not None \
                and m.line_frequency_hz is not None and not self.running:
            f = max(f, 2.0 * m.line_frequency_hz)
        for fault in self.faults:
            f = max(f, len(fault.amplitudes) * fault.omega_line / (2 * np.pi))
        for source in self.loads:
            load = source.load
            if load.frequency_hz is not None:
                f = max(f, load.frequency_hz)
            elif load.order is not None:
                ratio = self.reference_rpm[source.slot] / max(
                    self.reference_rpm[self.motor_slot or 0], 1e-300)
                f = max(f, load.order * abs(ratio) * max_driver_rpm / 60.0)
        for step in self.steps:
            if step.rise:
                f = max(f, 1.0 / step.rise)
        return f

    def motor_torque(self, t: float, phi: float, omega: float) -> float:
        """The motor's torque [N m] at time t, rotor angle phi [rad], speed omega [rad/s]."""
        m = self.motor
        if m is None or (self.trip_time is not None and t >= self.trip_time):
            return 0.0
        if m.kind == "table":
            assert self._table is not None
            return self._table(t)
        assert self.synchronous_rpm is not None and m.line_frequency_hz is not None
        assert m.pole_pairs is not None
        omega_sync = self.synchronous_rpm * RPM
        if self.running and m.kind == "synchronous":
            lag = omega_sync * t - (phi - self.motor_angle0)
            return (self.static_motor_torque + m.synchronous_stiffness * lag
                    + m.synchronous_damping * (omega_sync - omega))
        assert self._average is not None  # validation: a starting motor has average_torque
        slip = 1.0 - omega / omega_sync
        torque = self._average(slip)
        if self._pulsating is not None:
            omega_line = 2 * math.pi * m.line_frequency_hz
            psi = 2.0 * (omega_line * t - m.pole_pairs * phi)
            torque += self._pulsating(slip) * math.sin(psi)
        return torque

    def torques(self, t: float, phi: np.ndarray, omega: np.ndarray) -> np.ndarray:
        """Torques [N m] at the forced DOFs for their angles [rad] and speeds [rad/s]."""
        angles: list[float] = phi.tolist()
        speeds: list[float] = omega.tolist()
        out = [0.0] * len(angles)
        if self.motor_slot is not None:
            slot = self.motor_slot
            out[slot] += self.motor_torque(t, angles[slot], speeds[slot])
        for resisting in self.resisting:
            out[resisting.slot] -= resisting.opposing(speeds[resisting.slot] / RPM)
        for step in self.steps:
            if t >= step.start:
                out[step.slot] += step.at(t)
        for fault in self.faults:
            if t >= fault.start:
                out[fault.slot] += fault.at(t)
        for load in self.loads:
            out[load.slot] += load.at(t, angles[load.slot], speeds[load.slot])
        return np.array(out)


def build_sources(spec: TransientSpec, model: Model, resolve: Callable[[str, str], int], *,
                  driver: int | None, ratio: np.ndarray, reference_rpm: float) -> Sources:
    """Collect the run's sources with their DOFs.

    ``resolve(ref, path)`` gives a DOF; ``ratio`` is each DOF's speed per driver speed
    (NaN where the driver does not turn it); ``reference_rpm`` the driver's reference
    speed (synchronous or operating).
    """
    dofs: list[int] = []

    def slot(dof: int) -> int:
        if dof not in dofs:
            dofs.append(dof)
        return dofs.index(dof)

    if driver is not None:
        slot(driver)
    motor = spec.motor
    motor_slot = None
    if motor is not None:
        at = driver if motor.at is None else resolve(motor.at, "transient.motor.at")
        assert at is not None  # validation: a motor has a node
        motor_slot = slot(at)
    resisting = [(slot(resolve(r.at, f"transient.resisting.{name}.at")), r.torque)
                 for name, r in spec.resisting.items()]
    steps, faults, trip = _events(spec, resolve, slot, ratio)
    loads, names = [], []
    for name, load in model.loads.items():
        if isinstance(load, TorqueLoad) and (spec.loads is None or name in spec.loads):
            dof = resolve(load.at, f"loads.{name}.at")
            check_load_speed(load, float(ratio[dof]) if driver is not None else None,
                             path=f"loads.{name}", needs=NEEDS_DRIVER)
            loads.append(LoadSource(slot(dof), load))
            names.append(name)
    index = np.array(dofs, dtype=np.intp)
    ref = np.abs(ratio[index]) * reference_rpm if len(index) else np.zeros(0)
    ref = np.where(np.isfinite(ref) & (ref > 0), ref, max(reference_rpm, 1.0))
    return Sources(dofs=index, reference_rpm=ref, motor=motor, motor_slot=motor_slot,
                   synchronous_rpm=None if motor is None else motor.synchronous_rpm,
                   resisting=tuple(ResistingSource(s, torque, SIGN_BAND * float(ref[s]))
                                   for s, torque in resisting),
                   steps=tuple(steps), faults=tuple(faults), loads=tuple(loads),
                   load_names=tuple(names), trip_time=trip, running=spec.start == "running")


NEEDS_DRIVER = ("the run's driver (operation.driver or transient.motor.at): its node's "
                "speed follows the driver's")
"""What a run lacks for a speed-following load without a driver (in a run such a load was a
constant torque, cos(order x 0), before it was refused)."""


def _events(spec: TransientSpec, resolve: Callable[[str, str], int],
            slot: Callable[[int], int], ratio: np.ndarray,
            ) -> tuple[list[StepSource], list[FaultSource], float | None]:
    """The steps and ramps, the short circuits and the earliest trip of ``spec.events``."""
    steps, faults, trip = [], [], None
    for name, e in spec.events.items():
        if e.kind == "trip":
            trip = e.start if trip is None else min(trip, e.start)
            continue
        assert e.at is not None  # validation: every event but a trip has a node
        dof = resolve(e.at, f"transient.events.{name}.at")
        s = slot(dof)
        # an event's torque is positive in its node's running direction
        sense = -1.0 if np.isfinite(ratio[dof]) and ratio[dof] < 0 else 1.0
        if e.kind in ("step", "ramp"):
            rise = e.rise if e.kind == "ramp" else 0.0
            assert e.torque is not None and rise is not None  # validation: a ramp's rise
            steps.append(StepSource(s, e.start, sense * e.torque, rise))
        else:
            assert e.base is not None and e.line_frequency_hz is not None
            assert e.time_constant is not None
            faults.append(FaultSource(s, e.start, sense * e.base,
                                      2 * np.pi * e.line_frequency_hz, e.amplitudes,
                                      e.time_constant))
    return steps, faults, trip
