"""``torvib.transient``: a start-up, fault or load step integrated in time (dynamics.md 5).

See :mod:`torvib.transients._reduce` for the method (modal reduction with static correction,
DOP853) and :mod:`torvib.transients._sources` for the torques.
"""

from __future__ import annotations

import dataclasses
import math
import warnings
from collections.abc import Callable

import numpy as np

from ..analysis._modal import Modes
from ..errors import ArgumentError, ModelError, ModelWarning
from ..fe._damping import damping_matrices, torque_rows
from ..fe._kinematics import kinematics
from ..model._geometry import shear_stress_factor
from ..model._origin import located
from ..model._refs import ElementRef
from ..model._types import Model
from ..model._validation._transient import check_samples
from ._fatigue import allowable_events, cycles, damage
from ._reduce import dominant_omega, equivalent_viscous, prepare, reduce
from ._result import ElementPeak, Transient, TransientCheck
from ._sources import RPM, Sources, build_sources

DEFAULT_RTOL = 1e-5
"""Default relative error bound of the integrator (peak torques to better than 0.1 %)."""

CUTOFF_FACTOR = 5.0
"""Default cutoff: this many times the highest forcing frequency ..."""

CUTOFF_FLOOR_HZ = 500.0
"""... and at least this [Hz]."""

REVERSAL_BAND = 1e-3
"""A torque reversal crosses from below -band to above +band (or back), band this share of
the element's peak torque."""


def _reference(spec, model, driver_rpm_fallback=1.0) -> float:
    motor = spec.motor
    if motor is not None and motor.synchronous_rpm is not None:
        return motor.synchronous_rpm
    if model.operation is not None and model.operation.speed_rpm is not None:
        return float(model.operation.nominal_rpm)
    return driver_rpm_fallback


def _ratio(system, driver: int) -> np.ndarray:
    """Speed of every DOF per driver speed (NaN where the driver does not turn it)."""
    if system.model.operation is not None:
        return kinematics(system).ratio
    shapes = system.rigid_shapes
    for j in range(shapes.shape[1]):
        if shapes[driver, j] != 0:
            ratio = shapes[:, j] / shapes[driver, j]
            return np.where(ratio != 0, ratio, np.nan)
    return np.full(system.n_dof, np.nan)


def _modal_ratios(modes: Modes, kept: np.ndarray, model: Model, shift: int) -> np.ndarray:
    """zeta of the integrated modes from ``damping.modal`` (mode numbers of the model
    itself; ``shift`` rigid-body modes added by turning ground gears come first)."""
    spec = model.damping
    zeta = np.zeros(len(kept))
    for i, index in enumerate(kept):
        number = index + 1 - shift
        if not modes.rigid[index] and number >= 1:
            zeta[i] = spec.modal_ratio(number)
    return zeta


def _characteristic(sources: Sources, n_forced: int) -> np.ndarray:
    """A torque magnitude [N m] at each forced DOF: the scale of the response."""
    out = np.zeros(n_forced)
    m = sources.motor
    if m is not None and sources.motor_slot is not None:
        if m.torques is not None:
            out[sources.motor_slot] += max(abs(t) for t in m.torques)
        if m.average_torque is not None:
            out[sources.motor_slot] += max(abs(t) for t in m.average_torque.torque)
            if m.pulsating_torque is not None:
                out[sources.motor_slot] += max(abs(t) for t in m.pulsating_torque.torque)
    for slot, fn, _ in sources._resisting_fn:
        out[slot] += abs(fn(sources.reference_rpm[slot]))
    for slot, _, value, _ in sources.steps:
        out[slot] += abs(value)
    for slot, _, base, _, amps, _ in sources.faults:
        out[slot] += abs(base) * sum(abs(a) for a in amps)
    for slot, fn, _ in sources._load_fn:
        out[slot] += abs(fn(sources.reference_rpm[slot]))
    if not out.any():
        out[:] = 1.0
    return np.where(out > 0, out, out.max())


class _Integrator:
    """The reduced equations q'' + C_r q' + Lambda q = Phi_f^T T(t, Phi_f q, Phi_f q'),
    with the work of the torques and the dissipated energy as two extra states."""

    def __init__(self, sources: Sources, phi_f: np.ndarray, c_r: np.ndarray,
                 values: np.ndarray, rtol: float, atol: np.ndarray) -> None:
        r, nf = len(values), phi_f.shape[0]
        self.sources = sources
        self.r, self.nf = r, nf
        self.rtol = rtol
        self.atol = atol
        self.breakpoints = sources.breakpoints
        # z' = A z + B T: A = [[0, I], [-Lambda, -C_r]], B = [0; Phi_f^T]
        self.linear = np.zeros((2 * r, 2 * r))
        self.linear[:r, r:] = np.eye(r)
        self.linear[r:, :r] = -np.diag(values)
        self.linear[r:, r:] = -c_r
        self.load = np.ascontiguousarray(phi_f.T)
        # [Phi_f q; Phi_f v] in one product
        self.gather = np.zeros((2 * nf, 2 * r))
        self.gather[:nf, :r] = phi_f
        self.gather[nf:, r:] = phi_f
        self.values = values
        self.method = "DOP853"
        self.jacobian = np.zeros((2 * r + 2, 2 * r + 2))
        self.jacobian[:2 * r, :2 * r] = self.linear  # the torques' own derivatives left out
        self.progress = None
        self.calls = 0
        self.drift = np.zeros(r)
        self.drift_f = np.zeros(2 * nf)

    def set_drift(self, drift: np.ndarray) -> None:
        """Integrate the rigid-body coordinates relative to a steady rotation q = drift t
        (a running start), so that the error control sees the deviation, not the angle."""
        self.drift = np.asarray(drift, dtype=float)
        self.drift_f = self.gather[:, :self.r] @ self.drift

    def angles(self, t, states: np.ndarray) -> np.ndarray:
        """The modal coordinates q of states at times t (the drift added back)."""
        return states[..., :self.r] + np.multiply.outer(t, self.drift)

    def rhs(self, t: float, z: np.ndarray) -> np.ndarray:
        r, nf = self.r, self.nf
        if self.progress is not None:
            self.calls += 1
            if self.calls % 256 == 0:
                self.progress(t)
        state = z[:2 * r]
        at = self.gather @ state + self.drift_f * t
        speed = at[nf:]
        try:
            torque = self.sources.torques(t, at[:nf], speed)
        except OverflowError:  # Python floats raise where NumPy's give inf: the same end
            raise self._non_finite(t) from None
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
            raise self._non_finite(t)
        return out

    @staticmethod
    def _non_finite(t: float) -> ModelError:
        return ModelError(f"the equations of motion became non-finite at t = {t:.6g} s: a "
                          f"torque, a table value or a speed is out of any scale",
                          path="transient")

    def run(self, t0: float, t1: float, z0: np.ndarray, samples: np.ndarray,
            until=None, progress=None):
        """States at ``samples`` (within [t0, t1]); stops early where ``until(t, z)``
        crosses zero upwards. Returns (times, states, stop time or None)."""
        from scipy.integrate import solve_ivp

        edges = [t0] + [b for b in self.breakpoints if t0 < b < t1] + [t1]
        times, states = [], []
        self.progress = progress
        z = np.asarray(z0, dtype=float)
        if len(samples) and samples[0] <= t0:
            times.append(np.array([t0]))
            states.append(z[None, :])
        events = None
        if until is not None:
            def event(t, y):
                return until(t, y)
            event.terminal = True  # type: ignore[attr-defined]
            event.direction = 1  # type: ignore[attr-defined]
            events = [event]
        for a, b in zip(edges[:-1], edges[1:], strict=True):
            inside = samples[(samples > a) & (samples < b)]
            at_end = np.any(np.abs(samples - b) <= 1e-9 * max(abs(b), 1e-12))
            options = {"jac": self.jacobian} if self.method == "Radau" else {}
            # an overflow inside the solver's own steps shows as a non-finite state at the
            # next call of rhs, which stops the run with a ModelError: no warnings as well
            with np.errstate(over="ignore", invalid="ignore"):
                sol = solve_ivp(self.rhs, (a, b), z, method=self.method,
                                t_eval=np.append(inside, b), rtol=self.rtol, atol=self.atol,
                                events=events, **options)
            if sol.status == -1:
                raise ModelError(f"the integration failed after t = {a:g} s: {sol.message}",
                                 path="transient")
            # SciPy leaves t and y as empty lists where no output time was reached (an
            # `until` met before the first sample)
            t_sol = np.asarray(sol.t, dtype=float).reshape(-1)
            y_sol = np.asarray(sol.y, dtype=float).reshape(len(z), len(t_sol))
            if sol.status == 1:  # the `until` event
                t_stop = float(sol.t_events[0][0])
                times.append(np.append(t_sol, t_stop))
                states.append(np.vstack([y_sol.T, sol.y_events[0][0][None, :]]))
                return np.concatenate(times), np.concatenate(states), t_stop
            keep = len(t_sol) if at_end else len(t_sol) - 1
            times.append(t_sol[:keep])
            states.append(y_sol.T[:keep])
            z = y_sol[:, -1]
            if progress is not None:
                progress(b)
        return np.concatenate(times), np.concatenate(states), None


def _samples(t_end: float, step: float) -> np.ndarray:
    n = int(np.floor(t_end / step + 1e-9))
    times = np.arange(n + 1) * step
    if t_end - times[-1] > 1e-9 * step:
        times = np.append(times, t_end)
    return times


def _nice_step(step: float) -> float:
    """The largest 1-2-5 value not above ``step``."""
    exponent = np.floor(np.log10(step))
    for m in (5.0, 2.0, 1.0):
        if m * 10 ** exponent <= step:
            return float(m * 10 ** exponent)
    return float(10 ** exponent)


@located
def transient(model: Model, *, case: str | None = None, duration: float | None = None,
              rtol: float | None = None,
              progress: Callable[[float], None] | None = None) -> Transient:
    """Integrate the model's ``transient`` section (or one of its ``cases``).

    Parameters
    ----------
    model
        A validated model with a ``transient`` section.
    case
        A name in ``transient.cases`` (None: the section's own run).
    duration
        Overrides the section's duration [s].
    rtol
        Relative error bound of the integration; default the section's ``rtol``, else
        :data:`DEFAULT_RTOL` (peak torques to better than 0.1 %).
    progress
        Called as ``progress(fraction)`` as the run advances (the CLI's display).

    Returns
    -------
    Transient

    Raises
    ------
    ModelError
        No transient section, or a run that cannot start (see docs/transient.md).
    """
    if model.transient is None:
        raise ModelError("the model has no 'transient' section", path="transient")
    spec = model.transient.case(case)
    if duration is not None:
        if not 0 < duration < math.inf:
            raise ModelError(f"duration must be positive and finite, got {duration:g} s",
                             path="transient.duration")
        spec = dataclasses.replace(spec, duration=float(duration))
    rtol = rtol if rtol is not None else (spec.rtol if spec.rtol is not None else DEFAULT_RTOL)
    system = prepare(model)
    nodes = system.nodes
    if spec.start == "running" and system.n_rigid == 0:
        raise ModelError("a 'running' start needs a train free to turn, but this one is tied "
                         "to the frame (springs or gears on the ground); a driven machine "
                         "modelled as the frame turns with 'ground_gears'",
                         path="transient.start")

    def resolve(ref, path):
        return nodes.resolve(ref, path=path)

    op = model.operation
    driver = None
    if spec.motor is not None and spec.motor.at is not None:
        driver = resolve(spec.motor.at, "transient.motor.at")
    elif op is not None:
        driver = resolve(op.driver, "operation.driver")
    reference_rpm = _reference(spec, model)
    ratio = _ratio(system, driver) if driver is not None else np.full(system.n_dof, np.nan)
    sources = build_sources(spec, model, resolve, driver=driver, ratio=ratio,
                            reference_rpm=reference_rpm)
    if not len(sources.dofs):
        raise ModelError("the run has no torque: give a motor, resisting torques or events",
                         path="transient")
    if driver is None:
        driver = int(sources.dofs[0])
    max_rpm = reference_rpm * max(1.0, spec.until_speed or 1.0)
    forcing_hz = sources.forcing_frequency_hz(max_rpm)
    cutoff = spec.modes_up_to_hz or max(CUTOFF_FACTOR * forcing_hz, CUTOFF_FLOOR_HZ)
    red = reduce(system, sources.dofs, cutoff)
    modes = red.modes
    phi = red.shapes
    phi_f = phi[sources.dofs]
    r = red.n_kept

    # --- damping ---------------------------------------------------------------------
    dm = damping_matrices(system)
    omega_e = dominant_omega(modes)
    c_phys = dm.viscous
    notes = []
    if dm.has_hysteretic:
        c_phys = c_phys + equivalent_viscous(system, dm.h_values, omega_e)
        notes.append("loss factors as equivalent viscous damping c = eta k / omega_e, omega_e "
                     "the eigenfrequency of the mode in which the element holds its largest "
                     "share of strain energy")
    if dm.has_viscous:
        notes.append("viscous dampers, disk and spring damping" +
                     (", Rayleigh a M + b K" if dm.rayleigh_mass or dm.rayleigh_stiffness
                      else ""))
    shift = system.n_rigid - (0 if system.model is model else
                              _grounded_rigid(model))
    zeta = _modal_ratios(modes, red.kept, model, shift)
    c_r = np.asarray(phi.T @ (c_phys @ phi)) if c_phys.nnz else np.zeros((r, r))
    c_r = c_r + np.diag(2.0 * zeta * np.sqrt(np.maximum(red.eigenvalues, 0.0)))
    if np.any(zeta):
        notes.append("modal damping 2 zeta omega on the integrated flexible modes")
    damping_note = "; ".join(notes) if notes else "undamped"
    rows = torque_rows(system, dm)
    row_element = rows.element
    with np.errstate(divide="ignore", invalid="ignore"):
        row_scale = np.where(np.isfinite(omega_e[row_element]) & (rows.loss_factor > 0),
                             rows.loss_factor / omega_e[row_element], 0.0)
    elastic_phi = np.asarray(rows.elastic @ phi)
    elastic_res = np.asarray(rows.elastic @ red.residual)
    damping_phi = np.asarray(rows.viscous @ phi) + row_scale[:, None] * elastic_phi

    # --- initial state ---------------------------------------------------------------
    z0 = np.zeros(2 * r + 2)
    if spec.start == "running":
        assert op is not None  # validation: a running start has operation.speed
        sources = _running(sources, spec, model, system, ratio, driver, reference_rpm)
        omega0 = np.nan_to_num(ratio) * float(op.nominal_rpm) * RPM
        w_f0 = omega0[sources.dofs]
        # the static state carries the steady torques: harmonic loads and events excluded
        steady = dataclasses.replace(sources, loads=[], steps=[], faults=[])
        force0 = steady.torques(0.0, np.zeros(len(sources.dofs)), w_f0)
        flex = ~red.rigid
        q0 = np.zeros(r)
        q0[flex] = (phi_f[:, flex].T @ force0) / red.eigenvalues[flex]
        v0 = phi.T @ (system.mass @ omega0)
        rigid_force = phi_f[:, ~flex].T @ force0
        scale = np.sum(np.abs(force0 * phi_f[:, ~flex].T), axis=1) if (~flex).any() else []
        for j, (f, s) in enumerate(zip(rigid_force, scale, strict=True)):
            if s > 0 and abs(f) > 1e-3 * s:
                warnings.warn(ModelWarning(
                    f"the torques at the running state do not balance ({100 * abs(f) / s:.2g} "
                    f"% of their sum, rigid-body mode {j + 1}): the train does not start "
                    f"steady", path="transient.start"), stacklevel=2)
        z0[:r], z0[r:2 * r] = q0, v0
        sources = dataclasses.replace(sources, motor_angle0=float((phi_f @ q0)[
            sources.motor_slot]) if sources.motor_slot is not None else 0.0)

    # --- tolerances ------------------------------------------------------------------
    char = _characteristic(sources, len(sources.dofs))
    lam = red.eigenvalues
    atol = np.empty(2 * r + 2)
    rigid = red.rigid
    with np.errstate(divide="ignore"):
        q_scale = np.where(rigid, 0.0, (np.abs(phi_f).T @ char) / np.where(rigid, 1.0, lam))
    omega_ref = reference_rpm * RPM
    rigid_scale = 1.0 / np.maximum(np.abs(phi_f[0]), 1e-300)  # q per rad of the driver
    q_scale = np.where(rigid, rigid_scale * 1e-3, q_scale)  # 1 mrad of the driver
    v_scale = np.where(rigid, rigid_scale * omega_ref, q_scale * np.sqrt(np.maximum(lam, 0)))
    atol[:r] = rtol * q_scale
    atol[r:2 * r] = rtol * v_scale
    work_scale = float(np.sum(char)) * max(omega_ref, 1.0) * spec.duration
    atol[2 * r:] = rtol * work_scale
    atol = np.where(atol > 0, atol, rtol)

    # --- integrate -------------------------------------------------------------------
    step = spec.output_step or _nice_step(min(1e-3, 1.0 / (25.0 * max(forcing_hz, 50.0))))
    try:
        check_samples(spec.duration, step,
                      path="transient.duration" if case is None else f"transient.cases.{case}")
    except ModelError as exc:
        if duration is None:
            raise
        # the duration came from the call (the CLI's --duration), not from the model's file
        raise ArgumentError(f"duration {duration:g} s: {exc.message}") from None
    samples = _samples(spec.duration, step)
    integrator = _Integrator(sources, phi_f, c_r, lam, rtol, atol)
    integrator.method = spec.integrator
    if spec.start == "running":
        integrator.set_drift(np.where(red.rigid, z0[r:2 * r], 0.0))
    until = None
    if spec.until_speed is not None:
        target = spec.until_speed * reference_rpm * RPM
        row = phi[driver]

        def until(t, z):
            return float(row @ z[r:2 * r]) - target

    report = (lambda t: progress(min(t / spec.duration, 1.0))) if progress else None
    times, states, t_stop = integrator.run(0.0, spec.duration, z0, samples, until, report)

    # --- outputs ---------------------------------------------------------------------
    q, v = integrator.angles(times, states), states[:, r:2 * r]
    forces = np.array([sources.torques(t, phi_f @ qi, phi_f @ vi)
                       for t, qi, vi in zip(times, q, v, strict=True)])
    row_torques = q @ elastic_phi.T + forces @ elastic_res.T + v @ damping_phi.T
    speeds = v @ phi.T / RPM
    driver_rpm = speeds[:, driver]
    sense = _driving_sense(rows, red, sources, system)
    row_torques *= sense[row_element][None, :]

    def window(k: int):
        """Row torques and driver speed on a fine grid around sample k (re-integrated)."""
        a, b = times[max(k - 1, 0)], times[min(k + 1, len(times) - 1)]
        if b <= a:
            return None
        grid = np.linspace(a, b, 41)
        _, zs, _ = integrator.run(a, b, states[max(k - 1, 0)], grid)
        qs, vs = integrator.angles(grid[:len(zs)], zs), zs[:, r:2 * r]
        fs = np.array([sources.torques(t, phi_f @ qi, phi_f @ vi)
                       for t, qi, vi in zip(grid[:len(zs)], qs, vs, strict=True)])
        torques = (qs @ elastic_phi.T + fs @ elastic_res.T + vs @ damping_phi.T)
        return grid[:len(zs)], torques * sense[row_element][None, :], vs @ phi[driver] / RPM

    windows: dict[int, object] = {}
    elements, names, kinds, histories, checks = [], [], [], [], []
    for e, (start, stop) in enumerate(rows.spans):
        if stop <= start:
            continue
        name, kind = system.element_names[e], system.layout.kinds[e]
        block = row_torques[:, start:stop]
        peak = _refined_extreme(block, times, driver_rpm, windows, window, start, stop, +1)
        low = _refined_extreme(block, times, driver_rpm, windows, window, start, stop, -1)
        worst = int(np.argmax(np.max(np.abs(block), axis=0)))
        history = block[:, worst]
        names.append(name)
        kinds.append(kind)
        histories.append(history)
        top = max(abs(peak[0]), abs(low[0]))
        stress, dmg, allowed = _shaft_fatigue(model, name, kind, block, spec)
        elements.append(ElementPeak(
            name=name, kind=kind, max_torque=peak[0], time_of_max_s=peak[1],
            speed_at_max_rpm=peak[2], min_torque=low[0], time_of_min_s=low[1],
            speed_at_min_rpm=low[2], reversals=_reversals(history, REVERSAL_BAND * top),
            final_torque=float(history[-1]),
            max_stress=None if stress is None else stress * top / max(
                np.max(np.abs(block)), 1e-300),
            damage_per_event=dmg, allowable_events=allowed))
        checks.extend(_checks(model, elements[-1], spec))
    kinetic = 0.5 * float(v[-1] @ v[-1])
    strain = 0.5 * float(np.sum(lam * q[-1] ** 2))  # the drift lies in rigid modes
    work, dissipated = float(states[-1, 2 * r]), float(states[-1, 2 * r + 1])
    if spec.start == "running":
        work += 0.5 * float(z0[r:2 * r] @ z0[r:2 * r]) + 0.5 * float(np.sum(lam * z0[:r] ** 2))
    balance = (work - kinetic - strain - dissipated) / max(abs(work), kinetic + strain, 1e-300)
    stopped = "until" if t_stop is not None else "duration"
    _plausibility(spec, sources, driver_rpm, balance)
    return Transient(
        model=model, case=case, times=times, dof_labels=system.dof_labels,
        node_speeds_rpm=speeds, driver_speed_rpm=driver_rpm, element_names=tuple(names),
        element_kinds=tuple(kinds),
        element_torques=np.column_stack(histories) if histories else np.zeros((len(times), 0)),
        elements=tuple(elements), checks=tuple(checks), final_time_s=float(times[-1]),
        stopped_by=stopped, time_to_until_s=t_stop, reference_rpm=float(reference_rpm),
        method=(f"modal reduction: {r} of {system.n_dof} modes integrated (rigid-body modes "
                f"and flexible modes up to {cutoff:g} Hz), the rest quasi-static (static "
                f"correction); " + ("explicit Runge-Kutta DOP853 (order 8)"
                                    if spec.integrator == "DOP853" else
                                    "implicit Runge-Kutta Radau IIA (order 5, Jacobian of "
                                    "the linear part)") + f", rtol {rtol:g}"),
        damping=damping_note, cutoff_hz=float(cutoff), modes_integrated=r,
        modes_total=system.n_dof,
        energy={"work_in_j": work, "kinetic_j": kinetic, "strain_j": strain,
                "dissipated_j": dissipated, "balance_error": balance},
        rtol=float(rtol), loads=sources.load_names)


def _plausibility(spec, sources: Sources, driver_rpm: np.ndarray, balance: float) -> None:
    """Warnings for runs whose results must not be trusted as they stand."""
    m = sources.motor
    if m is not None and m.kind == "synchronous" and not sources.running \
            and sources.synchronous_rpm is not None \
            and float(np.max(driver_rpm)) > sources.synchronous_rpm * (1 + 1e-6):
        warnings.warn(ModelWarning(
            f"the synchronous motor ran past its synchronous speed "
            f"({float(np.max(driver_rpm)):.1f} > {sources.synchronous_rpm:g} rpm): its "
            f"asynchronous-start torque does not hold beyond pull-in; stop the run with "
            f"'until'", path="transient.until"), stacklevel=3)
    if abs(balance) > 1e-3:
        warnings.warn(ModelWarning(
            f"the energy balance of the run is off by {100 * abs(balance):.2g} %: the "
            f"integration is not accurate; lower rtol", path="transient.rtol"), stacklevel=3)


def _grounded_rigid(model: Model) -> int:
    from ..fe._assembly import assemble

    return assemble(model).n_rigid


def _running(sources: Sources, spec, model, system, ratio, driver, reference_rpm) -> Sources:
    """Sources for a start from the steady running state: a synchronous motor gives the
    static torque (from operation.power, else the balance of the other torques)."""
    m = spec.motor
    op = model.operation
    if m is None or m.kind != "synchronous":
        return sources
    omega = np.nan_to_num(ratio) * float(op.nominal_rpm) * RPM
    if m.synchronous_rpm is not None and abs(op.nominal_rpm - m.synchronous_rpm) > \
            1e-6 * m.synchronous_rpm:
        raise ModelError(f"a synchronous motor runs at its synchronous speed "
                         f"{m.synchronous_rpm:g} rpm, but operation.speed is "
                         f"{op.nominal_rpm:g} rpm", path="transient.start")
    if op.power is not None:
        torque = op.power / omega[driver]
    else:
        w_f = omega[sources.dofs]
        other = dataclasses.replace(sources, motor=None).torques(
            0.0, np.zeros(len(sources.dofs)), w_f)
        if system.n_rigid == 0:
            raise ModelError("a 'running' start of a synchronous motor in a train tied to the "
                             "frame needs operation.power (the static torque)",
                             path="transient.start")
        torque = -float(other @ w_f) / omega[driver]
    return dataclasses.replace(sources, static_motor_torque=float(torque))


def _driving_sense(rows, red, sources: Sources, system) -> np.ndarray:
    """+1 or -1 per element: the sign that makes its torque positive where the driver's
    torque accelerates the train (or, tied to the frame, loads it statically)."""
    slot = 0  # the driver is the first forced DOF
    flex = ~red.rigid
    x = red.shapes[:, flex] @ (red.shapes[sources.dofs[slot], flex] / red.eigenvalues[flex])
    x = x + red.residual[:, slot]
    t = rows.elastic @ x
    out = np.ones(len(system.element_names))
    for e, (start, stop) in enumerate(rows.spans):
        if stop > start:
            values = t[start:stop]
            big = values[int(np.argmax(np.abs(values)))]
            if abs(big) > 1e-9 * max(np.max(np.abs(t)), 1e-300) and big < 0:
                out[e] = -1.0
    return out


def _refined_extreme(block, times, driver_rpm, windows, window, start, stop, sign):
    """(value, time, driver rpm) of the largest (sign +1) or smallest (-1) torque of an
    element's rows, refined between samples by re-integration around the best candidates."""
    signed = sign * block
    envelope = np.max(signed, axis=1)
    k_best = int(np.argmax(envelope))
    best = (float(sign * envelope[k_best]), float(times[k_best]), float(driver_rpm[k_best]))
    interior = np.flatnonzero((envelope[1:-1] >= envelope[:-2]) & (envelope[1:-1] >= envelope[2:])
                              ) + 1
    if not len(interior):
        return best
    candidates = interior[np.argsort(envelope[interior])[::-1][:3]]
    for k in candidates:
        k = int(k)
        if k not in windows:
            windows[k] = window(k)
        found = windows[k]
        if found is None:
            continue
        grid, torques, rpm = found
        values = np.max(sign * torques[:, start:stop], axis=1)
        j = int(np.argmax(values))
        value = float(values[j])
        if 0 < j < len(values) - 1:
            y0, y1, y2 = values[j - 1], values[j], values[j + 1]
            curvature = y0 - 2 * y1 + y2
            if curvature < 0:
                value = float(y1 - (y2 - y0) ** 2 / (8 * curvature))
        if value > sign * best[0]:
            best = (sign * value, float(grid[j]), float(rpm[j]))
    return best


def _reversals(history: np.ndarray, band: float) -> int:
    if band <= 0:
        return 0
    state = np.where(history > band, 1, np.where(history < -band, -1, 0))
    signs = state[state != 0]
    return int(np.count_nonzero(signs[1:] != signs[:-1])) if len(signs) else 0


def _section(model: Model, name: str):
    ref = ElementRef.parse(name)
    return ref.shaft(model), ref.shaft_section(model)


def _shaft_fatigue(model: Model, name: str, kind: str, block: np.ndarray, spec):
    """(stress per N m, damage per event, allowable events) of a shaft section."""
    if kind != "shaft section":
        return None, None, None
    shaft, section = _section(model, name)
    if section is None:
        return None, None, None
    per_torque = shear_stress_factor(section)
    stress = per_torque * float(np.max(np.abs(block)))
    curve = model.materials[shaft.material].fatigue
    if curve is None:
        return stress, None, None
    worst = max(damage(cycles(per_torque * block[:, j]), curve) for j in range(block.shape[1]))
    allowed = allowable_events(worst, spec.fatigue_safety) if worst > 0 else None
    return stress, float(worst), None if allowed is None else float(allowed)


def _checks(model: Model, peak: ElementPeak, spec) -> list[TransientCheck]:
    out = []
    if peak.kind == "spring":
        spring = model.springs.get(peak.name)
        if spring is not None and spring.rated_torque is not None:
            out.append(TransientCheck(peak.name, "rated_torque", peak.peak_torque,
                                      spring.rated_torque,
                                      peak.peak_torque <= spring.rated_torque))
    if peak.kind == "shaft section" and peak.max_stress is not None:
        shaft, _ = _section(model, peak.name)
        limit = model.materials[shaft.material].allowable_shear_stress
        if limit is not None:
            out.append(TransientCheck(peak.name, "allowable_shear_stress", peak.max_stress,
                                      limit, peak.max_stress <= limit))
    if spec.events_required is not None and peak.damage_per_event is not None:
        allowed = peak.allowable_events if peak.allowable_events is not None else float("inf")
        out.append(TransientCheck(peak.name, "events_required", allowed,
                                  spec.events_required, allowed >= spec.events_required))
    return out
