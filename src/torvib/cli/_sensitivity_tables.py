"""What ``torvib sensitivity`` prints and writes: the tables and the JSON of its results.

The sensitivity table and JSON, the comparison of analytic against numerical values, the
step study and the mode-shape sensitivities; :mod:`torvib.cli.sensitivity` runs the command.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

if TYPE_CHECKING:
    from ..model import Model, Parameter
    from ..sensitivities import ScaledSteps, Sensitivity, StepStudy


def list_table(chosen: Sequence[Parameter]) -> str:
    width = max([len(p.path) for p in chosen] + [9])
    lines = [f"{'parameter':<{width}}  {'value':>12}  unit (as the file writes it)"]
    lines += [f"{p.path:<{width}}  {p.shown():>12.6g}  {p.display_unit}" for p in chosen]
    return "\n".join(lines)


def _mode_heading(result, row: int) -> str:
    number = int(result.numbers[row])
    if result.rigid[row]:
        return f"mode {number}: rigid-body mode, 0 Hz: every derivative is 0 (f stays 0)"
    if result.unresolved[row]:
        return (f"mode {number}: lost in the solver's round-off (see the warning): no "
                f"sensitivity")
    text = f"mode {number}: {result.frequencies_hz[row]:.3f} Hz"
    cluster = result.cluster_of(number)
    if cluster is not None:
        others = ", ".join(str(n) for n in cluster.numbers if n != number)
        text += (f"   [clustered with mode {others}: derivatives of the repeated eigenvalue "
                 f"over its eigenspace, k-th lowest as p increases]")
    return text


def sensitivity_table(result: Sensitivity, top: int) -> str:
    model = result.modes.system.model
    method = {"analytic": "analytic (eq. 23-25)", "forward": "forward differences (eq. 18)",
              "central": "central differences", "complex-step": "complex step"}[result.method]
    if result.step is not None:
        method += f", relative step {result.step:g}"
    lines = [f"{model.name}: relative sensitivities S = (p/f) df/dp, {method}"]
    if result.clusters:
        lines.append(f"clusters (relative gap <= {result.cluster_tol:g}): "
                     + ", ".join("-".join(str(n) for n in c.numbers) for c in result.clusters))
    width = max([len(n) for n in result.names] + [9])
    for row, number in enumerate(result.numbers):
        lines.append("")
        lines.append(_mode_heading(result, row))
        if result.rigid[row] or result.unresolved[row]:
            continue
        lines.append(f"  {'parameter':<{width}}  {'value':>10}  {'unit':<9}  "
                     f"{'df/dp [Hz/unit]':>15}  {'relative':>9}")
        for j in result.ranked(int(number), top=top):
            p = result.parameters[j]
            # df/dp per the unit shown: df/dp [Hz/SI] / (display units per SI unit)
            per_unit = result.derivatives[row, j] / p.shown(1.0)
            lines.append(f"  {p.path:<{width}}  {p.shown():>10.4g}  {p.display_unit:<9}  "
                         f"{per_unit:>+15.4e}  {result.relative[row, j]:>+9.4f}")
        if top < len(result.parameters):
            lines.append(f"  ({top} of {len(result.parameters)} parameters; --top N for more)")
    note = fixed_gears_note(model, result.names)
    if note:
        lines += ["", note]
    return "\n".join(lines)


_GEOMETRY = ("normal_module", "face_width", "helix_angle", "radius")


def fixed_gears_note(model: Model, names: Iterable[str]) -> str:
    """A footnote where gear inertias are fixed disks but the mesh geometry is a parameter."""
    fixed = [f"{n}.{role}" for n, mesh in model.gear_meshes.items()
             for role in ("pinion", "wheel")
             if not getattr(mesh, role).ground and getattr(mesh, role).rim is None]
    moved = any(name.startswith("gear_meshes.") and name.rpartition(".")[2] in _GEOMETRY
                for name in names)
    if not fixed or not moved:
        return ""
    return ("note: the gears' inertias are fixed disks, so the sensitivities to normal_module, "
            "face_width, helix_angle and radius move the pitch radii and the mesh stiffness "
            "only, not the inertias (give a gear 'inertia: auto' to derive its inertia from "
            "its geometry)")


def sensitivity_json(result: Sensitivity, top: int | None) -> dict[str, Any]:
    entries = []
    for row, number in enumerate(result.numbers):
        for j in result.ranked(int(number), top=top):
            p = result.parameters[j]
            entries.append({"mode": int(number), "frequency_hz": float(result.frequencies_hz[row]),
                            "parameter": p.path, "value": p.value, "unit": p.unit,
                            "display": p.text(),
                            "derivative": float(result.derivatives[row, j]),
                            "relative": float(result.relative[row, j]),
                            "clustered": bool(result.clustered[row])})
    return {
        "model": result.modes.system.model.name,
        "method": result.method,
        "step": result.step,
        "cluster_tolerance": result.cluster_tol,
        "clusters": [list(c.numbers) for c in result.clusters],
        "modes": [{"mode": int(n), "frequency_hz": float(result.frequencies_hz[i]),
                   "rigid": bool(result.rigid[i]),
                   "unresolved": bool(result.unresolved[i]),
                   "cluster": list(c.numbers) if (c := result.cluster_of(int(n))) else None}
                  for i, n in enumerate(result.numbers)],
        "parameters": [{"parameter": p.path, "value": p.value, "unit": p.unit,
                        "display": p.text()} for p in result.parameters],
        "sensitivities": entries,
    }


def compare(analytic: Sensitivity, others: dict[str, Sensitivity | ScaledSteps],
            top: int) -> tuple[str, list[dict[str, Any]]]:
    """Table and JSON rows of analytic against numerical relative sensitivities."""
    from ..sensitivities._compare import SENSITIVITY_FLOOR, relative_difference

    diffs = {m: relative_difference(r.relative, analytic.relative) for m, r in others.items()}
    noisy = {m: getattr(r, "below_round_off", np.zeros(analytic.relative.shape, dtype=bool))
             for m, r in others.items()}
    width = max([len(n) for n in analytic.names] + [9])
    head = f"  {'parameter':<{width}}  {'analytic':>10}" + "".join(
        f"  {m:>12}  {'rel. diff':>9}" for m in others)
    lines, rows = [], []
    for row, number in enumerate(analytic.numbers):
        if analytic.rigid[row] or analytic.unresolved[row]:
            continue
        lines += ["", _mode_heading(analytic, row), head]
        for j in analytic.ranked(int(number), top=top):
            text = f"  {analytic.names[j]:<{width}}  {analytic.relative[row, j]:>+10.5f}"
            entry = {"mode": int(number), "parameter": analytic.names[j],
                     "clustered": bool(analytic.clustered[row]),
                     "analytic": float(analytic.relative[row, j])}
            for m, r in others.items():
                text += f"  {r.relative[row, j]:>+12.5f}  {diffs[m][row, j]:>9.1e}"
                entry[m] = float(r.relative[row, j])
                entry[f"{m} difference"] = float(diffs[m][row, j])
            lines.append(text)
            rows.append(entry)
    simple = ~analytic.clustered & ~analytic.rigid & ~analytic.unresolved
    large = simple[:, None] & (np.abs(analytic.relative) >= 0.01)
    lines.append("")
    lines.append(f"largest relative difference |S - S_analytic| / max(|S_analytic|, "
                 f"{SENSITIVITY_FLOOR:g}) over all {len(analytic.names)} parameters:")
    for m, d in diffs.items():
        d = np.where(noisy[m], 0.0, d)
        text = (f"  {m}: {d[simple].max() if simple.any() else 0.0:.2e} over modes with "
                f"simple eigenvalues ({d[large].max() if large.any() else 0.0:.2e} where "
                f"|S| >= 0.01)")
        if noisy[m][simple].any():
            text += (f"; {int(noisy[m][simple].sum())} values below the method's round-off "
                     f"(e / step > |S| / 10) left out")
        if analytic.clustered.any():
            text += f"; {d[analytic.clustered].max():.2e} over clustered modes"
            if m != "complex-step":
                text += " (differences agree there only for steps large against the gap)"
        lines.append(text)
    return "\n".join(lines), rows


def study_table(study: StepStudy) -> str:
    p = study.parameter
    lines = [f"step study: mode {study.number} ({study.frequency_hz:.3f} Hz), {p.path} = "
             f"{p.value:g} {p.unit}; analytic S = {study.analytic:+.10f}"
             + (" (clustered mode)" if study.clustered else ""),
             f"  {'step':>7}  {'forward error':>13}  {'central error':>13}  "
             f"{'complex-step error':>18}"]
    for i, step in enumerate(study.steps):
        lines.append(f"  {step:>7.0e}  {study.error('forward')[i]:>13.2e}  "
                     f"{study.error('central')[i]:>13.2e}  "
                     f"{study.error('complex-step')[i]:>18.2e}")
    return "\n".join(lines)


def study_json(study: StepStudy) -> dict[str, Any]:
    return {"mode": study.number, "parameter": study.parameter.path,
            "analytic": study.analytic, "steps": study.steps.tolist(),
            **{m: getattr(study, m.replace("-", "_")).tolist()
               for m in ("forward", "central", "complex-step")},
            **{f"{m} error": study.error(m).tolist()
               for m in ("forward", "central", "complex-step")}}


def shapes_report(result: Sensitivity, top: int,
                  cluster_tol: float) -> tuple[str, list[dict[str, Any]]]:
    """Nelson's mode-shape sensitivities of the simple flexible modes of ``result``."""
    from ..sensitivities._nelson import shape_sensitivity

    lines, rows = ["", "mode-shape sensitivities (Nelson): mass norm of p dv/dp, the change "
                   "of the mass-normalised shape per relative change of p"], []
    labels = result.modes.system.dof_labels
    for row, number in enumerate(result.numbers):
        if result.rigid[row] or result.clustered[row]:
            continue
        shape = shape_sensitivity(result.modes, int(number), parameters=result.names,
                                  cluster_tol=cluster_tol)
        lines.append(f"mode {int(number)}: {shape.frequency_hz:.3f} Hz")
        for j in np.argsort(-shape.change, kind="stable")[:top]:
            peak = int(np.argmax(np.abs(shape.scaled[:, j])))
            lines.append(f"  {shape.names[j]:<48}  {shape.change[j]:>9.4f}  largest at "
                         f"{labels[peak]}")
            rows.append({"mode": int(number), "parameter": shape.names[j],
                         "change": float(shape.change[j]),
                         "derivative": shape.derivatives[:, j].tolist()})
    return "\n".join(lines), rows
