"""The damping of a transient run in the integrated modal coordinates (dynamics.md 5).

Viscous dampers, disk and spring damping and Rayleigh damping enter as they are; loss
factors (hysteretic damping) as the equivalent viscous c = eta k / omega_e, omega_e the
eigenfrequency of the mode in which the element holds its largest share of strain energy
(a time-domain run has no frequency of its own); ``damping.modal`` ratios zeta as 2 zeta
omega on the integrated flexible modes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..analysis._modal import Modes
from ..fe._assembly import System, assemble
from ..fe._damping import DampingMatrices, damping_matrices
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
    # turning ground gears add rigid-body modes ahead of the model's own mode numbers
    shift = system.n_rigid - (0 if system.model is model else _grounded_rigid(model))
    zeta = _modal_ratios(reduction.modes, reduction.kept, model, shift)
    phi, r = reduction.shapes, reduction.n_kept
    c_r = np.asarray(phi.T @ (c_phys @ phi)) if c_phys.nnz else np.zeros((r, r))
    c_r = c_r + np.diag(2.0 * zeta * np.sqrt(np.maximum(reduction.eigenvalues, 0.0)))
    if np.any(zeta):
        notes.append("modal damping 2 zeta omega on the integrated flexible modes")
    return RunDamping(modal=c_r, note="; ".join(notes) if notes else "undamped",
                      matrices=dm, omega_e=omega_e)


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


def _grounded_rigid(model: Model) -> int:
    """The rigid-body modes of the model itself, its ground gears on the frame."""
    return assemble(model).n_rigid
