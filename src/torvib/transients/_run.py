"""``torvib.transient``: a start-up, fault or load step integrated in time (dynamics.md 5).

The run in its steps, each a module of its own: the set-up (system, driver, sources, modal
reduction: :mod:`._setup`, :mod:`._sources`, :mod:`._reduce`), the damping in the reduced
coordinates (:mod:`._damping`), the initial state (:mod:`._start`), the integration with its
tolerances (:mod:`._integrator`), the outputs (:mod:`._outputs`), the element peaks and
fatigue (:mod:`._peaks`, :mod:`._fatigue`) and the checks (:mod:`._checks`).
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..errors import ArgumentError, ModelError
from ..model._origin import located
from ..model._types import Model, TransientSpec
from ..model._validation._transient import check_samples
from ._checks import energy_balance, limit_checks, plausibility, stress_limits, unreached
from ._damping import RunDamping, run_damping
from ._integrator import (
    Equations,
    Solver,
    equations,
    integrate,
    nice_step,
    output_samples,
    tolerances,
)
from ._outputs import element_torques, sampled, windows
from ._peaks import element_peaks
from ._plausible import check_output_step, check_resisting
from ._result import Transient
from ._setup import Setup, set_up
from ._sources import RPM
from ._start import Start, initial_state

DEFAULT_RTOL = 1e-5
"""Default relative error bound of the integrator (peak torques to better than 0.1 %)."""


@located
def transient(model: Model, *, case: str | None = None, duration: float | None = None,
              rtol: float | None = None,
              progress: Callable[[float], None] | None = None) -> Transient:
    """Integrate the model's ``transient`` section (or one of its ``cases``) in time.

    The train's modes up to a cutoff are integrated (DOP853, or Radau where the section
    says), the others respond quasi-statically (dynamics.md 5); every element's torque is
    followed, its peaks refined between samples, a shaft section's fatigue counted by
    rainflow and Miner (dynamics.md 6) and checked against the model's limits.

    Parameters
    ----------
    model : Model
        A validated model with a ``transient`` section.
    case : str or None
        A name in ``transient.cases`` (None: the section's own run).
    duration : float or None
        Length of the run [s], instead of the section's ``duration``.
    rtol : float or None
        Relative error bound of the integration [-]; default the section's ``rtol``, else
        :data:`DEFAULT_RTOL` (peak torques to better than 0.1 %).
    progress : callable or None
        Called as ``progress(fraction)`` as the run advances, fraction in [0, 1] (the
        command line's display).

    Returns
    -------
    Transient
        The sampled run: ``times`` [s], ``node_speeds_rpm`` and ``driver_speed_rpm``
        [rpm], ``element_torques`` [N m] of every element that carries torque, one
        :class:`ElementPeak` per element in ``elements`` (peak torques with their time and
        speed, reversals, stress and fatigue), the limit ``checks``, how the run stopped
        (``stopped_by``, ``time_to_until_s``), the events that never acted
        (``events_not_applied``: the run ended first), the method, damping and ``energy``
        balance.

    Raises
    ------
    ModelError
        No transient section, or a run that cannot start (see docs/transient.md): a load
        at an order at a node the driver does not turn, a resisting torque beyond 10 times
        the driver's rated torque, an ``output_step`` finer than 1/1000 of the period of
        the run's highest frequency.
    ArgumentError
        A ``duration`` of more output samples than torvib keeps.

    Examples
    --------
    The first 0.2 s of the mill's start-up:

    >>> model = torvib.load("examples/mill-side-drive.yaml")
    >>> run = torvib.transient(model, duration=0.2)
    >>> run.stopped_by, run.final_time_s, len(run.times)
    ('duration', 0.2, 201)
    >>> run.modes_integrated, run.modes_total
    (7, 55)
    >>> peak = max(run.elements, key=lambda e: e.peak_torque)
    >>> peak.name, f"{peak.max_torque / 1e3:.3g} kN*m at {peak.time_of_max_s:.3f} s"
    ('intermediate.sections.2', '371 kN*m at 0.054 s')
    """
    spec = _run_spec(model, case, duration)
    rtol = rtol if rtol is not None else (spec.rtol if spec.rtol is not None else DEFAULT_RTOL)
    run = _integrated(model, spec, case=case, duration=duration, rtol=rtol, progress=progress)
    result = _results(model, case, run)
    plausibility(run.start.sources, result.driver_speed_rpm, result.energy["balance_error"])
    stress_limits(model, result.elements)
    if run.t_stop is not None:
        unreached(result, spec, case)
    return result


@dataclass(frozen=True, eq=False)
class _Integrated:
    """A run as integrated: its set-up, damping, initial state, equations and solver, and
    its states at the output ``times`` (``t_stop``: where ``until`` stopped it, or None)."""

    spec: TransientSpec
    setup: Setup
    damping: RunDamping
    start: Start
    eq: Equations
    solver: Solver
    times: np.ndarray
    states: np.ndarray
    t_stop: float | None


def _integrated(model: Model, spec: TransientSpec, *, case: str | None,
                duration: float | None, rtol: float,
                progress: Callable[[float], None] | None) -> _Integrated:
    """Set the run up, from its system to its initial state, and integrate it."""
    setup = set_up(model, spec)
    where = "transient" if case is None else f"transient.cases.{case}"
    check_resisting(model, spec, setup, where)
    red = setup.reduction
    damping = run_damping(model, setup.system, red)
    start = initial_state(model, spec, setup)
    atol = tolerances(start.sources, setup.phi_f, red.eigenvalues, red.rigid, rtol=rtol,
                      reference_rpm=setup.reference_rpm, duration=spec.duration)
    solver = Solver(method=spec.integrator, rtol=rtol, atol=atol)
    samples = _samples(spec, case, duration, setup)
    eq = equations(start.sources, setup.phi_f, damping.modal, red.eigenvalues,
                   drift=start.drift)
    report = (lambda t: progress(min(t / spec.duration, 1.0))) if progress else None
    times, states, t_stop = integrate(eq, solver, 0.0, spec.duration, start.state, samples,
                                      _until(spec, setup), report)
    return _Integrated(spec=spec, setup=setup, damping=damping, start=start, eq=eq,
                       solver=solver, times=times, states=states, t_stop=t_stop)


def _results(model: Model, case: str | None, run: _Integrated) -> Transient:
    """The outputs of an integrated run: element torques, peaks, checks and energy."""
    spec, setup, red = run.spec, run.setup, run.setup.reduction
    out = element_torques(setup, run.damping)
    at = sampled(run.eq, setup, out, run.times, run.states)
    driver_rpm = at.speeds_rpm[:, setup.driver]
    peaks, histories = element_peaks(model, spec, setup.system, out, at, driver_rpm,
                                     windows(run.eq, run.solver, setup, out, at))
    system, times = setup.system, run.times
    return Transient(
        model=model, case=case, times=times, dof_labels=system.dof_labels,
        node_speeds_rpm=at.speeds_rpm, driver_speed_rpm=driver_rpm,
        element_names=tuple(p.name for p in peaks), element_kinds=tuple(p.kind for p in peaks),
        element_torques=np.column_stack(histories) if histories else np.zeros((len(times), 0)),
        elements=tuple(peaks),
        checks=tuple(check for p in peaks for check in limit_checks(model, p, spec)),
        final_time_s=float(times[-1]),
        stopped_by="until" if run.t_stop is not None else "duration",
        time_to_until_s=run.t_stop, reference_rpm=float(setup.reference_rpm),
        method=_method(setup, spec, run.solver.rtol), damping=run.damping.note,
        cutoff_hz=red.cutoff_hz, modes_integrated=red.n_kept, modes_total=system.n_dof,
        energy=energy_balance(at, run.start.state, red.eigenvalues,
                              running=spec.start == "running"),
        rtol=float(run.solver.rtol), loads=run.start.sources.load_names,
        events_not_applied=tuple(name for name, e in spec.events.items()
                                 if e.start >= float(times[-1])))


def _run_spec(model: Model, case: str | None, duration: float | None) -> TransientSpec:
    """The run of ``model.transient`` (or of its ``case``), with the call's ``duration``."""
    if model.transient is None:
        raise ModelError("the model has no 'transient' section", path="transient")
    spec = model.transient.case(case)
    if duration is not None:
        if not 0 < duration < math.inf:
            raise ModelError(f"duration must be positive and finite, got {duration:g} s",
                             path="transient.duration")
        spec = dataclasses.replace(spec, duration=float(duration))
    return spec


def _samples(spec: TransientSpec, case: str | None, duration: float | None,
             setup: Setup) -> np.ndarray:
    """The output times [s]: every ``output_step`` (no finer than the run's highest
    frequency can use), by default a 1-2-5 step of at most 1 ms and 1/25 of the period of
    the highest forcing frequency (50 Hz at least)."""
    if spec.output_step is not None:
        check_output_step(spec.output_step, setup,
                          "transient" if case is None else f"transient.cases.{case}")
    forcing_hz = setup.forcing_hz
    step = spec.output_step or nice_step(min(1e-3, 1.0 / (25.0 * max(forcing_hz, 50.0))))
    try:
        check_samples(spec.duration, step,
                      path="transient.duration" if case is None else f"transient.cases.{case}")
    except ModelError as exc:
        if duration is None:
            raise
        # the duration came from the call (the CLI's --duration), not from the model's file
        raise ArgumentError(f"duration {duration:g} s: {exc.message}") from None
    return output_samples(spec.duration, step)


def _until(spec: TransientSpec, setup: Setup) -> Callable[[float, np.ndarray], float] | None:
    """The stop condition of ``until``: the driver's speed minus its target [rad/s] (None
    without one)."""
    if spec.until_speed is None:
        return None
    target = spec.until_speed * setup.reference_rpm * RPM
    row, r = setup.reduction.shapes[setup.driver], setup.reduction.n_kept

    def until(t: float, z: np.ndarray) -> float:
        return float(row @ z[r:2 * r]) - target

    return until


def _method(setup: Setup, spec: TransientSpec, rtol: float) -> str:
    """The integration method of the run, in words."""
    red = setup.reduction
    solver = ("explicit Runge-Kutta DOP853 (order 8)" if spec.integrator == "DOP853" else
              "implicit Runge-Kutta Radau IIA (order 5, Jacobian of the linear part)")
    return (f"modal reduction: {red.n_kept} of {setup.system.n_dof} modes integrated "
            f"(rigid-body modes and flexible modes up to {red.cutoff_hz:g} Hz), the rest "
            f"quasi-static (static correction); {solver}, rtol {rtol:g}")
