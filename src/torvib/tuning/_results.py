"""The result of a tuning: the changed parameters, the modes left in a band, the verdict."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..analysis._resonance_result import ModeCheck, Resonance
from ..model._records import Tabular
from ..model._types import Model


@dataclass(frozen=True)
class Change:
    """One tuned parameter: initial and tuned value [SI], its bounds, step and weight."""

    path: str
    unit: str
    initial: float
    tuned: float
    low: float
    high: float
    step: float | None
    weight: float

    @property
    def field(self) -> str:
        return self.path.rpartition(".")[2]

    @property
    def relative(self) -> float:
        """(tuned - initial) / initial."""
        return (self.tuned - self.initial) / self.initial

    @property
    def at_bound(self) -> str | None:
        """``"low"`` or ``"high"`` where the tuned value sits on a bound."""
        tol = 1e-6 * (self.high - self.low)
        if self.tuned <= self.low + tol:
            return "low"
        if self.tuned >= self.high - tol:
            return "high"
        return None


@dataclass(frozen=True)
class Uncleared:
    """A chosen mode that the tuning could not clear, and why."""

    mode: int
    frequency_hz: float
    tuned_frequency_hz: float
    margin: float
    reason: str


@dataclass(frozen=True, eq=False)
class Tuning(Tabular):
    """The outcome of :func:`tune`.

    Attributes
    ----------
    feasible : bool
        True when the exact re-analysis of the tuned model shows every chosen mode outside
        every exclusion band, its converged estimate included, and no new violation.
    model : Model
        The tuned model (the best compromise when not feasible).
    changes : tuple of Change
    targets : tuple of int
        The chosen modes (1-based numbers of the original model).
    before, after : Resonance
        Exact resonance checks of the original and the tuned model, with the discretisation
        estimate included: each checked mode's band (``low_hz``, ``high_hz``) reaches from
        its frequency to its converged estimate, and its margin is that band's
        (:mod:`torvib.tuning._estimate`).
    pairing : numpy.ndarray
        For each mode of ``before`` (0-based), the index of the same mode (by shape, MAC) in
        ``after``; ``pairing_mac`` the MAC of each pair.
    uncleared : tuple of Uncleared
    new_violations : tuple of int
        Modes of the tuned model (1-based) that violate the margin while their counterparts
        in the original model kept it.
    objective : float
        sum_j w_j x_j^2 of the tuned values.
    problems : int
        Side choices solved; ``evaluations``: exact modal analyses done by the optimiser.
    before_converged_hz, after_converged_hz : numpy.ndarray
        Richardson's estimate of each mode's converged frequency [Hz] (every shaft element
        halved), per mode of ``before.modes`` and ``after.modes``; NaN where not estimated.
    """

    feasible: bool
    model: Model
    changes: tuple[Change, ...]
    targets: tuple[int, ...]
    before: Resonance
    after: Resonance
    pairing: np.ndarray
    pairing_mac: np.ndarray
    uncleared: tuple[Uncleared, ...]
    new_violations: tuple[int, ...]
    objective: float
    problems: int
    evaluations: int
    before_converged_hz: np.ndarray
    after_converged_hz: np.ndarray

    def __repr__(self) -> str:
        return self.short_repr()

    def summary(self) -> str:
        state = "feasible" if self.feasible else "not feasible"
        return (f"{state}, {len(self.changes)} parameter(s), modes "
                f"{', '.join(map(str, self.targets)) or 'none'} to clear")

    def records(self) -> list[dict]:
        """One row a changed parameter."""
        return [{"parameter": c.path, "initial": c.initial, "tuned": c.tuned, "unit": c.unit,
                 "relative_change": c.relative, "low": c.low, "high": c.high,
                 "at_bound": c.at_bound} for c in self.changes]

    @property
    def still_violating(self) -> tuple[int, ...]:
        """Checked modes of the original model (1-based) whose tuned counterparts violate the
        margin, chosen or not (the new violations of modes without a checked counterpart are
        ``new_violations``)."""
        return tuple(c.mode for c in self.before.checks
                     if (after := self.after_of(c.mode)) is not None and not after.ok)

    def after_of(self, mode: int) -> ModeCheck | None:
        """The check of the tuned model's counterpart of original mode ``mode`` (1-based)."""
        return self.after.check_of(int(self.pairing[mode - 1]) + 1)


__all__ = ["Change", "Tuning", "Uncleared"]
