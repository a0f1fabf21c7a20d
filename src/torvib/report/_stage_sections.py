"""The report's sections of the later stages: the sensitivities of the violating modes,
the tuning, the forced response and the transients.

Each builder takes the shared :class:`~._context.Context` and returns its
:class:`~._context.Section`, or None where the model does not ask for the stage (no
violation, no ``tuning``, ``loads`` or ``transient`` section).
"""

from __future__ import annotations

from typing import Any

from ..plot._excitations import margin_text
from . import _tables as tables
from ._context import Context, Section


def sensitivities_section(ctx: Context) -> Section | None:
    from ..plot.sensitivity import sensitivity_pages
    from ..sensitivities._analytic import sensitivity

    if ctx.resonance is None or not ctx.resonance.violations:
        return None
    numbers = [c.mode for c in ctx.resonance.violations]
    result = sensitivity(ctx.modes, numbers=numbers)
    modes = []
    for n in numbers:
        row = result.row(n)
        order = result.ranked(n, top=ctx.top)
        modes.append({"mode": n, "frequency": f"{result.frequencies_hz[row]:.3f}",
                      "rows": [{"name": result.names[j],
                                "value": tables.cell(float(result.relative[row, j]),
                                                     f"{result.relative[row, j]:+.4f}")}
                               for j in order]})
    figures = [ctx.figure(fig, f"Relative sensitivities of the violating modes, page {k + 1}.")
               for k, fig in enumerate(sensitivity_pages(result, numbers=numbers,
                                                         top=ctx.top))]
    return Section("sensitivities", "Sensitivities of the violating modes",
                   "sensitivities.html.j2", {"modes": modes, "figures": figures,
                                             "count": len(result.parameters)})


def _tuning_pairs(result) -> list[dict]:
    """Each original mode beside its tuned counterpart (paired by shape), both margins."""
    pairs = []
    for c in result.before.checks:
        a = result.after_of(c.mode)
        pairs.append({"mode": c.mode, "before": f"{c.frequency_hz:.3f}",
                      "before_margin": margin_text(c.margin),
                      "after": "-" if a is None else f"{a.frequency_hz:.3f}",
                      "after_margin": "above the cut-off" if a is None else
                      margin_text(a.margin),
                      "ok": a is None or a.ok, "target": c.mode in result.targets})
    return pairs


def tuning_section(ctx: Context) -> Section | None:
    from ..plot.resonance import tuning_chart
    from ..tuning._tune import tune

    if not ctx.model.tuning.vary or ctx.resonance is None:
        return None
    result = tune(ctx.model)
    changes = [{"path": c.path, "unit": c.unit, "initial": tables.cell(c.initial),
                "tuned": tables.cell(c.tuned, f"{c.tuned:.6g}"),
                "relative": f"{100 * c.relative:+.1f} %", "bound": c.at_bound or ""}
               for c in result.changes]
    pairs = _tuning_pairs(result)
    fig = ctx.figure(tuning_chart(result), "Tuning: each mode before (star) and after "
                     "(circle, paired by shape).")
    return Section("tuning", "Tuning", "tuning.html.j2",
                   {"feasible": result.feasible, "changes": changes, "pairs": pairs,
                    "targets": list(result.targets), "figure": fig,
                    "uncleared": [{"mode": u.mode, "reason": u.reason}
                                  for u in result.uncleared],
                    "new_violations": list(result.new_violations)})


def _forced_row(e: Any) -> dict:
    """An element's largest vibratory torque, its speed, stress and limit."""
    stress = e.max_stress_amplitude
    return {
        "name": e.name, "kind": e.kind,
        "torque": tables.cell(e.max_torque_amplitude, f"{e.max_torque_amplitude:.4g}"),
        "speed": tables.cell(e.speed_at_max_rpm, f"{e.speed_at_max_rpm:.0f}"),
        "peak": tables.cell(e.max_torque_peak),
        "static": tables.cell(e.static_torque),
        "stress": tables.cell(None if stress is None else stress / 1e6,
                              None if stress is None else f"{stress / 1e6:.3g}"),
        "limit": tables.cell(e.limit, None if e.limit is None else
                             f"{e.limit / 1e6:.3g} MPa" if e.kind == "shaft section"
                             else f"{e.limit:.4g} N m"),
        "utilisation": tables.cell(e.utilisation, None if e.utilisation is None
                                   else f"{100 * e.utilisation:.0f} %")}


def forced_section(ctx: Context) -> Section | None:
    """Forced response and its checks, where the model has ``loads`` (:func:`torvib.response`):
    the largest vibratory torque, stress and mesh force of every element with its limit."""
    if not getattr(ctx.model, "loads", None):
        return None
    try:
        from ..forced import response
    except ImportError:  # a torvib without the forced-response stage
        ctx.notes.append("the model has 'loads', but this torvib has no forced-response "
                         "stage: the forced-response section is left out")
        return None
    result = response(ctx.model)
    order = sorted(result.elements, key=lambda e: -(e.utilisation or 0.0))
    rows = [_forced_row(e) for e in order]
    checks = [{"element": c.element, "criterion": c.criterion,
               "value": tables.cell(c.value), "limit": tables.cell(c.limit), "ok": c.ok,
               "speed": f"{c.speed_rpm:.0f}"} for c in result.checks]
    from ..plot.forced import response_plot

    figures = [ctx.figure(response_plot(result), "Forced response: the elements closest to "
                          "their limits over the driver's speed, and the contributions to the "
                          "worst one.")]
    return Section("forced", "Forced response and checks", "forced.html.j2",
                   {"rows": rows, "checks": checks, "passed": result.passed,
                    "damping": result.damping, "undamped": result.undamped,
                    "solver": result.solver, "figures": figures,
                    "speeds": (float(result.speeds_rpm[0]), float(result.speeds_rpm[-1]))})


def _transient_row(e: Any) -> dict:
    """An element's peak torques with their time and speed, reversals, stress, fatigue."""
    return {
        "name": e.name, "kind": e.kind,
        "max": tables.cell(e.max_torque, f"{e.max_torque / 1e3:.4g}"),
        "t_max": tables.cell(e.time_of_max_s, f"{e.time_of_max_s:.3f}"),
        "n_max": tables.cell(e.speed_at_max_rpm, f"{e.speed_at_max_rpm:.0f}"),
        "min": tables.cell(e.min_torque, f"{e.min_torque / 1e3:.4g}"),
        "reversals": tables.cell(float(e.reversals), f"{e.reversals}"),
        "stress": tables.cell(None if e.max_stress is None else e.max_stress / 1e6,
                              None if e.max_stress is None else f"{e.max_stress / 1e6:.3g}"),
        "damage": tables.cell(e.damage_per_event, None if e.damage_per_event is None
                              else f"{e.damage_per_event:.2g}"),
        "events": tables.cell(e.allowable_events, None if e.allowable_events is None
                              else f"{e.allowable_events:.2g}"),
    }


def _transient_run(ctx: Context, case: str | None) -> dict:
    """One run (the section's own, or one of its cases): its table, checks and figure."""
    from ..plot.transient import transient_history
    from ..transients import transient

    result = transient(ctx.model, case=case)
    title = "the section's run" if case is None else f"case '{case}'"
    order = sorted(result.elements, key=lambda e: -max(abs(e.max_torque), abs(e.min_torque)))
    checks = [{"element": c.element, "criterion": c.criterion,
               "value": tables.cell(c.value), "limit": tables.cell(c.limit), "ok": c.ok}
              for c in result.checks]
    figure = ctx.figure(transient_history(result),
                        f"Transient, {title}: the driver's speed, and the torques of the "
                        f"most loaded elements against time and against speed.")
    return {"title": title, "case": case or "", "rows": [_transient_row(e) for e in order],
            "checks": checks, "passed": all(c.ok for c in result.checks),
            "final_time": f"{result.final_time_s:.3f}", "stopped_by": result.stopped_by,
            "method": result.method, "damping": result.damping, "figures": [figure]}


def transient_section(ctx: Context) -> Section | None:
    """Transients, where the model has a ``transient`` section (:func:`torvib.transient`): for
    the section itself and each of its ``cases``, the peak torque of every element with its
    time and driver speed, reversals, fatigue and the limit checks, and the run's figure."""
    spec = getattr(ctx.model, "transient", None)
    if spec is None:
        return None
    runs = [_transient_run(ctx, case) for case in (None, *spec.cases)]
    return Section("transient", "Transients", "transient.html.j2", {"runs": runs})
