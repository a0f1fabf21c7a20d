"""Damped modes: the complex eigenproblem (lambda^2 M + lambda C + K + i H) x = 0.

C holds every viscous damping (dampers, disks to the frame, springs' viscous part, Rayleigh
and modal damping), H the hysteretic one. The quadratic problem is solved in state space,
z = (x, lambda x):

    [[0, I], [-(K + i H), -C]] z = lambda [[I, 0], [0, M]] z

which is exact for non-proportional damping. Each root with a positive imaginary part is a
damped mode: damping ratio zeta = -Re(lambda) / |lambda|, damped natural frequency
Im(lambda) / (2 pi). The roots are paired with the undamped modes by the mass-weighted MAC of
their shapes (largest first). Models up to :data:`STATE_SPACE_LIMIT` DOF are solved in
full; larger ones on the computed undamped modes (a Ritz projection: exact only where the
damping couples no mode outside them).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg

from ..fe._damping import DampingMatrices, damping_matrices
from ._modal import Modes
from ._modal_damping import ModalDamping, _mass_times, modal_damping

STATE_SPACE_LIMIT = 600
"""Largest model [DOF] whose damped modes come from the full state-space problem."""


@dataclass(frozen=True, eq=False)
class DampedModes:
    """Damped modes paired with the undamped ones (same numbering, rigid modes included).

    Attributes
    ----------
    modes : Modes
        The undamped modes.
    eigenvalues : numpy.ndarray
        Complex lambda of the damped mode paired with each undamped mode (NaN for rigid-body
        modes and for modes without an oscillating partner, e.g. overdamped).
    damping_ratio : numpy.ndarray
        zeta = -Re(lambda) / |lambda| (NaN where there is no partner).
    damped_frequency_hz : numpy.ndarray
        Im(lambda) / (2 pi) [Hz].
    shapes : numpy.ndarray
        Complex mode shapes ``n_dof x n_modes`` (zeros where there is no partner).
    pairing : numpy.ndarray
        MAC of each pair (0 where there is none).
    method : str
        ``"state space"`` (exact) or ``"state space on the computed modes"`` (projected).
    """

    modes: Modes
    eigenvalues: np.ndarray
    damping_ratio: np.ndarray
    damped_frequency_hz: np.ndarray
    shapes: np.ndarray
    pairing: np.ndarray
    method: str


def _assign(score: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Pairs (row, column) by falling score, each row and column used once (greedy: the
    pairs of damped and undamped modes are clear-cut; scipy.optimize stays unimported)."""
    order = np.argsort(-score, axis=None)
    used_rows = np.zeros(score.shape[0], dtype=bool)
    used_cols = np.zeros(score.shape[1], dtype=bool)
    rows, cols = [], []
    for flat in order:
        r, c = divmod(int(flat), score.shape[1])
        if used_rows[r] or used_cols[c]:
            continue
        used_rows[r] = used_cols[c] = True
        rows.append(r)
        cols.append(c)
        if len(rows) == min(score.shape):
            break
    return np.array(rows, dtype=np.intp), np.array(cols, dtype=np.intp)


def _total_damping(modes: Modes, matrices: DampingMatrices, modal: ModalDamping | None):
    c, h = matrices.dense()
    if modal is not None:
        c = c + modal.matrix()
    return c, h


def _roots(k, m, c):
    n = k.shape[0]
    eye, zero = np.eye(n), np.zeros((n, n))
    a = np.block([[zero, eye], [-k, -c]])
    b = np.block([[eye, zero], [zero, m]])
    values, vectors = scipy.linalg.eig(a.astype(complex), b.astype(complex),
                                       check_finite=False)
    return values, vectors[:n]


def damped_modes(modes: Modes, *, matrices: DampingMatrices | None = None,
                 modal: ModalDamping | None = None) -> DampedModes:
    """The damped modes of a model, paired with its undamped modes.

    Parameters
    ----------
    modes
        The undamped modes (:func:`torvib.modal`).
    matrices
        Viscous and hysteretic damping; default :func:`torvib.fe.damping_matrices`.
    modal
        Modal damping; default the model's ``damping.modal`` on ``modes`` (None where the
        model has none).
    """
    system = modes.system
    matrices = damping_matrices(system) if matrices is None else matrices
    if modal is None and system.model.damping.has_modal:
        modal = modal_damping(modes)
    n, count = system.n_dof, len(modes.eigenvalues)
    if n <= STATE_SPACE_LIMIT:
        k, m = system.dense()
        c, h = _total_damping(modes, matrices, modal)
        values, shapes = _roots(k + 1j * h, m, c)
        method = "state space"
    else:
        phi = modes.shapes
        c = phi.T @ (matrices.viscous @ phi)
        if modal is not None:
            c = c + phi.T @ modal.apply(phi)
        h = phi.T @ (matrices.hysteretic @ phi)
        values, reduced = _roots(np.diag(modes.eigenvalues) + 1j * h, np.eye(count), c)
        shapes = phi @ reduced
        method = "state space on the computed modes"
    scale = np.sqrt(max(float(np.max(modes.eigenvalues)), 1.0))
    oscillating = np.flatnonzero(np.isfinite(values) & (values.imag > 1e-9 * scale))
    values, shapes = values[oscillating], shapes[:, oscillating]
    flexible = np.flatnonzero(~modes.rigid)
    out_values = np.full(count, np.nan + 0j)
    out_shapes = np.zeros((n, count), dtype=complex)
    quality = np.zeros(count)
    if len(flexible) and len(values):
        phi = modes.shapes[:, flexible]
        m_phi = _mass_times(system, phi)
        cross = np.abs(m_phi.T @ shapes) ** 2
        norms = np.real(np.einsum("ij,ij->j", shapes.conj(), _mass_times(system, shapes)))
        mac = cross / np.outer(np.einsum("ij,ij->j", phi, m_phi), norms)
        # Prefer the root whose frequency is nearest among shapes that match equally well
        # (repeated modes of symmetric branches share a subspace).
        omega = modes.omega[flexible]
        closeness = np.abs(values.imag[None, :] - omega[:, None]) / np.maximum(omega[:, None],
                                                                               1e-300)
        rows, cols = _assign(mac - 1e-3 * np.minimum(closeness, 1.0))
        out_values[flexible[rows]] = values[cols]
        out_shapes[:, flexible[rows]] = shapes[:, cols]
        quality[flexible[rows]] = mac[rows, cols]
    with np.errstate(invalid="ignore"):
        zeta = -out_values.real / np.abs(out_values)
    return DampedModes(modes=modes, eigenvalues=out_values, damping_ratio=zeta,
                       damped_frequency_hz=out_values.imag / (2 * np.pi), shapes=out_shapes,
                       pairing=quality, method=method)
