"""Damped modes: the complex eigenproblem (lambda^2 M + lambda C + K + i H) x = 0.

C holds every viscous damping (dampers, disks to the frame, springs' viscous part, Rayleigh
and modal damping), H the hysteretic one. The problem is solved in the coordinates of the
undamped modes, x = Phi q with Phi^T M Phi = I and Phi^T K Phi = Omega^2:

    (lambda^2 I + lambda Phi^T C Phi + Omega^2 + i Phi^T H Phi) q = 0

and, in state space, z = (q, lambda q), as the standard eigenproblem

    [[0, I], [-(Omega^2 + i Phi^T H Phi), -Phi^T C Phi]] z = lambda z.

Over the complete basis of a model (every mode computed, or computed here for a model up to
:data:`STATE_SPACE_LIMIT` DOF) this is a change of coordinates: exact for non-proportional
damping, and cheaper than the generalised problem in the physical DOFs. Where Phi^T C Phi and
Phi^T H Phi are diagonal (classical damping: modal, Rayleigh, one loss factor everywhere) the
modes decouple and each root comes from its own quadratic. Larger models are solved on the
computed undamped modes (a Ritz projection: exact only where the damping couples no mode
outside them).

Each root with a positive imaginary part is a damped mode: damping ratio
zeta = -Re(lambda) / |lambda|, damped natural frequency Im(lambda) / (2 pi). The roots are
paired with the undamped modes by the mass-weighted MAC of their shapes (largest first).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..fe._damping import DampingMatrices, damping_matrices
from ._modal import Modes
from ._modal import modal as solve_modes
from ._modal_damping import ModalDamping, _mass_times, dense_products, modal_damping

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
        Complex mode shapes ``n_dof x n_modes``, each scaled to x^H M x = 1 with its largest
        entry real and positive (zeros where there is no partner).
    pairing : numpy.ndarray
        MAC of each pair (0 where there is none).
    method : str
        ``"state space"`` (exact: on the complete basis of undamped modes) or ``"state space
        on the computed modes"`` (projected).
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


CLASSICAL_TOL = 1e-10
"""Largest coupling term of Phi^T C Phi and Phi^T H Phi, relative to their largest diagonal
term, that still counts as classical damping (the modes then decouple; the roots are the
coupled problem's to about that relative size)."""


def _projected(basis: np.ndarray, system, matrices: DampingMatrices,
               modal: ModalDamping | None) -> tuple[np.ndarray, np.ndarray]:
    """(Phi^T C Phi, Phi^T H Phi) of a basis of mass-normalised modes."""
    if dense_products(system):
        c, h = matrices.dense()
        c_q, h_q = basis.T @ (c @ basis), basis.T @ (h @ basis)
    else:
        c_q = basis.T @ (matrices.viscous @ basis)
        h_q = basis.T @ (matrices.hysteretic @ basis)
    if modal is not None:
        c_q = c_q + basis.T @ modal.apply(basis)
    # symmetric up to round-off; keeping them so keeps the classical test honest
    return (c_q + c_q.T) / 2, (h_q + h_q.T) / 2


def _decoupled(c: np.ndarray, h: np.ndarray) -> bool:
    """Whether both matrices are diagonal to :data:`CLASSICAL_TOL`."""
    for a in (c, h):
        scale = float(np.max(np.abs(np.diag(a)), initial=0.0))
        off = a - np.diag(np.diag(a))
        if np.any(off) and float(np.max(np.abs(off))) > CLASSICAL_TOL * scale:
            return False
    return True


def _roots(omega2: np.ndarray, c: np.ndarray, h: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Roots lambda and modal vectors q (``n x 2n``) of (lambda^2 + lambda c + omega2 + i h) q
    = 0, c and h given in modal coordinates."""
    n = len(omega2)
    hysteretic = bool(np.any(h))
    if _decoupled(c, h):
        # lambda^2 + c_r lambda + (omega_r^2 + i h_r) = 0, one mode at a time; the larger
        # root by the principal square root, the other from the product (no cancellation)
        c_r, k_r = np.diag(c), omega2 + 1j * np.diag(h)
        first = (-c_r - np.sqrt(c_r.astype(complex) ** 2 - 4 * k_r)) / 2
        with np.errstate(divide="ignore", invalid="ignore"):
            second = np.where(first != 0, k_r / first, -c_r - first)
        values = np.concatenate([first, second])
        vectors = np.hstack([np.eye(n), np.eye(n)]).astype(complex)
        return values, vectors
    a = np.zeros((2 * n, 2 * n), dtype=complex if hysteretic else float)
    a[:n, n:] = np.eye(n)
    a[n:, :n] = -(np.diag(omega2) + 1j * h if hysteretic else np.diag(omega2))
    a[n:, n:] = -c
    # the standard problem: LAPACK's geev, through NumPy (no SciPy import for a small model)
    values, vectors = np.linalg.eig(a)
    return values.astype(complex), vectors[:n].astype(complex)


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
    basis = modes
    if count < system.n_free and system.n_free <= STATE_SPACE_LIMIT:
        basis = solve_modes(system, solver="dense")  # complete: an exact change of DOFs
    complete = len(basis.eigenvalues) == system.n_free
    c, h = _projected(basis.shapes, system, matrices, modal)
    values, reduced = _roots(basis.eigenvalues, c, h)
    method = "state space" if complete else "state space on the computed modes"
    scale = np.sqrt(max(float(np.max(modes.eigenvalues)), 1.0))
    oscillating = np.flatnonzero(np.isfinite(values) & (values.imag > 1e-9 * scale))
    values, reduced = values[oscillating], reduced[:, oscillating]
    # x^H M x = q^H q = 1 on the M-orthonormal basis; the largest entry real and positive
    reduced = reduced / np.linalg.norm(reduced, axis=0)
    shapes = basis.shapes @ reduced
    if shapes.size:
        peaks = shapes[np.argmax(np.abs(shapes), axis=0), np.arange(shapes.shape[1])]
        shapes = shapes * (np.abs(peaks) / peaks)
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
