"""The maximum of every element over a speed range, exact however coarse the grid.

The response is evaluated also at every crossing of an excitation with a damped natural
frequency (:func:`crossings`); around every local maximum of the evaluated speeds that
reaches half the element's largest value, a bounded Brent search finds the peak
(:func:`refine`).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from ._loads import HarmonicLoad
from ._results import ResonanceCrossing


def crossings(excitations: Sequence[HarmonicLoad], numbers: np.ndarray, f_n: np.ndarray,
              low: float, high: float) -> list[ResonanceCrossing]:
    """Every speed in [low, high] [rpm] where an excitation's frequency meets a natural
    frequency ``f_n`` [Hz] of mode ``numbers``, by speed."""
    out = []
    for x in excitations:
        if x.hz_per_rpm <= 0:
            continue
        for number, f in zip(numbers, f_n, strict=True):
            speed = (f - x.fixed_hz) / x.hz_per_rpm
            if low <= speed <= high:
                out.append(ResonanceCrossing(x.name, int(number), float(f), float(speed)))
    return sorted(out, key=lambda c: c.speed_rpm)


def _bracket(f: Callable[[float], float], x0: float, v0: float, lo: float, hi: float
             ) -> tuple[float, float, list[tuple[float, float]]]:
    """(a, b, values seen): an interval in [lo, hi] around the local maximum of f uphill
    from x0, by steps that double until the value falls."""
    h = 1e-4 * max(abs(x0), 1e-3)
    left, right = max(lo, x0 - h), min(hi, x0 + h)
    f_left, f_right = f(left), f(right)
    seen = [(f_left, left), (f_right, right)]
    if f_left <= v0 and f_right <= v0:
        return left, right, seen
    sign = 1.0 if f_right >= f_left else -1.0
    x, v = (right, f_right) if sign > 0 else (left, f_left)
    previous, step = x0, h
    while True:
        step *= 2.0
        x_new = min(hi, max(lo, x + sign * step))
        v_new = f(x_new) if x_new != x else -np.inf
        if v_new <= v:
            a, b = sorted((previous, x_new))
            return a, b, seen
        previous, x, v = x, x_new, v_new


def climb(f: Callable[[float], float], x0: float, v0: float, lo: float, hi: float
          ) -> tuple[float, float]:
    """(x, f(x)) at the local maximum of f uphill from x0 within [lo, hi]: bracketed, then a
    bounded Brent search in the bracket."""
    from scipy.optimize import minimize_scalar  # slow to import: on use

    a, b, seen = _bracket(f, x0, v0, lo, hi)
    result = minimize_scalar(lambda n: -f(n), bounds=(a, b), method="bounded",
                             options={"xatol": 1e-9 * max(abs(b), 1e-3)})
    best = max([(v0, x0), *seen, (-result.fun, float(result.x))])
    return best[1], best[0]


def _component(at: Callable[[float], np.ndarray], e: int) -> Callable[[float], float]:
    """The amplitude of element e alone, at any speed."""
    return lambda n: float(at(n)[e])


def refine(at: Callable[[float], np.ndarray], union: np.ndarray, values: np.ndarray
           ) -> tuple[np.ndarray, np.ndarray]:
    """For every element: (max amplitude, speed at it) over [union[0], union[-1]].

    ``values`` ``(n_elements, len(union))`` are the amplitudes at the evaluated speeds
    ``union``, ``at(speed)`` those of every element at any speed. From every local maximum
    of ``values`` that reaches half the element's largest value, :func:`climb` finds the
    peak nearby.
    """
    best = values.max(axis=1)
    where = union[values.argmax(axis=1)]
    lo, hi = float(union[0]), float(union[-1])
    for e in range(values.shape[0]):
        v = values[e]
        if best[e] <= 0:
            continue
        for i in range(len(union)):
            left = v[i - 1] if i > 0 else -np.inf
            right = v[i + 1] if i + 1 < len(union) else -np.inf
            if v[i] < left or v[i] < right or v[i] < 0.5 * best[e]:
                continue
            x, value = climb(_component(at, e), float(union[i]), float(v[i]), lo, hi)
            if value > best[e]:
                best[e], where[e] = value, x
    return best, where
