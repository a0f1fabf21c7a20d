"""Steady-state forced response over the speed range (dynamics.md 2, 3).

At every driver speed, each excitation (a load at one harmonic) is solved on its own,
Z(omega) x = F with Z = K + i H + i omega C - omega^2 M (see :mod:`._solve` for the
solvers); the element torques follow from the torque rows. Excitations at one frequency add
as complex amplitudes; distinct frequencies add as amplitudes (``torque_amplitude``), or are
synthesised into a waveform where they are multiples of one fundamental (``torque_peak``).

The maximum of every element over a speed range is refined, so that it is exact to far
below 0.1 % however coarse the grid: the response is evaluated also at every crossing of an
excitation with a damped natural frequency, and around every local maximum (of the grid and
the crossings, at least half the element's largest value) a bounded Brent search finds the
peak.
"""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np

from ..analysis._damped import STATE_SPACE_LIMIT, damped_modes
from ..analysis._modal import Modes, modal
from ..analysis._modal_damping import modal_damping
from ..errors import ModelError, ModelWarning
from ..fe._assembly import System, assemble
from ..fe._damping import damping_matrices, torque_rows
from ..fe._kinematics import kinematics
from ..fe._static import static_torques
from ..model._geometry import gear_radii, line_of_action_factor, shear_stress_factor
from ..model._origin import located
from ..model._refs import ElementRef
from ..model._types import Model, SpeedRange
from ._combine import frequency_groups, multiples, waveform_peak
from ._loads import excitations
from ._results import (
    Contribution,
    ElementResponse,
    LimitCheck,
    ResonanceCrossing,
    Response,
)
from ._solve import DynamicStiffness

STATE_SPACE_SOLVE_LIMIT = 200
"""Largest model [DOF] solved by the complete state-space expansion when the method is chosen
automatically (one eigen-solution of size 2n, then O(n^2) per frequency)."""

STATE_SPACE_MODAL_LIMIT = 1500
"""Largest model [DOF] solved by the state-space expansion when its modal damping has a rank
of more than a quarter of the DOFs (a modal ratio on every mode, as the examples have): LU
and Woodbury then cost O(n^3) per frequency, the expansion O(n^3) once (a 452-DOF propeller
drive: 6.6 s against 25 s banded with Woodbury and 10 s dense)."""

DENSE_LIMIT = 400
"""Largest model [DOF] solved by dense LU when the method is chosen automatically."""

DEFAULT_SPEEDS = 201
"""Speeds of the default sweep over an operating range."""

_KINDS = ("shaft section", "spring", "gear mesh", "damper")


def _system(system_or_model) -> System:
    system = assemble(system_or_model) if isinstance(system_or_model, Model) else system_or_model
    if system.constrained:  # the response solves the full matrices: refuse, never ignore
        rigid = next(n for n, s in system.model.springs.items() if s.rigid)
        raise ModelError("the forced response does not take rigid joints yet: give the joint "
                         "a stiffness instead of 'rigid: true'", path=f"springs.{rigid}")
    return system


class Engine:
    """Everything the response at a speed needs, built once per model."""

    def __init__(self, system: System, *, method: str = "auto", n_modes: int | None = None,
                 need_loads: bool = True) -> None:
        self.system = system
        model = system.model
        n = system.n_dof
        if method not in ("auto", "dense", "sparse", "state space", "modal"):
            raise ValueError(f"method must be 'auto', 'dense', 'sparse', 'state space' or "
                             f"'modal', not {method!r}")
        if need_loads and not model.loads:  # before any solver work (seconds at 1,000 DOF)
            raise ModelError("the model has no loads: nothing excites it (add a 'loads' "
                             "section)", path="loads")
        self.matrices = damping_matrices(system)
        self.rows = torque_rows(system, self.matrices)
        self.modes: Modes = modal(system, n_modes=n_modes)
        self.modal = modal_damping(self.modes) if model.damping.has_modal else None
        if method == "auto":
            rank = 0 if self.modal is None else len(self.modal.weights)
            method = ("state space" if n <= STATE_SPACE_SOLVE_LIMIT
                      or (rank > n // 4 and n <= STATE_SPACE_MODAL_LIMIT) else
                      "dense" if n <= DENSE_LIMIT else "sparse")
        self.undamped = not (self.matrices.has_viscous or self.matrices.has_hysteretic
                             or (self.modal is not None and len(self.modal.weights)))
        self.solver = DynamicStiffness(system, self.matrices, self.modal, method, self.modes)
        n_computed = len(self.modes.eigenvalues)
        state_space = ("exact expansion in all 2n complex modes of the damped state space"
                       if method != "state space" or self.solver._fallback is None else
                       "direct dense LU per frequency (exact; the state space was "
                       "ill-conditioned)")
        self.solver_text = {
            "state space": state_space,
            "dense": "direct dense LU per frequency (exact)",
            "sparse": ("direct banded LU per frequency (exact; bandwidth "
                       f"{getattr(self.solver, 'bandwidth', 0)} after reverse Cuthill-McKee)"
                       if getattr(self.solver, "_bands", None) is not None else
                       "direct sparse LU per frequency (exact)")
            + (", modal damping by a low-rank (Woodbury) update" if self.modal else ""),
            "modal": f"modal superposition on {n_computed} of {n} modes"
            + (" (the full basis: exact)" if n_computed == n else
               " (modes left out neglected)"),
        }[method]
        self.damping_text = self._describe_damping()
        self.speeds = kinematics(system) if model.operation is not None else None
        mesh_rows = {}
        for e, (name, kind) in enumerate(zip(system.element_names, system.layout.kinds,
                                             strict=True)):
            if kind == "gear mesh":
                mesh_rows[name] = self.rows.spans[e][0]
        self.excitations = excitations(system, self.speeds, mesh_rows)
        lines = [(x.fixed_hz, x.hz_per_rpm) for x in self.excitations]
        self.group = frequency_groups(lines)
        n_groups = int(self.group.max()) + 1 if len(lines) else 0
        self.onehot = np.zeros((len(lines), n_groups))
        self.onehot[np.arange(len(lines)), self.group] = 1.0
        distinct = [lines[int(np.flatnonzero(self.group == g)[0])] for g in range(n_groups)]
        self.multiples = multiples(distinct)
        kinds = system.layout.kinds
        self.elements = [e for e, k in enumerate(kinds) if k in _KINDS]
        self.starts = np.array([self.rows.spans[e][0] for e in self.elements], dtype=np.intp)
        self._cache: dict[float, np.ndarray] = {}

    def _describe_damping(self) -> str:
        model = self.system.model
        parts = []
        if self.modal is not None:
            n, count = self.system.n_dof, len(self.modes.eigenvalues)
            spec = model.damping
            ratio = (f"{100 * spec.modal:g} %" if spec.modal is not None else "0 %")
            extra = f" ({len(spec.modal_modes)} modes set apart)" if spec.modal_modes else ""
            where = (f"on all {n} modes (exact)" if count == n else
                     f"on the {count} computed modes of {n}; the modes not computed are "
                     f"undamped")
            parts.append(f"modal {ratio}{extra} {where}")
        if model.damping.rayleigh_mass or model.damping.rayleigh_stiffness:
            parts.append(f"Rayleigh a = {model.damping.rayleigh_mass:g} 1/s, "
                         f"b = {model.damping.rayleigh_stiffness:g} s")
        if self.matrices.has_hysteretic:
            parts.append("hysteretic (loss factors)")
        if np.any(self.matrices.c_values):
            parts.append("viscous (dampers, disks to the frame, springs)")
        return "; ".join(parts) if parts else "none: the response is undamped"

    # -- evaluation --------------------------------------------------------------------

    def natural_frequencies(self) -> tuple[np.ndarray, np.ndarray]:
        """(mode numbers, damped natural frequencies [Hz]) of the flexible modes."""
        modes = self.modes
        numbers = modes.numbers[~modes.rigid]
        if not self.undamped and self.system.n_dof <= STATE_SPACE_LIMIT:
            damped = damped_modes(modes, matrices=self.matrices, modal=self.modal)
            f = damped.damped_frequency_hz[~modes.rigid]
            keep = np.isfinite(f)
            return numbers[keep], f[keep]
        return numbers, modes.frequencies_hz[~modes.rigid]

    def torques(self, speeds: np.ndarray) -> np.ndarray:
        """Complex row torques ``(n_rows, n_speeds, n_excitations)`` [N m]."""
        speeds = np.atleast_1d(np.asarray(speeds, dtype=float))
        exc = self.excitations
        n_rows, n = self.rows.n_rows, self.system.n_dof
        out = np.zeros((n_rows, len(speeds), len(exc)), dtype=complex)
        freq = np.column_stack([x.frequency_hz(speeds) for x in exc])
        amp = np.column_stack([x.amplitude_at(speeds) for x in exc])
        s_idx, j_idx = np.nonzero((freq > 0) & (amp != 0))
        step = max(1, int(2e7 // max(n, 1)))
        for start in range(0, len(s_idx), step):
            s, j = s_idx[start:start + step], j_idx[start:start + step]
            omega = 2 * np.pi * freq[s, j]
            a = amp[s, j]
            loads = np.zeros((n, len(s)), dtype=complex)
            columns = [np.flatnonzero(j == jj) for jj in range(len(exc))]
            for jj, cols in enumerate(columns):
                if len(cols):
                    loads[exc[jj].dofs[:, None], cols[None, :]] += (
                        exc[jj].unit_load[:, None] * a[cols][None, :])
            if self.undamped:
                self._check_resonance(omega, j)
            x = self.solver.solve(omega, loads)
            t = self.rows.torques(x, omega)
            for jj, cols in enumerate(columns):
                if len(cols) and exc[jj].mesh_row is not None:
                    t[exc[jj].mesh_row, cols] += a[cols] * exc[jj].row_correction
            out[:, s, j] = t
        return out

    def resonant(self, omega: np.ndarray) -> tuple[int, int] | None:
        """(column, mode number) of the first omega at a natural frequency (1e-9), if any."""
        natural = self.modes.omega[~self.modes.rigid]
        if not len(natural):
            return None
        gap = np.abs(omega[:, None] - natural[None, :]) / natural[None, :]
        hit = np.argwhere(gap <= 1e-9)
        if not len(hit):
            return None
        return int(hit[0][0]), int(self.modes.numbers[~self.modes.rigid][hit[0][1]])

    def _check_resonance(self, omega: np.ndarray, j: np.ndarray) -> None:
        hit = self.resonant(omega)
        if hit is not None:
            col, mode = hit
            x = self.excitations[j[col]]
            raise ModelError(f"exact resonance without damping: load '{x.name}' at "
                             f"{omega[col] / (2 * np.pi):.6g} Hz meets mode {mode}; the "
                             f"undamped response is infinite (add damping, e.g. "
                             f"'damping: {{modal: 1 %}}')", path=f"loads.{x.load}")

    def combine(self, torques: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(row amplitude sums ``(n_rows, n_speeds)``, complex torques per frequency group)."""
        grouped = torques @ self.onehot
        return np.abs(grouped).sum(axis=-1), grouped

    def element_peaks(self, amplitude: np.ndarray, grouped: np.ndarray) -> np.ndarray | None:
        """Waveform peak of every response element ``(n_elements, n_speeds)``, or None.

        The peak of a row is at most its amplitude sum: a row's waveform is synthesised only
        where its amplitude sum exceeds the element's largest peak found so far (the rows in
        falling order of amplitude), which gives the exact maximum over the rows. Each pass
        synthesises the rows of every element at once.
        """
        if self.multiples is None:
            return None
        q = self.multiples
        n_speeds = amplitude.shape[1]
        cols = np.arange(n_speeds)
        spans = [self.rows.spans[e] for e in self.elements]
        orders = [np.argsort(-amplitude[a:b], axis=0) + a for a, b in spans]
        best = np.zeros((len(spans), n_speeds))
        for k in range(max(b - a for a, b in spans)):
            which, rows, speeds = [], [], []
            for index, ((a, b), order) in enumerate(zip(spans, orders, strict=True)):
                if k >= b - a:
                    continue
                r = order[k]
                need = cols if k == 0 else np.flatnonzero(amplitude[r, cols] > best[index])
                which.append(np.full(len(need), index))
                rows.append(r[need])
                speeds.append(need)
            if not rows or not sum(len(r) for r in rows):
                break
            at_element, at_row, at_speed = (np.concatenate(x) for x in (which, rows, speeds))
            peaks = waveform_peak(grouped[at_row, at_speed], q)
            np.maximum.at(best, (at_element, at_speed), peaks)
        return best

    def per_element(self, rows: np.ndarray) -> np.ndarray:
        """Largest over each response element's rows: ``(n_elements, ...)``."""
        return np.maximum.reduceat(rows, self.starts, axis=0)

    def at(self, speed: float) -> np.ndarray:
        """Element amplitudes at one speed (cached)."""
        key = float(speed)
        if key not in self._cache:
            amplitude, _ = self.combine(self.torques(np.array([key])))
            self._cache[key] = self.per_element(amplitude)[:, 0]
        return self._cache[key]


def _speeds(model: Model, speeds_rpm) -> tuple[np.ndarray, bool]:
    """The driver speeds of the sweep and whether they span a range."""
    op = model.operation
    if speeds_rpm is None:
        if op is None:
            return np.array([0.0]), False
        if isinstance(op.speed_rpm, SpeedRange):
            return np.linspace(op.speed_rpm.min, op.speed_rpm.max, DEFAULT_SPEEDS), True
        return np.array([float(op.speed_rpm)]), False
    if isinstance(speeds_rpm, tuple) and len(speeds_rpm) == 3:
        low, high, count = speeds_rpm
        if not (0 <= low < high and int(count) >= 2):
            raise ValueError(f"speeds (low, high, n) need 0 <= low < high and n >= 2, got "
                             f"{speeds_rpm}")
        return np.linspace(float(low), float(high), int(count)), True
    values = np.sort(np.atleast_1d(np.asarray(speeds_rpm, dtype=float)))
    if np.any(values < 0) or not np.all(np.isfinite(values)):
        raise ValueError("speeds must be finite and zero or more")
    return values, len(values) > 1 and values[-1] > values[0]


def _crossings(engine: Engine, low: float, high: float) -> list[ResonanceCrossing]:
    numbers, f_n = engine.natural_frequencies()
    out = []
    for x in engine.excitations:
        if x.hz_per_rpm <= 0:
            continue
        for number, f in zip(numbers, f_n, strict=True):
            speed = (f - x.fixed_hz) / x.hz_per_rpm
            if low <= speed <= high:
                out.append(ResonanceCrossing(x.name, int(number), float(f), float(speed)))
    return sorted(out, key=lambda c: c.speed_rpm)


def _climb(f, x0: float, v0: float, lo: float, hi: float) -> tuple[float, float]:
    """The local maximum of f uphill from x0 within [lo, hi]: steps that double until the
    value falls bracket it, then a bounded Brent search in the bracket."""
    from scipy.optimize import minimize_scalar  # slow to import: on use

    h = 1e-4 * max(abs(x0), 1e-3)
    left, right = max(lo, x0 - h), min(hi, x0 + h)
    f_left, f_right = f(left), f(right)
    if f_left <= v0 and f_right <= v0:
        a, b = left, right
    else:
        sign = 1.0 if f_right >= f_left else -1.0
        x, v = (right, f_right) if sign > 0 else (left, f_left)
        previous, step = x0, h
        while True:
            step *= 2.0
            x_new = min(hi, max(lo, x + sign * step))
            v_new = f(x_new) if x_new != x else -np.inf
            if v_new <= v:
                a, b = sorted((previous, x_new))
                break
            previous, x, v = x, x_new, v_new
    result = minimize_scalar(lambda n: -f(n), bounds=(a, b), method="bounded",
                             options={"xatol": 1e-9 * max(abs(b), 1e-3)})
    candidates = [(v0, x0), (f_left, left), (f_right, right), (-result.fun, float(result.x))]
    best = max(candidates)
    return best[1], best[0]


def _refine(engine: Engine, union: np.ndarray, values: np.ndarray):
    """For every element: (max amplitude, speed at it) over [union[0], union[-1]].

    From every local maximum of the evaluated speeds (grid and crossings) that reaches half
    the element's largest value, :func:`_climb` finds the peak nearby.
    """
    best = values.max(axis=1)
    at = union[values.argmax(axis=1)]
    lo, hi = float(union[0]), float(union[-1])
    for e in range(values.shape[0]):
        v = values[e]
        if best[e] <= 0:
            continue
        for i in range(len(union)):
            left = v[i - 1] if i > 0 else -np.inf
            right = v[i + 1] if i + 1 < len(union) else -np.inf
            if v[i] < left or v[i] < right or v[i] < 0.5 * best[e]:
                continue
            x, value = _climb(lambda n, e=e: float(engine.at(n)[e]), float(union[i]),
                              float(v[i]), lo, hi)
            if value > best[e]:
                best[e], at[e] = value, x
    return best, at


@located
def response(system_or_model: System | Model, *, speeds_rpm: Any = None, method: str = "auto",
             n_modes: int | None = None, refine: bool = True,
             synthesis: bool = True) -> Response:
    """Steady-state vibratory torque and stress in every element over the driver speeds.

    Parameters
    ----------
    system_or_model
        A model (assembled here) or an assembled system, with ``loads``.
    speeds_rpm
        Driver speeds [rpm]: an array, or ``(low, high, n)``; default the operating range
        (201 speeds) or the operating speed.
    method
        ``"auto"`` (the complete state-space expansion up to
        :data:`STATE_SPACE_SOLVE_LIMIT` DOF, dense LU up to :data:`DENSE_LIMIT`, sparse LU
        above), ``"state space"``, ``"dense"``, ``"sparse"`` or ``"modal"`` (superposition on
        the computed modes). All but ``"modal"`` on a truncated basis are exact.
    n_modes
        Undamped modes to compute (modal damping, crossings, modal superposition); default
        all for a small model, 20 for a large one (see :func:`torvib.modal`).
    refine
        Refine the maxima between the speeds (default). Off, the maxima are those of the
        grid (quicker, not exact between the speeds).
    synthesis
        Synthesise the waveform peaks ``torque_peak`` where the frequencies are multiples of
        one fundamental (default); off, ``torque_peak`` is None.

    Returns
    -------
    Response

    Raises
    ------
    ModelError
        No loads; an exact resonance of an undamped model.
    """
    system = _system(system_or_model)
    model = system.model
    engine = Engine(system, method=method, n_modes=n_modes)
    if not synthesis:
        engine.multiples = None
    grid, sweep = _speeds(model, speeds_rpm)
    sweep_refined = sweep and refine
    crossings = _crossings(engine, grid[0], grid[-1]) if sweep_refined else []
    union = np.unique(np.concatenate([grid, [c.speed_rpm for c in crossings]]))
    if engine.undamped and crossings:
        union = grid
        warnings.warn(ModelWarning(
            f"the model has no damping: the response is unbounded at the {len(crossings)} "
            f"crossings of an excitation with a natural frequency in the speed range (first "
            f"at {crossings[0].speed_rpm:.6g} rpm); the maxima are those of the speed grid",
            path="damping"), stacklevel=2)
    torques = engine.torques(union)
    amplitude, grouped = engine.combine(torques)
    element_amp = engine.per_element(amplitude)
    element_peak = engine.element_peaks(amplitude[:, on_grid := np.searchsorted(union, grid)],
                                        grouped[:, on_grid])
    for i, n in enumerate(union):
        engine._cache[float(n)] = element_amp[:, i]
    if sweep_refined and not engine.undamped:
        best, best_at = _refine(engine, union, element_amp)
    else:
        best, best_at = element_amp.max(axis=1), union[element_amp.argmax(axis=1)]
    best_speeds = np.unique(best_at)
    at_best = engine.torques(best_speeds)
    amp_best, grouped_best = engine.combine(at_best)
    peaks_best = engine.element_peaks(amp_best, grouped_best)
    column = np.searchsorted(best_speeds, best_at)
    static = static_torques(system, rows=engine.rows) if (
        model.operation is not None and model.operation.power is not None) else None
    elements = []
    for index, e in enumerate(engine.elements):
        c = column[index]
        elements.append(_element(engine, e, best[index], best_at[index],
                                 element_amp[index, on_grid],
                                 None if element_peak is None else element_peak[index],
                                 static, at_best[:, c], amp_best[:, c],
                                 None if peaks_best is None else float(peaks_best[index, c])))
    return Response(model=model.name, speeds_rpm=grid, elements=tuple(elements),
                    checks=tuple(_checks(elements)), excitations=engine.excitations,
                    crossings=tuple(crossings), static=static, solver=engine.solver_text,
                    damping=engine.damping_text, undamped=engine.undamped,
                    refined=bool(sweep_refined and not engine.undamped))


def _factors(system: System, e: int) -> tuple[float | None, float | None, float | None]:
    """(stress per torque [1/m^3], force per torque [1/m], limit) of element e."""
    model = system.model
    name, kind = system.element_names[e], system.layout.kinds[e]
    if kind == "shaft section":
        ref = ElementRef.parse(name)
        shaft, section = ref.shaft(model), ref.shaft_section(model)
        assert shaft is not None and section is not None  # the layout names real sections
        return (shear_stress_factor(section), None,
                model.materials[shaft.material].allowable_shear_stress)
    if kind == "gear mesh":
        mesh = model.gear_meshes[name]
        r_p = float(gear_radii(mesh)[0])
        g = float(line_of_action_factor(mesh))
        return None, 1.0 / (g * r_p), None
    if kind == "spring":
        return None, None, model.springs[name].rated_vibratory_torque
    return None, None, None


def _element(engine: Engine, e: int, best: float, best_at: float, amplitude: np.ndarray,
             peak: np.ndarray | None, static, torques: np.ndarray, row_amp: np.ndarray,
             max_peak: float | None) -> ElementResponse:
    """One element's result; ``torques`` ``(n_rows, n_excitations)`` and ``row_amp`` are
    those at its speed of maximum."""
    system = engine.system
    name, kind = system.element_names[e], system.layout.kinds[e]
    stress, force, limit = _factors(system, e)
    start, stop = engine.rows.spans[e]
    critical = start + int(np.argmax(row_amp[start:stop]))
    contributions = []
    for j, x in enumerate(engine.excitations):
        t = torques[critical, j]
        if abs(t) > 0:
            contributions.append(Contribution(
                load=x.load, harmonic=x.harmonic, order=x.order,
                frequency_hz=float(x.frequency_hz(best_at)), torque_amplitude=float(abs(t)),
                phase_deg=float(np.degrees(np.angle(t)))))
    # largest first; equal ones (symmetric branches) in a stable order, by load
    contributions.sort(key=lambda c: (-float(f"{c.torque_amplitude:.9g}"), c.load, c.harmonic))
    static_torque = None
    if static is not None and name in static.element_torques:
        static_torque = abs(static.element_torques[name])
    if kind == "gear mesh" and static_torque:
        limit = static_torque      # the torque-reversal threshold of the pinion torque
    return ElementResponse(
        name=name, kind=kind, torque_amplitude=amplitude, torque_peak=peak,
        max_torque_amplitude=float(best), speed_at_max_rpm=float(best_at),
        max_torque_peak=max_peak,
        static_torque=static_torque,
        stress_amplitude=None if stress is None else amplitude * stress,
        max_stress_amplitude=None if stress is None else float(best * stress),
        force_amplitude=None if force is None else amplitude * force,
        max_force_amplitude=None if force is None else float(best * force),
        limit=limit, contributions=tuple(contributions))


def _checks(elements: list[ElementResponse]) -> list[LimitCheck]:
    out = []
    for r in elements:
        if r.kind == "shaft section" and r.limit is not None and \
                r.max_stress_amplitude is not None:
            out.append(LimitCheck(r.name, "shear stress amplitude <= allowable_shear_stress",
                             r.max_stress_amplitude, r.limit, r.max_stress_amplitude <= r.limit,
                             r.speed_at_max_rpm))
        elif r.kind == "spring" and r.limit is not None:
            out.append(LimitCheck(r.name, "vibratory torque <= rated_vibratory_torque",
                             r.max_torque_amplitude, r.limit, r.max_torque_amplitude <= r.limit,
                             r.speed_at_max_rpm))
        elif r.kind == "gear mesh" and r.static_torque:
            out.append(LimitCheck(r.name, "vibratory pinion torque < static (no torque "
                                  "reversal)", r.max_torque_amplitude, r.static_torque,
                                  r.max_torque_amplitude < r.static_torque, r.speed_at_max_rpm))
    return out
