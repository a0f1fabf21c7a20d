"""What every element carried in a run: its largest and smallest torque with their time and
the driver's speed, its torque reversals and, for a shaft section, its stress and fatigue.

A peak between two samples is found by re-integrating the run around the three best local
extrema of the sampled torque on a fine grid and fitting a parabola through the best grid
point and its neighbours (:func:`refined_extreme`).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..fe._assembly import System
from ..model._types import Model, TransientSpec
from ._fatigue import shaft_fatigue
from ._outputs import ElementTorques, Sampled, Window
from ._result import ElementPeak

REVERSAL_BAND = 1e-3
"""A torque reversal crosses from below -band to above +band (or back), band this share of
the element's peak torque."""

CANDIDATES = 3
"""The local extrema of the sampled torque that are refined by re-integration."""


@dataclass(frozen=True)
class Extreme:
    """An element's largest (or smallest) torque ``value`` [N m], at ``time_s`` [s] and
    the driver's speed ``driver_rpm`` then."""

    value: float
    time_s: float
    driver_rpm: float


def element_peaks(model: Model, spec: TransientSpec, system: System, out: ElementTorques,
                  run: Sampled, driver_rpm: np.ndarray,
                  window: Callable[[int], Window | None],
                  ) -> tuple[list[ElementPeak], list[np.ndarray]]:
    """The peak record and the torque history [N m] of every element that carries torque
    (a shaft section's: that of its most loaded finite element)."""
    peaks, histories = [], []
    for e, (start, stop) in enumerate(out.rows.spans):
        if stop <= start:
            continue
        block = run.torques[:, start:stop]
        high = refined_extreme(block, run.times, driver_rpm, window, start, stop, +1)
        low = refined_extreme(block, run.times, driver_rpm, window, start, stop, -1)
        history = block[:, int(np.argmax(np.max(np.abs(block), axis=0)))]
        peaks.append(_peak(model, spec, system.element_names[e], system.layout.kinds[e],
                           block, history, high, low))
        histories.append(history)
    return peaks, histories


def _peak(model: Model, spec: TransientSpec, name: str, kind: str, block: np.ndarray,
          history: np.ndarray, high: Extreme, low: Extreme) -> ElementPeak:
    """The record of one element's rows ``block`` (``history``: its most loaded row's)."""
    top = max(abs(high.value), abs(low.value))
    stress, dmg, allowed = shaft_fatigue(model, name, kind, block, spec.fatigue_safety)
    return ElementPeak(
        name=name, kind=kind, max_torque=high.value, time_of_max_s=high.time_s,
        speed_at_max_rpm=high.driver_rpm, min_torque=low.value, time_of_min_s=low.time_s,
        speed_at_min_rpm=low.driver_rpm, reversals=reversals(history, REVERSAL_BAND * top),
        final_torque=float(history[-1]),
        max_stress=None if stress is None else stress * top / max(
            np.max(np.abs(block)), 1e-300),
        damage_per_event=dmg, allowable_events=allowed)


def refined_extreme(block: np.ndarray, times: np.ndarray, driver_rpm: np.ndarray,
                    window: Callable[[int], Window | None], start: int, stop: int,
                    sign: int) -> Extreme:
    """The largest (sign +1) or smallest (-1) torque of an element's rows ``block`` (rows
    ``start:stop``), refined between samples by re-integration around the best candidates."""
    envelope = np.max(sign * block, axis=1)
    k_best = int(np.argmax(envelope))
    best = Extreme(float(sign * envelope[k_best]), float(times[k_best]),
                   float(driver_rpm[k_best]))
    interior = np.flatnonzero((envelope[1:-1] >= envelope[:-2]) & (envelope[1:-1] >= envelope[2:])
                              ) + 1
    if not len(interior):
        return best
    for k in interior[np.argsort(envelope[interior])[::-1][:CANDIDATES]]:
        found = window(int(k))
        if found is None:
            continue
        values = np.max(sign * found.torques[:, start:stop], axis=1)
        j = int(np.argmax(values))
        value = _vertex(values, j)
        if value > sign * best.value:
            best = Extreme(sign * value, float(found.times[j]), float(found.driver_rpm[j]))
    return best


def _vertex(values: np.ndarray, j: int) -> float:
    """The top of the parabola through ``values`` j - 1, j, j + 1 (``values[j]`` itself at
    an end of the grid or where they do not curve downwards)."""
    value = float(values[j])
    if 0 < j < len(values) - 1:
        y0, y1, y2 = values[j - 1], values[j], values[j + 1]
        curvature = y0 - 2 * y1 + y2
        if curvature < 0:
            value = float(y1 - (y2 - y0) ** 2 / (8 * curvature))
    return value


def reversals(history: np.ndarray, band: float) -> int:
    """Sign changes of ``history`` beyond +-``band`` (0 for a band of 0)."""
    if band <= 0:
        return 0
    state = np.where(history > band, 1, np.where(history < -band, -1, 0))
    signs = state[state != 0]
    return int(np.count_nonzero(signs[1:] != signs[:-1])) if len(signs) else 0
