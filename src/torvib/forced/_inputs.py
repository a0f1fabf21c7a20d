"""What the forced response and the FRF read and refuse: the system (no rigid joints), the
grid ``(low, high, n)`` of speeds or frequencies, and an exact resonance without damping."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..analysis._damped import DampedModes
from ..analysis._modal import Modes
from ..errors import ArgumentError, ModelError
from ..fe._assembly import System, assemble
from ..model._types import Model

RESONANCE_GAP = 1e-9
"""Relative distance of an excitation from a natural frequency that counts as exact
resonance (of an undamped model: its response is infinite)."""


def system_of(system_or_model: System | Model, damped: DampedModes | None = None) -> System:
    """The assembled system (the damped modes' own where they are given), refusing rigid
    joints: the response solves the full matrices, so they are refused, never ignored."""
    if damped is not None:
        own = damped.modes.system
        model = (system_or_model if isinstance(system_or_model, Model)
                 else system_or_model.model)
        if model is not own.model:
            raise ArgumentError("damped: the damped modes of another model (give "
                                "torvib.damped_modes of this model's modes)")
        system = own
    else:
        system = (assemble(system_or_model) if isinstance(system_or_model, Model)
                  else system_or_model)
    if system.constrained:
        rigid = next(n for n, s in system.model.springs.items() if s.rigid)
        raise ModelError("the forced response does not take rigid joints yet: give the joint "
                         "a stiffness instead of 'rigid: true'", path=f"springs.{rigid}")
    return system


def linear_grid(spec: Any, *, what: str) -> np.ndarray | None:
    """``numpy.linspace(low, high, n)`` of a tuple ``(low, high, n)`` (``what``: "speeds"
    or "frequencies", for the message), None for anything else (values given one by one).

    Raises
    ------
    ValueError
        The tuple does not hold 0 <= low < high and n >= 2.
    """
    if not (isinstance(spec, tuple) and len(spec) == 3):
        return None
    low, high, count = spec
    if not (0 <= low < high and int(count) >= 2):
        raise ValueError(f"{what} (low, high, n) need 0 <= low < high and n >= 2, got {spec}")
    return np.linspace(float(low), float(high), int(count))


def exact_resonance(omega: np.ndarray, modes: Modes) -> tuple[int, int] | None:
    """(index, mode number) of the first omega [rad/s] at a flexible natural frequency (to
    :data:`RESONANCE_GAP`), or None."""
    natural = modes.omega[~modes.rigid]
    if not len(natural):
        return None
    gap = np.abs(np.asarray(omega)[:, None] - natural[None, :]) / natural[None, :]
    hit = np.argwhere(gap <= RESONANCE_GAP)
    if not len(hit):
        return None
    return int(hit[0][0]), int(modes.numbers[~modes.rigid][hit[0][1]])
