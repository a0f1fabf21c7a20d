"""Type stub of :mod:`torvib.transients`: the names its ``__init__.py`` loads on first use
(lazy_loader.attach_stub reads the imports below; type checkers read them all)."""

from ._fatigue import allowable_events, cycles, damage, turning_points
from ._result import ElementPeak, Transient, TransientCheck
from ._run import transient

__all__ = ["ElementPeak", "Transient", "TransientCheck", "allowable_events", "cycles", "damage",
           "transient", "turning_points"]
