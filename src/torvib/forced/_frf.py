"""Frequency response functions: every node's receptance and every element's torque per
unit harmonic torque at one node (dynamics.md section 2)."""

from __future__ import annotations

from typing import Any

import numpy as np

from ..errors import ModelError
from ..fe._assembly import System
from ..model._origin import located
from ..model._types import Model
from ._engine import Engine
from ._inputs import exact_resonance, linear_grid, system_of
from ._results import FrequencyResponse


def _frequencies(frequencies_hz: Any) -> np.ndarray:
    """The frequencies [Hz] of an array or a grid ``(low, high, n)``, those at or below 0 Hz
    left out (omega = 0 is the static problem, singular for a free train: no vibration)."""
    grid = linear_grid(frequencies_hz, what="frequencies")
    f = np.atleast_1d(np.asarray(frequencies_hz if grid is None else grid, dtype=float))
    if np.any(f <= 0) or not np.all(np.isfinite(f)):
        f = f[f > 0]
        if not len(f):
            raise ValueError("frequencies must be above 0 Hz")
    return f


@located
def frf(system_or_model: System | Model, node: str, frequencies_hz: Any, *,
        method: str = "auto", n_modes: int | None = None) -> FrequencyResponse:
    """Receptance and element torques per unit harmonic torque at one node.

    Solves Z(omega) x = e_node, Z = K + i H + i omega C - omega^2 M, as :func:`torvib.response`
    does (same damping, same solvers, each solution checked by its residual; dynamics.md
    section 2). Receptance reciprocity holds: Z is complex symmetric.

    Parameters
    ----------
    system_or_model : System or Model
        A model (assembled here) or an assembled system.
    node : str
        The node the unit torque acts on (a disk, or ``shaft.i``).
    frequencies_hz : array_like or tuple
        Frequencies [Hz]: an array, or ``(low, high, n)``; those at or below 0 Hz are left
        out.
    method : str
        The solver, as in :func:`torvib.response`.
    n_modes : int, optional
        Undamped modes to compute (modal damping, modal superposition).

    Returns
    -------
    FrequencyResponse
        The complex receptance x / T [rad/(N m)] of every DOF at every frequency, each
        element's largest torque per unit torque [-], the solver and its worst residual.

    Raises
    ------
    ModelError
        ``node`` names no node of the model; an exact resonance of an undamped model.

    Examples
    --------
    One inertia J = 2 kg m^2 on a spring k = 8e5 N m/rad with loss factor 0.05: at its
    natural frequency k |x| / T = 1 / eta.

    >>> import math
    >>> model = torvib.model_from_dict({"name": "one", "disks": {"j": {"inertia": 2.0}},
    ...     "springs": {"k": {"between": ["j", "ground"], "stiffness": 8e5,
    ...                       "loss_factor": 0.05}}})
    >>> f_n = math.sqrt(8e5 / 2.0) / (2 * math.pi)
    >>> h = torvib.frf(model, "j", [f_n])
    >>> f"{8e5 * abs(h.receptance[0, 0]):.6g}", h.residual_max < 1e-10
    ('20', True)
    """
    system = system_of(system_or_model)
    dof = system.nodes.resolve(node, path="--frf")
    f = _frequencies(frequencies_hz)
    engine = Engine(system, method=method, n_modes=n_modes, need_loads=False)
    omega = 2 * np.pi * f
    loads = np.zeros((system.n_dof, len(f)), dtype=complex)
    loads[dof] = 1.0
    hit = exact_resonance(omega, engine.modes) if engine.undamped else None
    if hit is not None:
        raise ModelError(f"exact resonance without damping: {f[hit[0]]:.6g} Hz is the natural "
                         f"frequency of mode {hit[1]}; the undamped receptance is infinite",
                         path="--frequencies")
    x = engine.solve(omega, loads)
    torque = engine.per_element(np.abs(engine.rows.torques(x, omega)))
    names = tuple(system.element_names[e] for e in engine.elements)
    kinds = tuple(system.layout.kinds[e] for e in engine.elements)
    return FrequencyResponse(input=node, frequencies_hz=f, labels=system.dof_labels,
                             receptance=x, element_names=names, element_kinds=kinds,
                             torque_per_unit_torque=torque, solver=engine.solver_text,
                             residual_max=engine.log.residual_max)
