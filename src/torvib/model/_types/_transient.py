"""The ``transient`` section's dataclasses: motor, resisting torques, events, the ground
gears, the run's settings and its cases, and the materials' S-N curve (``fatigue``).

A transient run (dynamics.md section 5) starts from rest or from the steady running state
and integrates the equations of motion under a driving motor, resisting torques and events.
Everything here is SI (speeds in rpm, as everywhere in the model); nothing computes.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ...errors import ModelError
from .._frozen import freeze_fields
from ._operation import SpeedTorque

MOTOR_KINDS = ("synchronous", "induction", "table")
EVENT_KINDS = ("step", "ramp", "short_circuit", "trip")


@dataclass(frozen=True)
class Fatigue:
    """An S-N curve in shear (Basquin) with Goodman's mean-stress correction.

    N = cycles (stress_amplitude / tau_a,eq)^exponent with tau_a,eq = tau_a / (1 - |tau_m| /
    ultimate_strength) (dynamics.md section 6); stresses in Pa.
    """

    stress_amplitude: float
    cycles: float
    exponent: float
    ultimate_strength: float


@dataclass(frozen=True)
class SlipTable:
    """A torque [N m] over the slip s = 1 - n / n_sync, interpolated linearly."""

    slip: tuple[float, ...]
    torque: tuple[float, ...]

    def at(self, slip: float | np.ndarray) -> np.ndarray:
        """T(s); beyond the table, held at its end values (standstill side, s > 1) or
        continued along its last segment (s below the smallest tabulated slip)."""
        order = np.argsort(self.slip)
        s_tab = np.asarray(self.slip, dtype=float)[order]
        t_tab = np.asarray(self.torque, dtype=float)[order]
        s = np.asarray(slip, dtype=float)
        value = np.interp(s, s_tab, t_tab)
        if len(s_tab) >= 2 and s_tab[1] > s_tab[0]:
            slope = (t_tab[1] - t_tab[0]) / (s_tab[1] - s_tab[0])
            value = np.where(s < s_tab[0], t_tab[0] + slope * (s - s_tab[0]), value)
        return value


@dataclass(frozen=True)
class Motor:
    """The driving torque of a transient run, at node ``at`` (default: operation.driver).

    ``kind`` ``"synchronous"``: asynchronous start, T = T_avg(s) + T_p(s) sin(psi) with
    psi = 2 (omega_line t - p phi_motor) (dynamics.md section 5); ``"induction"``: T_avg(s) only;
    ``"table"``: T(t) from ``times`` [s] and ``torques`` [N m], linear.

    In a ``running`` start a synchronous motor runs in synchronism: it gives the static
    torque plus ``synchronous_stiffness`` [N m/rad] times the lag of its rotor behind the
    rotating field and ``synchronous_damping`` [N m s/rad] times its slip speed (both 0 when
    not given: a constant torque).
    """

    kind: str
    at: str | None = None
    line_frequency_hz: float | None = None
    pole_pairs: int | None = None
    average_torque: SlipTable | None = None
    pulsating_torque: SlipTable | None = None
    times: tuple[float, ...] | None = None
    torques: tuple[float, ...] | None = None
    synchronous_stiffness: float = 0.0
    synchronous_damping: float = 0.0

    @property
    def synchronous_rpm(self) -> float | None:
        """n_sync = 60 f_line / p [rpm] (None for a time table)."""
        if self.line_frequency_hz is None or self.pole_pairs is None:
            return None
        return 60.0 * self.line_frequency_hz / self.pole_pairs


@dataclass(frozen=True)
class ResistingTorque:
    """A torque opposing the motion of node ``at``: -sign(n) T(|n|), n the node's speed."""

    at: str
    torque: SpeedTorque


@dataclass(frozen=True)
class TransientEvent:
    """A torque added at node ``at`` from time ``start`` [s].

    ``step``: ``torque`` [N m] from ``start`` on; ``ramp``: rising linearly to ``torque``
    over ``rise`` [s]; ``short_circuit``: base sum_h a_h exp(-t'/tau) sin(h omega_line t'),
    t' = t - start; ``trip``: the motor is switched off at ``start`` (no ``at``).
    """

    kind: str
    start: float
    at: str | None = None
    torque: float | None = None
    rise: float | None = None
    line_frequency_hz: float | None = None
    amplitudes: tuple[float, ...] = ()
    time_constant: float | None = None
    base: float | None = None


@dataclass(frozen=True)
class GroundGears:
    """The gears on the ground (a mill's girth gear) turning as one rigid body in the run:
    a node ``name`` of inertia [kg m^2], to which resisting torques may be applied."""

    inertia: float
    name: str = "ground_gears"


@dataclass(frozen=True)
class TransientSpec:
    """The file's ``transient`` section (see docs/transient.md).

    ``until_speed`` is a fraction of the driver's synchronous speed (of operation.speed for
    a table motor); ``rtol`` the integrator's relative error bound; ``modes_up_to_hz`` the
    highest eigenfrequency integrated dynamically (None: automatic); ``events_required``
    the number of such events the shafts must survive (``--strict``); ``fatigue_safety``
    divides the allowable number of events; ``loads`` names the torque loads of the model's
    ``loads`` section applied in the run (None: all of them); ``integrator`` ``"DOP853"``
    (explicit, the default) or ``"Radau"`` (implicit, for a stiff reduced model: a high
    ``modes_up_to``).
    """

    start: str = "rest"
    duration: float = 1.0
    until_speed: float | None = None
    motor: Motor | None = None
    resisting: dict[str, ResistingTorque] = field(default_factory=dict)
    events: dict[str, TransientEvent] = field(default_factory=dict)
    output_step: float | None = None
    rtol: float | None = None
    modes_up_to_hz: float | None = None
    ground_gears: GroundGears | None = None
    events_required: float | None = None
    fatigue_safety: float = 1.0
    loads: tuple[str, ...] | None = None
    integrator: str = "DOP853"
    cases: dict[str, TransientSpec] = field(default_factory=dict)

    def __post_init__(self) -> None:
        freeze_fields(self, "resisting", "events", "cases")

    def case(self, name: str | None) -> TransientSpec:
        """The run named ``name`` (None: the section's own run)."""
        if name is None:
            return self
        if name not in self.cases:
            known = ", ".join(self.cases) or "none defined"
            raise ModelError(f"no transient case '{name}' (cases: {known})",
                             path="transient.cases")
        return self.cases[name]
