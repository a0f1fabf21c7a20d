"""The verdict on a tuning's candidate: each chosen mode cleared or not, new violations, rank.

A candidate is a set of parameter values that was re-analysed exactly (its resonance check
with the discretisation estimate included, :mod:`torvib.tuning._estimate`); its modes are
paired with the original ones by shape (MAC), so that the verdict follows a physical mode, not
a mode number.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..analysis._pairing import paired_mac
from ..analysis._resonance_result import Resonance
from ._estimate import Estimated
from ._setup import Setup

MAC_CLEARED = 0.8
"""The least MAC between a chosen mode and its tuned counterpart for the mode to count as
cleared: below it the pairing is ambiguous (the mode may have become another one)."""


@dataclass(frozen=True, eq=False)
class Candidate:
    """One exactly re-analysed point: its values [SI], objective, check, pairing, verdict."""

    values: np.ndarray
    objective: float
    result: Resonance
    pairing: np.ndarray
    pairing_mac: np.ndarray
    target_fails: tuple[int, ...]
    new_violations: tuple[int, ...]
    worst_target_margin: float
    estimate: Estimated
    choice: dict[int, str] = field(default_factory=dict)  # {} for the original model

    @property
    def rank(self) -> tuple:
        """Fewest violations (chosen modes left in a band plus new ones), then fewer new
        ones, then (where some are left) the largest worst margin of the chosen modes, then
        the smallest change."""
        violations = len(self.target_fails) + len(self.new_violations)
        return (violations, len(self.new_violations),
                -self.worst_target_margin if violations else 0.0, self.objective)

    def counterpart(self, number: int) -> int:
        """The tuned mode (1-based) paired by shape with original mode ``number``."""
        return int(self.pairing[number - 1]) + 1

    def margin_after(self, number: int) -> float:
        """The margin of the counterpart of original mode ``number`` (inf: above the
        cut-off)."""
        check = self.result.check_of(self.counterpart(number))
        return check.margin if check is not None else math.inf

    def ambiguous(self, number: int) -> str:
        """The reason a mode is not cleared where its pairing is ambiguous (else '')."""
        value = float(self.pairing_mac[number - 1])
        check = self.result.check_of(self.counterpart(number))
        if value >= MAC_CLEARED or (check is not None and not check.ok):
            return ""
        return (f"its tuned counterpart is ambiguous: the best pairing by shape has MAC "
                f"{value:.2f}, below {MAC_CLEARED:g}, so it may have turned into another mode")

    def fails_by_estimate(self, number: int) -> bool:
        """Whether original mode ``number``'s counterpart keeps the margin at its frequency
        but not with its converged estimate."""
        return self.estimate.fails_by_estimate(self.counterpart(number))


def judge(setup: Setup, estimate: Estimated, values: np.ndarray,
          choice: dict[int, str] | None = None) -> Candidate:
    """The verdict on one exactly re-analysed candidate, against the original modes (MAC),
    its modes judged with their converged estimates."""
    before, targets, separation = setup.before, setup.targets, setup.separation
    result = estimate.result
    pairing, pairing_mac = paired_mac(before.modes, result.modes)
    fails, margins = [], []
    for number in targets:
        check = result.check_of(int(pairing[number - 1]) + 1)
        margin = check.margin if check is not None else math.inf
        margins.append(abs(margin) - separation)
        # A mode counts as cleared only where its tuned counterpart is certain: MAC of the
        # pair at least MAC_CLEARED (above 0.5 no other mode can pair as well).
        if (check is not None and not check.ok) or pairing_mac[number - 1] < MAC_CLEARED:
            fails.append(number)
    inverse = {int(after): i for i, after in enumerate(pairing)}
    new = []
    for check in result.violations:
        original = before.check_of(inverse.get(check.mode - 1, -1) + 1)
        if original is None or original.ok:
            if inverse.get(check.mode - 1, -1) + 1 not in targets:
                new.append(check.mode)
    return Candidate(values, setup.problem.objective(values), result, pairing, pairing_mac,
                     tuple(fails), tuple(new), min(margins) if margins else math.inf,
                     estimate, choice or {})
