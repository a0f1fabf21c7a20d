"""Damped modes: the complex eigenproblem (lambda^2 M + lambda C + K + i H) x = 0
(dynamics.md section 1).

C holds every viscous damping (dampers, disks to the frame, springs' viscous part, Rayleigh
and modal damping), H the hysteretic one. The problem is solved in the coordinates of the
undamped modes, x = Phi q with Phi^T M Phi = I and Phi^T K Phi = Omega^2, as the standard
eigenproblem of the state space (:mod:`._state_space`, the one builder the forced response
shares):

    [[0, I], [-(Omega^2 + i Phi^T H Phi), -Phi^T C Phi]] z = lambda z,   z = (q, lambda q).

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

from dataclasses import dataclass, field

import numpy as np

from ..fe._damping import DampingMatrices, damping_matrices
from ._modal import Modes
from ._modal_damping import ModalDamping, _mass_times, modal_damping
from ._state_space import StateSpace, complete_basis, state_space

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
        Complex lambda [1/s] of the damped mode paired with each undamped mode (NaN for
        rigid-body modes and for modes without an oscillating partner, e.g. overdamped).
    damping_ratio : numpy.ndarray
        zeta = -Re(lambda) / |lambda| [-] (NaN where there is no partner).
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
    state_space : StateSpace or None
        The state space the roots come from (its eigen-solution is reused by
        :func:`torvib.response`, which then does not solve it again).
    """

    modes: Modes
    eigenvalues: np.ndarray
    damping_ratio: np.ndarray
    damped_frequency_hz: np.ndarray
    shapes: np.ndarray
    pairing: np.ndarray
    method: str
    state_space: StateSpace | None = field(default=None, repr=False)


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


def _roots(space: StateSpace) -> tuple[np.ndarray, np.ndarray]:
    """Roots lambda and their shapes x = Phi q (``n_dof x 2m``), from one quadratic a mode
    where the damping is classical, else from the state space's eigen-solution."""
    basis = space.basis
    if space.classical:
        # lambda^2 + c_r lambda + (omega_r^2 + i h_r) = 0, one mode at a time; the larger
        # root by the principal square root, the other from the product (no cancellation)
        c_r = np.diag(space.viscous)
        k_r = basis.eigenvalues + 1j * np.diag(space.hysteretic)
        first = (-c_r - np.sqrt(c_r.astype(complex) ** 2 - 4 * k_r)) / 2
        with np.errstate(divide="ignore", invalid="ignore"):
            second = np.where(first != 0, k_r / first, -c_r - first)
        return np.concatenate([first, second]), np.hstack([basis.shapes, basis.shapes])
    values, vectors = space.eigen
    kept = space.kept
    q = vectors[:len(kept)]
    # x^H M x = q^H q = 1 on the M-orthonormal basis
    return values, basis.shapes[:, kept] @ (q / np.linalg.norm(q, axis=0))


def _oscillating(modes: Modes, values: np.ndarray, shapes: np.ndarray
                 ) -> tuple[np.ndarray, np.ndarray]:
    """The roots with a positive imaginary part (damped modes, not overdamped or rigid), each
    shape with its largest entry real and positive."""
    scale = np.sqrt(max(float(np.max(modes.eigenvalues)), 1.0))
    keep = np.flatnonzero(np.isfinite(values) & (values.imag > 1e-9 * scale))
    values, shapes = values[keep], shapes[:, keep]
    if shapes.size:
        peaks = shapes[np.argmax(np.abs(shapes), axis=0), np.arange(shapes.shape[1])]
        shapes = shapes * (np.abs(peaks) / peaks)
    return values, shapes


def _pair(modes: Modes, values: np.ndarray, shapes: np.ndarray
          ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(eigenvalues, shapes, MAC) of the roots paired with each undamped mode (NaN, zeros
    and 0 where a mode has no partner)."""
    system = modes.system
    count = len(modes.eigenvalues)
    flexible = np.flatnonzero(~modes.rigid)
    out_values = np.full(count, np.nan + 0j)
    out_shapes = np.zeros((system.n_dof, count), dtype=complex)
    quality = np.zeros(count)
    if not (len(flexible) and len(values)):
        return out_values, out_shapes, quality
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
    return out_values, out_shapes, quality


def damped_modes(modes: Modes, *, matrices: DampingMatrices | None = None,
                 modal: ModalDamping | None = None) -> DampedModes:
    """The damped modes of a model, paired with its undamped modes.

    Solves (lambda^2 M + lambda C + K + i H) x = 0 in state space in the coordinates of the
    undamped modes (dynamics.md section 1): exact on the complete basis, which is computed
    here for a model up to :data:`STATE_SPACE_LIMIT` DOF when ``modes`` hold fewer.

    Parameters
    ----------
    modes : Modes
        The undamped modes (:func:`torvib.modal`).
    matrices : DampingMatrices, optional
        Viscous C [N m s/rad] and hysteretic H [N m/rad] damping; default
        :func:`torvib.fe.damping_matrices` of the model.
    modal : ModalDamping, optional
        Modal damping; default the model's ``damping.modal`` on ``modes`` (none where the
        model has none).

    Returns
    -------
    DampedModes
        Per undamped mode: the complex root lambda [1/s] paired with it, its damping ratio
        zeta [-], damped natural frequency [Hz], complex shape and pairing MAC; NaN for
        rigid-body modes and modes without an oscillating partner.

    Examples
    --------
    >>> modes = torvib.modal(torvib.assemble(torvib.load("examples/mill-side-drive.yaml")))
    >>> d = torvib.damped_modes(modes)
    >>> f"{d.damped_frequency_hz[0]:.4g} Hz, zeta {d.damping_ratio[0]:.3f}", d.method
    ('7.154 Hz, zeta 0.031', 'state space')
    """
    system = modes.system
    matrices = damping_matrices(system) if matrices is None else matrices
    if modal is None and system.model.damping.has_modal:
        modal = modal_damping(modes)
    basis = modes
    if len(modes.eigenvalues) < system.n_free and system.n_free <= STATE_SPACE_LIMIT:
        basis = complete_basis(modes)  # complete: an exact change of DOFs
    space = state_space(basis, matrices, modal)
    values, shapes = _oscillating(modes, *_roots(space))
    out_values, out_shapes, quality = _pair(modes, values, shapes)
    with np.errstate(invalid="ignore"):
        zeta = -out_values.real / np.abs(out_values)
    return DampedModes(modes=modes, eigenvalues=out_values, damping_ratio=zeta,
                       damped_frequency_hz=out_values.imag / (2 * np.pi), shapes=out_shapes,
                       pairing=quality,
                       method="state space" if space.complete else
                       "state space on the computed modes", state_space=space)
