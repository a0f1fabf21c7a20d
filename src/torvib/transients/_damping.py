"""The damping of a transient run in the integrated modal coordinates (dynamics.md 5).

Viscous dampers, disk and spring damping and Rayleigh damping enter as they are; loss
factors (hysteretic damping) as the equivalent viscous c = eta k / omega_e, omega_e the
eigenfrequency of the mode in which the element holds its largest share of strain energy
(a time-domain run has no frequency of its own); ``damping.modal`` ratios zeta as 2 zeta
omega on the integrated flexible modes, each ratio that of the model's own mode it is
(:func:`modal_ratios`).

All of it acts on the vibration: the velocity relative to the rigid-body motion of the
train, Phi_flex q_flex' (dynamics.md 5). A disk's absolute damping to the frame (a
propeller's c = dT/domega) on the full speed would brake the run-up itself; the load torque
of a machine belongs in the run's ``resisting`` torques.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..analysis._modal import modal
from ..analysis._pairing import mac
from ..fe._assembly import System, assemble
from ..fe._damping import DampingMatrices, damping_matrices
from ..model._origin import warn
from ..model._types import Model
from ._reduce import Reduction, dominant_omega, equivalent_viscous


@dataclass(frozen=True, eq=False)
class RunDamping:
    """The damping of a run.

    Attributes
    ----------
    modal : numpy.ndarray
        ``r x r``: C_r = Phi_r^T C Phi_r plus diag(2 zeta omega) [1/s].
    note : str
        How the damping was applied, in words (``"undamped"`` without any).
    matrices : DampingMatrices
        The system's damping matrices.
    omega_e : numpy.ndarray
        Per element, the angular frequency [rad/s] its loss factor is taken at (NaN for
        elements without stiffness).
    """

    modal: np.ndarray
    note: str
    matrices: DampingMatrices
    omega_e: np.ndarray


def run_damping(model: Model, system: System, reduction: Reduction) -> RunDamping:
    """The damping of ``model``'s run on ``system`` in the integrated modes ``reduction``."""
    dm = damping_matrices(system)
    omega_e = dominant_omega(reduction.modes)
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
    zeta = modal_ratios(model, reduction)
    phi, r = reduction.shapes, reduction.n_kept
    c_r = np.asarray(phi.T @ (c_phys @ phi)) if c_phys.nnz else np.zeros((r, r))
    # damping acts on the vibration, the motion relative to the rigid-body motion of the
    # train: a disk's damping to the frame (a propeller's dT/domega) or Rayleigh's a M on
    # the full speed would brake the run-up itself (the machine's load torque belongs in
    # `resisting`); the torques stay where they act, so only the rigid columns go
    c_r[:, reduction.rigid] = 0.0
    c_r = c_r + np.diag(2.0 * zeta * np.sqrt(np.maximum(reduction.eigenvalues, 0.0)))
    if np.any(zeta):
        notes.append("modal damping 2 zeta omega on the integrated flexible modes")
    if notes and np.any(reduction.rigid):
        notes.append("all of it on the vibration, the motion relative to the train's "
                     "rigid-body rotation")
    return RunDamping(modal=c_r, note="; ".join(notes) if notes else "undamped",
                      matrices=dm, omega_e=omega_e)


PAIR_LIMIT = 0.5
"""The least MAC at which a mode of the run is taken for a mode of the model (turning
ground gears change the shapes a little; a new mode of the turning body matches none)."""


def modal_ratios(model: Model, reduction: Reduction) -> np.ndarray:
    """zeta of each integrated mode from ``damping.modal`` (0 for rigid-body modes).

    Per-mode ratios name the model's own modes, numbered as :func:`torvib.modal` numbers
    them (rigid-body modes counted). Where the run turns the ground gears, its modes are
    those of another system (one more DOF and rigid-body mode, shapes a little changed, a
    new mode where the turning body is light): each is paired by shape with a mode of the
    model (MAC on the model's DOFs, Hungarian assignment), a mode without a counterpart
    gets the default ratio.
    """
    spec = model.damping
    kept = reduction.kept
    flexible = ~reduction.modes.rigid[kept]
    zeta = np.zeros(len(kept))
    default = spec.modal if spec.modal is not None else 0.0
    if not spec.modal_modes:
        zeta[flexible] = default  # one ratio for every flexible mode
        return zeta
    # the run's system is the model's own, or its modes are paired with the model's
    numbers = kept + 1 if reduction.system.model is model else _paired_numbers(model, reduction)
    zeta[flexible] = [spec.modal_ratio(int(n)) if n >= 1 else default
                      for n in numbers[flexible]]
    return zeta


def _paired_numbers(model: Model, reduction: Reduction) -> np.ndarray:
    """For each integrated mode, the 1-based number of the model's own mode it is (0: none,
    and for rigid-body modes); warns where a mode given a ratio of its own has no
    counterpart among the integrated modes."""
    from scipy.optimize import linear_sum_assignment

    system = assemble(model)
    labels = reduction.system.dof_labels
    rows = np.array([labels.index(label) for label in system.dof_labels])
    run = reduction.modes.shapes[:, reduction.kept][rows]
    own = modal(system, n_modes=min(system.n_dof, reduction.modes.shapes.shape[1] + 2))
    flex_run = np.flatnonzero(~reduction.modes.rigid[reduction.kept])
    flex_own = np.flatnonzero(~own.rigid)
    values = mac(own.shapes[:, flex_own], run[:, flex_run], system.mass)
    pick_own, pick_run = linear_sum_assignment(-values)
    numbers = np.zeros(len(reduction.kept), dtype=np.intp)
    good = values[pick_own, pick_run] >= PAIR_LIMIT
    numbers[flex_run[pick_run[good]]] = flex_own[pick_own[good]] + 1
    for number in sorted(model.damping.modal_modes):
        index = number - 1
        if index < len(own.rigid) and not own.rigid[index] \
                and own.frequencies_hz[index] <= reduction.cutoff_hz and number not in numbers:
            column = values[int(np.flatnonzero(flex_own == index)[0])]
            warn(f"no mode of the run (the ground gears turning) has the shape of the model's "
                 f"mode {number} ({own.frequencies_hz[index]:.4g} Hz; best MAC "
                 f"{float(column.max()) if len(column) else 0.0:.2f}): its damping ratio is "
                 f"not applied", model=model, path=f"damping.modal.modes.{number}",
                 stacklevel=6)
    return numbers
