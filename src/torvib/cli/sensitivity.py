"""``torvib sensitivity``: which design parameters move which eigenfrequency."""

from __future__ import annotations

import argparse
import math
from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from .common import mode_list, note, out, positive_int, save_pages, write_json

if TYPE_CHECKING:
    from ..model import Model, Parameter
    from ..sensitivities import Sensitivity, StepStudy

TABLE_TOP = 10
"""Parameters per mode in the table and the plot unless ``--top`` says otherwise."""


def _name_list(text: str) -> list[str]:
    names = [name.strip() for name in text.split(",") if name.strip()]
    if not names:
        raise argparse.ArgumentTypeError(f"expected parameter names such as "
                                         f"'stage_1.face_width', got {text!r}")
    return names


def _number(text: str, *, allow_zero: bool, below: float | None = None) -> float:
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
    if not (value >= 0 if allow_zero else value > 0):
        kind = "non-negative" if allow_zero else "positive"
        raise argparse.ArgumentTypeError(f"expected a {kind} number, got {text!r}")
    if below is not None and not value < below:
        raise argparse.ArgumentTypeError(f"expected a number below {below:g}, got {text!r}")
    return value


def add_parsers(subparsers: Any) -> None:
    from ..sensitivities._options import CLUSTER_TOL, METHODS

    p = subparsers.add_parser(
        "sensitivity", help="sensitivities of the eigenfrequencies to the design parameters",
        description="Relative sensitivities S = (p/f) df/dp of the eigenfrequencies to every "
        "design parameter (paper eq. 23-25), analytic or numerical, sorted by size per mode.")
    p.add_argument("model", metavar="MODEL", help="model file (.yaml, .toml or .json)")
    p.add_argument("--list", action="store_true",
                   help="list the design parameters with their values and units, and stop")
    p.add_argument("--modes", type=mode_list, metavar="LIST",
                   help="1-based mode numbers, e.g. 3,10 or 2-5 (default: all)")
    p.add_argument("--parameters", type=_name_list, metavar="P,...",
                   help="parameter paths, full or short (stage_1.face_width); default: all")
    p.add_argument("--method", choices=METHODS, default="analytic",
                   help="analytic (eq. 23-25, default), forward (eq. 18) or central "
                   "differences, or complex-step")
    p.add_argument("--step", type=lambda t: _number(t, allow_zero=False, below=1.0),
                   metavar="REL",
                   help="relative step of a numerical method (default 1e-6 forward, 1e-4 "
                   "central, 1e-20 complex-step)")
    p.add_argument("--top", type=positive_int, metavar="N",
                   help=f"largest N parameters per mode (default {TABLE_TOP} in the table "
                   "and plot, all in the JSON)")
    p.add_argument("--cluster-tol", type=lambda t: _number(t, allow_zero=True),
                   default=CLUSTER_TOL, metavar="REL",
                   help=f"relative frequency gap below which modes form a cluster (default "
                   f"{CLUSTER_TOL:g}; 0: off)")
    p.add_argument("--compare", action="store_true",
                   help="analytic against numerical values (central and complex-step, or "
                   "--method) with relative differences")
    p.add_argument("--step-study", action="store_true",
                   help="errors of the numerical methods over steps 1e-1..1e-12 for the first "
                   "chosen mode and parameter (default: its largest sensitivity)")
    p.add_argument("--shapes", action="store_true",
                   help="mode-shape sensitivities (Nelson's method) of the chosen modes")
    p.add_argument("--json", metavar="FILE", help="write the results as JSON ('-': stdout)")
    p.add_argument("--shared-scale", action="store_true",
                   help="one sensitivity axis for every mode of the plot")
    p.add_argument("--plot", metavar="FILE.png",
                   help="bar chart of the relative sensitivities, one panel a mode, every "
                   "chosen mode (several pages: FILE.png, FILE-2.png, ...)")
    p.set_defaults(run=run_sensitivity)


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


def compare(analytic: Sensitivity, others: dict[str, Sensitivity],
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


def _modes(args, system):
    from ..analysis._modal import DENSE_LIMIT, modal

    n_modes = None
    if args.modes and system.n_dof > DENSE_LIMIT:
        # a few modes above the highest asked for, to see its close neighbours
        n_modes = max(max(args.modes) + 3, 20)
    return modal(system, n_modes=n_modes)


def run_sensitivity(args: argparse.Namespace) -> int:
    from .. import assemble, load
    from ..sensitivities._analytic import sensitivity
    from ..sensitivities._selection import choose_parameters
    from ..sensitivities._steps import scaled_steps

    model = load(args.model)
    chosen = choose_parameters(model, args.parameters)
    if args.list:
        if args.json:
            write_json({"parameters": [{"parameter": p.path, "value": p.value, "unit": p.unit,
                                        "display": p.text()} for p in chosen]}, args.json)
        if args.json != "-":
            out(list_table(chosen), args)
        return 0
    modes = _modes(args, assemble(model))
    options = {"parameters": [p.path for p in chosen], "numbers": args.modes,
               "cluster_tol": args.cluster_tol}
    result = sensitivity(modes, method=args.method, step=args.step, **options)
    top = args.top or TABLE_TOP
    text = [sensitivity_table(result, top)]
    data = sensitivity_json(result, args.top)
    if args.compare:
        analytic = result if result.method == "analytic" else sensitivity(modes, **options)
        methods = ["central", "complex-step"] if result.method == "analytic" else [args.method]
        others, steps = {}, {}
        for m in methods:
            if args.step is None and m != "complex-step":
                others[m] = scaled_steps(analytic, method=m)
                steps[m] = others[m].steps
            else:
                others[m] = result if m == result.method else sensitivity(
                    modes, method=m, step=args.step, **options)
        table, data["compare"] = compare(analytic, others, top)
        text = [f"{modes.system.model.name}: analytic against numerical relative "
                f"sensitivities\n" + table]
        for m, chosen_steps in steps.items():
            text.append(f"{m} steps: the default {chosen_steps.min():.0e}, larger (up to "
                        f"{chosen_steps.max():.0e}) for the values of "
                        f"{int(np.sum(chosen_steps > chosen_steps.min()))} parameters that "
                        f"drown in the eigenproblem's round-off at the default step")
            data[f"{m} steps"] = dict(zip(analytic.names, chosen_steps.tolist(), strict=True))
    if args.step_study:
        study = _study(result, args)
        text.append("\n" + study_table(study))
        data["step_study"] = study_json(study)
    if args.shapes:
        table, data["shape_sensitivities"] = shapes_report(result, top, args.cluster_tol)
        text.append(table)
    if args.json:
        write_json(data, args.json)
    if args.json != "-":
        out("\n".join(text), args)
    if args.plot:
        from ..plot import sensitivity_pages

        names = save_pages(sensitivity_pages(result, top=top, shared_scale=args.shared_scale),
                           args.plot)
        note(f"sensitivity chart: {len(names)} page(s): {', '.join(names)}")
    return 0


def _study(result, args):
    """The step study for the first chosen flexible mode and its first (or largest) parameter."""
    from ..errors import ArgumentError
    from ..sensitivities._compare import step_study

    flexible = [int(n) for i, n in enumerate(result.numbers) if not result.rigid[i]]
    if not flexible:
        raise ArgumentError("--step-study needs a flexible mode (the chosen ones are rigid)")
    number = flexible[0]
    j = 0 if args.parameters else int(result.ranked(number, top=1)[0])
    return step_study(result.modes, number=number, parameter=result.names[j],
                      cluster_tol=args.cluster_tol)
