"""The gaps between exclusion bands: where on the frequency axis a mode clears the margin.

Every excitation's band widened by the separation margin is an exclusion interval; merged,
they split the axis into open gaps, and a mode that must clear a band leaves it into the gap
below or the gap above (:mod:`torvib.tuning._tune`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..analysis._resonance_result import Resonance


@dataclass(frozen=True, eq=False)
class Gaps:
    """Closed exclusion intervals [f_lo (1 - m), f_hi (1 + m)], merged and sorted [Hz].

    Compares by identity (it holds an array).
    """

    intervals: np.ndarray

    def interval_containing(self, f: float) -> tuple[float, float] | None:
        for lo, hi in self.intervals:
            if lo <= f <= hi:
                return float(lo), float(hi)
        return None

    def gap_of(self, f: float) -> tuple[float, float]:
        """The open gap (L, U) holding f (f outside every interval)."""
        below = [hi for lo, hi in self.intervals if hi < f]
        above = [lo for lo, hi in self.intervals if lo > f]
        return (max(below) if below else 0.0), (min(above) if above else math.inf)

    def neighbours(self, interval: tuple[float, float]) -> dict[str, tuple[float, float]]:
        """The gaps just below and just above an interval."""
        lo, hi = interval
        below = [h for _, h in self.intervals if h < lo]
        above = [low for low, _ in self.intervals if low > hi]
        return {"down": (max(below) if below else 0.0, lo),
                "up": (hi, min(above) if above else math.inf)}


def exclusion_gaps(result: Resonance) -> Gaps:
    """Merged exclusion intervals of a resonance result's excitations and margin.

    Every excitation's band [f_lo, f_hi] is widened by the separation margin m to
    [f_lo (1 - m), f_hi (1 + m)]; overlapping intervals are merged. A mode clears the margin
    where it lies in a gap between them.

    Parameters
    ----------
    result : Resonance
        A resonance check (:func:`torvib.resonance`): its excitations and separation margin.

    Returns
    -------
    Gaps
        ``intervals``: the merged exclusion intervals, ``k x 2`` [Hz], ascending;
        :meth:`Gaps.interval_containing` and :meth:`Gaps.gap_of` locate a frequency.

    Examples
    --------
    The mill's mode 2 (54.93 Hz) lies in the bands of the 50 Hz line and of the girth gear
    mesh (57.2 Hz), merged (margin 10 %: 45 Hz to 57.2 x 1.1 Hz):

    >>> check = torvib.resonance(torvib.load("examples/mill-side-drive.yaml"))
    >>> gaps = torvib.exclusion_gaps(check)
    >>> [round(f, 2) for f in gaps.interval_containing(54.93)]
    [45.0, 62.93]
    """
    m = result.separation_margin
    exc = result.excitations
    raw = sorted(zip(exc.low_hz * (1 - m), exc.high_hz * (1 + m), strict=True))
    merged: list[list[float]] = []
    for lo, hi in raw:
        if merged and lo <= merged[-1][1]:
            merged[-1][1] = max(merged[-1][1], hi)
        else:
            merged.append([lo, hi])
    return Gaps(np.array(merged).reshape(-1, 2))
