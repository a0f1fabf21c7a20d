"""``torvib sensitivity``: which design parameters move which eigenfrequency."""

from __future__ import annotations

import argparse
import math
from typing import TYPE_CHECKING, Any

from ._sensitivity_tables import (
    compare,
    list_table,
    sensitivity_json,
    sensitivity_table,
    shapes_report,
    study_json,
    study_table,
)
from .common import mode_list, note, out, positive_int, save_pages, write_json

if TYPE_CHECKING:
    from ..analysis import Modes
    from ..model import Parameter
    from ..sensitivities import Sensitivity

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

    model = load(args.model)
    chosen = choose_parameters(model, args.parameters)
    if args.list:
        return _list(chosen, args)
    modes = _modes(args, assemble(model))
    options = {"parameters": [p.path for p in chosen], "numbers": args.modes,
               "cluster_tol": args.cluster_tol}
    result = sensitivity(modes, method=args.method, step=args.step, **options)
    top = args.top or TABLE_TOP
    text = [sensitivity_table(result, top)]
    data = sensitivity_json(result, args.top)
    if args.compare:
        text = _compared(args, modes, result, options, data)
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


def _list(chosen: tuple[Parameter, ...], args: argparse.Namespace) -> int:
    """``--list``: the design parameters with their values and units."""
    if args.json:
        write_json({"parameters": [{"parameter": p.path, "value": p.value, "unit": p.unit,
                                    "display": p.text()} for p in chosen]}, args.json)
    if args.json != "-":
        out(list_table(chosen), args)
    return 0


def _compared(args: argparse.Namespace, modes: Modes, result: Sensitivity,
              options: dict[str, Any], data: dict[str, Any]) -> list[str]:
    """``--compare``: analytic against central and complex-step values (or ``--method``);
    without ``--step`` the differences take steps scaled per parameter
    (:func:`torvib.scaled_steps`). Adds the comparison to ``data``; returns the text."""
    from ..sensitivities._analytic import sensitivity
    from ..sensitivities._steps import scaled_steps

    analytic = result if result.method == "analytic" else sensitivity(modes, **options)
    methods = ["central", "complex-step"] if result.method == "analytic" else [args.method]
    others: dict[str, Any] = {}
    steps = {}
    for m in methods:
        if args.step is None and m != "complex-step":
            others[m] = scaled_steps(analytic, method=m)
            steps[m] = others[m].steps
        else:
            others[m] = result if m == result.method else sensitivity(
                modes, method=m, step=args.step, **options)
    table, data["compare"] = compare(analytic, others, args.top or TABLE_TOP)
    text = [f"{modes.system.model.name}: analytic against numerical relative "
            f"sensitivities\n" + table]
    for m, chosen_steps in steps.items():
        text.append(f"{m} steps: the default {chosen_steps.min():.0e}, larger (up to "
                    f"{chosen_steps.max():.0e}) for the values of "
                    f"{int((chosen_steps > chosen_steps.min()).sum())} parameters that "
                    f"drown in the eigenproblem's round-off at the default step")
        data[f"{m} steps"] = dict(zip(analytic.names, chosen_steps.tolist(), strict=True))
    return text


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
