"""Fatigue from a stress history (dynamics.md 6).

Cycles are counted by rainflow (ASTM E1049, the ``rainflow`` package; a residual half cycle
counts 0.5). Each cycle of range 2 tau_a about the mean tau_m is corrected for its mean by
Goodman, tau_a,eq = tau_a / (1 - |tau_m| / tau_u), and lasts N = N_ref (tau_ref /
tau_a,eq)^m cycles (Basquin, no endurance limit: every cycle counts, the safe side). Miner
sums the damage D = sum n_i / N_i; the allowable number of events is 1 / (D S) with S the
safety factor. A shaft section's stress history is SCF (D/2) / Jp times its torque
(:func:`shaft_fatigue`).
"""

from __future__ import annotations

import numpy as np

from ..model._geometry import shear_stress_factor
from ..model._refs import ElementRef
from ..model._types import Fatigue, Model


def turning_points(values: np.ndarray) -> np.ndarray:
    """The local extrema of a sampled history (ends included), each refined by a parabola
    through it and its two neighbours (the history between samples is smooth)."""
    x = np.asarray(values, dtype=float)
    if len(x) < 3:
        return x.copy()
    d = np.diff(x)
    nz = np.flatnonzero(d != 0)
    if not len(nz):
        return x[[0, -1]]
    sign = np.sign(d[nz])
    change = nz[1:][sign[1:] != sign[:-1]]  # index of the first step after each turn
    inner = change  # the extremum sits at sample `change`
    y0, y1, y2 = x[inner - 1], x[inner], x[np.minimum(inner + 1, len(x) - 1)]
    curvature = y0 - 2 * y1 + y2
    with np.errstate(divide="ignore", invalid="ignore"):
        peak = y1 - (y2 - y0) ** 2 / (8 * curvature)
    peak = np.where(np.abs(curvature) > 0, peak, y1)
    # a refined extremum never lies inside its neighbours' range
    peak = np.where(curvature < 0, np.maximum(peak, y1), np.minimum(peak, y1))
    return np.concatenate([[x[0]], peak, [x[-1]]])


def cycles(stress: np.ndarray, *, refine: bool = True) -> np.ndarray:
    """Rainflow cycles of a history: rows (range, mean, count).

    ``refine``: the history is a smooth signal sampled finely, and its extrema are refined
    between samples (:func:`turning_points`); off, the values are taken as they are (a
    sequence of reversals, as in ASTM E1049's examples).
    """
    import rainflow  # type: ignore[import-untyped]

    points = turning_points(stress) if refine else np.asarray(stress, dtype=float)
    out = [(rng, mean, count) for rng, mean, count, _, _ in rainflow.extract_cycles(points)]
    return np.array(out, dtype=float).reshape(-1, 3)


def damage(counted: np.ndarray, curve: Fatigue) -> float:
    """Miner's damage of rainflow cycles (range, mean, count) on an S-N curve."""
    if not len(counted):
        return 0.0
    amplitude = counted[:, 0] / 2.0
    mean = np.abs(counted[:, 1])
    margin = 1.0 - mean / curve.ultimate_strength
    if np.any((margin <= 0) & (amplitude > 0)):
        return float("inf")  # a mean stress at or beyond the ultimate strength
    # a steep curve (a large exponent m) puts (tau_ref / tau_a,eq)^m beyond any float: an
    # infinite life (no damage) below the reference amplitude, a zero one (infinite damage)
    # above it, which is what the curve says; numpy's overflow warning would only leak
    with np.errstate(divide="ignore", over="ignore"):
        equivalent = np.where(amplitude > 0, amplitude / np.where(margin > 0, margin, 1.0), 0.0)
        life = curve.cycles * (curve.stress_amplitude / np.where(equivalent > 0, equivalent,
                                                                 np.inf)) ** curve.exponent
        return float(np.sum(np.where(equivalent > 0, counted[:, 2] / life, 0.0)))


def allowable_events(damage_per_event: float, safety: float = 1.0) -> float:
    """1 / (D S): the number of events the part survives (inf where D is 0)."""
    if damage_per_event <= 0:
        return float("inf")
    return 1.0 / (damage_per_event * safety)


def shaft_fatigue(model: Model, name: str, kind: str, block: np.ndarray, safety: float,
                  ) -> tuple[float | None, float | None, float | None]:
    """(largest stress [Pa], damage per event, allowable events) of an element's torque
    rows ``block`` [N m] (one column per finite element): all None but for a shaft
    section, damage and events None without an S-N curve (events also where no cycle does
    damage); ``safety`` the factor S on the events."""
    if kind != "shaft section":
        return None, None, None
    ref = ElementRef.parse(name)
    shaft, section = ref.shaft(model), ref.shaft_section(model)
    if shaft is None or section is None:
        return None, None, None
    per_torque = shear_stress_factor(section)
    stress = per_torque * float(np.max(np.abs(block)))
    curve = model.materials[shaft.material].fatigue
    if curve is None:
        return stress, None, None
    worst = max(damage(cycles(per_torque * block[:, j]), curve) for j in range(block.shape[1]))
    allowed = allowable_events(worst, safety) if worst > 0 else None
    return stress, float(worst), None if allowed is None else float(allowed)
