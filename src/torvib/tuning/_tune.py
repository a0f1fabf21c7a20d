"""Tuning eigenfrequencies out of resonance bands (the paper's last step).

The problem. Design parameters p_j that may change within bounds [low_j, high_j] (some in
discrete steps), and modes that must clear the separation margin. Find the smallest weighted
relative change

    minimise  sum_j w_j x_j^2,   x_j = (p_j - p_j0) / p_j0,

such that every chosen mode lies outside every excitation's exclusion band
[f_lo (1 - m), f_hi (1 + m)] and no other checked mode is pushed into one.

The exclusion bands split the frequency axis into gaps; a mode that must clear a band can leave
it downwards or upwards, so the feasible region is not connected. Each choice of side for
the violating chosen modes is one smooth problem: every constrained mode must lie in one gap,
L_i < f_i(x) < U_i. Modes are constrained by number (the eigenvalues in ascending order, which
stay continuous where two modes veer and swap their shapes), so a swap cannot open a false
way through a band. Each problem is solved by SLSQP (``scipy.optimize.minimize``) with the
exact analytic gradients df_i/dx_j = p_j0 df_i/dp_j (:func:`torvib.sensitivity`). Every
candidate is then re-analysed exactly (:func:`torvib.resonance`), discrete steps are
honoured by rounding and a further exact check, and the verdict comes from that exact
re-analysis only, with the modes of the tuned model paired to the original ones by shape (MAC)
and each mode judged together with its converged estimate (the discretisation error of the
shaft elements, Richardson): a mode clears where its frequency and its converged estimate
both keep the margin.

Here: the phases of the search and the outcome. The set-up (variables, the original check,
the modes to clear) is in :mod:`._setup`, the discretisation estimate in :mod:`._estimate`,
the gaps and sides of the modes in :mod:`._sides`, the smooth sub-problems in
:mod:`._problem`, one side choice solved and refined in :mod:`._refine`, the rounding of
values to steps and file digits in :mod:`._rounding`, the verdict on a candidate in
:mod:`._verdict`, the reasons for a mode left in a band in :mod:`._reasons`.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence

from ..model._origin import located
from ..model._parameters import with_values
from ..model._types import Model, Variable
from ._gaps import Gaps
from ._reasons import explain
from ._refine import solve_choice
from ._results import Change, Tuning, Uncleared
from ._setup import Setup, set_up
from ._verdict import Candidate, judge

MAX_STARTS = 16
"""Most side choices (smooth sub-problems) solved; the cheapest by a first-order estimate go
first."""


def _solve(setup: Setup, choices: list[dict[int, str]], tag: str) -> list[Candidate]:
    """Solve the sub-problem of each side choice, round to the steps, re-analyse exactly,
    refine (:func:`~torvib.tuning._refine.solve_choice`)."""
    out = []
    for k, choice in enumerate(choices, start=1):
        setup.report(f"{tag} {k}/{len(choices)}: "
                     + ", ".join(f"mode {n} {side}" for n, side in choice.items()))
        out += solve_choice(setup, choice)
    return out


def _alone(setup: Setup) -> list[Candidate]:
    """Phase 1: each violating chosen mode alone, each side it can reach: which modes can be
    cleared at all, and how."""
    problem = setup.problem
    choices = [c for n in sorted(problem.options)
               for c in problem.side_choices({n: problem.reachable(n)})]
    return _solve(setup, choices, "mode alone")


def _clearable_sides(alone: list[Candidate]) -> dict[int, list[str]]:
    """The sides by which each mode cleared alone, without a new violation."""
    sides: dict[int, list[str]] = {}
    for c in alone:
        (number, side), = c.choice.items()
        if number not in c.target_fails and not c.new_violations:
            sides.setdefault(number, []).append(side)
    return sides


def _together(setup: Setup, sides: dict[int, list[str]]) -> list[Candidate]:
    """Phase 2: the clearable modes together, over the sides that worked alone."""
    choices = setup.problem.side_choices({n: tuple(v) for n, v in sides.items()})
    return _solve(setup, choices[:MAX_STARTS], "together")


def _one_by_one(setup: Setup, sides: dict[int, list[str]],
                alone: list[Candidate]) -> list[Candidate]:
    """Phase 3, where the modes conflict: add them one by one, cheapest first, keeping each
    that can join the others without a new violation."""
    cost = {n: min(c.objective for c in alone if c.choice.get(n) in sides[n]) for n in sides}
    accepted: dict[int, str] = {}
    out: list[Candidate] = []
    for n in sorted(sides, key=lambda m: cost[m]):
        trials = setup.problem.side_choices({**{m: (s,) for m, s in accepted.items()},
                                             n: tuple(sides[n])})
        tried = _solve(setup, trials, f"adding mode {n}")
        out += tried
        good = [c for c in tried if not c.new_violations
                and not set(c.choice) & set(c.target_fails)]
        if good:
            accepted = dict(min(good, key=lambda c: c.objective).choice)
    return out


def _outcome(setup: Setup, candidates: list[Candidate]) -> Tuning:
    """The best candidate (:attr:`Candidate.rank`) as the result, with reasons for the modes
    it leaves in a band."""
    best = min(candidates, key=lambda c: c.rank)
    problem, before = setup.problem, setup.before
    changes = tuple(Change(p.path, p.unit, p.value, float(x), v.low, v.high, v.step, v.weight)
                    for (p, v), x in zip(setup.variables, best.values, strict=True))
    uncleared = tuple(
        Uncleared(number, float(before.modes.frequencies_hz[number - 1]),
                  float(best.result.modes.frequencies_hz[best.pairing[number - 1]]),
                  best.margin_after(number),
                  best.ambiguous(number) or explain(setup, number))
        for number in best.target_fails)
    feasible = not best.target_fails and not best.new_violations
    setup.report("feasible" if feasible else "not feasible: best compromise kept")
    return Tuning(feasible=feasible,
                  model=with_values(setup.model, dict(zip(problem.paths, best.values,
                                                          strict=True))),
                  changes=changes, targets=setup.targets, before=before, after=best.result,
                  pairing=best.pairing, pairing_mac=best.pairing_mac, uncleared=uncleared,
                  new_violations=best.new_violations, objective=best.objective,
                  problems=len(candidates) - 1, evaluations=problem.evaluations,
                  before_converged_hz=setup.estimate.converged_hz,
                  after_converged_hz=best.estimate.converged_hz)


@located
def tune(model: Model, *, vary: Mapping[str, Variable] | None = None,
         modes: Sequence[int] | None = None, margin: float | None = None,
         progress: Callable[[str], None] | None = None) -> Tuning:
    """Change the allowed parameters so that the chosen modes clear the separation margin.

    The smallest weighted relative change sum_j w_j x_j^2 (x_j = (p_j - p_j0) / p_j0) within
    the bounds, found by SLSQP with analytic gradients for each choice of side (below or
    above its band) of the modes to clear; the verdict comes from an exact re-analysis of
    the tuned model (module docstring, docs/tuning.md).

    Parameters
    ----------
    model : Model
        The drivetrain, with its ``operation`` and ``resonance`` settings.
    vary : mapping of str to Variable, optional
        Full or short parameter path -> :class:`~torvib.Variable` (bounds and step in the
        parameter's SI unit); default the model's ``tuning.vary``.
    modes : sequence of int, optional
        1-based modes that must clear the margin; default the model's ``tuning.modes``, else
        every checked mode that violates it.
    margin : float, optional
        Separation margin [fraction, 0.1 = 10 %]; default ``tuning.margin``, else the
        resonance section's.
    progress : callable, optional
        Called with a line of text at each step (the library itself never prints).

    Returns
    -------
    Tuning
        ``feasible`` (every chosen mode cleared, no other pushed into a band), the tuned
        ``model``, the ``changes`` (initial and tuned value of each parameter [SI]), the
        resonance checks ``before`` and ``after`` with the pairing of their modes (MAC), and
        the modes left ``uncleared`` with the reason.

    Raises
    ------
    ModelError
        A bad ``tuning`` section of the model (a key path names it).
    ArgumentError
        A bad ``vary`` or ``modes`` argument.

    Examples
    --------
    Two inertias on a spring, their mode (104.8 Hz) 5 % above a 100 Hz excitation: the
    spring is stiffened until the mode clears the 10 % margin.

    >>> from torvib import Disk, Excitation, Model, Operation, ResonanceSpec, Spring, Variable
    >>> model = Model(name="pair", disks={"a": Disk(inertia=2.0), "b": Disk(inertia=3.0)},
    ...               springs={"k": Spring(between=("a", "b"), stiffness=5.2e5)},
    ...               operation=Operation(driver="a", speed_rpm=60.0),
    ...               resonance=ResonanceSpec(separation_margin=0.1,
    ...                                       frequencies={"exc": Excitation(100.0)}))
    >>> tuned = torvib.tune(model, vary={"k.stiffness": Variable(2e5, 1e6)})
    >>> tuned.feasible
    True
    >>> change = tuned.changes[0]
    >>> print(f"{change.path}: {change.relative:+.1%}")
    springs.k.stiffness: +10.3%
    >>> print(f"{tuned.after.checks[0].frequency_hz:.2f} Hz")
    110.01 Hz
    """
    setup = set_up(model, vary, modes, margin, progress)
    candidates = [judge(setup, setup.estimate, setup.problem.initial_values)]
    alone = _alone(setup)
    candidates += alone
    sides = _clearable_sides(alone)
    if len(sides) > 1:
        together = _together(setup, sides)
        candidates += together
        if not any(c.rank[0] == len(setup.problem.options) - len(sides) for c in together):
            candidates += _one_by_one(setup, sides, alone)
    return _outcome(setup, candidates)


__all__ = ["Change", "Gaps", "Tuning", "Uncleared", "tune"]
