"""The frequencies of a frequency response: those asked for, checked; for a sweep the damped
natural frequencies in its range added; an undamped resonance refused (dynamics.md
section 2).

A sweep ``(low, high, n)`` samples the receptance between its frequencies; a damped peak is
about 2 zeta f_n wide, narrower than most grids (the mill's first mode: 0.45 Hz against a
grid step of 0.5 Hz), so the grid gets every damped natural frequency in its range added.
An undamped mode that the loaded node excites has an infinite receptance at its natural
frequency: a sweep over it, or a frequency on it, is refused (the value a grid would show
depends only on how close it comes).
"""

from __future__ import annotations

import math
import operator
from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import ArgumentError, ModelError
from ._engine import Engine
from ._inputs import RESONANCE_GAP

MAX_FREQUENCIES = 100_000
"""Most frequencies of one frequency response (a sweep's n, or an array's length)."""

UNDAMPED_RATIO = 1e-9
"""Damping ratio of a mode, phi^T (H + omega_r C) phi / (2 omega_r^2), at or below which it
counts as undamped: its peak would exceed 5e8 times the static receptance. The ratio is a sum
of products of positive semi-definite matrices, zero only where the damping does no work on
the mode (C phi = H phi = 0): then phi is an exact, undamped mode of the damped model."""

NODAL_SHARE = 1e-8
"""|phi_r| at the loaded node, relative to the mode's largest entry, at or below which the
node lies on a node of mode r (the load does not excite it; a node by symmetry comes out of
the eigensolver at about 1e-15)."""


@dataclass(frozen=True, eq=False)
class Asked:
    """The frequencies asked for [Hz], and for a sweep its range ``(low, high)``."""

    values: np.ndarray
    sweep: tuple[float, float] | None


def _count(value: Any) -> int:
    """The n of a sweep: a whole number from 2 to :data:`MAX_FREQUENCIES`."""
    try:
        count = operator.index(value)
    except TypeError:
        whole = isinstance(value, float) and math.isfinite(value) and value == int(value)
        if not whole:
            raise ArgumentError(f"frequencies_hz (low, high, n): n must be a whole number, "
                                f"not {value!r}") from None
        count = int(value)
    if not 2 <= count <= MAX_FREQUENCIES:
        raise ArgumentError(f"frequencies_hz (low, high, n): n must be 2 to "
                            f"{MAX_FREQUENCIES:,}, not {count}")
    return count


def _bad(values: np.ndarray) -> str | None:
    """What is wrong with the first frequency that is not finite and above 0 Hz, or None."""
    wrong = np.flatnonzero(~(np.isfinite(values) & (values > 0)))
    if not len(wrong):
        return None
    value = float(values[wrong[0]])
    why = "is not a finite number" if not math.isfinite(value) else \
        "is at or below 0 Hz (0 Hz is the static problem)"
    return f"{value:g} Hz {why}"


def asked(frequencies_hz: Any) -> Asked:
    """The frequencies of ``frequencies_hz``: an array, or a sweep ``(low, high, n)``.

    Raises
    ------
    ArgumentError
        A frequency not finite or at or below 0 Hz (none is left out), a sweep without
        0 < low < high or with n not a whole number from 2 to :data:`MAX_FREQUENCIES`, an
        empty array or one longer than that.
    """
    if isinstance(frequencies_hz, tuple) and len(frequencies_hz) == 3:
        low, high, n = frequencies_hz
        ends = np.array([low, high], dtype=float)
        problem = _bad(ends)
        if problem is not None:
            raise ArgumentError(f"frequencies_hz (low, high, n) = {frequencies_hz}: {problem}")
        if not ends[0] < ends[1]:
            raise ArgumentError(f"frequencies_hz (low, high, n) = {frequencies_hz}: need "
                                f"low < high")
        values = np.linspace(ends[0], ends[1], _count(n))
        return Asked(values, (float(ends[0]), float(ends[1])))
    values = np.atleast_1d(np.asarray(frequencies_hz, dtype=float)).ravel()
    if not 1 <= len(values) <= MAX_FREQUENCIES:
        raise ArgumentError(f"frequencies_hz: give 1 to {MAX_FREQUENCIES:,} frequencies, not "
                            f"{len(values)}")
    problem = _bad(values)
    if problem is not None:
        raise ArgumentError(f"frequencies_hz: {problem}; every frequency must be finite and "
                            f"above 0 Hz")
    return Asked(values, None)


@dataclass(frozen=True, eq=False)
class NaturalModes:
    """The flexible modes near the frequencies of a response: number, natural frequency [Hz]
    (the damped one where solved), whether undamped and whether the loaded node excites it."""

    numbers: np.ndarray
    frequency_hz: np.ndarray
    undamped: np.ndarray
    excited: np.ndarray


def damping_ratios(engine: Engine, index: np.ndarray) -> np.ndarray:
    """phi^T (H + omega_r C) phi / (2 omega_r^2) of the modes ``index`` (C with the modal
    damping): the first-order damping ratio, exact for classical damping."""
    modes = engine.modes
    phi = modes.shapes[:, index]
    omega = np.sqrt(modes.eigenvalues[index])
    if not len(index) or engine.undamped:
        return np.zeros(len(index))
    work = engine.z.times(omega, phi.astype(complex)).imag  # (H + omega C) phi
    return np.einsum("ij,ij->j", phi, work) / (2 * omega**2)


def natural_modes(engine: Engine, dof: int, low: float, high: float, *,
                  damped: bool = True) -> NaturalModes:
    """The computed flexible modes whose natural frequency lies in [low, high] [Hz]: the
    damped natural frequency where ``damped`` (and solved), else the undamped one."""
    modes = engine.modes
    if damped:
        numbers, f_n = engine.natural_frequencies()
    else:
        flexible = ~modes.rigid
        numbers, f_n = modes.numbers[flexible], modes.frequencies_hz[flexible]
    keep = (f_n >= low * (1 - RESONANCE_GAP)) & (f_n <= high * (1 + RESONANCE_GAP))
    numbers, f_n = numbers[keep], f_n[keep]
    index = numbers - 1
    shapes = modes.shapes[:, index]
    peak = np.abs(shapes).max(axis=0, initial=0.0)
    excited = np.abs(shapes[dof]) > NODAL_SHARE * peak
    undamped = damping_ratios(engine, index) <= UNDAMPED_RATIO
    return NaturalModes(numbers, f_n, undamped, excited)


def _listed(numbers: np.ndarray, f: np.ndarray, count: int = 4) -> str:
    """``mode 2 (7.146 Hz), mode 3 (54.93 Hz) and 3 more``."""
    parts = [f"mode {n} ({x:.4g} Hz)" for n, x in zip(numbers[:count], f[:count], strict=True)]
    more = f" and {len(numbers) - count} more" if len(numbers) > count else ""
    return ", ".join(parts) + more


def refuse_undamped(found: NaturalModes, node: str, sweep: tuple[float, float],
                    whole_model: bool) -> None:
    """Refuse a sweep over the natural frequency of an undamped mode that ``node`` excites.

    Raises
    ------
    ModelError
        At ``damping``: the modes, their frequencies and the remedies.
    """
    hit = found.undamped & found.excited
    if not np.any(hit):
        return
    what = ("the model has no damping" if whole_model else
            "no damping acts on " + ("these modes" if hit.sum() > 1 else "this mode"))
    raise ModelError(
        f"{what}: the receptance to a torque at {node} is infinite at "
        f"{_listed(found.numbers[hit], found.frequency_hz[hit])}, within the frequencies "
        f"{sweep[0]:g}..{sweep[1]:g} Hz; a grid would show a finite peak that depends only "
        f"on its spacing. Add damping (e.g. 'damping: {{modal: 1 %}}'), or give frequencies "
        f"clear of these natural frequencies", path="damping")


def with_natural(grid: np.ndarray, natural: np.ndarray) -> np.ndarray:
    """The grid [Hz] with the natural frequencies added, sorted; a grid frequency within
    :data:`~._inputs.RESONANCE_GAP` of one is replaced by it, repeated ones are kept once."""
    if not len(natural):
        return grid
    natural = np.unique(natural)
    near = np.abs(grid[:, None] - natural[None, :]) <= RESONANCE_GAP * natural[None, :]
    return np.unique(np.concatenate([grid[~near.any(axis=1)], natural]))


def refuse_exact(f: np.ndarray, found: NaturalModes) -> None:
    """Refuse a frequency [Hz] on the natural frequency of an undamped mode (to
    :data:`~._inputs.RESONANCE_GAP`): Z(omega) is singular there.

    Raises
    ------
    ModelError
        At ``--frequencies``: the frequency and the mode.
    """
    undamped = found.undamped
    if not np.any(undamped):
        return
    natural = found.frequency_hz[undamped]
    hit = np.argwhere(np.abs(f[:, None] - natural[None, :]) <= RESONANCE_GAP * natural[None, :])
    if len(hit):
        i, j = hit[0]
        raise ModelError(f"exact resonance without damping: {f[i]:.6g} Hz is the natural "
                         f"frequency of mode {found.numbers[undamped][j]}; the undamped "
                         f"receptance is infinite (add damping, e.g. 'damping: {{modal: 1 %}}')",
                         path="--frequencies")
