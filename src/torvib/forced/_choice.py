"""Which solver solves Z(omega) x = F, and why (the results' ``solver`` text).

``"auto"`` takes the complete state-space expansion (:mod:`._expansion`: one eigen-solution
of size 2n, then O(n^2) per frequency) for a small model or one whose modal damping is of
high rank, dense LU (:mod:`._direct`) up to :data:`DENSE_LIMIT` DOF, banded or sparse LU
above. The exact solvers are checked by their residual (:mod:`._checked`); their fallback is
the direct LU.
"""

from __future__ import annotations

from collections.abc import Callable
from functools import cache

from ..analysis._modal import Modes
from ..analysis._state_space import StateSpace
from ._checked import Choice, Solver
from ._direct import DenseLU, sparse_direct
from ._expansion import StateSpaceExpansion
from ._stiffness import DynamicStiffness
from ._superposition import ModalSuperposition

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

METHODS = ("auto", "dense", "sparse", "state space", "modal")


def check_method(method: str) -> None:
    """Refuse a method that is none of :data:`METHODS` (before any solver work)."""
    if method not in METHODS:
        raise ValueError(f"method must be 'auto', 'dense', 'sparse', 'state space' or "
                         f"'modal', not {method!r}")


def automatic(z: DynamicStiffness) -> str:
    """The method ``"auto"`` stands for (module docstring)."""
    n = z.n_dof
    rank = 0 if z.modal is None else len(z.modal.weights)
    if n <= STATE_SPACE_SOLVE_LIMIT or (rank > n // 4 and n <= STATE_SPACE_MODAL_LIMIT):
        return "state space"
    return "dense" if n <= DENSE_LIMIT else "sparse"


def direct(z: DynamicStiffness) -> Solver:
    """Dense LU up to :data:`DENSE_LIMIT` DOF, banded or sparse LU above."""
    return DenseLU(z) if z.n_dof <= DENSE_LIMIT else sparse_direct(z)


def choose_solver(z: DynamicStiffness, modes: Modes, *, method: str = "auto",
                  space: Callable[[], StateSpace]) -> Choice:
    """The solver of ``method`` for ``z``, its reason and its fallback.

    ``modes`` are the computed undamped modes (the basis of ``"modal"``); ``space`` gives
    the complete state space (called only for ``"state space"``). A state space whose
    eigenvectors are ill-conditioned is replaced by dense LU, and the reason says so.
    """
    check_method(method)
    if method == "auto":
        method = automatic(z)
    fallback = cache(lambda: direct(z))
    if method == "dense":
        solver: Solver = DenseLU(z)
        return Choice(solver, solver.text)
    if method == "sparse":
        solver = sparse_direct(z)
        return Choice(solver, solver.text)
    if method == "modal":
        solver = ModalSuperposition(z, modes)
        return Choice(solver, solver.text, fallback if solver.exact else None)
    expansion = StateSpaceExpansion(space())
    if not expansion.well_conditioned:  # (nearly) defective
        return Choice(DenseLU(z), "direct dense LU per frequency (exact; the state space was "
                                  "ill-conditioned)")
    return Choice(expansion, expansion.text, fallback)
