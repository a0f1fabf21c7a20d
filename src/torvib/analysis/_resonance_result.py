"""The result of a resonance check: one verdict per checked mode, the modes left out.

:class:`Resonance` holds the excitations, the margin and cut-off the check used, the signed
margin of every checked mode against every excitation (see :data:`MARGIN_DEFINITION`) and,
per mode, the nearest excitation (:class:`ModeCheck`); :class:`LeftOut` says why a mode was
not checked.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model._records import Tabular
from ._bands import FrequencyBands
from ._excitations import Excitations
from ._margins import MARGIN_DEFINITION
from ._modal import Modes


@dataclass(frozen=True)
class ModeCheck:
    """The check of one mode against its nearest excitation.

    Attributes
    ----------
    mode : int
        1-based mode number.
    frequency_hz : float
        Eigenfrequency [Hz] of the model as given.
    low_hz, high_hz : float
        The mode's band [Hz] over the parameter ranges (both equal ``frequency_hz`` without).
    nearest_excitation : str
        Name of the excitation with the smallest |margin| (the first of several at 0).
    excitation_index : int
        Its index in ``Resonance.excitations.lines``.
    excitation_hz : float
        The point [Hz] of that excitation's band nearest the mode.
    excitation_low_hz, excitation_high_hz : float
        That excitation's band [Hz] over the operating speeds.
    margin : float
        Signed margin against it (a fraction; see :data:`MARGIN_DEFINITION`).
    ok : bool
        |margin| > separation margin.
    dominant : tuple of (str, float)
        Elements with the largest shares of the mode's strain energy.
    """

    mode: int
    frequency_hz: float
    low_hz: float
    high_hz: float
    nearest_excitation: str
    excitation_index: int
    excitation_hz: float
    excitation_low_hz: float
    excitation_high_hz: float
    margin: float
    ok: bool
    dominant: tuple[tuple[str, float], ...]


@dataclass(frozen=True)
class LeftOut:
    """A mode not checked; ``reason``: ``"rigid-body mode"``, ``"above the cut-off"``,
    ``"no excitations"`` (the model has none to check against) or ``"lost in round-off"``
    (an ill-conditioned model: the mode's frequency carries no digit, and the check is
    incomplete)."""

    mode: int
    frequency_hz: float
    reason: str


@dataclass(frozen=True, eq=False)
class Resonance(Tabular):
    """Result of a resonance check.

    Attributes
    ----------
    excitations : Excitations
        The excitation lines and the operating speed(s).
    separation_margin : float
        m, a fraction.
    max_frequency_hz : float
        Cut-off [Hz]: modes whose band lies wholly above it are left out.
    max_frequency_default : bool
        True where the cut-off is the default (1 + m) x the highest excitation.
    checks : tuple of ModeCheck
        One per checked mode, in mode order.
    margins : numpy.ndarray
        ``len(checks) x len(excitations)``: signed margin of every checked mode against every
        excitation.
    left_out : tuple of LeftOut
        Rigid-body modes and modes above the cut-off.
    modes : Modes
        The nominal modes.
    bands : FrequencyBands
        Each mode's band over the parameter ranges (zero width without ranges).
    complete : bool
        False where fewer modes were computed than reach the cut-off (a sparse solution with
        too few modes): modes above the highest computed one are unchecked.
    """

    excitations: Excitations
    separation_margin: float
    max_frequency_hz: float
    max_frequency_default: bool
    checks: tuple[ModeCheck, ...]
    margins: np.ndarray
    left_out: tuple[LeftOut, ...]
    modes: Modes
    bands: FrequencyBands
    complete: bool

    definition = MARGIN_DEFINITION

    def __repr__(self) -> str:
        return self.short_repr()

    def summary(self) -> str:
        return (f"{len(self.violations)} of {len(self.checks)} checked modes violate the "
                f"{100 * self.separation_margin:g} % margin "
                f"({len(self.excitations)} excitations, cut-off {self.max_frequency_hz:.4g} Hz)")

    def records(self) -> list[dict]:
        """One row a checked mode, in mode order."""
        return [{"mode": c.mode, "frequency_hz": c.frequency_hz,
                 "nearest_excitation": c.nearest_excitation, "excitation_hz": c.excitation_hz,
                 "margin": c.margin, "ok": c.ok} for c in self.checks]

    @property
    def violations(self) -> tuple[ModeCheck, ...]:
        """The checks that fail, in mode order."""
        return tuple(c for c in self.checks if not c.ok)

    @property
    def ok(self) -> bool:
        """True when every checked mode keeps the margin (and the check is complete)."""
        return self.complete and not self.violations

    def violated_by(self, mode: int) -> tuple[tuple[str, float], ...]:
        """Every excitation whose margin a checked mode violates, as (name, signed margin),
        nearest first (the first is the check's ``nearest_excitation`` where it fails);
        empty for a mode that keeps the margin or was left out.

        A mode may lie within the margin of several excitations (the mill's mode 2: 4.0 %
        below the girth mesh and 9.9 % above the 50 Hz line); the check names the nearest.
        """
        for k, c in enumerate(self.checks):
            if c.mode == mode:
                row = self.margins[k]
                names = self.excitations.names
                failing = np.flatnonzero(np.abs(row) <= self.separation_margin)
                order = sorted(failing, key=lambda j: (abs(row[j]), j))
                return tuple((names[j], float(row[j])) for j in order)
        return ()

    def check_of(self, mode: int) -> ModeCheck | None:
        """The check of a 1-based mode number, None where it was left out."""
        for c in self.checks:
            if c.mode == mode:
                return c
        return None
