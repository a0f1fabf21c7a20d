"""The discretisation estimate in a tuning's verdict: each mode as the band from its frequency
to its converged one.

A shaft element's frequency error is O(h^2) (theory.md section 2); Richardson's estimate from
a solution with every shaft element halved (:func:`torvib.analysis._convergence.convergence`)
gives each mode's converged frequency f_x. A tuning places a mode just beyond a band edge (by
:data:`~torvib.tuning._problem.INSIDE`, 0.01 %), far closer than the error of a usual
discretisation (0.1 % to 1 %): judged by its frequency f_h alone, a mode "cleared" at +10.01 %
could lie at +9.7 % once converged. So the verdict takes every checked mode as the band
between f_h and f_x (widening a band over parameter ranges by the same ratio) and checks that
band against the excitations: a mode clears only where its frequency and its converged
estimate both keep the margin.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from ..analysis._convergence import convergence
from ..analysis._resonance import check
from ..analysis._resonance_result import Resonance
from ._sides import ABOVE_CUTOFF


@dataclasses.dataclass(frozen=True, eq=False)
class Estimated:
    """A resonance check with the discretisation estimate included.

    ``result``: the check with each estimated mode's band reaching from its frequency to its
    converged estimate; ``nominal``: the check of the frequencies alone; ``converged_hz``:
    f_x [Hz] per mode of ``result.modes`` (NaN where not estimated); ``relative_error``:
    (f_h - f_x) / f_x per mode (0 where not estimated).
    """

    result: Resonance
    nominal: Resonance
    converged_hz: np.ndarray
    relative_error: np.ndarray

    def fails_by_estimate(self, number: int) -> bool:
        """Whether a mode (1-based) keeps the margin at its frequency but not with its
        converged estimate."""
        judged, nominal = self.result.check_of(number), self.nominal.check_of(number)
        return judged is not None and not judged.ok and (nominal is None or nominal.ok)

    def error_of(self, number: int) -> float:
        """The estimated relative error of a 1-based mode (0 where not estimated)."""
        return float(self.relative_error[number - 1]) if number <= len(self.relative_error) \
            else 0.0


def _estimated_numbers(result: Resonance) -> list[int]:
    """The checked modes and the few just above the cut-off that the tuning constrains (a
    mode left out at f_h may fall below the cut-off, into a band, at its converged f_x)."""
    above = [x.mode for x in result.left_out if x.reason == "above the cut-off"]
    return sorted([c.mode for c in result.checks] + above[:ABOVE_CUTOFF])


def with_estimate(result: Resonance) -> Estimated:
    """``result`` judged again with every checked mode (and the few just above the cut-off)
    as the band between its frequency and its converged estimate.

    Without shafts (springs and disks only) the estimate is the frequency itself and the
    check is ``result``'s.
    """
    modes = result.modes
    n = len(modes.eigenvalues)
    converged, error = np.full(n, np.nan), np.zeros(n)
    numbers = _estimated_numbers(result)
    if not numbers:
        return Estimated(result, result, converged, error)
    conv = convergence(modes, numbers=numbers)
    index = np.array(numbers, dtype=np.intp) - 1
    converged[index] = conv.extrapolated_hz
    error[index] = conv.relative_error
    ratio = np.ones(n)
    ratio[index] = conv.extrapolated_hz / conv.frequencies_hz
    bands = result.bands
    widened = dataclasses.replace(
        bands, low_hz=np.minimum(bands.low_hz, bands.low_hz * ratio),
        high_hz=np.maximum(bands.high_hz, bands.high_hz * ratio))
    cutoff = None if result.max_frequency_default else result.max_frequency_hz
    judged = check(modes, result.excitations, margin=result.separation_margin,
                   max_frequency_hz=cutoff, bands=widened)
    return Estimated(judged, result, converged, error)
