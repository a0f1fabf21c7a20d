"""Every solution of Z(omega) x = F checked by its residual, and re-solved where it fails.

The relative residual r = ||Z x - F|| / ||F|| of each load column (2-norms) is the backward
error of the solution: x solves a problem within r of the one asked, and its relative error
is at most about cond(Z) r. Where the worst residual of a frequency exceeds
:data:`RESIDUAL_LIMIT`, a solver that claims to be exact is replaced at that frequency by its
fallback (a direct LU); the worst residual of the final solutions and the count of the
frequencies re-solved are reported with the solver (``Response.residual_max``,
``Response.solver``).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from ._stiffness import DynamicStiffness

RESIDUAL_LIMIT = 1e-10
"""Largest relative residual ||Z x - F|| / ||F|| of a frequency accepted from a solver that
claims to be exact; above, the frequency is solved again by the fallback."""


class Solver(Protocol):
    """One way of solving Z(omega) x = F for many frequencies."""

    name: str
    """Short name (``"direct dense LU"``) for the report of a fallback."""
    text: str
    """What it does and how exact it is: the response's ``solver`` text."""
    exact: bool
    """Whether it claims the exact solution (then each one is checked, and re-solved where
    its residual exceeds :data:`RESIDUAL_LIMIT`)."""

    def solve(self, omega: np.ndarray, loads: np.ndarray) -> np.ndarray:
        """x for every column of ``loads`` (``n_dof x n``) at its own ``omega`` [rad/s]."""
        ...


@dataclass(frozen=True)
class Choice:
    """A solver and why: ``reason`` is the text the results show as their ``solver``.

    ``fallback`` gives the solver (built on first use) for the frequencies whose residual is
    too large; None where there is none (a direct LU is its own reference)."""

    solver: Solver
    reason: str
    fallback: Callable[[], Solver] | None = None


@dataclass(frozen=True, eq=False)
class Solution:
    """Checked solutions: ``x`` (``n_dof x n``), the residual of each column, the distinct
    frequencies solved and those re-solved by the fallback."""

    x: np.ndarray
    residual: np.ndarray
    frequencies: int
    refits: int


def solve_checked(choice: Choice, z: DynamicStiffness, omega: np.ndarray,
                  loads: np.ndarray) -> Solution:
    """x of Z(omega_j) x_j = F_j for every column, checked by its residual (module doc)."""
    omega = np.asarray(omega, dtype=float)
    x = choice.solver.solve(omega, loads)
    residual = z.residual(omega, x, loads)
    distinct, which = np.unique(omega, return_inverse=True)
    if choice.fallback is None or not choice.solver.exact or not len(omega):
        return Solution(x, residual, len(distinct), 0)
    worst = np.zeros(len(distinct))
    np.maximum.at(worst, which, np.nan_to_num(residual, nan=np.inf))
    bad = ~(worst <= RESIDUAL_LIMIT)
    if not np.any(bad):
        return Solution(x, residual, len(distinct), 0)
    cols = np.flatnonzero(bad[which])
    x = x.copy()
    x[:, cols] = choice.fallback().solve(omega[cols], loads[:, cols])
    residual = residual.copy()
    residual[cols] = z.residual(omega[cols], x[:, cols], loads[:, cols])
    return Solution(x, residual, len(distinct), int(bad.sum()))


@dataclass
class SolveLog:
    """The worst residual and the fallbacks over all solutions of one result."""

    residual_max: float = 0.0
    frequencies: int = 0
    refits: int = 0
    fallback: str = ""

    def add(self, solution: Solution, choice: Choice) -> None:
        if len(solution.residual):
            worst = float(np.max(np.nan_to_num(solution.residual, nan=np.inf)))
            self.residual_max = max(self.residual_max, worst)
        self.frequencies += solution.frequencies
        self.refits += solution.refits
        if solution.refits and choice.fallback is not None:
            self.fallback = choice.fallback().name

    def describe(self, reason: str) -> str:
        """``reason``, and where frequencies were re-solved, how many and by what."""
        if not self.refits:
            return reason
        return (f"{reason}; {self.fallback} at {self.refits} of {self.frequencies} "
                f"frequencies (residual above {RESIDUAL_LIMIT:g})")
