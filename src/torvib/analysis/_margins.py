"""The separation-margin rule (API 613/617/684): the signed margin between frequency bands.

Every flexible mode must lie outside the band [f_lo (1 - m), f_hi (1 + m)] of every
excitation, where [f_lo, f_hi] is the excitation's band over the operating speed range (one
frequency at a fixed speed) and m the separation margin. The margin of a mode against one
excitation is the signed fraction

    margin = (f_n - f_e) / f_e,

with f_e the point of the excitation band nearest the mode: negative where the mode lies below
the excitation, 0 where the mode lies inside the band. With parameter ranges the mode itself is
a band [f_n,lo, f_n,hi] (:func:`torvib.frequency_bands`) and the margin is taken between the
nearest edges (0 where the bands overlap). A mode passes when |margin| > m: a margin of exactly
m puts the mode on the edge of the closed band and fails.

No mode above (1 + m) times the highest excitation can fail: that is the default cut-off of
the check, above which modes are left out.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike

from ._bands import FrequencyBands
from ._excitations import Excitations

MARGIN_DEFINITION = (
    "margin = (f_n - f_e) / f_e, signed (negative: the mode lies below the excitation), f_e "
    "the point of the excitation's band over the operating speeds nearest the mode (the "
    "nearest edges of both bands where the mode has a band over parameter ranges), 0 where "
    "the bands overlap; a mode passes when |margin| > m, i.e. it lies outside "
    "[f_lo (1 - m), f_hi (1 + m)]; a margin of exactly m fails"
)


def separation_margin(mode_low_hz: ArrayLike, mode_high_hz: ArrayLike, exc_low_hz: ArrayLike,
                      exc_high_hz: ArrayLike) -> np.ndarray:
    """Signed separation margin between mode bands and excitation bands (broadcasting).

    Parameters
    ----------
    mode_low_hz, mode_high_hz : array_like of float
        Edges of each mode's band [Hz] (equal for a single frequency).
    exc_low_hz, exc_high_hz : array_like of float
        Edges of each excitation's band [Hz] (equal at a fixed speed).

    Returns
    -------
    numpy.ndarray of float
        The margin [-] of each broadcast pair: (f_n,lo - f_hi) / f_hi where the mode lies
        above the excitation, (f_n,hi - f_lo) / f_lo where it lies below (negative), 0 where
        the bands overlap.

    Examples
    --------
    A 100 Hz mode against an excitation band of 90-95 Hz lies 5.3 % above it; against a
    line at 100 Hz, modes at 80, 100 and 110 Hz:

    >>> print(f"{float(torvib.separation_margin(100.0, 100.0, 90.0, 95.0)):.4f}")
    0.0526
    >>> torvib.separation_margin([80.0, 100.0, 110.0], [80.0, 100.0, 110.0], 100.0, 100.0)
    array([-0.2,  0. ,  0.1])
    """
    a, b, lo, hi = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in
                                         (mode_low_hz, mode_high_hz, exc_low_hz, exc_high_hz)))
    out = np.zeros(a.shape)
    above = a > hi
    below = b < lo
    # Division only where the branch applies: an excitation band may start at 0 Hz (a speed
    # range from standstill), and nothing lies below it.
    np.divide(a - hi, hi, out=out, where=above)
    np.divide(b - lo, lo, out=out, where=below)
    return out


def passes(margin: ArrayLike, separation: float) -> np.ndarray:
    """Whether margins keep the separation: |margin| > m (a margin of exactly m fails).

    Parameters
    ----------
    margin : array_like of float
        Signed margins [-] (:func:`separation_margin`).
    separation : float
        The required separation margin m [-] (0.10 for 10 %).

    Returns
    -------
    numpy.ndarray of bool
        True where the mode lies outside the excitation's band widened by m.

    Examples
    --------
    >>> torvib.passes([0.05, -0.2, 0.1], 0.1)
    array([False,  True, False])
    """
    return np.abs(margin) > separation


def default_max_frequency_hz(excitations: Excitations, separation: float) -> float:
    """(1 + m) x the highest excitation [Hz]: no mode above it can break the margin."""
    if len(excitations) == 0:
        return 0.0
    return float((1.0 + separation) * np.max(excitations.high_hz))


def above_cutoff(bands: FrequencyBands, excitations: Excitations, separation: float,
                 cutoff: float, default: bool) -> np.ndarray:
    """Modes above the cut-off [Hz] (the whole band above it), one bool per mode."""
    if not default or len(excitations) == 0:
        return bands.low_hz > cutoff
    # The default cut-off (1 + m) f_max, judged by the margin from the highest line itself:
    # a mode exactly m above it is on the band's edge, fails, and must not be left out by a
    # rounding of the product (1 + m) f_max.
    top = int(np.argmax(excitations.high_hz))
    line = excitations.lines[top]
    return separation_margin(bands.low_hz, bands.high_hz, line.low_hz, line.high_hz) \
        > separation
