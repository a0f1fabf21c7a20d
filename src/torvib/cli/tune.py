"""``torvib tune``: move eigenfrequencies out of the resonance bands."""

from __future__ import annotations

import argparse
import sys
from datetime import date
from typing import TYPE_CHECKING, Any

from .common import (
    margin_percent,
    mode_list,
    out,
    save_figure,
    signed_percent,
    unit_option,
    write_json,
)

if TYPE_CHECKING:
    from ..model import Model
    from ..tuning import Tuning


def add_parsers(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "tune", help="change design parameters so that modes clear the separation margin",
        description="Tune design parameters within bounds so that the chosen modes clear the "
        "separation margin from every excitation, with the smallest weighted relative change, "
        "without pushing other modes into a band. The verdict comes from an exact "
        "re-analysis of the tuned model.")
    p.add_argument("model", metavar="MODEL", help="model file (.yaml, .toml or .json)")
    p.add_argument("--vary", action="append", metavar="P=LOW:HIGH[:STEP]", default=[],
                   help="a parameter that may change, its bounds and optionally a step for "
                   "discrete sizes, e.g. gear_meshes.stage_1.face_width=150mm:320mm:5mm "
                   "(repeat for more; replaces the model file's tuning.vary)")
    p.add_argument("--weight", action="append", metavar="P=W", default=[],
                   help="weight of a parameter's relative change in the objective (default 1)")
    p.add_argument("--modes", type=mode_list, metavar="N,N", help="modes that must clear the "
                   "margin, e.g. 13, 12,13 or 12-14 (default: the model's tuning.modes, else "
                   "every violating checked mode)")
    p.add_argument("--margin", metavar="M", help="separation margin, e.g. 10%%")
    p.add_argument("-o", "--output", metavar="TUNED.yaml", help="write the tuned model")
    p.add_argument("--json", metavar="FILE", help="write the results as JSON ('-': stdout)")
    p.add_argument("--plot", metavar="FILE.png",
                   help="frequency chart: original (stars) and tuned (circles, paired by "
                   "shape) eigenfrequencies side by side")
    p.add_argument("--strict", action="store_true",
                   help="exit status 1 when the tuning is not feasible")
    p.add_argument("--quiet", action="store_true", help="no progress display")
    p.set_defaults(run=run_tune)


def _vary(model, items: list[str], weights: list[str]):
    from ..errors import ArgumentError, ModelError
    from ..model._parameters import check_start, resolve
    from ..model._reading._limits import plain, quantity
    from ..model._types import Variable

    def parameter_of(flag: str, item: str, name: str):
        try:
            return resolve(model, name.strip())
        except ArgumentError as exc:
            raise ArgumentError(f"{flag} {item}: {exc}") from None

    weight_of = {}
    for item in weights:
        name, sep, text = item.partition("=")
        parameter = parameter_of("--weight", item, name)
        try:
            number = float(text)
        except ValueError:
            raise ArgumentError(f"--weight {item}: expected P=NUMBER") from None
        try:  # finite, within 1e-6..1e6 (a weight of 0 or less is the tuning's own check)
            weight = plain(number, "weight", path=f"--weight {parameter.path}")
        except ModelError as exc:
            raise ArgumentError(f"--weight {item}: {exc.message}") from None
        if parameter.path in weight_of:
            raise ArgumentError(f"--weight {item}: '{parameter.path}' is given a weight twice")
        weight_of[parameter.path] = weight
    vary = {}
    for item in items:
        name, sep, bounds = item.partition("=")
        parts = bounds.split(":")
        if not sep or len(parts) not in (2, 3) or not all(p.strip() for p in parts):
            raise ArgumentError(f"--vary {item}: expected PARAMETER=LOW:HIGH or "
                                f"PARAMETER=LOW:HIGH:STEP, e.g. stage_1.face_width=150mm:320mm")
        parameter = parameter_of("--vary", item, name)
        if parameter.path in vary:
            raise ArgumentError(f"--vary {item}: '{parameter.path}' is given twice")
        try:
            low, high, *step = (quantity(x.strip(), parameter.kind, path="--vary")
                                for x in parts)
            _check_bounds(item, low, high, step[0] if step else None)
            check_start(parameter, low, high, path=f"--vary {parameter.path}")
        except ModelError as exc:
            raise ArgumentError(f"--vary {item}: {exc.message}") from None
        vary[parameter.path] = Variable(low=low, high=high, step=step[0] if step else None,
                                        weight=weight_of.get(parameter.path, 1.0))
    if not vary:
        vary = {path: Variable(v.low, v.high, v.step, weight_of.get(path, v.weight))
                for path, v in model.tuning.vary.items()}
    return vary


def _value(value: float, parameter) -> str:
    """A value [SI] in the unit the model file wrote the parameter in."""
    return parameter.text(value, digits=6)


def _check_bounds(item: str, low: float, high: float, step: float | None) -> None:
    """The checks of a file's tuning.vary for a --vary option: positive, ordered, a step
    with a multiple inside the bounds."""
    import math

    from ..errors import ModelError

    if not 0 < low < high:
        raise ModelError("the bounds need 0 < LOW < HIGH")
    if step is not None:
        if not step > 0:
            raise ModelError("the step must be positive")
        if math.floor(high / step) * step < low - 1e-12 * high:
            raise ModelError("no multiple of the step lies within the bounds")


def _margin(x: float) -> str:
    """A mode's margin, or the note that it lies above the cut-off (no check)."""
    return "above the cut-off" if x == float("inf") else signed_percent(x)


def tune_text(result: Tuning, model_name: str, model: Model | None = None) -> str:
    from ..model._parameters import FIELD_KINDS, Parameter, parameters

    shown = {p.path: p for p in parameters(model)} if model is not None else {}

    lines = [f"{model_name}: tuning {len(result.changes)} parameter(s) to clear mode(s) "
             f"{', '.join(map(str, result.targets)) or 'none'} "
             f"(margin {margin_percent(result.before.separation_margin)})", "",
             f"{'parameter':<40} {'initial':>14} {'tuned':>14} {'change':>8}  bounds"]
    for c in result.changes:
        p = shown.get(c.path)
        if p is None:
            kind = FIELD_KINDS[c.field]
            p = Parameter(c.path, c.initial, kind, kind.display)
        bound = f"  (at its {c.at_bound} bound)" if c.at_bound else ""
        step = f", step {_value(c.step, p)}" if c.step else ""
        lines.append(f"{c.path:<40} {_value(c.initial, p):>14} {_value(c.tuned, p):>14} "
                     f"{100 * c.relative:>+7.1f}%  {_value(c.low, p)} .. "
                     f"{_value(c.high, p)}{step}{bound}")
    lines += ["", *_mode_table(result), "", *_verdict(result)]
    return "\n".join(lines)


def _converged(values, index: int) -> str:
    """A mode's converged estimate [Hz], or '-' where it was not estimated."""
    import math

    value = float(values[index])
    return f"{value:.3f}" if math.isfinite(value) else "-"


def _mode_table(result: Tuning) -> list[str]:
    """The modes before and after, paired by shape, with their converged estimates."""
    from ..tuning._verdict import MAC_CLEARED

    lines = ["modes before and after (paired by shape, MAC; margins with the converged "
             "estimate included):",
             f"{'mode':>4} {'before [Hz]':>12} {'converged':>10} {'margin':>8}   {'mode':>4} "
             f"{'after [Hz]':>11} {'converged':>10} {'margin':>18} {'MAC':>5}  "
             f"nearest excitation after   result"]
    for check in result.before.checks:
        after_index = int(result.pairing[check.mode - 1])
        after = result.after.check_of(after_index + 1)
        f_after = float(result.after.modes.frequencies_hz[after_index])
        margin = after.margin if after is not None else float("inf")
        ok = after is None or after.ok
        ambiguous = result.pairing_mac[check.mode - 1] < MAC_CLEARED
        status = ("ambiguous pairing" if ok and not check.ok and ambiguous else
                  "cleared" if ok and not check.ok else "still violates" if not ok and not
                  check.ok else "ok" if ok else "NEW VIOLATION")
        target = "*" if check.mode in result.targets else " "
        lines.append(f"{check.mode:>3}{target} {check.frequency_hz:>12.3f} "
                     f"{_converged(result.before_converged_hz, check.mode - 1):>10} "
                     f"{_margin(check.margin):>8}   {after_index + 1:>4} {f_after:>11.3f} "
                     f"{_converged(result.after_converged_hz, after_index):>10} "
                     f"{_margin(margin):>18} {result.pairing_mac[check.mode - 1]:>5.2f}  "
                     f"{(after.nearest_excitation if after else '-'):<25} {status}")
    lines.append(f"(* a mode to clear; a mode counts as cleared only where the MAC of its pair "
                 f"is {MAC_CLEARED:g} or more; converged: every shaft element halved, "
                 f"Richardson's estimate, and a margin is that of the band from the frequency "
                 f"to it)")
    return lines


def _verdict(result: Tuning) -> list[str]:
    """FEASIBLE or NOT FEASIBLE, the modes left in a band and why."""
    lines = []
    if result.feasible:
        lines.append("FEASIBLE: every chosen mode clears the margin, its converged estimate "
                     "included, in the exact re-analysis of the tuned model, and no other mode "
                     "was pushed into a band.")
    else:
        lines.append("NOT FEASIBLE: the best compromise is shown (fewest violations, then the "
                     "largest worst margin).")
        for u in result.uncleared:
            lines.append(f"  mode {u.mode} ({u.frequency_hz:.2f} Hz -> "
                         f"{u.tuned_frequency_hz:.2f} Hz, margin {_margin(u.margin)}): {u.reason}")
        if result.new_violations:
            lines.append("  new violations in the tuned model: modes "
                         + ", ".join(map(str, result.new_violations)))
    others = [n for n in result.still_violating if n not in result.targets]
    if others:
        lines.append(f"  still violating, not chosen: mode{'s' if len(others) > 1 else ''} "
                     + ", ".join(map(str, others)))
    return lines


def tune_json(result: Tuning, tuned_file: str | None,
              model: Model | None = None) -> dict[str, Any]:
    from ..model._parameters import parameters
    from .resonance import check_json

    shown = {p.path: p for p in parameters(model)} if model is not None else {}

    def checks(res, converged):
        # each check with its mode's converged estimate (null where not estimated)
        return [{**check_json(res, k, c), "converged_hz": float(converged[c.mode - 1])}
                for k, c in enumerate(res.checks)]

    return {
        "feasible": result.feasible,
        "margin": result.before.separation_margin,
        "targets": list(result.targets),
        "parameters": {c.path: {"initial": c.initial, "tuned": c.tuned, "low": c.low,
                                "high": c.high, "unit": c.unit, "step": c.step,
                                "weight": c.weight, "relative_change": c.relative,
                                "at_bound": c.at_bound,
                                **({"display": {"initial": shown[c.path].text(c.initial),
                                                "tuned": shown[c.path].text(c.tuned),
                                                "unit": shown[c.path].display_unit}}
                                   if c.path in shown else {})}
                       for c in result.changes},
        "before": checks(result.before, result.before_converged_hz),
        "after": checks(result.after, result.after_converged_hz),
        "still_violating": list(result.still_violating),
        "pairs": [{"before": i + 1, "after": int(j) + 1, "mac": float(result.pairing_mac[i])}
                  for i, j in enumerate(result.pairing)],
        "uncleared_modes": [{"mode": u.mode, "frequency_hz": u.frequency_hz,
                             "tuned_frequency_hz": u.tuned_frequency_hz, "margin": u.margin,
                             "reason": u.reason} for u in result.uncleared],
        "new_violations": list(result.new_violations),
        "objective": result.objective,
        "tuned_model": tuned_file,
    }


def run_tune(args: argparse.Namespace) -> int:
    from pathlib import Path

    from .. import load
    from ..model._parameters import expand_groups
    from ..model._units import FRACTION
    from ..model._writer import model_text, written_values
    from ..tuning._tune import tune
    from ._files import write_atomic
    model = load(args.model)

    def progress(line: str) -> None:
        if not args.quiet:
            print(f"tune: {line}", file=sys.stderr, flush=True)

    margin = unit_option(args.margin, FRACTION, "--margin") if args.margin else None
    result = tune(model, vary=_vary(model, args.vary, args.weight), modes=args.modes,
                  margin=margin, progress=progress)
    # the verdict includes each mode's converged estimate; a mode whose discretisation
    # error exceeds the tolerance still gets the warning of `torvib check`
    from ..analysis._convergence import convergence, convergence_warnings

    convergence_warnings(convergence(result.after.modes,
                                     numbers=[c.mode for c in result.after.checks]),
                         source=args.model)
    if args.output:
        # a parameter group is written as its members' values
        values = expand_groups(model, {c.path: c.tuned for c in result.changes})
        steps = {c.path: c.step for c in result.changes if c.step and c.path in values}
        written = written_values(args.model, values, steps)
        header = (f"Tuned by torvib tune on {date.today().isoformat()} from {args.model}"
                  f" ({'feasible' if result.feasible else 'NOT feasible: best compromise'}):\n"
                  + "\n".join(f"  {path}: {old} -> {new}"
                              for path, (old, new) in written.items()))
        suffix = Path(args.output).suffix.lower()  # -o: no file that appeared is replaced
        write_atomic(args.output, model_text(args.model, values, suffix=suffix, header=header,
                                             steps=steps))
    if args.json:
        write_json(tune_json(result, args.output, model), args.json)
    if args.json != "-":
        out(tune_text(result, model.name, model), args)
    if args.plot:
        from ..plot import tuning_chart

        save_figure(tuning_chart(result), args.plot)
    return 1 if args.strict and not result.feasible else 0
