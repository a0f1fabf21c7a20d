"""Frequency response functions: every node's receptance and every element's torque per
unit harmonic torque at one node (dynamics.md 2)."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..errors import ModelError
from ..fe._assembly import System
from ..model._origin import located
from ..model._types import Model
from ._response import Engine, _system
from ._results import FrequencyResponse


@located
def frf(system_or_model: System | Model, node: str, frequencies_hz: Any, *,
        method: str = "auto", n_modes: int | None = None) -> FrequencyResponse:
    """Receptance x / T [rad/(N m)] of every DOF and element torque per unit torque, for a
    unit harmonic torque at ``node``, at ``frequencies_hz`` (an array, or ``(low, high, n)``).

    Z(omega) x = e_node is solved as in :func:`torvib.response` (same damping, same
    solvers). Receptance reciprocity holds: Z is complex symmetric.

    Raises
    ------
    ModelError
        ``node`` names no node of the model.
    """
    system = _system(system_or_model)
    dof = system.nodes.resolve(node, path="--frf")
    if isinstance(frequencies_hz, tuple) and len(frequencies_hz) == 3:
        low, high, count = frequencies_hz
        if not (0 <= low < high and int(count) >= 2):
            raise ValueError(f"frequencies (low, high, n) need 0 <= low < high and n >= 2, "
                             f"got {frequencies_hz}")
        frequencies_hz = np.linspace(float(low), float(high), int(count))
    f = np.atleast_1d(np.asarray(frequencies_hz, dtype=float))
    if np.any(f <= 0) or not np.all(np.isfinite(f)):
        # omega = 0 is the static problem, singular for a free train: not a vibration
        f = f[f > 0]
        if not len(f):
            raise ValueError("frequencies must be above 0 Hz")
    engine = Engine(system, method=method, n_modes=n_modes, need_loads=False)
    omega = 2 * np.pi * f
    loads = np.zeros((system.n_dof, len(f)), dtype=complex)
    loads[dof] = 1.0
    hit = engine.resonant(omega) if engine.undamped else None
    if hit is not None:
        raise ModelError(f"exact resonance without damping: {f[hit[0]]:.6g} Hz is the natural "
                         f"frequency of mode {hit[1]}; the undamped receptance is infinite",
                         path="--frequencies")
    x = engine.solver.solve(omega, loads)
    rows = np.abs(engine.rows.torques(x, omega))
    torque = engine.per_element(rows)
    names = tuple(system.element_names[e] for e in engine.elements)
    kinds = tuple(system.layout.kinds[e] for e in engine.elements)
    return FrequencyResponse(input=node, frequencies_hz=f, labels=system.dof_labels,
                             receptance=x, element_names=names, element_kinds=kinds,
                             torque_per_unit_torque=torque, solver=engine.solver_text)
