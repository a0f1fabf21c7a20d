"""The sides of a tuning: the gap each constrained mode must end in, for a choice of sides.

The modes a tuning constrains (the checked ones and a few just above the cut-off) are
classified once: a mode outside every band stays in its gap (``fixed``); a chosen mode that
violates the margin may leave its band by a side (``options``): ``"down"`` or ``"up"``, into
the gap below or above. Modes are constrained by number (the eigenvalues in ascending order),
so a side of a mode held in its band by a neighbour that no allowed parameter moves passes
it: ``"up past 1"`` puts the next eigenvalue into the gap above, beyond the neighbour, and the
neighbour's bounds one number lower (the two modes veer and swap their shapes).

Each gap is narrowed by the mode's estimated discretisation error e = (f_h - f_x) / f_x
(:mod:`torvib.tuning._estimate`): the frequency f_h and its converged estimate f_h / (1 + e)
both lie inside it.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

import numpy as np

from ..analysis._resonance_result import Resonance
from ._gaps import Gaps

Gap = tuple[float, float]

PASSED = 5e-3
"""Relative distance by which a chosen mode passes a neighbour that holds it in its band: the
eigenvalue that takes its shape lies this far beyond the neighbour's frequency. Closer, the
two shapes stay mixed and the pairing is ambiguous; a side then passes one neighbour more."""

ABOVE_CUTOFF = 3
"""Modes just above the cut-off that are kept above it (they must not fall into a band)."""


def parse(side: str) -> tuple[str, int]:
    """``"up past 2"`` -> ``("up", 2)``; ``"down"`` -> ``("down", 0)``."""
    base, _, passed = side.partition(" past ")
    return base, int(passed or 0)


def narrowed(gap: Gap, error: float) -> Gap:
    """The part (L', U') of a gap (L, U) where a mode of estimated discretisation error e lies
    with its converged estimate f / (1 + e): L' = L max(1, 1 + e), U' = U min(1, 1 + e)."""
    lo, hi = gap
    return lo * max(1.0, 1.0 + error), hi * min(1.0, 1.0 + error)


@dataclass(eq=False)
class Sides:
    """The constrained modes of a tuning, their gaps and the sides of the chosen ones.

    ``numbers``: the constrained modes (1-based, ascending); ``fixed``: number -> the gap a
    mode stays in; ``options``: number -> side -> the gap a violating chosen mode may enter;
    ``frequencies``: the original frequencies [Hz] of every mode; ``errors``: number -> the
    estimated discretisation error of the original model. ``options`` grows where a side
    passes a neighbour more (:meth:`pass_one_more`).
    """

    numbers: np.ndarray
    fixed: dict[int, Gap]
    options: dict[int, dict[str, Gap]]
    frequencies: np.ndarray
    errors: dict[int, float]

    def gap(self, number: int, side: str) -> Gap:
        """The gap a violating chosen mode may leave its band into, narrowed by its error."""
        return narrowed(self.options[number][side], self.errors.get(number, 0.0))

    def bounds(self, choice: Mapping[int, str],
               errors: Mapping[int, float] | None = None) -> dict[int, Gap]:
        """The gap of every constrained mode by number for a choice of sides, narrowed by
        ``errors`` (default the original model's)."""
        errors = self.errors if errors is None else errors
        out = dict(self.fixed)
        for n, side in choice.items():
            base, k = parse(side)
            step = 1 if base == "up" else -1
            moved = {m - step: out.pop(m) for m in (n + step * j for j in range(1, k + 1))
                     if m in out}
            out.pop(n, None)
            out.update(moved)
            lo, hi = self.options[n][side]
            if k:  # beyond the last neighbour passed
                f = float(self.frequencies[n + step * k - 1])
                lo, hi = (max(lo, f * (1 + PASSED)), hi) if step > 0 else \
                    (lo, min(hi, f * (1 - PASSED)))
            out[n + step * k] = (lo, hi)
        return {n: narrowed(gap, errors.get(n, 0.0)) for n, gap in out.items()}

    def possible(self, choice: Mapping[int, str]) -> bool:
        """Whether the order of the modes allows a choice: f_i <= f_j for i < j (a lower
        bound above a later mode's upper bound is impossible; so is leaving downwards from a
        band that starts at 0 Hz)."""
        bounds = self.bounds(choice)
        lows = [bounds[n][0] for n in sorted(bounds)]
        highs = [bounds[n][1] for n in sorted(bounds)]
        return not (any(lows[i] >= min(highs[i + 1:], default=math.inf)
                        for i in range(len(lows))) or any(hi <= 0 for hi in highs))

    def choices(self, sides: Mapping[int, Sequence[str]]) -> list[dict[int, str]]:
        """Every combination of the sides given per mode that the order of modes allows."""
        modes = sorted(sides)
        out = []
        for picked in itertools.product(*(sides[n] for n in modes)):
            choice = dict(zip(modes, picked, strict=True))
            if self.possible(choice):
                out.append(choice)
        return out

    def _edge(self, number: int, side: str, passed: int) -> float:
        """The bound (lower going up, upper going down) on the eigenvalue that holds a chosen
        mode's shape once it has passed ``passed`` neighbours: the gap's edge, beyond the last
        neighbour passed by :data:`PASSED`, narrowed by that eigenvalue's error."""
        step = 1 if side == "up" else -1
        lo, hi = self.options[number][side]
        holder = number + step * passed
        if passed:
            f = float(self.frequencies[holder - 1])
            lo, hi = (max(lo, f * (1 + PASSED)), hi) if step > 0 else \
                (lo, min(hi, f * (1 - PASSED)))
        lo, hi = narrowed((lo, hi), self.errors.get(holder if passed else number, 0.0))
        return lo if step > 0 else hi

    def cross_where_held(self, number: int, side: str,
                         reach: Callable[[int], tuple[float, float]]) -> None:
        """Let a chosen mode pass the neighbours that hold it in its band.

        "Mode 13 up" asks the 13th eigenvalue into the gap above. Where mode 14 lies below
        that gap too (in the band, or within the narrowing) and the allowed parameters cannot
        move it there (``reach``: its least and greatest relative change to first order,
        with a factor 2 to spare), mode 13 never gets there; the chosen mode's shape does, by
        passing mode 14, as mode 14: the side becomes "up past 1". Mode 15 is passed too
        where it lies below the bound on mode 14 (beyond mode 14 by :data:`PASSED`), and so on.
        """
        step = 1 if side == "up" else -1
        passed = 0
        while True:
            m = number + step * (passed + 1)
            if m not in self.numbers or m in self.options:
                break
            edge, f = self._edge(number, side, passed), float(self.frequencies[m - 1])
            if (f >= edge) if step > 0 else (f <= edge):
                break  # not in the way
            least, most = reach(m)
            need = edge / f - 1
            if (2 * most >= need) if step > 0 else (2 * least <= need):
                break  # it can follow: the modes move on together
            passed += 1
        if passed:
            gaps = self.options[number]
            gaps[f"{side} past {passed}"] = gaps.pop(side)

    def pass_one_more(self, number: int, side: str) -> str | None:
        """The side that passes one neighbour more than ``side`` (for a chosen mode left
        mixed with the neighbour it veers with), registered as an option; None where no
        constrained neighbour is left to pass."""
        base, k = parse(side)
        step = 1 if base == "up" else -1
        neighbour = number + step * (k + 1)
        if neighbour not in self.numbers or neighbour in self.options:
            return None
        wider = f"{base} past {k + 1}"
        self.options[number].setdefault(wider, self.options[number][side])
        return wider


def classify(before: Resonance, gaps: Gaps, targets: Sequence[int],
             errors: Mapping[int, float]) -> Sides:
    """The constrained modes of a tuning, the gap of each that must stay put, and the sides of
    each violating chosen mode (into the gaps next to the band it lies in, by its frequency
    or by its converged estimate)."""
    modes = before.modes
    checked = [c.mode for c in before.checks]
    flexible = [i + 1 for i in range(len(modes.eigenvalues)) if not modes.rigid[i]]
    above = [n for n in flexible if n not in checked
             and modes.frequencies_hz[n - 1] > before.max_frequency_hz]
    numbers = np.array(sorted(checked + above[:ABOVE_CUTOFF]), dtype=int)
    fixed: dict[int, Gap] = {}
    options: dict[int, dict[str, Gap]] = {}
    for n in map(int, numbers):
        f = float(modes.frequencies_hz[n - 1])
        check = before.check_of(n)
        interval = (gaps.interval_containing(f)
                    or gaps.interval_containing(f / (1 + errors.get(n, 0.0))))
        if interval is None:
            # outside every band at its nominal value (a band over parameter ranges may
            # still make it fail): it stays in its gap
            fixed[n] = gaps.gap_of(f)
        elif check is not None and not check.ok and n in targets:
            options[n] = gaps.neighbours(interval)
        # a violating mode that is not a target is left free: it cannot newly violate
    return Sides(numbers, fixed, options, np.asarray(modes.frequencies_hz), dict(errors))
