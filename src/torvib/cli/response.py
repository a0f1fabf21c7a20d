"""``torvib response``: damped steady-state vibratory torque and stress, checks, FRF."""

from __future__ import annotations

import argparse
import math
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

import numpy as np

from ..errors import ArgumentError
from ._frf_tables import frf_json, frf_table
from .common import out, positive_int, save_figure, unit_option, write_json

if TYPE_CHECKING:
    from ..forced import FrequencyResponse, Response
    from ..model._units import Kind


def add_parsers(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "response", help="damped forced response: vibratory torque and stress per element",
        description="Steady-state forced response to the model's loads (transmission errors, "
        "harmonic torques) over the speed range: vibratory torque, stress and static torque "
        "of every element, the largest contributions and the checks against the limits. "
        "With --frf: receptances and element torques per unit torque at one node. Exit "
        "status 1 with --strict when a check fails.")
    p.add_argument("model", metavar="MODEL", help="model file (.yaml, .toml or .json)")
    p.add_argument("--speeds", metavar="LOW:HIGH:N",
                   help="driver speeds, rpm where no unit is written, e.g. 600:1000:401 or "
                   "600rpm:1000rpm:401 (default: the operating range, 201 speeds, or the "
                   "operating speed)")
    p.add_argument("--frf", metavar="NODE",
                   help="frequency response to a unit harmonic torque at NODE")
    p.add_argument("--frequencies", metavar="LOW:HIGH:N",
                   help="frequencies of --frf, Hz where no unit is written, e.g. 1:500:1000 "
                   "or 1Hz:0.5kHz:1000; the damped natural frequencies in the range are "
                   "added and the peaks refined between them")
    p.add_argument("--top", type=positive_int, metavar="N",
                   help="show only the N elements closest to their limits (default: all in "
                   "the table, 6 in the plot); with --frf the N largest peaks (default: all "
                   "in the table; in the plot the driver, each disk, each spring, mesh and shaft)")
    p.add_argument("--json", metavar="FILE", help="write the results as JSON ('-': stdout)")
    p.add_argument("--plot", metavar="FILE.png",
                   help="vibratory torque (or stress over limit) against speed, contributions "
                   "at the worst speed; with --frf a Bode magnitude plot")
    p.add_argument("--strict", action="store_true",
                   help="exit status 1 when a check fails")
    p.set_defaults(run=run_response)


_EXAMPLES = {"--speeds": "600:1000:401 or 600rpm:1000rpm:401",
             "--frequencies": "1:500:1000 or 1Hz:500Hz:1000"}


def _range(text: str, flag: str, kind: Kind) -> tuple[float, float, int]:
    """LOW:HIGH:N of ``--speeds`` (rpm) or ``--frequencies`` (Hz): LOW and HIGH plain numbers
    in those units or values with a unit (``100rpm``, ``2kHz``), N a whole number.

    Raises
    ------
    ArgumentError
        Naming the option, the value and what is wrong with it.
    """
    from ..forced._frf_grid import MAX_FREQUENCIES

    parts = text.split(":")
    if len(parts) != 3 or not all(p.strip() for p in parts):
        raise ArgumentError(f"{flag} {text}: expected LOW:HIGH:N, e.g. {_EXAMPLES[flag]}")
    for end, part in zip(("LOW", "HIGH"), parts[:2], strict=False):
        try:
            number = float(part)
        except ValueError:
            continue  # a value with a unit: read below
        if not math.isfinite(number):
            raise ArgumentError(f"{flag} {text}: {end} {part.strip()} is not a finite number")
    low, high = (unit_option(p.strip(), kind, flag) for p in parts[:2])
    try:
        count = int(parts[2])
    except ValueError:
        raise ArgumentError(f"{flag} {text}: N {parts[2].strip()!r} is not a whole number "
                            f"(e.g. {_EXAMPLES[flag]})") from None
    unit = "Hz" if flag == "--frequencies" else "rpm"
    if flag == "--frequencies" and low <= 0:
        raise ArgumentError(f"{flag} {text}: LOW {parts[0].strip()} is at or below 0 Hz; "
                            f"frequencies start above 0 Hz (0 Hz is static)")
    if low < 0:
        raise ArgumentError(f"{flag} {text}: LOW {parts[0].strip()} is below 0 {unit}")
    if not low < high:
        raise ArgumentError(f"{flag} {text}: need LOW < HIGH, got {low:g}..{high:g} {unit}")
    most = MAX_FREQUENCIES if flag == "--frequencies" else None
    if count < 2 or (most is not None and count > most):
        raise ArgumentError(f"{flag} {text}: N must be 2 or more"
                            + (f" and at most {most:,}" if most else "") + f", not {count}")
    return low, high, count


def _ranked(result) -> list:
    """Elements by how close they come to their limit (utilisation), then by torque."""
    return sorted(result.elements, key=lambda e: (-(e.utilisation or -1.0),
                                                  -e.max_torque_amplitude))


def _contributions(e, count: int = 2) -> str:
    total = sum(c.torque_amplitude for c in e.contributions) or 1.0
    parts = []
    for c in e.contributions[:count]:
        name = c.load if len([x for x in e.contributions if x.load == c.load]) == 1 and \
            c.harmonic == 1 else f"{c.load} x{c.harmonic}"
        parts.append(f"{name} {100 * c.torque_amplitude / total:.0f}%")
    return ", ".join(parts)


def _share(value: float, limit: float) -> str:
    """value / limit in percent, whole; in three digits where it is absurdly large."""
    percent = 100 * value / limit
    return f"{percent:.0f}%" if abs(percent) < 1e5 else f"{percent:.3g}%"


def _check_text(e, checks: dict) -> str:
    c = checks.get(e.name)
    if c is None:
        return ""
    verdict = "ok" if c.ok else "FAIL"
    if e.kind == "shaft section":
        return f"{_share(c.value, c.limit)} of {c.limit / 1e6:g} MPa {verdict}"
    if e.kind == "spring":
        return f"{_share(c.value, c.limit)} of {c.limit / 1e3:g} kN*m {verdict}"
    return (f"{_share(c.value, c.limit)} of static: "
            + ("no reversal ok" if c.ok else "torque reversal FAIL"))


def _residual_line(result: Response | FrequencyResponse) -> str:
    """The worst relative residual of the solutions (their backward error)."""
    return f"  residual: {result.residual_max:.1e} (largest ||Z x - F|| / ||F||)"


def response_table(result: Response, *, top: int | None = None) -> str:
    speeds = result.speeds_rpm
    where = (f"at {speeds[0]:g} rpm" if len(speeds) == 1 else
             f"over {speeds[0]:g}..{speeds[-1]:g} rpm ({len(speeds)} speeds"
             + (", maxima refined)" if result.refined else ")"))
    lines = [f"{result.model}: forced response {where}",
             f"  solver: {result.solver}",
             _residual_line(result),
             f"  damping: {result.damping}"]
    if result.undamped:
        lines.append("  UNDAMPED: the model has no damping; the response is undamped")
    checks = {c.element: c for c in result.checks}
    rows = _ranked(result)[:top] if top else list(result.elements)
    table = [("element", "kind", "max torque", "at rpm", "stress", "static", "largest "
              "contributions", "check")]
    for e in rows:
        table.append((
            e.name, e.kind, f"{e.max_torque_amplitude / 1e3:.4g} kN*m",
            f"{e.speed_at_max_rpm:.1f}",
            "" if e.max_stress_amplitude is None else f"{e.max_stress_amplitude / 1e6:.3g} MPa",
            "" if e.static_torque is None else f"{e.static_torque / 1e3:.4g} kN*m",
            _contributions(e), _check_text(e, checks)))
    widths = [max(len(r[i]) for r in table) for i in range(len(table[0]))]
    right = {2, 3, 4, 5}
    for r in table:
        lines.append("  " + "  ".join(
            (cell.rjust(w) if i in right else cell.ljust(w))
            for i, (cell, w) in enumerate(zip(r, widths, strict=True))).rstrip())
    failed = [c for c in result.checks if not c.ok]
    lines.append(f"  checks: {len(result.checks) - len(failed)} passed, {len(failed)} failed"
                 + (": " + ", ".join(f"{c.element} ({c.criterion})" for c in failed)
                    if failed else ""))
    if any(e.max_torque_peak is not None for e in result.elements):
        lines.append("  torque peaks: waveform synthesis over one period of the fundamental "
                     "(JSON torque_peak)")
    return "\n".join(lines)


def _floats(values) -> list | None:
    if values is None:
        return None
    return [float(v) if np.isfinite(v) else None for v in np.asarray(values)]


def _opt(value) -> float | None:
    return None if value is None or not np.isfinite(value) else float(value)


def response_json(result: Response) -> dict[str, Any]:
    return {
        "model": result.model,
        "speeds_rpm": _floats(result.speeds_rpm),
        "solver": result.solver,
        "residual_max": _opt(result.residual_max),
        "damping": result.damping,
        "undamped": result.undamped,
        "refined": result.refined,
        "elements": [{
            "name": e.name, "kind": e.kind,
            "torque_amplitude": _floats(e.torque_amplitude),
            "max_torque_amplitude": _opt(e.max_torque_amplitude),
            "speed_at_max_rpm": _opt(e.speed_at_max_rpm),
            "torque_peak": _floats(e.torque_peak),
            "max_torque_peak": _opt(e.max_torque_peak),
            "static_torque": _opt(e.static_torque),
            "stress_amplitude": _floats(e.stress_amplitude),
            "max_stress_amplitude": _opt(e.max_stress_amplitude),
            "force_amplitude": _floats(e.force_amplitude),
            "max_force_amplitude": _opt(e.max_force_amplitude),
            "limit": _opt(e.limit),
            "contributions": [{"load": c.load, "harmonic": c.harmonic, "order": c.order,
                               "frequency_hz": c.frequency_hz,
                               "torque_amplitude": c.torque_amplitude,
                               "phase_deg": c.phase_deg} for c in e.contributions],
        } for e in result.elements],
        "checks": [{"element": c.element, "criterion": c.criterion, "value": c.value,
                    "limit": c.limit, "ok": c.ok, "speed_rpm": c.speed_rpm}
                   for c in result.checks],
        "crossings": [{"excitation": c.excitation, "mode": c.mode,
                       "frequency_hz": c.frequency_hz, "speed_rpm": c.speed_rpm}
                      for c in result.crossings],
    }


def _emit(args: argparse.Namespace, data: dict, table: Callable[[], str], figure: str,
          result: object, top: int | None) -> None:
    """--json, the table (unless the JSON goes to stdout), then --plot with the plot function
    ``figure`` of :mod:`torvib.plot` (imported only when a plot is asked for)."""
    if args.json:
        write_json(data, args.json)
    if args.json != "-":
        out(table(), args)
    if args.plot:
        from .. import plot

        save_figure(getattr(plot, figure)(result, top=top), args.plot)


def run_response(args: argparse.Namespace) -> int:
    from .. import load
    from ..errors import ModelError
    from ..forced import frf, response
    from ..model import _units as units

    if args.frf is not None or args.frequencies is not None:
        if args.frf is None or args.frequencies is None:
            raise ModelError("--frf NODE and --frequencies LOW:HIGH:N go together")
        if args.speeds is not None:
            raise ModelError("--speeds does not apply to --frf (give --frequencies)")
        frequencies = _range(args.frequencies, "--frequencies", units.FREQUENCY)
        h = frf(load(args.model), args.frf, frequencies)
        # the plot's default curves are the named ones (driver, disks; springs, meshes, shafts)
        _emit(args, frf_json(h), lambda: frf_table(h, top=args.top), "frf_plot", h, args.top)
        return 0
    speeds = None if args.speeds is None else _range(args.speeds, "--speeds", units.SPEED)
    result = response(load(args.model), speeds_rpm=speeds)
    _emit(args, response_json(result), lambda: response_table(result, top=args.top),
          "response_plot", result, args.top or 6)
    return 1 if args.strict and not result.passed else 0
