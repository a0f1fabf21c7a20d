"""The maximum of every element over a speed range (dynamics.md section 3).

The response is evaluated on the grid and at the marks: every crossing of an excitation with
a damped natural frequency (:func:`crossings`) and every breakpoint of a torque table (where
the amplitude has a kink, :func:`breakpoints`). For every element a search starts from each
mark and from each local maximum of its evaluated values (none left out, however small):

- a bracket uphill: the neighbouring evaluated speeds where the start is a local maximum of
  the samples, else steps from the start that double until the value falls;
- in the bracket, a safeguarded parabolic search (a golden section where the parabola does
  not help) until the bracket is 4e-9 of the speed wide.

Every search ends at a local maximum of the element's amplitude (or at an end of the range)
and the largest is the element's maximum. All searches run at once: each step evaluates the
probes of every search in one batched call. What this proves: no peak at a crossing, at a
breakpoint or at a local maximum the grid shows is missed. A peak of other origin that lies
between two evaluated speeds, on a slope of the samples, is found only where the grid
resolves it.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence

import numpy as np

from ..model._types import SpeedTorque
from ._loads import HarmonicLoad
from ._results import ResonanceCrossing

Amplitudes = Callable[[np.ndarray], np.ndarray]
"""Element amplitudes ``(n_elements, n)`` at ``n`` driver speeds [rpm]."""

_GOLDEN = 0.3819660112501051          # (3 - sqrt 5) / 2
_XTOL = 1e-9                          # relative speed tolerance of a search
_MAX_STEPS = 200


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


def breakpoints(excitations: Sequence[HarmonicLoad], low: float, high: float) -> list[float]:
    """The driver speeds [rpm] in [low, high] of every breakpoint of a torque table (given at
    the speeds of the node the load acts on)."""
    out = []
    for x in excitations:
        torque = x.amplitude
        if not isinstance(torque, SpeedTorque) or torque.speeds_rpm is None or \
                not x.speed_ratio or not np.isfinite(x.speed_ratio):
            continue
        for node_speed in torque.speeds_rpm:
            speed = abs(node_speed / x.speed_ratio)
            if low <= speed <= high:
                out.append(float(speed))
    return sorted(set(out))


class _Probe:
    """The amplitude of element ``e[j]`` at speed ``x[j]`` for many searches at once, each
    distinct speed evaluated once."""

    def __init__(self, amplitudes: Amplitudes) -> None:
        self._amplitudes = amplitudes

    def __call__(self, e: np.ndarray, x: np.ndarray) -> np.ndarray:
        if not len(x):
            return np.zeros(0)
        speeds, which = np.unique(x, return_inverse=True)
        return self._amplitudes(speeds)[e, which]


def _bracket_uphill(probe: _Probe, e: np.ndarray, x0: np.ndarray, v0: np.ndarray,
                    lo: float, hi: float) -> tuple[np.ndarray, ...]:
    """(a, b, c, f(a), f(b), f(c)) with a <= b <= c and f(b) >= f(a), f(c): steps from x0
    uphill that double until the value falls (or the range ends)."""
    h = 1e-4 * np.maximum(np.abs(x0), 1e-3)
    left, right = np.maximum(lo, x0 - h), np.minimum(hi, x0 + h)
    both = probe(np.concatenate([e, e]), np.concatenate([left, right]))
    f_left, f_right = both[:len(e)], both[len(e):]
    out = [left, x0.copy(), right, f_left, v0.copy(), f_right]
    sign = np.where(f_right >= f_left, 1.0, -1.0)
    x = np.where(sign > 0, right, left)
    fx = np.where(sign > 0, f_right, f_left)
    previous, f_previous, step = x0.copy(), v0.copy(), h.copy()
    active = np.flatnonzero(~((f_left <= v0) & (f_right <= v0)))
    for _ in range(_MAX_STEPS):
        if not len(active):
            break
        step[active] *= 2.0
        x_new = np.clip(x[active] + sign[active] * step[active], lo, hi)
        f_new = probe(e[active], x_new)
        stuck = x_new == x[active]                  # at an end of the range
        falls = (f_new <= fx[active]) | stuck
        done = active[falls]
        end, f_end = np.where(stuck, x[active], x_new)[falls], f_new[falls]
        rising = sign[done] > 0                     # previous < x < end, else end < x < prev
        out[0][done] = np.where(rising, previous[done], end)
        out[3][done] = np.where(rising, f_previous[done], f_end)
        out[2][done] = np.where(rising, end, previous[done])
        out[5][done] = np.where(rising, f_end, f_previous[done])
        out[1][done], out[4][done] = x[done], fx[done]
        go = active[~falls]
        previous[go], f_previous[go] = x[go], fx[go]
        x[go], fx[go] = x_new[~falls], f_new[~falls]
        active = go
    return tuple(out)


def _parabola(a: np.ndarray, b: np.ndarray, c: np.ndarray, fa: np.ndarray, fb: np.ndarray,
              fc: np.ndarray) -> np.ndarray:
    """The vertex of the parabola through (a, fa), (b, fb), (c, fc) as an offset from b
    (NaN where there is none)."""
    r = (b - a) * (fb - fc)
    q = (b - c) * (fb - fa)
    with np.errstate(divide="ignore", invalid="ignore"):
        return -0.5 * ((b - a) * r - (b - c) * q) / (r - q)


def _search(probe: _Probe, e: np.ndarray, bracket: tuple[np.ndarray, ...]
            ) -> tuple[np.ndarray, np.ndarray]:
    """(x, f(x)) at a local maximum of f in each bracket (a, b, c, f(a), f(b), f(c)),
    a <= b <= c with f(b) >= f(a), f(c): parabolic steps safeguarded by golden sections
    (Brent's rule), until the bracket is 4e-9 of the speed wide."""
    a, b, c, fa, fb, fc = (np.array(v, dtype=float) for v in bracket)
    last, before = np.zeros(len(a)), np.zeros(len(a))     # the steps of the two last moves
    active = np.arange(len(a))
    for _ in range(_MAX_STEPS):
        tol = _XTOL * np.maximum(np.abs(b[active]), 1e-3)
        keep = c[active] - a[active] > 4 * tol
        active, tol = active[keep], tol[keep]
        if not len(active):
            break
        aa, bb, cc = a[active], b[active], c[active]
        step = _parabola(aa, bb, cc, fa[active], fb[active], fc[active])
        good = (np.isfinite(step) & (bb + step >= aa + tol) & (bb + step <= cc - tol)
                & (np.abs(step) < 0.5 * np.abs(before[active])))
        golden = np.where(cc - bb > bb - aa, _GOLDEN * (cc - bb), -_GOLDEN * (bb - aa))
        step = np.where(good, step, golden)
        # at least tol, into the larger side (which is longer than tol): every probe shrinks
        # the bracket
        step = np.where(np.abs(step) < tol, np.where(cc - bb > bb - aa, tol, -tol), step)
        before[active] = np.where(good, last[active], np.where(golden > 0, cc - bb, bb - aa))
        last[active] = step
        u = np.clip(bb + step, aa, cc)
        fu = probe(e[active], u)
        _update(active, u, fu, a, b, c, fa, fb, fc)
    return b, fb


def _update(active: np.ndarray, u: np.ndarray, fu: np.ndarray, a: np.ndarray, b: np.ndarray,
            c: np.ndarray, fa: np.ndarray, fb: np.ndarray, fc: np.ndarray) -> None:
    """The brackets after probing u: the best point stays in the middle."""
    better = fu > fb[active]
    right = u > b[active]
    move = active[better & right]       # the new best right of b: b becomes the left end
    a[move], fa[move] = b[move], fb[move]
    move = active[better & ~right]
    c[move], fc[move] = b[move], fb[move]
    hit = active[better]
    b[hit], fb[hit] = u[better], fu[better]
    move = active[~better & right]      # not better: u becomes the end on its side
    c[move], fc[move] = u[~better & right], fu[~better & right]
    move = active[~better & ~right]
    a[move], fa[move] = u[~better & ~right], fu[~better & ~right]


def refine(amplitudes: Amplitudes, union: np.ndarray, values: np.ndarray,
           marks: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """For every element: (max amplitude, speed at it) over [union[0], union[-1]].

    ``values`` ``(n_elements, len(union))`` are the amplitudes at the evaluated speeds
    ``union``, ``amplitudes(speeds)`` those of every element at any speeds, ``marks`` the
    indices into ``union`` of the crossings and breakpoints. A search starts from every
    mark and from every local maximum of ``values`` of every element (module docstring).
    """
    n = len(union)
    pad = np.full((values.shape[0], 1), -np.inf)
    local = ((values >= np.hstack([pad, values[:, :-1]]))
             & (values >= np.hstack([values[:, 1:], pad])))
    marked = np.zeros(n, dtype=bool)
    marked[np.asarray(marks, dtype=np.intp)] = True
    e, i = np.nonzero((local | marked[None, :]) & (values > 0))
    best, where = values.max(axis=1), union[values.argmax(axis=1)]
    if not len(e):
        return best, where
    probe = _Probe(amplitudes)
    lo, hi = float(union[0]), float(union[-1])
    # a local maximum of the samples: the peak lies between its neighbours (an end of the
    # range is its own neighbour)
    left, right = np.maximum(i - 1, 0), np.minimum(i + 1, n - 1)
    bracket = [union[left], union[i], union[right], values[e, left], values[e, i],
               values[e, right]]
    bracket = [np.array(v, dtype=float) for v in bracket]
    up = np.flatnonzero(~local[e, i])
    if len(up):
        found = _bracket_uphill(probe, e[up], union[i[up]].astype(float), values[e[up], i[up]],
                                lo, hi)
        for target, value in zip(bracket, found, strict=True):
            target[up] = value
    x, fx = _search(probe, e, tuple(bracket))
    order = np.lexsort((-fx, e))                     # per element, the largest first
    first = order[np.r_[True, e[order][1:] != e[order][:-1]]]
    better = fx[first] > best[e[first]]
    best[e[first][better]] = fx[first][better]
    where[e[first][better]] = x[first][better]
    return best, where
