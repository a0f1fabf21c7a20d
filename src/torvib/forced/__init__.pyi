"""Type stub of :mod:`torvib.forced`: the names its ``__init__.py`` loads on first use
(lazy_loader.attach_stub reads the imports below; type checkers read them all)."""

from ._frf import frf
from ._loads import HarmonicLoad
from ._response import response
from ._results import (
    Contribution,
    ElementResponse,
    FrequencyResponse,
    LimitCheck,
    ResonanceCrossing,
    Response,
)

__all__ = [
    "Contribution",
    "ElementResponse",
    "FrequencyResponse",
    "HarmonicLoad",
    "LimitCheck",
    "ResonanceCrossing",
    "Response",
    "frf",
    "response",
]
