"""The operating point (driver, speed, power) and the harmonic loads the train carries."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
from numpy.typing import ArrayLike

from .._frozen import FrozenDict, freeze_fields


@dataclass(frozen=True)
class SpeedRange:
    """An operating speed range [rpm] for a variable-speed drive."""

    min: float
    max: float


@dataclass(frozen=True)
class Operation:
    """The operating point: the driver node and its speed [rpm] (or speed range).

    ``power`` [W] is transmitted by the driver (static torques in every element);
    ``absorbed`` maps the nodes where it leaves a free (ungrounded) train to their shares
    (fractions summing to 1). ``line_frequency_hz`` [Hz]: the supply frequency of a motor
    fed from the grid; its electrical torques at 1x and 2x the line frequency are
    excitations of the resonance check (None: no electrical lines).
    """

    driver: str
    speed_rpm: float | SpeedRange
    power: float | None = None
    absorbed: dict[str, float] = field(default_factory=FrozenDict)
    line_frequency_hz: float | None = None

    def __post_init__(self) -> None:
        freeze_fields(self, "absorbed")

    @property
    def nominal_rpm(self) -> float:
        """The speed itself, or the top of the range."""
        s = self.speed_rpm
        return s.max if isinstance(s, SpeedRange) else s


@dataclass(frozen=True)
class SpeedTorque:
    """A torque amplitude [N m] that may depend on speed [rpm], and its evaluation.

    Three forms: a constant ``value`` (``at_speed_rpm`` None); a power law
    T = value (|n| / at_speed_rpm)^exponent; a table ``speeds_rpm`` -> ``values``,
    interpolated linearly and held constant beyond its ends.
    """

    value: float | None = None
    at_speed_rpm: float | None = None
    exponent: float = 0.0
    speeds_rpm: tuple[float, ...] | None = None
    values: tuple[float, ...] | None = None

    @property
    def constant(self) -> bool:
        return self.speeds_rpm is None and (self.at_speed_rpm is None or self.exponent == 0)

    def at(self, speed_rpm: ArrayLike) -> np.ndarray:
        """T [N m] at a speed or an array of speeds [rpm] (the sign of n is ignored)."""
        n = np.abs(np.asarray(speed_rpm, dtype=float))
        if self.speeds_rpm is not None:
            assert self.values is not None  # a table has values (its reader and checks)
            return np.asarray(np.interp(n, self.speeds_rpm, self.values))
        if self.at_speed_rpm is None or self.exponent == 0:
            return np.full_like(n, self.value)
        return self.value * (n / self.at_speed_rpm) ** self.exponent


@dataclass(frozen=True)
class TorqueLoad:
    """A harmonic torque at a node: amplitude ``torque`` (maybe speed-dependent, speeds of
    that node), at a fixed ``frequency_hz`` or at ``order`` times the node's speed; phase
    [rad]."""

    at: str
    torque: SpeedTorque
    frequency_hz: float | None = None
    order: float | None = None
    phase: float = 0.0


@dataclass(frozen=True)
class TransmissionError:
    """Transmission error amplitudes [m] of a mesh at its harmonics 1, 2, ...; phase [rad]
    (of every harmonic)."""

    mesh: str
    amplitudes: tuple[float, ...]
    phase: float = 0.0
