"""Tuning design parameters so that eigenfrequencies leave the resonance bands."""

from ._problem import Gaps, exclusion_gaps
from ._tune import Change, Tuning, Uncleared, tune

__all__ = ["Change", "Gaps", "Tuning", "Uncleared", "exclusion_gaps", "tune"]
