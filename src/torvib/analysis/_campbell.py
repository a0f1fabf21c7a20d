"""Campbell-diagram crossings: the driver speeds where an excitation line meets a mode.

The torsional modes do not depend on the speed (the superimposed rotation adds no term to
the linear equations, theory.md section 2), so a line f = f_0 + c n over the driver speed n
meets mode f_n at n = (f_n - f_0) / c.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from ._resonance_result import Resonance


@dataclass(frozen=True)
class Crossing:
    """Where a speed-proportional excitation line meets a mode (Campbell diagram).

    ``speed_rpm`` is the driver speed [rpm] at which the line reaches the mode's frequency
    ``frequency_hz`` [Hz]; ``in_range`` says whether it lies in the operating range.
    """

    mode: int
    excitation: str
    speed_rpm: float
    frequency_hz: float
    in_range: bool


def crossings(result: Resonance, *, max_speed_rpm: float | None = None) -> tuple[Crossing, ...]:
    """Every crossing of a checked mode with a speed-proportional line up to a speed.

    Parameters
    ----------
    result : Resonance
        A resonance check (:func:`torvib.resonance`, :func:`torvib.check`).
    max_speed_rpm : float, optional
        Highest driver speed [rpm] to look at; default the top of the operating range.

    Returns
    -------
    tuple of Crossing
        Sorted by speed: the checked mode, the excitation line, the driver speed [rpm] where
        the line reaches the mode's frequency [Hz], and whether it lies in the operating
        range. The line f = f_0 + c n meets mode f_n at n = (f_n - f_0) / c.

    Examples
    --------
    >>> result = torvib.resonance(torvib.load("examples/variable-speed-conveyor.yaml"))
    >>> [(c.mode, c.excitation, round(c.speed_rpm)) for c in torvib.crossings(result)
    ...  if c.in_range]
    [(7, 'stage_1 mesh x1', 1443)]
    """
    low, high = result.excitations.speed_range_rpm
    top = high if max_speed_rpm is None else max_speed_rpm
    out = []
    for c in result.checks:
        for line in result.excitations.lines:
            if not line.moves_with_speed:
                continue
            speed = (c.frequency_hz - line.fixed_hz) / line.hz_per_rpm
            if 0 < speed <= top:
                out.append(Crossing(c.mode, line.name, float(speed), c.frequency_hz,
                                    bool(low <= speed <= high)))
    return tuple(sorted(out, key=lambda x: (x.speed_rpm, x.mode, x.excitation)))
