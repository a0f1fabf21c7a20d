"""Damped steady-state forced response: vibratory torque and stress in every element, checks
against limits, frequency response functions (dynamics.md 2-4)."""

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
    "HarmonicLoad",
    "LimitCheck",
    "FrequencyResponse",
    "ResonanceCrossing",
    "Response",
    "frf",
    "response",
]
