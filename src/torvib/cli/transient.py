"""``torvib transient``: start-up, fault and load-step runs with peak torques and fatigue."""

from __future__ import annotations

import argparse
import csv
import math
import sys
import time
from typing import TYPE_CHECKING

from ..errors import ModelError

if TYPE_CHECKING:
    from ..transients import Transient
from .common import out, save_figure, write_json


def _duration(text: str) -> float:
    from ..model import _units as units

    try:
        value = units.parse(text, units.TIME, path="--duration")
    except ModelError as exc:
        raise argparse.ArgumentTypeError(exc.message) from None
    if not value > 0:
        raise argparse.ArgumentTypeError(f"expected a positive duration, got {text!r}")
    return value


def _rtol(text: str) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not 1e-12 <= value <= 1e-2:
        raise argparse.ArgumentTypeError(f"expected a value in [1e-12, 1e-2], got {value:g}")
    return value


def add_parsers(subparsers: argparse._SubParsersAction) -> None:
    p = subparsers.add_parser(
        "transient", help="start-up, short circuit, load steps: peak torques and fatigue",
        description="Integrate the model's transient section in time: peak torque of every "
        "element with its time and speed, torque reversals, rainflow fatigue damage per event "
        "and the allowable number of events.")
    p.add_argument("model", metavar="MODEL", help="model file (.yaml, .toml or .json)")
    p.add_argument("--case", metavar="NAME", help="a run of transient.cases (default: the "
                   "section's own run)")
    p.add_argument("--duration", type=_duration, metavar="T",
                   help="length of the run (e.g. '3 s'), instead of the model's")
    p.add_argument("--rtol", type=_rtol, metavar="R",
                   help="relative error bound of the integration (default 1e-5)")
    p.add_argument("--history", metavar="FILE.csv",
                   help="write every element torque and node speed against time")
    p.add_argument("--json", metavar="FILE", help="write the results as JSON ('-': stdout)")
    p.add_argument("--plot", metavar="FILE.png",
                   help="draw the driver speed and the most loaded elements' torques")
    p.add_argument("--strict", action="store_true",
                   help="exit 1 when an element exceeds a limit of the model (rated_torque, "
                   "allowable_transient_shear_stress) or allows fewer events than "
                   "events_required, or when an event of the run did not act (the run "
                   "ended first)")
    p.set_defaults(run=run_transient)


class _Progress:
    """A progress display on stderr for runs longer than a second."""

    def __init__(self) -> None:
        self.start = time.perf_counter()
        self.last = self.start
        self.shown = False
        self.tty = sys.stderr.isatty()

    def __call__(self, fraction: float) -> None:
        now = time.perf_counter()
        if now - self.start < 1.0 or now - self.last < (0.5 if self.tty else 5.0):
            return
        self.last = now
        self.shown = True
        text = f"torvib: transient {100 * fraction:5.1f} % ({now - self.start:.0f} s)"
        print(("\r" + text) if self.tty else text, end="" if self.tty else "\n",
              file=sys.stderr, flush=True)

    def done(self) -> None:
        if self.shown and self.tty:
            print(file=sys.stderr)


def _kn(value: float) -> str:
    return f"{value / 1e3:10.2f}"


def _events(value) -> str:
    if value is None:
        return "-"
    return f"{value:.3g}" if math.isfinite(value) else "unlimited"  # no damage at all


def _damage(value) -> str:
    if value is None:
        return "-"
    # infinite where a mean stress reaches the ultimate strength: the part fails at once
    return f"{value:9.2e}" if math.isfinite(value) else "failure"


def peak_table(result: Transient) -> str:
    """The peak table: one line per element."""
    head = (f"{'element':<26} {'kind':<13} {'max [kN*m]':>10} {'t [s]':>7} {'n [rpm]':>8} "
            f"{'min [kN*m]':>10} {'t [s]':>7} {'rev':>4} {'tau [MPa]':>9} {'damage':>9} "
            f"{'allowable':>9}")
    lines = [head]
    for e in result.elements:
        stress = "-" if e.max_stress is None else f"{e.max_stress / 1e6:9.1f}"
        damage = _damage(e.damage_per_event)
        lines.append(f"{e.name:<26} {e.kind:<13} {_kn(e.max_torque)} {e.time_of_max_s:7.3f} "
                     f"{e.speed_at_max_rpm:8.1f} {_kn(e.min_torque)} {e.time_of_min_s:7.3f} "
                     f"{e.reversals:4d} {stress:>9} {damage:>9} "
                     f"{_events(e.allowable_events):>9}")
    return "\n".join(lines)


def summary(result: Transient) -> str:
    case = f" (case {result.case})" if result.case else ""
    lines = [f"{result.model.name}{case}: transient to t = {result.final_time_s:.4g} s, "
             f"stopped by {result.stopped_by}"
             + (f" (driver at {result.driver_speed_rpm[-1]:.1f} rpm after "
                f"{result.time_to_until_s:.4g} s)" if result.time_to_until_s is not None
                else f", driver at {result.driver_speed_rpm[-1]:.1f} rpm"),
             f"  method: {result.method}",
             f"  damping: {result.damping}",
             f"  loads: {', '.join(result.loads)}" if result.loads else "  loads: none",
             "  torques in the driving sense (positive: as the driver loads the element)",
             peak_table(result)]
    if result.events_not_applied:
        lines.append(_not_applied(result))
    for c in result.checks:
        if not c.ok:
            lines.append(f"  check failed: {c.element} {c.criterion}: {c.value:.4g} against "
                         f"{c.limit:.4g}")
    if result.checks and result.ok:
        lines.append(f"  all {len(result.checks)} checks pass")
    return "\n".join(lines)


def _not_applied(result: Transient) -> str:
    """The line naming the events that never acted, with their start times."""
    assert result.model.transient is not None  # a run has its section
    events = result.model.transient.case(result.case).events
    return ("  events not applied (the run ended first; the checks do not cover them): "
            + ", ".join(f"{name} at {events[name].start:g} s"
                        for name in result.events_not_applied))


def _number(value):
    if value is None:
        return None
    value = float(value)
    return value if math.isfinite(value) else None


def transient_json(result: Transient) -> dict:
    last = result.node_speeds_rpm[-1]
    return {
        "model": result.model.name,
        "case": result.case,
        "final_time_s": result.final_time_s,
        "stopped_by": result.stopped_by,
        "time_to_until_s": result.time_to_until_s,
        "reference_speed_rpm": result.reference_rpm,
        "method": result.method,
        "damping": result.damping,
        "rtol": result.rtol,
        "cutoff_hz": result.cutoff_hz,
        "modes_integrated": result.modes_integrated,
        "loads": list(result.loads),
        "events_not_applied": list(result.events_not_applied),
        "final_state": {
            "driver_speed_rpm": float(result.driver_speed_rpm[-1]),
            "node_speeds_rpm": {label: float(n) for label, n in
                                zip(result.dof_labels, last, strict=True)},
            "element_torques": {e.name: e.final_torque for e in result.elements},
        },
        "energy": {k: float(v) for k, v in result.energy.items()},
        "elements": [{
            "name": e.name, "kind": e.kind,
            "max_torque": e.max_torque, "time_of_max_s": e.time_of_max_s,
            "speed_at_max_rpm": e.speed_at_max_rpm,
            "min_torque": e.min_torque, "time_of_min_s": e.time_of_min_s,
            "speed_at_min_rpm": e.speed_at_min_rpm,
            "reversals": e.reversals,
            "max_stress": _number(e.max_stress),
            "damage_per_event": _number(e.damage_per_event),
            "allowable_events": _number(e.allowable_events),
        } for e in result.elements],
        "checks": [{"element": c.element, "criterion": c.criterion, "value": _number(c.value),
                    "limit": c.limit, "ok": bool(c.ok)} for c in result.checks],
    }


def write_history(result: Transient, target: str) -> None:
    """Every element torque [N m] and node speed [rpm] against time, one row per sample
    (written atomically to the target checked before the run)."""
    from ._files import approved, write_atomic

    header = (["time_s", "driver_speed_rpm"]
              + [f"speed_rpm:{label}" for label in result.dof_labels]
              + [f"torque_Nm:{name}" for name in result.element_names])

    def write(stream) -> None:
        writer = csv.writer(stream, lineterminator="\n")
        writer.writerow(header)
        for i, t in enumerate(result.times):
            writer.writerow([f"{t:.9g}", f"{result.driver_speed_rpm[i]:.9g}"]
                            + [f"{x:.9g}" for x in result.node_speeds_rpm[i]]
                            + [f"{x:.9g}" for x in result.element_torques[i]])

    output = approved(target)
    assert output.path is not None
    write_atomic(output.path, write)


def run_transient(args: argparse.Namespace) -> int:
    from .. import load, transient

    model = load(args.model)
    progress = _Progress()
    try:
        result = transient(model, case=args.case, duration=args.duration, rtol=args.rtol,
                           progress=progress)
    finally:
        progress.done()
    if args.json:
        write_json(transient_json(result), args.json)
    if args.json != "-":
        out(summary(result), args)
    if args.history:
        write_history(result, args.history)
    if args.plot:
        from ..plot import transient_history

        save_figure(transient_history(result), args.plot)
    if args.strict and (not result.ok or result.events_not_applied):
        return 1
    return 0
