"""Type stub of :mod:`torvib.forced`: the names its ``__init__.py`` loads on first use
(lazy_loader.attach_stub reads the imports below; type checkers read them all)."""

from ._frf import frf
from ._frf_results import FrequencyResponse, FrfPeak
from ._loads import HarmonicLoad
from ._response import response
from ._results import (
    Contribution,
    ElementResponse,
    LimitCheck,
    ResonanceCrossing,
    Response,
)

__all__ = [
    "Contribution",
    "ElementResponse",
    "FrequencyResponse",
    "FrfPeak",
    "HarmonicLoad",
    "LimitCheck",
    "ResonanceCrossing",
    "Response",
    "frf",
    "response",
]
