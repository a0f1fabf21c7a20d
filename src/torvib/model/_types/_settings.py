"""Model-wide sections that are no part of the train: global damping, and the settings of
the resonance check and of tuning."""

from __future__ import annotations

from dataclasses import dataclass, field

from .._frozen import FrozenDict, freeze_fields


@dataclass(frozen=True)
class Excitation:
    """A fixed excitation frequency [Hz] given by the user, with its harmonics 1..n."""

    frequency_hz: float
    harmonics: int = 1


@dataclass(frozen=True)
class Order:
    """An excitation at ``order`` times the speed of a node (or of a ground gear)."""

    of: str
    order: float


@dataclass(frozen=True)
class ResonanceSpec:
    """Settings of the resonance check (the file's ``resonance`` section).

    ``separation_margin`` is a fraction (0.1 for 10 %); ``ranges`` maps a parameter path to
    its (low, high) bounds in SI units.
    """

    mesh_harmonics: int = 3
    separation_margin: float = 0.10
    running_orders: tuple[float, ...] = (1.0, 2.0)
    frequencies: dict[str, Excitation] = field(default_factory=FrozenDict)
    orders: dict[str, Order] = field(default_factory=FrozenDict)
    max_frequency_hz: float | None = None
    ranges: dict[str, tuple[float, float]] = field(default_factory=FrozenDict)

    def __post_init__(self) -> None:
        if not isinstance(self.ranges, FrozenDict):
            object.__setattr__(self, "ranges", FrozenDict(
                (k, tuple(v)) for k, v in self.ranges.items()))
        freeze_fields(self, "running_orders", "frequencies", "orders")


@dataclass(frozen=True)
class Variable:
    """A design parameter that tuning may change: bounds [SI], optional step, weight.

    ``step`` makes the parameter discrete (values on multiples of ``step``); ``weight``
    scales its relative change in the tuning objective.
    """

    low: float
    high: float
    step: float | None = None
    weight: float = 1.0


@dataclass(frozen=True)
class TuningSpec:
    """Settings of ``torvib tune`` (the file's ``tuning`` section).

    ``vary`` maps a full parameter path to its :class:`Variable`; ``modes`` are the 1-based
    modes that must clear the margin (None: every violating checked mode); ``margin`` is a
    fraction (None: the resonance section's).
    """

    vary: dict[str, Variable] = field(default_factory=FrozenDict)
    modes: tuple[int, ...] | None = None
    margin: float | None = None

    def __post_init__(self) -> None:
        freeze_fields(self, "vary", "modes")


@dataclass(frozen=True)
class Damping:
    """Global damping (the file's ``damping`` section).

    ``modal``: the damping ratio zeta of every flexible mode (None: no modal damping);
    ``modal_modes``: ratios of single modes by 1-based mode number (rigid-body modes
    counted), overriding ``modal``; ``rayleigh_mass`` a [1/s] and ``rayleigh_stiffness``
    b [s]: C += a M + b K.
    """

    modal: float | None = None
    modal_modes: dict[int, float] = field(default_factory=FrozenDict)
    rayleigh_mass: float = 0.0
    rayleigh_stiffness: float = 0.0

    def __post_init__(self) -> None:
        freeze_fields(self, "modal_modes")

    @property
    def has_modal(self) -> bool:
        return self.modal is not None or bool(self.modal_modes)

    def modal_ratio(self, mode: int) -> float:
        """zeta of 1-based mode ``mode`` (0 where no modal damping is given for it)."""
        return self.modal_modes.get(mode, self.modal if self.modal is not None else 0.0)
