"""``torvib resonance``: separation margins of the modes from the excitations."""

from __future__ import annotations

import argparse
from typing import TYPE_CHECKING, Any

from .common import margin_percent, out, save_figure, unit_option, write_json

if TYPE_CHECKING:
    from ..analysis import ModeCheck, Resonance


def add_parsers(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "resonance", help="separation margins of the eigenfrequencies from the excitations",
        description="Check every mode against the gear-mesh, running-speed and user "
        "excitations (API 613/617/684 style separation margin). Exit status 1 with --strict "
        "when a mode violates the margin.")
    p.add_argument("model", metavar="MODEL", help="model file (.yaml, .toml or .json)")
    p.add_argument("--margin", metavar="PCT",
                   help="separation margin, e.g. '10%%' or 0.1 (default: the model's "
                   "resonance.separation_margin, else 10%%)")
    speed = p.add_mutually_exclusive_group()
    speed.add_argument("--speed", metavar="SPEED",
                       help="fixed driver speed instead of the model's, e.g. '990rpm'")
    speed.add_argument("--speed-range", metavar="MIN:MAX",
                       help="driver speed range instead of the model's, e.g. '600rpm:1000rpm'")
    p.add_argument("--max-frequency", metavar="FREQ",
                   help="cut-off above which modes are left out, e.g. '2kHz' (default: the "
                   "model's resonance.max_frequency, else (1 + m) x the highest excitation)")
    p.add_argument("--json", metavar="FILE", help="write the results as JSON ('-': stdout)")
    p.add_argument("--plot", metavar="FILE.png",
                   help="frequency chart (fixed speed) or interference diagram (speed range)")
    p.add_argument("--frequency-axis", choices=("auto", "log", "linear", "split"),
                   default="auto",
                   help="frequency axis of the plot: log, linear, or split (Campbell diagram: "
                   "a panel for the low frequencies); auto (default) picks one")
    p.add_argument("--strict", action="store_true",
                   help="exit status 1 when any mode violates the separation margin")
    p.set_defaults(run=run_resonance)


def _speed_range(text: str) -> tuple[float, float]:
    from ..errors import ArgumentError
    from ..model import _units as units

    low, sep, high = text.partition(":")
    if not sep or not low.strip() or not high.strip():
        raise ArgumentError(f"--speed-range {text}: expected MIN:MAX, e.g. '600rpm:1000rpm'")
    return (unit_option(low, units.SPEED, "--speed-range"),
            unit_option(high, units.SPEED, "--speed-range"))


def options(args: argparse.Namespace) -> dict[str, Any]:
    """Keyword arguments of :func:`torvib.resonance` from the command line."""
    from ..model import _units as units

    kwargs: dict[str, Any] = {}
    if args.margin is not None:
        kwargs["margin"] = unit_option(args.margin, units.FRACTION, "--margin")
    if args.speed is not None:
        kwargs["speed_rpm"] = unit_option(args.speed, units.SPEED, "--speed")
    if args.speed_range is not None:
        kwargs["speed_range_rpm"] = _speed_range(args.speed_range)
    if args.max_frequency is not None:
        kwargs["max_frequency_hz"] = unit_option(args.max_frequency, units.FREQUENCY,
                                             "--max-frequency")
    return kwargs


def _numbers(numbers: list[int]) -> str:
    """1, 2, 3, 5 -> '1-3, 5'."""
    runs: list[list[int]] = []
    for n in numbers:
        if runs and n == runs[-1][-1] + 1:
            runs[-1].append(n)
        else:
            runs.append([n])
    return ", ".join(f"{r[0]}-{r[-1]}" if len(r) > 2 else ", ".join(map(str, r)) for r in runs)


def _band(low: float, high: float) -> str:
    return f"{low:.3f}" if low == high else f"{low:.3f}..{high:.3f}"


def _speed_text(exc) -> str:
    low, high = exc.speed_range_rpm
    speed = f"{low:g} rpm" if exc.fixed_speed else f"{low:g}..{high:g} rpm"
    return f"driver {exc.driver} at {speed}"


def _header(result, model_name: str) -> list[str]:
    from ..model._parameters import resolve

    exc = result.excitations
    m = result.separation_margin
    lines = [f"{model_name}: resonance check, {_speed_text(exc)}",
             f"separation margin {margin_percent(m)}: every mode must lie outside "
             f"[f_lo (1 - m), f_hi (1 + m)] of every excitation band",
             f"  margin = (f_n - f_e) / f_e, signed (negative: mode below the excitation), "
             f"0 inside a band; exactly {margin_percent(m)} fails"]
    bands = result.bands
    if bands.ranges:
        lines.append(f"parameter ranges, modes analysed exactly at {bands.n_analyses} corners:")
        model = result.modes.system.model
        for path, (low, high) in bands.ranges.items():
            parameter = resolve(model, path)
            lines.append(f"  {path}: {parameter.text(low)} .. {parameter.text(high)}")
    return lines


def _excitation_table(exc) -> list[str]:
    width = max([len(line.name) for line in exc] + [10])
    kinds = max([len(line.kind) for line in exc] + [9])  # "electrical" is the longest
    head = "f [Hz]" if exc.fixed_speed else "band f_lo..f_hi [Hz]"
    lines = [f"excitations ({len(exc)}):", f"  {'name':<{width}}  {'kind':<{kinds}}  {head}"]
    for line in exc:
        lines.append(f"  {line.name:<{width}}  {line.kind:<{kinds}}  "
                     f"{_band(line.low_hz, line.high_hz)}")
    return lines


def _crossing_rpm(result, check) -> str:
    """Driver speed [rpm] at which the nearest excitation meets f_e (speed ranges only)."""
    line = result.excitations.lines[check.excitation_index]
    if not line.moves_with_speed:
        return "fixed"
    return f"{(check.excitation_hz - line.fixed_hz) / line.hz_per_rpm:.0f}"


def _margin(margin: float) -> str:
    return "inside" if margin == 0 else f"{100 * margin:+.1f}%"


def _check_table(result) -> list[str]:
    checks = sorted(result.checks, key=lambda c: (c.ok, c.mode))
    if not checks:
        return ["no mode to check"]
    exc_width = max(len(c.nearest_excitation) for c in checks)
    f_width = max(len(_band(c.low_hz, c.high_hz)) for c in checks)
    fixed = result.excitations.fixed_speed
    at = "" if fixed else f"  {'at rpm':>6}"
    lines = [f"{len(result.violations)} of {len(result.checks)} checked modes violate the "
             f"{margin_percent(result.separation_margin)} margin:",
             f"{'mode':>4}  {'f_n [Hz]':>{f_width}}  {'nearest excitation':<{exc_width}}  "
             f"{'f_e [Hz]':>9}{at}  {'margin':>8}  result  strain energy"]
    for c in checks:
        dominant = ", ".join(f"{name} {100 * share:.0f}%" for name, share in c.dominant
                             if share >= 0.005)
        speed = "" if fixed else f"  {_crossing_rpm(result, c):>6}"
        lines.append(f"{c.mode:>4}  {_band(c.low_hz, c.high_hz):>{f_width}}  "
                     f"{c.nearest_excitation:<{exc_width}}  {c.excitation_hz:>9.3f}{speed}  "
                     f"{_margin(c.margin):>8}  {'ok' if c.ok else 'FAIL':<6}  {dominant}")
    return lines


def _several(result) -> list[str]:
    """The failing modes that lie within the margin of more than their nearest excitation:
    each with every excitation it violates (the check table names the nearest only)."""
    rows = []
    for c in result.violations:
        hits = result.violated_by(c.mode)
        if len(hits) > 1:
            rows.append(f"  {c.mode:>4}: " + ", ".join(f"{name} {_margin(margin)}"
                                                      for name, margin in hits))
    if not rows:
        return []
    return ["modes within the margin of more than one excitation (nearest first):", *rows]


def _left_out(result) -> list[str]:
    lines = []
    for reason in ("rigid-body mode", "above the cut-off", "no excitations",
                   "lost in round-off"):
        numbers = [x.mode for x in result.left_out if x.reason == reason]
        if not numbers:
            continue
        what = f"modes {_numbers(numbers)}" if len(numbers) > 1 else f"mode {numbers[0]}"
        if reason == "above the cut-off":
            source = ("(1 + m) x the highest excitation" if result.max_frequency_default
                      else "as given")
            lines.append(f"left out: {what} above the cut-off {result.max_frequency_hz:.1f} Hz "
                         f"({source})")
        elif reason == "rigid-body mode":
            lines.append(f"left out: {what} (rigid-body, never checked)")
        elif reason == "lost in round-off":
            lines.append(f"left out: {what} (lost in the solver's round-off: the model is "
                         f"ill-conditioned, see the warning; the check is incomplete)")
        else:
            lines.append(f"left out: {what} (the model has no excitations)")
    if not result.complete and not result.modes.unresolved.any():
        lines.append(f"WARNING: modes computed only up to "
                     f"{result.modes.frequencies_hz[-1]:.1f} Hz, below the cut-off; the "
                     f"check is incomplete")
    weak = [c.mode for c in result.checks if result.bands.min_mac[c.mode - 1] < 0.8]
    if weak:
        lines.append(f"note: modes {_numbers(weak)} change shape across the parameter ranges "
                     f"(MAC < 0.8 at some corner): their bands follow the closest shape")
    return lines


def _crossings(result) -> list:
    """Every crossing of a checked mode with an excitation line inside the speed range."""
    from ..analysis._campbell import crossings

    if result.excitations.fixed_speed:
        return []
    return [c for c in crossings(result) if c.in_range]


def _crossing_table(result) -> list[str]:
    found = _crossings(result)
    if not found:
        return [] if result.excitations.fixed_speed else ["critical speeds: none in the range"]
    width = max(len(c.excitation) for c in found)
    lines = [f"critical speeds in the range ({len(found)}): every crossing of a checked mode "
             f"with an excitation line",
             f"  {'speed [rpm]':>11}  {'mode':>4}  {'f [Hz]':>10}  excitation"]
    lines += [f"  {c.speed_rpm:>11.1f}  {c.mode:>4}  {c.frequency_hz:>10.3f}  "
              f"{c.excitation:<{width}}" for c in found]
    return lines


def resonance_text(result: Resonance) -> str:
    """The human-readable report: header, excitations, checks (violations first), critical
    speeds over a speed range."""
    parts = [_header(result, result.modes.system.model.name), _excitation_table(result.excitations),
             _check_table(result), _several(result), _crossing_table(result), _left_out(result)]
    return "\n\n".join("\n".join(p) for p in parts if p)


def _line_json(line) -> dict:
    return {"name": line.name, "kind": line.kind, "sources": list(line.sources),
            "harmonic": line.harmonic, "frequency_hz": line.high_hz, "low_hz": line.low_hz,
            "high_hz": line.high_hz, "hz_per_rpm": line.hz_per_rpm, "fixed_hz": line.fixed_hz}


def check_json(result: Resonance, k: int, c: ModeCheck) -> dict[str, Any]:
    """JSON of check ``c``, the ``k``-th of ``result.checks`` (also used by ``tune``)."""
    return {"mode": c.mode, "frequency_hz": c.frequency_hz, "low_hz": c.low_hz,
            "high_hz": c.high_hz, "nearest_excitation": c.nearest_excitation,
            "excitation_hz": c.excitation_hz, "excitation_low_hz": c.excitation_low_hz,
            "excitation_high_hz": c.excitation_high_hz, "margin": c.margin, "ok": c.ok,
            "min_mac": float(result.bands.min_mac[c.mode - 1]),
            "dominant_strain_energy": {name: share for name, share in c.dominant},
            "margins": [float(x) for x in result.margins[k]],
            "violated_by": [{"excitation": name, "margin": margin}
                            for name, margin in result.violated_by(c.mode)]}


def _line_frequency(result: Resonance) -> float | None:
    """``operation.line_frequency`` [Hz] of the model checked (None where not given)."""
    op = result.modes.system.model.operation
    return None if op is None else op.line_frequency_hz


def resonance_json(result: Resonance) -> dict[str, Any]:
    """The results as plain data (``--json``); margins are signed fractions."""
    exc = result.excitations
    low, high = exc.speed_range_rpm
    return {
        "model": result.modes.system.model.name,
        "driver": exc.driver,
        "speed_rpm": low if exc.fixed_speed else None,
        "speed_range_rpm": None if exc.fixed_speed else [low, high],
        "line_frequency_hz": _line_frequency(result),
        "separation_margin": result.separation_margin,
        "margin_definition": result.definition,
        "max_frequency_hz": result.max_frequency_hz,
        "max_frequency_default": result.max_frequency_default,
        "parameter_ranges": {p: [lo, hi] for p, (lo, hi) in result.bands.ranges.items()},
        "corner_analyses": result.bands.n_analyses,
        "complete": result.complete,
        "ok": result.ok,
        "violations": [c.mode for c in result.violations],
        "excitations": [_line_json(line) for line in exc],
        "checks": [check_json(result, k, c) for k, c in enumerate(result.checks)],
        "left_out": [{"mode": x.mode, "frequency_hz": x.frequency_hz, "reason": x.reason}
                     for x in result.left_out],
        "crossings": [{"mode": c.mode, "excitation": c.excitation, "speed_rpm": c.speed_rpm,
                       "frequency_hz": c.frequency_hz} for c in _crossings(result)],
    }


def run_resonance(args: argparse.Namespace) -> int:
    from .. import load
    from ..analysis._convergence import convergence, convergence_warnings
    from ..analysis._resonance import resonance
    from ..errors import ModelError

    kwargs = options(args)
    model = load(args.model)
    if model.operation is None:
        raise ModelError("the model has no 'operation' section (driver and speed), which the "
                         "resonance check needs", path="operation", source=args.model)
    result = resonance(model, **kwargs)
    conv = convergence(result.modes, numbers=[c.mode for c in result.checks])
    convergence_warnings(conv, resonance=result, source=args.model)
    if args.json:
        from .modal import convergence_json

        write_json({**resonance_json(result), "convergence": convergence_json(conv)},
                   args.json)
    if args.json != "-":
        out(resonance_text(result), args)
    if args.plot:
        from ..plot import campbell_diagram, frequency_chart

        axis = args.frequency_axis
        if result.excitations.fixed_speed:
            figure = frequency_chart(result, yscale="log" if axis == "split" else axis)
        else:
            figure = campbell_diagram(result, yaxis=axis)
        save_figure(figure, args.plot)
    return 1 if args.strict and not result.ok else 0
