"""Tuned values as a model file can hold them: discrete steps and six significant digits.

The verdict of a tuning is about exactly the model the tuned file holds: a solver's value is
rounded to its variable's steps (floor and ceil both tried) and to the digits a file writes,
and only then re-analysed.
"""

from __future__ import annotations

import itertools
import math
from collections.abc import Sequence

import numpy as np

from ..model._parameters import Parameter
from ..model._types import Variable

Variables = Sequence[tuple[Parameter, Variable]]
"""The tuning's (parameter, variable) pairs."""

MAX_ROUNDINGS = 64
"""Most floor/ceil combinations tried when discrete steps are rounded."""


def roundings(values: np.ndarray, variables: Variables) -> list[np.ndarray]:
    """Floor/ceil combinations of the stepped variables (within bounds)."""
    options = []
    for value, (_, v) in zip(values, variables, strict=True):
        if v.step is None:
            options.append([value])
            continue
        lo = math.ceil(v.low / v.step - 1e-9) * v.step
        hi = math.floor(v.high / v.step + 1e-9) * v.step
        down = min(max(math.floor(value / v.step + 1e-9) * v.step, lo), hi)
        up = min(max(math.ceil(value / v.step - 1e-9) * v.step, lo), hi)
        nearest_first = [down, up] if abs(down - value) <= abs(up - value) else [up, down]
        options.append(nearest_first if down != up else [down])
    combos = list(itertools.islice(itertools.product(*options), MAX_ROUNDINGS))
    return [np.array(c) for c in combos]


def as_written(values: np.ndarray, variables: Variables) -> np.ndarray:
    """Values as written to a model file (6 significant digits, which the file's own unit
    keeps where it is a power of ten of SI: mm, GPa, N/(mm*um)...): the verdict is then about
    exactly the model that the tuned file holds. A value on a bound keeps the bound (the
    rounding never leaves the bounds)."""
    out = []
    for value, (_, v) in zip(values, variables, strict=True):
        # within the rounding (and the solver's tolerance) of a bound: the bound itself
        near = 1e-6 * (v.high - v.low) + 5e-6 * abs(value)
        if v.step is None and not (value <= v.low + near or value >= v.high - near):
            value = float(f"{value:.6g}")
        out.append(min(max(v.low, value), v.high) if v.step is None else value)
        if v.step is None and value <= v.low + near:
            out[-1] = v.low
        elif v.step is None and value >= v.high - near:
            out[-1] = v.high
    return np.array(out)
