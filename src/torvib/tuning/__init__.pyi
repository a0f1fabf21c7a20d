"""Type stub of :mod:`torvib.tuning`: the names its ``__init__.py`` loads on first use
(lazy_loader.attach_stub reads the imports below; type checkers read them all)."""

from ._gaps import Gaps, exclusion_gaps
from ._results import Change, Tuning, Uncleared
from ._tune import tune

__all__ = ["Change", "Gaps", "Tuning", "Uncleared", "exclusion_gaps", "tune"]
