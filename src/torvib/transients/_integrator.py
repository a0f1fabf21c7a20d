"""The reduced equations of a transient run, their error tolerances and their integration.

q'' + C_r q' + Lambda q = Phi_f^T T(t, Phi_f q, Phi_f q') in the integrated modal coordinates
q (dynamics.md 5), as the first-order system z' = A z + B T with two more states: the work of
the torques and the energy dissipated by damping (the energy balance of the run). SciPy's
``solve_ivp`` integrates it, restarting at every time where a torque jumps.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..errors import ModelError
from ._sources import RPM, Sources

PROGRESS_CALLS = 256
"""The progress display is told the time every this many evaluations of the equations."""


@dataclass(frozen=True, eq=False)
class Equations:
    """The reduced equations: z = [q, q', work, dissipated], z' = :meth:`rhs` (t, z).

    ``linear`` is A = [[0, I], [-Lambda, -C_r]], ``load`` Phi_f^T (B without its zero rows),
    ``gather`` the product [Phi_f q; Phi_f v] of the forced DOFs' angles and speeds,
    ``values`` Lambda. In a running start the rigid-body coordinates are integrated relative
    to a steady rotation q = ``drift`` t, so that the error control sees the deviation, not
    the angle (``drift_f``: that rotation's [angles; speeds] at the forced DOFs per second).
    """

    sources: Sources
    linear: np.ndarray
    load: np.ndarray
    gather: np.ndarray
    values: np.ndarray
    drift: np.ndarray
    drift_f: np.ndarray

    @property
    def r(self) -> int:
        """The number of integrated modes."""
        return len(self.values)

    def angles(self, t: float | np.ndarray, states: np.ndarray) -> np.ndarray:
        """The modal coordinates q of states at times t (the drift added back)."""
        return states[..., :self.r] + np.multiply.outer(t, self.drift)

    def rhs(self, t: float, z: np.ndarray) -> np.ndarray:
        """dz/dt at time ``t`` [s]."""
        r, nf = self.r, self.load.shape[1]
        state = z[:2 * r]
        at = self.gather @ state + self.drift_f * t
        speed = at[nf:]
        try:
            torque = self.sources.torques(t, at[:nf], speed)
        except OverflowError:  # Python floats raise where NumPy's give inf: the same end
            raise non_finite(t) from None
        out = np.empty_like(z)
        out[:2 * r] = self.linear @ state  # the drift lies in rigid modes (lambda = 0)
        v = state[r:]
        out[:r] -= self.drift
        elastic_and_damping = out[r:2 * r].copy()
        out[r:2 * r] += self.load @ torque
        out[2 * r] = torque @ speed
        # v^T C_r v = -v^T (-Lambda q - C_r v) - v^T Lambda q
        out[2 * r + 1] = -(v @ elastic_and_damping) - v @ (self.values * state[:r])
        # Left to the solver, a NaN shrinks the step to nothing over minutes, one warning per
        # rejected step; stopped here, the run says what went wrong. The two power states
        # are dot products of every torque, speed and modal state (0 * inf is NaN too), so
        # they turn non-finite with any of them: two scalar tests instead of one per state.
        if not (math.isfinite(out[2 * r]) and math.isfinite(out[2 * r + 1])):
            raise non_finite(t)
        return out


def equations(sources: Sources, phi_f: np.ndarray, c_r: np.ndarray, values: np.ndarray,
              *, drift: np.ndarray | None = None) -> Equations:
    """The reduced equations of the integrated modes ``phi_f`` (their rows at the forced
    DOFs), modal damping matrix ``c_r`` and eigenvalues ``values``; ``drift`` [1/s]: the
    steady rotation of a running start (None: none)."""
    r, nf = len(values), phi_f.shape[0]
    linear = np.zeros((2 * r, 2 * r))
    linear[:r, r:] = np.eye(r)
    linear[r:, :r] = -np.diag(values)
    linear[r:, r:] = -c_r
    gather = np.zeros((2 * nf, 2 * r))
    gather[:nf, :r] = phi_f
    gather[nf:, r:] = phi_f
    if drift is None:
        rotation, forced = np.zeros(r), np.zeros(2 * nf)
    else:
        rotation = np.asarray(drift, dtype=float)
        forced = gather[:, :r] @ rotation
    return Equations(sources=sources, linear=linear, load=np.ascontiguousarray(phi_f.T),
                     gather=gather, values=values, drift=rotation, drift_f=forced)


def non_finite(t: float) -> ModelError:
    """The error of equations that turned non-finite at time ``t`` [s]."""
    return ModelError(f"the equations of motion became non-finite at t = {t:.6g} s: a "
                      f"torque, a table value or a speed is out of any scale", path="transient")


@dataclass(frozen=True)
class Solver:
    """How to integrate: ``method`` ("DOP853" or "Radau"), the relative error bound ``rtol``
    and the absolute bounds ``atol`` per state (:func:`tolerances`)."""

    method: str
    rtol: float
    atol: np.ndarray


def integrate(eq: Equations, solver: Solver, t0: float, t1: float, z0: np.ndarray,
              samples: np.ndarray, until: Callable[[float, np.ndarray], float] | None = None,
              progress: Callable[[float], None] | None = None,
              ) -> tuple[np.ndarray, np.ndarray, float | None]:
    """States at ``samples`` (increasing, within [t0, t1]): one state per sample, at its
    own time; stops early where ``until(t, z)`` crosses zero upwards. Returns (times,
    states, stop time or None).

    The run is integrated piecewise between the breakpoints of the torques; each sample
    belongs to the piece that ends at or after it (a sample on a breakpoint to the piece
    before it), so that a sample a rounding error away from a breakpoint is neither lost
    nor doubled.
    """
    from scipy.integrate import solve_ivp

    edges = [t0] + [b for b in eq.sources.breakpoints if t0 < b < t1] + [t1]
    times, states = [], []
    z = np.asarray(z0, dtype=float)
    if len(samples) and samples[0] <= t0:
        times.append(np.array([t0]))
        states.append(z[None, :])
    rhs = _reporting(eq.rhs, progress)
    events = None if until is None else [_event(until)]
    options = {"jac": _jacobian(eq)} if solver.method == "Radau" else {}
    for a, b in zip(edges[:-1], edges[1:], strict=True):
        wanted = samples[(samples > a) & (samples <= b)]
        # the piece's end is integrated to in any case: the next piece starts from it
        t_eval = wanted if len(wanted) and wanted[-1] == b else np.append(wanted, b)
        # an overflow inside the solver's own steps shows as a non-finite state at the
        # next call of rhs, which stops the run with a ModelError: no warnings as well
        with np.errstate(over="ignore", invalid="ignore"):
            sol = solve_ivp(rhs, (a, b), z, method=solver.method, t_eval=t_eval,
                            rtol=solver.rtol, atol=solver.atol, events=events, **options)
        if sol.status == -1:
            raise ModelError(f"the integration failed after t = {a:g} s: {sol.message}",
                             path="transient")
        # SciPy leaves t and y as empty lists where no output time was reached (an
        # `until` met before the first sample)
        t_sol = np.asarray(sol.t, dtype=float).reshape(-1)
        y_sol = np.asarray(sol.y, dtype=float).reshape(len(z), len(t_sol))
        if sol.status == 1:  # the `until` event
            t_stop = float(sol.t_events[0][0])
            keep = min(len(t_sol), len(wanted))
            times.append(np.append(t_sol[:keep], t_stop))
            states.append(np.vstack([y_sol.T[:keep], sol.y_events[0][0][None, :]]))
            return np.concatenate(times), np.concatenate(states), t_stop
        times.append(t_sol[:len(wanted)])
        states.append(y_sol.T[:len(wanted)])
        z = y_sol[:, -1]
        if progress is not None:
            progress(b)
    return np.concatenate(times), np.concatenate(states), None


def _reporting(rhs: Callable[[float, np.ndarray], np.ndarray],
               progress: Callable[[float], None] | None,
               ) -> Callable[[float, np.ndarray], np.ndarray]:
    """``rhs``, telling ``progress`` the time every :data:`PROGRESS_CALLS` calls."""
    if progress is None:
        return rhs
    calls = 0

    def reporting(t: float, z: np.ndarray) -> np.ndarray:
        nonlocal calls
        calls += 1
        if calls % PROGRESS_CALLS == 0:
            progress(t)
        return rhs(t, z)

    return reporting


def _event(until: Callable[[float, np.ndarray], float]) -> Callable[[float, np.ndarray], float]:
    """A terminal solve_ivp event where ``until`` crosses zero upwards."""
    def event(t: float, y: np.ndarray) -> float:
        return until(t, y)

    event.terminal = True  # type: ignore[attr-defined]
    event.direction = 1  # type: ignore[attr-defined]
    return event


def _jacobian(eq: Equations) -> np.ndarray:
    """The Jacobian Radau is given: the linear part's (the torques' own derivatives left
    out, and those of the two energy states)."""
    r = eq.r
    jacobian = np.zeros((2 * r + 2, 2 * r + 2))
    jacobian[:2 * r, :2 * r] = eq.linear
    return jacobian


def characteristic_torques(sources: Sources) -> np.ndarray:
    """A torque magnitude [N m] at each forced DOF: the scale of the response."""
    out = np.zeros(len(sources.dofs))
    m = sources.motor
    if m is not None and sources.motor_slot is not None:
        if m.torques is not None:
            out[sources.motor_slot] += max(abs(t) for t in m.torques)
        if m.average_torque is not None:
            out[sources.motor_slot] += max(abs(t) for t in m.average_torque.torque)
            if m.pulsating_torque is not None:
                out[sources.motor_slot] += max(abs(t) for t in m.pulsating_torque.torque)
    for resisting in sources.resisting:
        out[resisting.slot] += abs(resisting.law(sources.reference_rpm[resisting.slot]))
    for step in sources.steps:
        out[step.slot] += abs(step.torque)
    for fault in sources.faults:
        out[fault.slot] += abs(fault.base) * sum(abs(a) for a in fault.amplitudes)
    for load in sources.loads:
        out[load.slot] += abs(load.amplitude(sources.reference_rpm[load.slot]))
    if not out.any():
        out[:] = 1.0
    return np.where(out > 0, out, out.max())


def tolerances(sources: Sources, phi_f: np.ndarray, values: np.ndarray, rigid: np.ndarray,
               *, rtol: float, reference_rpm: float, duration: float) -> np.ndarray:
    """The absolute error bound of every state: ``rtol`` times its scale under the run's
    torques (a flexible mode's static deflection, 1 mrad of the driver for a rigid-body
    mode, the work of the torques over ``duration`` [s] for the energy states)."""
    r = len(values)
    char = characteristic_torques(sources)
    atol = np.empty(2 * r + 2)
    with np.errstate(divide="ignore"):
        q_scale = np.where(rigid, 0.0,
                           (np.abs(phi_f).T @ char) / np.where(rigid, 1.0, values))
    omega_ref = reference_rpm * RPM
    rigid_scale = 1.0 / np.maximum(np.abs(phi_f[0]), 1e-300)  # q per rad of the driver
    q_scale = np.where(rigid, rigid_scale * 1e-3, q_scale)  # 1 mrad of the driver
    v_scale = np.where(rigid, rigid_scale * omega_ref,
                       q_scale * np.sqrt(np.maximum(values, 0)))
    atol[:r] = rtol * q_scale
    atol[r:2 * r] = rtol * v_scale
    work_scale = float(np.sum(char)) * max(omega_ref, 1.0) * duration
    atol[2 * r:] = rtol * work_scale
    return np.where(atol > 0, atol, rtol)


def output_samples(t_end: float, step: float) -> np.ndarray:
    """The output times 0, step, 2 step, ... and ``t_end`` [s] (the last one exactly
    ``t_end``, also where a multiple of ``step`` meets it to rounding)."""
    n = int(np.floor(t_end / step + 1e-9))
    times = np.arange(n + 1) * step
    if n == 0 or t_end - times[-1] > 1e-9 * step:
        times = np.append(times, t_end)
    else:
        times[-1] = t_end
    return times


def nice_step(step: float) -> float:
    """The largest 1-2-5 value not above ``step``."""
    exponent = np.floor(np.log10(step))
    for m in (5.0, 2.0, 1.0):
        if m * 10 ** exponent <= step:
            return float(m * 10 ** exponent)
    return float(10 ** exponent)
