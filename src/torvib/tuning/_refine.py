"""One side choice of a tuning solved: the smooth sub-problem, rounding, exact re-analysis,
and the refinements its verdict asks for.

The sub-problem (:mod:`torvib.tuning._problem`) keeps each constrained mode's converged
estimate in its gap with the discretisation errors of the original model. Two things it
cannot see are put right by solving the choice again (at most :data:`MAX_REFINES` times):

- a tuned mode's error differs from the original's (it grows with the frequency): where a
  mode fails by its estimate alone although the sub-problem held, the choice is solved
  with the tuned modes' errors;
- a chosen mode may end mixed with a neighbour it veers with (an ambiguous pairing, MAC
  below :data:`~torvib.tuning._verdict.MAC_CLEARED`): the side then passes that neighbour
  too (``"up past k"``, :meth:`torvib.tuning._sides.Sides.pass_one_more`).
"""

from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from ..analysis._resonance import resonance
from ..errors import ModelError
from ..model._parameters import with_values
from ._estimate import with_estimate
from ._rounding import as_written, roundings
from ._setup import Setup
from ._verdict import MAC_CLEARED, Candidate, judge

MAX_REFINES = 3
"""Most re-solves of one side choice (with the tuned modes' errors, or passing a neighbour)."""

ERROR_CHANGE = 1e-5
"""A change of a mode's estimated relative error below which the estimate counts as settled
(a tuned mode keeps 1e-4 beyond its band edge: :data:`~torvib.tuning._problem.INSIDE`)."""


def candidates(setup: Setup, values: np.ndarray, choice: dict[int, str]) -> list[Candidate]:
    """The solver's values rounded to the steps and the file's digits, each re-analysed
    exactly with its discretisation estimate."""
    out = []
    for rounded in roundings(values, setup.variables):
        rounded = as_written(rounded, setup.variables)
        tuned = with_values(setup.model, dict(zip(setup.problem.paths, rounded, strict=True)))
        try:
            result = resonance(tuned, margin=setup.separation, max_frequency_hz=setup.cutoff)
        except ModelError:
            continue  # an invalid geometry (e.g. a bore beyond the outer diameter)
        candidate = judge(setup, with_estimate(result), rounded, choice)
        out.append(candidate)
        left = candidate.rank[0]
        setup.report(f"  exact check: "
                     f"{'clears all' if not left else f'{left} violation(s) left'}, "
                     f"change {math.sqrt(candidate.objective):.3f}")
    return out


def _tuned_errors(setup: Setup, best: Candidate, choice: dict[int, str], values: np.ndarray,
                  errors: Mapping[int, float]) -> dict[int, float] | None:
    """The errors to solve again with, where a mode fails by its estimate alone while the
    sub-problem held (None otherwise): per constrained number the larger of the used and the
    tuned error, so that the gaps only narrow from round to round."""
    problem = setup.problem
    by_estimate = ([n for n in best.target_fails if best.fails_by_estimate(n)]
                   + [n for n in best.new_violations if best.estimate.fails_by_estimate(n)])
    if not by_estimate or not problem.meets(choice, values, errors):
        return None
    tuned = {int(n): best.estimate.error_of(int(n)) for n in problem.numbers}
    merged = {n: max(e, errors.get(n, 0.0)) if e > 0 else min(e, errors.get(n, 0.0))
              for n, e in tuned.items()}
    if all(abs(merged[n] - errors.get(n, 0.0)) <= ERROR_CHANGE for n in merged):
        return None  # settled: the violations are not the estimate's
    return merged


def _wider(setup: Setup, best: Candidate, choice: dict[int, str]) -> dict[int, str] | None:
    """The choice with a side that passes one neighbour more, for a chosen mode whose tuned
    counterpart is ambiguous (None where there is none)."""
    for n in best.target_fails:
        if n in choice and best.pairing_mac[n - 1] < MAC_CLEARED:
            wider = setup.problem.pass_one_more(n, choice[n])
            if wider is not None:
                return {**choice, n: wider}
    return None


def solve_choice(setup: Setup, choice: dict[int, str]) -> list[Candidate]:
    """Every candidate of one side choice, refined as its verdicts ask (module docstring)."""
    problem, out = setup.problem, []
    errors = dict(problem.errors)
    for _ in range(MAX_REFINES + 1):
        values = problem.solve(choice, errors)
        found = candidates(setup, values, choice)
        out += found
        if not found:
            break
        best = min(found, key=lambda c: c.rank)
        if best.rank[0] == 0:
            break
        tuned = _tuned_errors(setup, best, choice, values, errors)
        wider = _wider(setup, best, choice) if tuned is None else None
        if tuned is not None:
            errors = tuned
            setup.report("  again with the tuned modes' discretisation errors")
        elif wider is not None:
            choice = wider
            setup.report("  again: " + ", ".join(f"mode {n} {s}" for n, s in choice.items()))
        else:
            break
    return out
