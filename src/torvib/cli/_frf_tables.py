"""What ``torvib response --frf`` prints and writes: the table and the JSON of a frequency
response; :mod:`torvib.cli.response` runs the command."""

from __future__ import annotations

from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from ..forced import FrequencyResponse


def _floats(values) -> list:
    return [float(v) if np.isfinite(v) else None for v in np.asarray(values)]


def _opt(value) -> float | None:
    return None if value is None or not np.isfinite(value) else float(value)


def frf_json(result: FrequencyResponse) -> dict[str, Any]:
    peaks = {p.name: p for p in result.element_peaks}
    return {
        "input": result.input,
        "frequencies_hz": _floats(result.frequencies_hz),
        "solver": result.solver,
        "residual_max": _opt(result.residual_max),
        "undamped": result.undamped,
        "refined": result.refined,
        "natural_frequencies": [{"mode": n, "frequency_hz": float(f)} for n, f in
                                zip(result.natural_modes, result.natural_frequencies_hz,
                                    strict=True)],
        "named_nodes": [{"name": p.name, "label": result.named_nodes[p.name],
                         "peak_receptance": _opt(p.value),
                         "frequency_at_peak_hz": _opt(p.frequency_hz)}
                        for p in result.node_peaks],
        "nodes": [{"label": label, "receptance": _floats(np.abs(result.receptance[i])),
                   "phase_deg": _floats(np.degrees(np.angle(result.receptance[i])))}
                  for i, label in enumerate(result.labels)],
        "elements": [{"name": name, "kind": kind,
                      "torque_per_unit_torque": _floats(result.torque_per_unit_torque[i]),
                      "peak_torque_per_unit_torque": _opt(peaks[name].value),
                      "frequency_at_peak_hz": _opt(peaks[name].frequency_hz)}
                     for i, (name, kind) in enumerate(zip(result.element_names,
                                                          result.element_kinds, strict=True))],
    }


def _natural_line(result: FrequencyResponse) -> str | None:
    """The natural frequencies a sweep got added, in one line (None: not a sweep)."""
    if not result.refined:
        return None
    if result.undamped:
        return ("  UNDAMPED: the model has no damping; no natural frequency that the load "
                "excites lies in the range")
    if not len(result.natural_modes):
        return "  natural frequencies in the range: none"
    shown = ", ".join(f"{f:.4g} Hz ({n})" for n, f in zip(
        result.natural_modes[:8], result.natural_frequencies_hz[:8], strict=False))
    more = len(result.natural_modes) - 8
    return ("  natural frequencies added (mode): " + shown
            + (f" and {more} more" if more > 0 else ""))


def frf_table(result: FrequencyResponse, *, top: int | None = None) -> str:
    f = result.frequencies_hz
    grid = len(f) - len(np.unique(result.natural_frequencies_hz))
    count = (f"{grid} frequencies and {len(f) - grid} natural" if len(f) > grid else
             f"{len(f)} frequencies")
    lines = [f"frequency response to a unit torque at {result.input}, {f[0]:g}..{f[-1]:g} Hz "
             f"({count})", f"  solver: {result.solver}",
             f"  residual: {result.residual_max:.1e} (largest ||Z x - F|| / ||F||)"]
    natural = _natural_line(result)
    if natural is not None:
        lines.append(natural)
    lines.append("  peaks: " + ("refined between the frequencies" if result.refined else
                                "the largest at the frequencies given"))
    names = [p.name if result.named_nodes[p.name] == p.name else
             f"{p.name} ({result.named_nodes[p.name]})" for p in result.node_peaks]
    width = max([len(n) for n in names] + [26])
    lines.append(f"  {'node':<{width}}  {'peak |x/T_in| [rad/(N*m)]':>25}  at Hz")
    for name, p in zip(names, result.node_peaks, strict=True):
        lines.append(f"  {name:<{width}}  {p.value:>25.4g}  {p.frequency_hz:.4g}")
    lines.append("  element                      peak |T/T_in|  at Hz")
    order = sorted(result.element_peaks, key=lambda p: -p.value)
    for p in order[:top] if top else order:
        lines.append(f"  {p.name:<28} {p.value:>13.4g}  {p.frequency_hz:.4g}")
    return "\n".join(lines)
