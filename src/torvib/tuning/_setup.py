"""The set-up of a tuning (phase 0): the variables, the original model's exact check, the
modes to clear and the smooth sub-problems, shared by every later phase of :func:`torvib.tune`.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass

from ..analysis._resonance import resonance
from ..analysis._resonance_result import Resonance
from ..errors import ArgumentError, ModelError
from ..model._parameters import Parameter, check_start, resolve
from ..model._types import Model, Variable
from ..model._validation._values import variable_problem
from ._estimate import Estimated, with_estimate
from ._gaps import exclusion_gaps
from ._problem import Problem


def variables_of(model: Model,
                 vary: Mapping[str, Variable] | None) -> list[tuple[Parameter, Variable]]:
    """(Parameter, Variable) pairs of the ``vary`` argument, else of the model's
    ``tuning.vary`` (a bad entry of the model is a ModelError at its key path, a bad
    argument an ArgumentError)."""
    from_model = vary is None
    spec = model.tuning.vary if vary is None else vary

    def fault(message: str, name: str) -> Exception:
        if from_model:
            return ModelError(message, path=f"tuning.vary.{name}")
        return ArgumentError(f"vary {name}: {message}")

    if not spec:
        message = "nothing to vary: give --vary PARAMETER=LOW:HIGH or a 'tuning.vary' section"
        raise ModelError(message, path="tuning.vary") if from_model else ArgumentError(message)
    out = []
    for name, v in spec.items():
        parameter = resolve(model, name, path=f"tuning.vary.{name}" if from_model else None)
        problem = variable_problem(v)
        if problem is not None:
            raise fault(problem[1], f"{name}.{problem[0]}")
        if parameter.value == 0:
            raise fault("a parameter at 0 has no relative change", name)
        try:
            check_start(parameter, v.low, v.high, path=f"tuning.vary.{name}")
        except ModelError as exc:
            if from_model:
                raise
            raise fault(exc.message, name) from None
        out.append((parameter, v))
    return out


@dataclass(frozen=True, eq=False)
class Setup:
    """What every phase of a tuning shares: the model, its variables, the original check
    (with the discretisation estimate included: ``before`` is ``estimate.result``), the chosen
    modes, the cut-off kept for the re-analyses, the sub-problems, the report."""

    model: Model
    variables: tuple[tuple[Parameter, Variable], ...]
    before: Resonance
    estimate: Estimated
    targets: tuple[int, ...]
    cutoff: float
    problem: Problem
    report: Callable[[str], None]

    @property
    def separation(self) -> float:
        return self.before.separation_margin


def set_up(model: Model, vary: Mapping[str, Variable] | None, modes: Sequence[int] | None,
           margin: float | None, progress: Callable[[str], None] | None) -> Setup:
    """Phase 0: the variables, the exact check of the original model, the chosen modes."""
    report = progress or (lambda _text: None)
    variables = tuple(variables_of(model, vary))
    margin = margin if margin is not None else model.tuning.margin
    estimate = with_estimate(resonance(model, margin=margin))
    before = estimate.result
    checked = {c.mode for c in before.checks}
    targets = tuple(modes if modes is not None else
                    model.tuning.modes if model.tuning.modes is not None else
                    [c.mode for c in before.violations])
    for number in targets:
        if number not in checked:
            message = (f"mode {number} is not checked by the resonance analysis (a rigid-body "
                       f"mode, above the cut-off {before.max_frequency_hz:.1f} Hz, or no such "
                       f"mode); checked modes: {', '.join(map(str, sorted(checked)))}")
            if modes is None:
                raise ModelError(message, path="tuning.modes")
            raise ArgumentError(message)
    # Modes pushed just above the default cut-off stay in the tuned model's table (there is
    # no band above it, so this cannot add violations); a cut-off the user set is kept.
    cutoff = before.max_frequency_hz * (1.25 if before.max_frequency_default else 1.0)
    errors = {n: estimate.error_of(n) for n in range(1, len(before.modes.eigenvalues) + 1)
              if estimate.error_of(n) != 0.0}
    problem = Problem(model, variables, before, exclusion_gaps(before), targets, errors)
    report(f"{len(variables)} parameter(s), {len(targets)} mode(s) to clear "
           f"({', '.join(map(str, targets)) or 'none'}), margin "
           f"{100 * before.separation_margin:g} %")
    return Setup(model, variables, before, estimate, targets, cutoff, problem, report)
