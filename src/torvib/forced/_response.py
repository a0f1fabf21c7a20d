"""Steady-state forced response over the speed range (dynamics.md sections 2, 3).

At every driver speed, each excitation (a load at one harmonic) is solved on its own,
Z(omega) x = F with Z = K + i H + i omega C - omega^2 M (the solvers: :mod:`._choice`), and
the element torques follow from the torque rows (:class:`._engine.Engine`). Excitations at
one frequency add as complex amplitudes; distinct frequencies add as amplitudes
(``torque_amplitude``), or are synthesised into a waveform where they are multiples of one
fundamental (``torque_peak``). The maximum of every element over a speed range is refined
(:mod:`._peaks`): searched from every resonance crossing, torque-table breakpoint and local
maximum of the evaluated speeds.
"""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np

from ..analysis._damped import DampedModes
from ..errors import ModelWarning
from ..fe._assembly import System
from ..fe._static import StaticTorques, static_torques
from ..model._origin import located
from ..model._types import Model, SpeedRange
from ._elements import element_checks, element_response
from ._engine import Engine
from ._inputs import linear_grid, system_of
from ._peaks import breakpoints, crossings
from ._peaks import refine as refine_maxima
from ._results import ElementResponse, ResonanceCrossing, Response

DEFAULT_SPEEDS = 201
"""Speeds of the default sweep over an operating range."""


def _speeds(model: Model, speeds_rpm: Any) -> tuple[np.ndarray, bool]:
    """The driver speeds of the sweep and whether they span a range."""
    op = model.operation
    if speeds_rpm is None:
        if op is None:
            return np.array([0.0]), False
        if isinstance(op.speed_rpm, SpeedRange):
            return np.linspace(op.speed_rpm.min, op.speed_rpm.max, DEFAULT_SPEEDS), True
        return np.array([float(op.speed_rpm)]), False
    grid = linear_grid(speeds_rpm, what="speeds")
    if grid is not None:
        return grid, True
    values = np.sort(np.atleast_1d(np.asarray(speeds_rpm, dtype=float)))
    if np.any(values < 0) or not np.all(np.isfinite(values)):
        raise ValueError("speeds must be finite and zero or more")
    return values, len(values) > 1 and values[-1] > values[0]


def _evaluated(engine: Engine, grid: np.ndarray, refined: bool
               ) -> tuple[np.ndarray, np.ndarray, list[ResonanceCrossing]]:
    """(speeds to evaluate: the grid and the marks, the marks' indices among them, the
    crossings); the marks are the resonance crossings and the torque tables' breakpoints."""
    if not refined:
        return grid, np.zeros(0, dtype=np.intp), []
    numbers, f_n = engine.natural_frequencies()
    found = crossings(engine.excitations, numbers, f_n, grid[0], grid[-1])
    if engine.undamped and found:
        warnings.warn(ModelWarning(
            f"the model has no damping: the response is unbounded at the {len(found)} "
            f"crossings of an excitation with a natural frequency in the speed range (first "
            f"at {found[0].speed_rpm:.6g} rpm); the maxima are those of the speed grid",
            path="damping"), stacklevel=3)
        return grid, np.zeros(0, dtype=np.intp), found
    marks = np.array([c.speed_rpm for c in found]
                     + breakpoints(engine.excitations, grid[0], grid[-1]), dtype=float)
    union = np.unique(np.concatenate([grid, marks]))
    return union, np.searchsorted(union, marks), found


@located
def response(system_or_model: System | Model, *, speeds_rpm: Any = None, method: str = "auto",
             n_modes: int | None = None, refine: bool = True, synthesis: bool = True,
             damped: DampedModes | None = None) -> Response:
    """Steady-state vibratory torque and stress in every element over the driver speeds.

    Solves Z(omega) x = F, Z = K + i H + i omega C - omega^2 M, for every excitation at every
    speed (dynamics.md sections 2, 3), each solution checked by its residual.

    Parameters
    ----------
    system_or_model : System or Model
        A model (assembled here) or an assembled system, with ``loads``.
    speeds_rpm : array_like or tuple, optional
        Driver speeds [rpm]: an array, or ``(low, high, n)``; default the operating range
        (201 speeds) or the operating speed.
    method : str
        ``"auto"`` (the complete state-space expansion up to 200 DOF, dense LU up to 400,
        sparse LU above), ``"state space"``, ``"dense"``, ``"sparse"`` or ``"modal"``
        (superposition on the computed modes, with static correction of the modes left out:
        dynamics.md section 2). All but ``"modal"`` on a truncated basis are exact.
    n_modes : int, optional
        Undamped modes to compute (modal damping, crossings, modal superposition); default
        all for a small model, 20 for a large one (see :func:`torvib.modal`).
    refine : bool
        Refine the maxima between the speeds (default). Off, the maxima are those of the
        grid (quicker, not exact between the speeds).
    synthesis : bool
        Synthesise the waveform peaks ``torque_peak`` where the frequencies are multiples of
        one fundamental (default); off, ``torque_peak`` is None.
    damped : DampedModes, optional
        The damped modes of this model computed before (:func:`torvib.damped_modes`): the
        response takes their undamped modes, damping and state-space solution instead of
        solving them again.

    Returns
    -------
    Response
        Per element its torque amplitude [N m] over the speeds, the refined maximum and the
        speed there [rpm], stress [Pa] or mesh force [N], static torque and contributions;
        the checks against the limits, the resonance crossings, the solver and its worst
        residual ``residual_max``.

    Raises
    ------
    ModelError
        No loads; an exact resonance of an undamped model.

    Examples
    --------
    >>> r = torvib.response(torvib.load("examples/mill-side-drive.yaml"))
    >>> r.solver
    'exact expansion in all 2n complex modes of the damped state space'
    >>> coupling = r.element("pencoflex")
    >>> f"{coupling.max_torque_amplitude / 1e3:.3g} kN*m", f"{coupling.utilisation:.0%}"
    ('4.14 kN*m', '21%')
    >>> r.residual_max < 1e-10
    True
    """
    system = system_of(system_or_model, damped)
    engine = Engine(system, method=method, n_modes=n_modes, damped=damped,
                    synthesis=synthesis)
    grid, sweep = _speeds(system.model, speeds_rpm)
    union, marks, found = _evaluated(engine, grid, sweep and refine)
    refined = bool(sweep and refine and not engine.undamped)
    static = _static(engine)
    elements = _elements(engine, *_sweep(engine, grid, union, marks, refined), static)
    return Response(model=system.model.name, speeds_rpm=grid, elements=tuple(elements),
                    checks=tuple(element_checks(elements)), excitations=engine.excitations,
                    crossings=tuple(found), static=static, solver=engine.solver_text,
                    damping=engine.damping_text, undamped=engine.undamped, refined=refined,
                    residual_max=engine.log.residual_max)


def _sweep(engine: Engine, grid: np.ndarray, union: np.ndarray, marks: np.ndarray,
           refined: bool) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray | None]:
    """(maximum of every element, the speed there, its amplitudes on the grid, its waveform
    peaks on the grid or None) from the speeds ``union`` (the grid and the marks at
    ``marks``: crossings and breakpoints)."""
    amplitude, grouped = engine.combine(engine.torques(union))
    element_amp = engine.per_element(amplitude)
    on_grid = np.searchsorted(union, grid)
    element_peak = engine.element_peaks(amplitude[:, on_grid], grouped[:, on_grid])
    best, best_at = (refine_maxima(engine.amplitudes, union, element_amp, marks) if refined
                     else (element_amp.max(axis=1), union[element_amp.argmax(axis=1)]))
    return best, best_at, element_amp[:, on_grid], element_peak


def _static(engine: Engine) -> StaticTorques | None:
    """The static torques from the operating power, or None without one."""
    op = engine.system.model.operation
    if op is None or op.power is None:
        return None
    return static_torques(engine.system, rows=engine.rows)


def _elements(engine: Engine, best: np.ndarray, best_at: np.ndarray, amplitude: np.ndarray,
              peak: np.ndarray | None, static: StaticTorques | None) -> list[ElementResponse]:
    """Every element's result, with its torques at its speed of maximum (evaluated there
    once more, every element's speed at once)."""
    best_speeds = np.unique(best_at)
    at_best = engine.torques(best_speeds)
    amp_best, grouped_best = engine.combine(at_best)
    peaks_best = engine.element_peaks(amp_best, grouped_best)
    column = np.searchsorted(best_speeds, best_at)
    out = []
    for index, e in enumerate(engine.elements):
        c = column[index]
        out.append(element_response(
            engine, e, best[index], best_at[index], amplitude[index],
            None if peak is None else peak[index], static, at_best[:, c], amp_best[:, c],
            None if peaks_best is None else float(peaks_best[index, c])))
    return out
