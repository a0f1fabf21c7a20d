"""Fast scalar forms of the torque laws a transient run evaluates at every step.

The integrator calls the sources' torques thousands of times with Python floats: a law is
compiled once into a plain function (a scalar ``np.interp`` costs more than the whole search
over a short table).
"""

from __future__ import annotations

import bisect
from collections.abc import Callable

import numpy as np

from ..model._types import SlipTable, SpeedTorque


def interpolation(xs: list[float], ys: list[float]) -> Callable[[float], float]:
    """Linear interpolation over increasing ``xs``, held at the ends."""
    last = len(xs) - 1

    def at(x: float) -> float:
        if x <= xs[0]:
            return ys[0]
        if x >= xs[last]:
            return ys[last]
        i = bisect.bisect_right(xs, x)
        x0, x1 = xs[i - 1], xs[i]
        return ys[i - 1] + (ys[i] - ys[i - 1]) * (x - x0) / (x1 - x0)

    return at


def speed_function(torque: SpeedTorque) -> Callable[[float], float]:
    """A fast scalar form T(|n|) [N m] of a :class:`~torvib.model.SpeedTorque` (n in rpm)."""
    if torque.speeds_rpm is not None and torque.values is not None:
        table = interpolation([float(x) for x in torque.speeds_rpm],
                              [float(y) for y in torque.values])
        return lambda n: table(abs(n))
    assert torque.value is not None
    value = float(torque.value)
    if torque.at_speed_rpm is None or torque.exponent == 0:
        return lambda n: value
    at, exponent = float(torque.at_speed_rpm), float(torque.exponent)
    return lambda n: value * (abs(n) / at) ** exponent


def slip_function(table: SlipTable) -> Callable[[float], float]:
    """A fast scalar form of :meth:`~torvib.model.SlipTable.at` (extrapolated linearly below
    the smallest slip: a rotor past synchronous speed)."""
    order = np.argsort(table.slip)
    s_tab = np.asarray(table.slip, dtype=float)[order]
    t_tab = np.asarray(table.torque, dtype=float)[order]
    slope = (t_tab[1] - t_tab[0]) / (s_tab[1] - s_tab[0])
    low, first = float(s_tab[0]), float(t_tab[0])
    lookup = interpolation(s_tab.tolist(), t_tab.tolist())

    def at(s: float) -> float:
        if s < low:
            return first + slope * (s - low)
        return lookup(s)

    return at
