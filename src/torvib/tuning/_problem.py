"""The smooth sub-problems of tuning: a mode in each gap, constraints, SLSQP.

Used by :func:`torvib.tune`; see :mod:`torvib.tuning._tune` for the formulation.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from functools import cached_property

import numpy as np

from ..analysis._modal import modal
from ..analysis._resonance_result import Resonance
from ..errors import ModelError
from ..fe._assembly import assemble
from ..model._parameters import Parameter, with_values
from ..model._types import Model, Variable
from ..sensitivities._analytic import sensitivity
from ._gaps import Gaps
from ._sides import classify

INSIDE = 1e-4
"""Relative distance kept from a band edge (a mode exactly on an edge fails the check): a
tuned mode keeps at least 0.01 % more than the margin, which survives rounding and reads
unambiguously (10.01 %, not 10.00 %)."""


class Problem:
    """Evaluations (cached) and the SLSQP solve of one tuning problem.

    A small stateful helper: it counts and caches exact analyses, which the optimiser asks
    for repeatedly at the same points.
    """

    def __init__(self, model: Model, variables: Sequence[tuple[Parameter, Variable]],
                 before: Resonance, gaps: Gaps, targets: Sequence[int],
                 errors: Mapping[int, float] | None = None) -> None:
        self.model = model
        self.variables = variables
        self.paths = [p.path for p, _ in variables]
        self.initial_values = np.array([p.value for p, _ in variables])
        self.weights = np.array([v.weight for _, v in variables])
        self.lower = np.array([v.low for _, v in variables]) / self.initial_values - 1
        self.upper = np.array([v.high for _, v in variables]) / self.initial_values - 1
        self.before = before
        self.gaps = gaps
        self.targets = tuple(targets)
        # estimated discretisation errors (f_h - f_x) / f_x by mode number: a constrained
        # mode's frequency and its converged estimate f_h / (1 + e) must both lie in its gap
        self.errors: dict[int, float] = dict(errors or {})
        self.evaluations = 0
        self._cache: dict[bytes, tuple[np.ndarray, np.ndarray | None]] = {}
        self.initial_modes = before.modes
        self.sides = classify(before, gaps, self.targets, self.errors)
        self.numbers, self.fixed, self.options = (self.sides.numbers, self.sides.fixed,
                                                  self.sides.options)
        sens = sensitivity(before.modes, parameters=self.paths, numbers=list(self.numbers))
        f = before.modes.frequencies_hz[self.numbers - 1]
        self.initial_relative = sens.derivatives * self.initial_values / f[:, None]
        for n in list(self.options):
            for side in ("down", "up"):
                self.sides.cross_where_held(n, side, self.first_order_reach)

    def pass_one_more(self, number: int, side: str) -> str | None:
        """:meth:`Sides.pass_one_more <torvib.tuning._sides.Sides.pass_one_more>`."""
        return self.sides.pass_one_more(number, side)

    def row_of(self, number: int) -> int:
        return int(np.flatnonzero(self.numbers == number)[0])

    def cost(self, x: np.ndarray) -> float:
        """The objective sum_j w_j x_j^2 of relative changes x."""
        return float(np.sum(self.weights * x * x))

    def objective(self, values: np.ndarray) -> float:
        """The objective of parameter values [SI]: :meth:`cost` of their relative change."""
        return self.cost(values / self.initial_values - 1)

    def side_choices(self, sides: dict[int, tuple[str, ...]] | None = None
                     ) -> list[dict[int, str]]:
        """Choices of side for violating chosen modes, cheapest (first order) first.

        ``sides`` maps each mode to the sides to try (default both, for every violating
        chosen mode). Choices that the order of the modes rules out are dropped.
        """
        sides = sides if sides is not None else {n: tuple(self.options[n]) for n in self.options}
        choices = self.sides.choices(sides)
        return sorted(choices, key=self._estimate)

    def first_order_reach(self, number: int) -> tuple[float, float]:
        """Least and greatest relative change of a mode's frequency that the allowed
        parameters give within their bounds, to first order."""
        row = self.initial_relative[self.row_of(number)]
        ends = np.stack([row * self.lower, row * self.upper])
        return float(np.sum(ends.min(axis=0))), float(np.sum(ends.max(axis=0)))

    def reachable(self, number: int) -> tuple[str, ...]:
        """The sides a violating mode may leave its band by: those that the allowed
        parameters reach within their bounds to first order, with a factor 2 to spare for
        what the first order misses (veering, large changes)."""
        f0 = float(self.initial_modes.frequencies_hz[number - 1])
        least, most = self.first_order_reach(number)
        out = []
        for side in self.options[number]:
            lo, hi = self.gap(number, side)
            down = side.startswith("down")
            need = hi / f0 - 1 if down else lo / f0 - 1
            if (down and 2 * least <= need) or (not down and 2 * most >= need):
                out.append(side)
        return tuple(out)

    @cached_property
    def _touched(self) -> list[int]:
        """Elements the allowed parameters touch (those with nonzero dK/dp or dM/dp)."""
        from ..sensitivities._derivatives import parameter_derivatives

        system = self.initial_modes.system
        derivs = parameter_derivatives(system, [p for p, _ in self.variables])
        touched: set[int] = set()
        for matrix, pattern in ((derivs.stiffness, system.layout.k),
                                (derivs.mass, system.layout.m)):
            owner = np.repeat(np.arange(len(pattern.span)), [b - a for a, b in pattern.span])
            touched |= set(owner[np.unique(matrix.nonzero()[1])].tolist())
        return sorted(touched)

    def touched_energy(self, number: int) -> float:
        """Largest of the strain and kinetic energy shares of a mode held by the elements
        that the allowed parameters touch."""
        idx = self._touched
        strain = float(self.initial_modes.strain_energy[number - 1, idx].sum())
        kinetic = float(self.initial_modes.kinetic_energy[number - 1, idx].sum())
        return max(strain, kinetic)

    def gap(self, number: int, side: str) -> tuple[float, float]:
        """The gap a violating chosen mode may leave its band into, narrowed by its error."""
        return self.sides.gap(number, side)

    def _bounds(self, choice: dict[int, str], errors: Mapping[int, float] | None = None
                ) -> dict[int, tuple[float, float]]:
        return self.sides.bounds(choice, errors)

    def _estimate(self, choice: dict[int, str]) -> float:
        """First-order cost: least weighted norm moving each mode to its target edge."""
        total = 0.0
        for n, side in choice.items():
            row = self.initial_relative[self.row_of(n)]
            f = float(self.initial_modes.frequencies_hz[n - 1])
            lo, hi = self.gap(n, side)
            edge = hi if side.startswith("down") else lo
            need = edge / f - 1
            reach = float(np.sum(row * row / self.weights))
            total += need * need / reach if reach > 0 else math.inf
        return total

    def evaluate(self, x: np.ndarray) -> tuple[np.ndarray, np.ndarray | None]:
        """Frequencies [Hz] of the constrained modes at x, and df/dx (``modes x params``)."""
        key = x.tobytes()
        if key not in self._cache:
            values = self.initial_values * (1 + x)
            model = with_values(self.model, dict(zip(self.paths, values, strict=True)))
            try:
                modes = modal(assemble(model), n_modes=int(self.numbers.max()) + 1)
            except ModelError:
                self._cache[key] = (np.full(len(self.numbers), np.nan), None)
                return self._cache[key]
            self.evaluations += 1
            # Modes are constrained by number, and the gradient of the k-th eigenvalue is the
            # simple formula wherever the eigenvalues are distinct (cluster_tol=0). The
            # one-sided eigenspace derivatives of a close pair swap the slopes of two modes
            # that approach each other, and SLSQP then never converges at a veering.
            sens = sensitivity(modes, parameters=self.paths, numbers=list(self.numbers),
                               cluster_tol=0.0)
            f = modes.frequencies_hz[self.numbers - 1]
            self._cache[key] = (f, sens.derivatives * self.initial_values)
        return self._cache[key]

    def _constraints(self, bounds):
        entries: list[tuple[int, float, float]] = []  # (row, 1 / bound, +1 lower, -1 upper)
        for n, (lo, hi) in sorted(bounds.items()):
            r = self.row_of(n)
            if lo > 0:
                entries.append((r, 1 / lo, 1.0))
            if math.isfinite(hi):
                entries.append((r, 1 / hi, -1.0))
        rows = np.array([e[0] for e in entries], dtype=int)
        scale = np.array([e[1] for e in entries])
        sign = np.array([e[2] for e in entries])

        def fun(x):
            f, _ = self.evaluate(x)
            if np.isnan(f).any():
                return np.full(len(rows), -1.0)
            # lower: f/L - 1 - eps >= 0;  upper: 1 - f/U - eps >= 0
            return sign * (f[rows] * scale - 1) - INSIDE

        def jac(x):
            _, dfdx = self.evaluate(x)
            if dfdx is None:
                return np.zeros((len(rows), len(self.paths)))
            return (sign * scale)[:, None] * dfdx[rows]

        return {"type": "ineq", "fun": fun, "jac": jac}

    def _start(self, choice: dict[int, str]) -> np.ndarray:
        """A first-order guess: least weighted-norm x moving the chosen modes to their edges."""
        rows, need = [], []
        for n, side in choice.items():
            lo, hi = self.gap(n, side)
            f = float(self.initial_modes.frequencies_hz[n - 1])
            rows.append(self.initial_relative[self.row_of(n)])
            need.append((hi if side.startswith("down") else lo) / f - 1)
        if not rows:
            return np.zeros(len(self.paths))
        a = np.array(rows) / np.sqrt(self.weights)
        y = np.linalg.lstsq(a, np.array(need) * (1 + 10 * INSIDE), rcond=None)[0]
        return np.clip(y / np.sqrt(self.weights), self.lower, self.upper)

    def _restore(self, x: np.ndarray, fun) -> np.ndarray:
        """Push a slightly infeasible optimum along its own direction until it is feasible.

        Where a mode veers into a neighbour, its frequency rises ever more slowly and SLSQP
        may stop just short of the band edge; the smallest feasible stretch t x (t >= 1, in
        the bounds) found by sampling and bisection keeps the direction of the change.
        """
        if np.min(fun(x), initial=0.0) >= 0 or not np.any(x):
            return x
        with np.errstate(divide="ignore", invalid="ignore"):
            room = np.where(x > 0, self.upper / x, np.where(x < 0, self.lower / x, np.inf))
        t_max = float(np.min(room))
        low, high = 1.0, None
        for t in (1.002, 1.005, 1.01, 1.02, 1.05, 1.1, 1.2, 1.5, 2.0, 3.0, 5.0, t_max):
            t = min(t, t_max)
            if np.min(fun(t * x), initial=0.0) >= 0:
                high = t
                break
            low = t
            if t >= t_max:
                break
        if high is None:
            return x
        for _ in range(30):
            mid = 0.5 * (low + high)
            low, high = (low, mid) if np.min(fun(mid * x), initial=0.0) >= 0 else (mid, high)
            if high - low < 1e-9 * high:
                break
        return high * x

    def meets(self, choice: dict[int, str], values: np.ndarray,
              errors: Mapping[int, float] | None = None) -> bool:
        """Whether parameter values [SI] keep every constrained mode in its narrowed gap (the
        sub-problem's own constraints, by the frequencies the optimiser saw)."""
        fun = self._constraints(self._bounds(choice, errors))["fun"]
        return bool(np.min(fun(values / self.initial_values - 1), initial=0.0) >= 0)

    def solve(self, choice: dict[int, str],
              errors: Mapping[int, float] | None = None) -> np.ndarray:
        """Parameter values [SI] of the best point found for one side choice, each
        constrained mode in its gap with its converged estimate (``errors`` by mode number:
        default those of the original model)."""
        from scipy.optimize import minimize

        constraint = self._constraints(self._bounds(choice, errors))
        box = list(zip(self.lower, self.upper, strict=True))
        best, best_key = None, None
        for x0 in (np.clip(np.zeros(len(self.paths)), self.lower, self.upper),
                   self._start(choice)):
            result = minimize(self.cost, x0,
                              jac=lambda x: 2 * self.weights * x, bounds=box,
                              constraints=[constraint], method="SLSQP",
                              options={"maxiter": 50, "ftol": 1e-10})
            x = self._restore(np.clip(result.x, self.lower, self.upper), constraint["fun"])
            g = constraint["fun"](x)
            key = (max(0.0, -float(np.min(g, initial=0.0))), self.cost(x))
            if best_key is None or key < best_key:
                best, best_key = x, key
        assert best is not None  # two starts were tried
        # SLSQP leaves parameters that do not matter a hair off their start: put them back
        # where the constraints still hold, so that the change names only what matters.
        snapped = np.where(np.abs(best) < 1e-3, 0.0, best)
        if np.any(snapped != best) and np.min(constraint["fun"](snapped), initial=0.0) >= 0:
            best = snapped
        return self.initial_values * (1 + best)
