"""Modal damping (dynamics.md section 1): C_m = M Phi diag(2 zeta_r omega_r) Phi^T M.

Phi holds the mass-normalised flexible modes that were computed; rigid-body modes are
undamped. Over the whole basis this gives every flexible mode exactly its ratio zeta_r
(Phi^T C_m Phi = diag(2 zeta_r omega_r)). With a truncated basis (sparse solver, a few lowest
modes), the modes left out get no modal damping: they are undamped.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..errors import ModelError
from ..fe._assembly import System
from ..model._origin import located, warn
from ._modal import DENSE_LIMIT, Modes


@dataclass(frozen=True, eq=False)
class ModalDamping:
    """The low-rank factors of a modal damping matrix.

    Attributes
    ----------
    modes : Modes
        The modes it was built on.
    ratios : numpy.ndarray
        zeta_r of every computed mode (0 for rigid-body modes).
    numbers : numpy.ndarray
        1-based numbers of the damped modes (flexible, zeta > 0).
    factor : numpy.ndarray
        ``n_dof x n_damped``: M phi_r of the damped modes.
    weights : numpy.ndarray
        2 zeta_r omega_r [1/s] of the damped modes.
    complete : bool
        True where every mode of the model was computed (the form is then exact).
    """

    modes: Modes
    ratios: np.ndarray
    numbers: np.ndarray
    factor: np.ndarray
    weights: np.ndarray
    complete: bool

    def matrix(self) -> np.ndarray:
        """C_m = M Phi diag(2 zeta omega) Phi^T M [N m s/rad], dense ``n_dof x n_dof``."""
        return (self.factor * self.weights) @ self.factor.T

    def apply(self, x: np.ndarray) -> np.ndarray:
        """C_m @ x without forming C_m."""
        return self.factor @ (self.weights[:, None] * (self.factor.T @ x)) if x.ndim > 1 \
            else self.factor @ (self.weights * (self.factor.T @ x))


def dense_products(system: System) -> bool:
    """Whether products with the system's matrices go dense: up to :data:`DENSE_LIMIT` DOF,
    where the modes are solved densely too (no sparse matrix is built)."""
    return system.n_dof <= DENSE_LIMIT


def _mass_times(system, x: np.ndarray) -> np.ndarray:
    """M x: dense where the model is small (the dense path needs no sparse matrix)."""
    if dense_products(system):
        return system.dense()[1] @ x
    return system.mass @ x


def _check_mode_entries(modes: Modes, entries: Mapping[int, float]) -> None:
    """The per-mode entries of ``damping.modal.modes`` against the computed modes.

    An entry for a mode beyond those computed (``modal --modes 3`` with an entry for mode
    13) damps nothing that was computed: a located note (a ModelWarning), not an error, as
    the same file is right for a run that computes more modes. An entry for a computed
    rigid-body mode is an error of the model: a rigid-body mode has no damping ratio.
    """
    n = len(modes.eigenvalues)
    beyond = sorted(number for number in entries if number > n)
    if beyond:
        listed = ", ".join(map(str, beyond))
        why = (f"the model has {n} modes" if n == modes.system.n_dof else
               f"only the {n} lowest modes were computed")
        warn(f"the damping ratio of mode{'s' if len(beyond) > 1 else ''} {listed} is not used: "
             f"{why}", model=modes, path=f"damping.modal.modes.{beyond[0]}", stacklevel=3)
    for number in sorted(entries):
        if number <= n and modes.rigid[number - 1]:
            raise ModelError(f"mode {number} is a rigid-body mode: it has no damping ratio",
                             path=f"damping.modal.modes.{number}")


@located
def modal_damping(modes: Modes, ratios: ArrayLike | None = None) -> ModalDamping:
    """Modal damping on computed modes.

    Parameters
    ----------
    modes : Modes
        Mass-normalised modes (:func:`torvib.modal`).
    ratios : float or array_like of float, optional
        Damping ratio zeta [-] per computed mode (an array) or one for all; default the
        model's ``damping.modal`` section (``modal`` for every flexible mode, ``modes`` per
        mode). Rigid-body modes get none.

    Returns
    -------
    ModalDamping
        C_m = M Phi diag(2 zeta_r Omega_r) Phi^T M [N m s/rad] in low-rank form (dynamics.md
        section 1): the ratio of every computed mode, the numbers of the damped ones, the
        factor M phi_r and the weights 2 zeta_r Omega_r [1/s], and whether every mode of the
        model was computed (the form is then exact).

    Raises
    ------
    ModelError
        A ratio is given for a rigid-body mode (the file and line named).

    Warns
    -----
    ModelWarning
        A ratio is given for a mode beyond those computed: it is not used.

    Examples
    --------
    The propeller drive (1 % on every flexible mode) is free to turn: mode 1 is its
    rigid-body rotation and gets no damping.

    >>> modes = torvib.modal(torvib.assemble(torvib.load("examples/propeller-drive.yaml")))
    >>> damping = torvib.modal_damping(modes)
    >>> damping.ratios[:3], damping.numbers[:3], damping.complete
    (array([0.  , 0.01, 0.01]), array([2, 3, 4]), True)
    >>> print(f"{damping.weights[0] / modes.omega[1]:.3g}")     # 2 zeta
    0.02
    """
    n = len(modes.eigenvalues)
    if ratios is None:
        spec = modes.system.model.damping
        _check_mode_entries(modes, spec.modal_modes)
        zeta = np.array([spec.modal_ratio(i + 1) for i in range(n)])
    else:
        zeta = np.broadcast_to(np.asarray(ratios, dtype=float), (n,)).copy()
    zeta[modes.rigid] = 0.0
    damped = np.flatnonzero(zeta > 0)
    factor = _mass_times(modes.system, modes.shapes[:, damped])
    return ModalDamping(modes=modes, ratios=zeta, numbers=damped + 1,
                        factor=np.asarray(factor), weights=2.0 * zeta[damped] *
                        modes.omega[damped], complete=n == modes.system.n_dof)
