"""Tuning design parameters so that eigenfrequencies leave the resonance bands."""

from ._problem import Gaps, exclusion_gaps
from ._results import Change, Tuning, Uncleared
from ._tune import tune

__all__ = ["Change", "Gaps", "Tuning", "Uncleared", "exclusion_gaps", "tune"]
