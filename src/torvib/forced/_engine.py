"""Everything the response at a driver speed needs, built once per model (dynamics.md
sections 2, 3): the excitations, the solver of Z(omega) x = F, the element torques and their
combination over the excitations' frequencies."""

from __future__ import annotations

from functools import cached_property

import numpy as np

from ..analysis._damped import STATE_SPACE_LIMIT, DampedModes, damped_modes
from ..analysis._modal import Modes, modal
from ..analysis._modal_damping import modal_damping
from ..analysis._state_space import StateSpace, complete_basis, state_space
from ..errors import ArgumentError, ModelError
from ..fe._assembly import System
from ..fe._damping import damping_matrices, torque_rows
from ..fe._kinematics import kinematics
from ._checked import SolveLog, solve_checked
from ._choice import check_method, choose_solver
from ._combine import frequency_groups, multiples, waveform_peak
from ._inputs import exact_resonance
from ._loads import excitations
from ._stiffness import DynamicStiffness

_KINDS = ("shaft section", "spring", "gear mesh", "damper")


def damping_text(system: System, modes: Modes, z: DynamicStiffness) -> str:
    """The damping of the model in words, and how modes not computed are treated."""
    model, matrices = system.model, z.matrices
    parts = []
    if z.modal is not None:
        n, count = system.n_dof, len(modes.eigenvalues)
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
    if matrices.has_hysteretic:
        parts.append("hysteretic (loss factors)")
    if np.any(matrices.c_values):
        parts.append("viscous (dampers, disks to the frame, springs)")
    return "; ".join(parts) if parts else "none: the response is undamped"


class Engine:
    """The response of one model at any driver speeds.

    Parameters
    ----------
    system : System
        The assembled model (no rigid joints).
    method : str
        The solver (:func:`._choice.choose_solver`).
    n_modes : int or None
        Undamped modes to compute; None: :func:`torvib.modal`'s default.
    need_loads : bool
        Refuse a model without loads (the response; the FRF needs none).
    damped : DampedModes or None
        The damped modes computed before: their modes, damping and state space are reused.
    synthesis : bool
        Synthesise waveform peaks where the frequencies are multiples of one fundamental.
    """

    def __init__(self, system: System, *, method: str = "auto", n_modes: int | None = None,
                 need_loads: bool = True, damped: DampedModes | None = None,
                 synthesis: bool = True) -> None:
        self.system = system
        model = system.model
        check_method(method)
        if need_loads and not model.loads:  # before any solver work (seconds at 1,000 DOF)
            raise ModelError("the model has no loads: nothing excites it (add a 'loads' "
                             "section)", path="loads")
        self._damped = damped
        if damped is not None and n_modes is not None and \
                n_modes != len(damped.modes.eigenvalues):
            raise ArgumentError(f"n_modes {n_modes}: the damped modes given hold "
                                f"{len(damped.modes.eigenvalues)} modes")
        self.modes = modal(system, n_modes=n_modes) if damped is None else damped.modes
        given = None if damped is None else damped.state_space
        if given is not None:  # the damping the damped modes were solved with
            matrices, modal_part = given.matrices, given.modal
        else:
            matrices = damping_matrices(system)
            modal_part = modal_damping(self.modes) if model.damping.has_modal else None
        self.z = DynamicStiffness(system, matrices, modal_part)
        self.rows = torque_rows(system, matrices)
        self.undamped = not (matrices.has_viscous or matrices.has_hysteretic
                             or (modal_part is not None and len(modal_part.weights)))
        self.choice = choose_solver(self.z, self.modes, method=method, space=self._state_space)
        self.log = SolveLog()
        self.damping_text = damping_text(system, self.modes, self.z)
        self.speeds = kinematics(system) if model.operation is not None else None
        mesh_rows = {name: self.rows.spans[e][0] for e, (name, kind) in enumerate(
            zip(system.element_names, system.layout.kinds, strict=True)) if kind == "gear mesh"}
        self.excitations = excitations(system, self.speeds, mesh_rows)
        lines = [(x.fixed_hz, x.hz_per_rpm) for x in self.excitations]
        group = frequency_groups(lines)
        n_groups = int(group.max()) + 1 if len(lines) else 0
        self.onehot = np.zeros((len(lines), n_groups))
        self.onehot[np.arange(len(lines)), group] = 1.0
        distinct = [lines[int(np.flatnonzero(group == g)[0])] for g in range(n_groups)]
        self.multiples = multiples(distinct) if synthesis else None
        kinds = system.layout.kinds
        self.elements = [e for e, k in enumerate(kinds) if k in _KINDS]
        self.starts = np.array([self.rows.spans[e][0] for e in self.elements], dtype=np.intp)

    # -- the damped modes and the state space, each solved once -----------------------

    @cached_property
    def damped(self) -> DampedModes | None:
        """The damped modes: those given, else solved here up to :data:`STATE_SPACE_LIMIT`
        DOF (None above)."""
        if self._damped is not None:
            return self._damped
        if self.system.n_dof > STATE_SPACE_LIMIT:
            return None
        return damped_modes(self.modes, matrices=self.z.matrices, modal=self.z.modal)

    def _state_space(self) -> StateSpace:
        """The complete state space: the damped modes' own where it is complete."""
        damped = self.damped
        if damped is not None and damped.state_space is not None and \
                damped.state_space.complete:
            return damped.state_space
        return state_space(complete_basis(self.modes), self.z.matrices, self.z.modal)

    @property
    def solver_text(self) -> str:
        """How Z(omega) x = F was solved, with the frequencies re-solved so far."""
        return self.log.describe(self.choice.reason)

    def natural_frequencies(self) -> tuple[np.ndarray, np.ndarray]:
        """(mode numbers, damped natural frequencies [Hz]) of the flexible modes."""
        modes = self.modes
        numbers = modes.numbers[~modes.rigid]
        damped = None if self.undamped else self.damped
        if damped is not None:
            f = damped.damped_frequency_hz[~modes.rigid]
            keep = np.isfinite(f)
            return numbers[keep], f[keep]
        return numbers, modes.frequencies_hz[~modes.rigid]

    # -- evaluation --------------------------------------------------------------------

    def solve(self, omega: np.ndarray, loads: np.ndarray) -> np.ndarray:
        """x of Z(omega) x = F for every column, checked by its residual (logged)."""
        solution = solve_checked(self.choice, self.z, omega, loads)
        self.log.add(solution, self.choice)
        return solution.x

    def _loads(self, s: np.ndarray, j: np.ndarray, a: np.ndarray) -> np.ndarray:
        """Load vectors ``n_dof x len(s)`` of excitation j[i] at amplitude a[i]."""
        loads = np.zeros((self.system.n_dof, len(s)), dtype=complex)
        for jj, x in enumerate(self.excitations):
            cols = np.flatnonzero(j == jj)
            if len(cols):
                loads[x.dofs[:, None], cols[None, :]] += x.unit_load[:, None] * a[cols][None, :]
        return loads

    def torques(self, speeds: np.ndarray) -> np.ndarray:
        """Complex row torques ``(n_rows, n_speeds, n_excitations)`` [N m]."""
        speeds = np.atleast_1d(np.asarray(speeds, dtype=float))
        exc = self.excitations
        out = np.zeros((self.rows.n_rows, len(speeds), len(exc)), dtype=complex)
        freq = np.column_stack([x.frequency_hz(speeds) for x in exc])
        amp = np.column_stack([x.amplitude_at(speeds) for x in exc])
        s_idx, j_idx = np.nonzero((freq > 0) & (amp != 0))
        step = max(1, int(2e7 // max(self.system.n_dof, 1)))
        for start in range(0, len(s_idx), step):
            s, j = s_idx[start:start + step], j_idx[start:start + step]
            omega, a = 2 * np.pi * freq[s, j], amp[s, j]
            if self.undamped:
                self._refuse_resonance(omega, j)
            t = self.rows.torques(self.solve(omega, self._loads(s, j, a)), omega)
            for jj, x in enumerate(exc):
                cols = np.flatnonzero(j == jj)
                if len(cols) and x.mesh_row is not None:
                    t[x.mesh_row, cols] += a[cols] * x.row_correction
            out[:, s, j] = t
        return out

    def _refuse_resonance(self, omega: np.ndarray, j: np.ndarray) -> None:
        hit = exact_resonance(omega, self.modes)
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
        cols = np.arange(amplitude.shape[1])
        spans = [self.rows.spans[e] for e in self.elements]
        orders = [np.argsort(-amplitude[a:b], axis=0) + a for a, b in spans]
        best = np.zeros((len(spans), amplitude.shape[1]))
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

    def amplitudes(self, speeds: np.ndarray) -> np.ndarray:
        """Element amplitudes ``(n_elements, len(speeds))`` at driver speeds [rpm]."""
        amplitude, _ = self.combine(self.torques(speeds))
        return self.per_element(amplitude)
