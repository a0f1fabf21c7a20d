"""Transient torsional analysis: start-up, short circuit, load steps, fatigue (dynamics.md 5-6).

One function, :func:`transient`, integrates a model's ``transient`` section and returns a
frozen :class:`Transient`.
"""

from ._fatigue import allowable_events, cycles, damage, turning_points
from ._result import ElementPeak, Transient, TransientCheck
from ._run import transient

__all__ = ["ElementPeak", "Transient", "TransientCheck", "allowable_events", "cycles", "damage",
           "transient", "turning_points"]
