"""The torques acting in a transient run, as functions of time and of the nodes' motion.

Every source acts at one DOF (a "forced node"); the integrator evaluates all of them at once
from the angles and speeds of the forced nodes (dynamics.md 5):

- the motor at its node: a synchronous motor's asynchronous start T_avg(s) + T_p(s) sin(psi),
  psi = 2 (omega_line t - p phi_motor) (so that dpsi/dt = 2 s omega_line); an induction
  motor's T_avg(s); a time table T(t); in a ``running`` start of a synchronous motor, the
  static torque plus the synchronous stiffness and damping against the rotating field;
- resisting torques -sign(n) T(|n|) (the sign smoothed over a small band around standstill);
- events: steps, ramps, short circuits T_base sum_h a_h exp(-t'/tau) sin(h omega_line t'),
  trips (the motor switched off);
- the forced-response loads in the time domain: an order load T(n) cos(order phi_node + phase)
  follows the node's angle through a run-up, a fixed-frequency load T(n) cos(omega t + phase).
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from ..model._types import Model, Motor, SlipTable, SpeedTorque, TorqueLoad, TransientSpec

RPM = np.pi / 30.0
"""rad/s per rpm."""

SIGN_BAND = 1e-3
"""Half-width of the smoothed sign of a resisting torque, as a share of the node's
reference speed: below it the torque grows linearly with speed (no stick-slip jump)."""


def _interp(xs: list, ys: list):
    """Linear interpolation over increasing ``xs``, held at the ends (plain floats: a scalar
    np.interp costs more than the whole search over a short table)."""
    import bisect

    last = len(xs) - 1

    def at(x: float) -> float:
        if x <= xs[0]:
            return ys[0]
        if x >= xs[last]:
            return ys[last]
        i = bisect.bisect_right(xs, x)
        x0, x1 = xs[i - 1], xs[i]
        return ys[i - 1] + (ys[i] - ys[i - 1]) * (x - x0) / (x1 - x0)

    return at


def speed_function(torque: SpeedTorque) -> Callable[[float], float]:
    """A fast scalar form T(|n|) [N m] of a :class:`~torvib.model.SpeedTorque` (n in rpm)."""
    if torque.speeds_rpm is not None and torque.values is not None:
        table = _interp([float(x) for x in torque.speeds_rpm], [float(y) for y in torque.values])
        return lambda n: table(abs(n))
    assert torque.value is not None
    value = float(torque.value)
    if torque.at_speed_rpm is None or torque.exponent == 0:
        return lambda n: value
    at, exponent = float(torque.at_speed_rpm), float(torque.exponent)
    return lambda n: value * (abs(n) / at) ** exponent


def slip_function(table: SlipTable) -> Callable[[float], float]:
    """A fast scalar form of :meth:`~torvib.model.SlipTable.at`."""
    order = np.argsort(table.slip)
    s_tab = np.asarray(table.slip, dtype=float)[order]
    t_tab = np.asarray(table.torque, dtype=float)[order]
    slope = (t_tab[1] - t_tab[0]) / (s_tab[1] - s_tab[0])
    low, first = float(s_tab[0]), float(t_tab[0])
    lookup = _interp(s_tab.tolist(), t_tab.tolist())

    def at(s: float) -> float:
        if s < low:
            return first + slope * (s - low)
        return lookup(s)

    return at


@dataclass(frozen=True, eq=False)
class Sources:
    """All torques of a run, evaluated at the forced DOFs ``dofs``.

    ``local[i]`` is the position in ``dofs`` of source i's node. ``reference_rpm`` per forced
    DOF is its speed when the driver turns at its reference speed (for the sign band).
    """

    spec: TransientSpec
    dofs: np.ndarray
    motor_slot: int | None
    motor: Motor | None
    synchronous_rpm: float | None
    reference_rpm: np.ndarray
    resisting: list = field(default_factory=list)      # (slot, SpeedTorque)
    steps: list = field(default_factory=list)          # (slot, start, torque, rise or 0)
    faults: list = field(default_factory=list)         # (slot, start, base, omega, amps, tau)
    loads: list = field(default_factory=list)          # (slot, TorqueLoad)
    load_names: tuple = ()
    trip_time: float | None = None
    running: bool = False
    static_motor_torque: float = 0.0
    motor_angle0: float = 0.0
    _average: Any = field(default=None, init=False)
    _pulsating: Any = field(default=None, init=False)
    _table: Any = field(default=None, init=False)
    _resisting_fn: list = field(default_factory=list, init=False)
    _load_fn: list = field(default_factory=list, init=False)

    def __post_init__(self) -> None:
        m = self.motor
        if m is not None and m.average_torque is not None:
            object.__setattr__(self, "_average", slip_function(m.average_torque))
            if m.pulsating_torque is not None:
                object.__setattr__(self, "_pulsating", slip_function(m.pulsating_torque))
        if m is not None and m.kind == "table":
            assert m.times is not None and m.torques is not None
            object.__setattr__(self, "_table", _interp(list(m.times), list(m.torques)))
        self._resisting_fn.extend((slot, speed_function(t),
                                   SIGN_BAND * float(self.reference_rpm[slot]))
                                  for slot, t in self.resisting)
        self._load_fn.extend((slot, speed_function(load.torque), load)
                             for slot, load in self.loads)

    @property
    def breakpoints(self) -> list[float]:
        """Times where a torque jumps or changes its law (the integrator restarts there)."""
        times = [s[1] for s in self.steps] + [s[1] + s[3] for s in self.steps if s[3]]
        times += [f[1] for f in self.faults]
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
        for _, _, _, omega, amps, _ in self.faults:
            f = max(f, len(amps) * omega / (2 * np.pi))
        for slot, load in self.loads:
            if load.frequency_hz is not None:
                f = max(f, load.frequency_hz)
            elif load.order is not None:
                ratio = self.reference_rpm[slot] / max(self.reference_rpm[self.motor_slot or 0],
                                                       1e-300)
                f = max(f, load.order * abs(ratio) * max_driver_rpm / 60.0)
        for _, _, _, rise in self.steps:
            if rise:
                f = max(f, 1.0 / rise)
        return f

    def motor_torque(self, t: float, phi: float, omega: float) -> float:
        """The motor's torque [N m] at time t, rotor angle phi [rad], speed omega [rad/s]."""
        m = self.motor
        if m is None or (self.trip_time is not None and t >= self.trip_time):
            return 0.0
        if m.kind == "table":
            return self._table(t)
        assert self.synchronous_rpm is not None and m.line_frequency_hz is not None
        assert m.pole_pairs is not None
        omega_sync = self.synchronous_rpm * RPM
        if self.running and m.kind == "synchronous":
            lag = omega_sync * t - (phi - self.motor_angle0)
            return (self.static_motor_torque + m.synchronous_stiffness * lag
                    + m.synchronous_damping * (omega_sync - omega))
        slip = 1.0 - omega / omega_sync
        torque = self._average(slip)
        if self._pulsating is not None:
            omega_line = 2 * math.pi * m.line_frequency_hz
            psi = 2.0 * (omega_line * t - m.pole_pairs * phi)
            torque += self._pulsating(slip) * math.sin(psi)
        return torque

    def torques(self, t: float, phi: np.ndarray, omega: np.ndarray) -> np.ndarray:
        """Torques [N m] at the forced DOFs for their angles [rad] and speeds [rad/s]."""
        phi = phi.tolist()
        omega = omega.tolist()
        out = [0.0] * len(phi)
        if self.motor_slot is not None:
            out[self.motor_slot] += self.motor_torque(t, phi[self.motor_slot],
                                                      omega[self.motor_slot])
        for slot, torque, band in self._resisting_fn:
            n = omega[slot] / RPM
            out[slot] -= torque(n) * min(max(n / band, -1.0), 1.0)
        for slot, start, value, rise in self.steps:
            if t >= start:
                out[slot] += value * (min((t - start) / rise, 1.0) if rise else 1.0)
        for slot, start, base, omega_line, amps, tau in self.faults:
            if t >= start:
                tp = t - start
                decay = math.exp(-tp / tau)
                out[slot] += base * decay * sum(a * math.sin((h + 1) * omega_line * tp)
                                                for h, a in enumerate(amps))
        for slot, torque, load in self._load_fn:
            amplitude = torque(omega[slot] / RPM)
            if load.frequency_hz is not None:
                angle = 2 * math.pi * load.frequency_hz * t
            else:
                angle = load.order * phi[slot]
            out[slot] += amplitude * math.cos(angle + load.phase)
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
            assert e.torque is not None
            steps.append((s, e.start, sense * e.torque, e.rise if e.kind == "ramp" else 0.0))
        else:
            assert e.base is not None and e.line_frequency_hz is not None
            faults.append((s, e.start, sense * e.base, 2 * np.pi * e.line_frequency_hz,
                           e.amplitudes, e.time_constant))
    loads, names = [], []
    for name, load in model.loads.items():
        if isinstance(load, TorqueLoad) and (spec.loads is None or name in spec.loads):
            loads.append((slot(resolve(load.at, f"loads.{name}.at")), load))
            names.append(name)
    index = np.array(dofs, dtype=np.intp)
    ref = np.abs(ratio[index]) * reference_rpm if len(index) else np.zeros(0)
    ref = np.where(np.isfinite(ref) & (ref > 0), ref, max(reference_rpm, 1.0))
    return Sources(spec=spec, dofs=index, motor_slot=motor_slot, motor=motor,
                   synchronous_rpm=None if motor is None else motor.synchronous_rpm,
                   reference_rpm=ref, resisting=resisting, steps=steps, faults=faults,
                   loads=loads, load_names=tuple(names), trip_time=trip,
                   running=spec.start == "running")
