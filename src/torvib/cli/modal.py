"""``torvib modal`` and ``torvib check``."""

from __future__ import annotations

import argparse
import sys
from typing import TYPE_CHECKING, Any

import numpy as np

from .common import mode_list, note, out, percent, positive_int, save_pages, write_json

if TYPE_CHECKING:
    from ..analysis import Modes
    from ..analysis._convergence import Convergence
    from ..fe import Kinematics, System


LIST_ALL_UP_TO = 500
"""Largest model [DOF] of which ``torvib modal`` gives every mode unless ``--modes`` says
otherwise. A larger model gets its lowest :data:`torvib.analysis._modal.SPARSE_DEFAULT_MODES`
(shift-invert Lanczos, a fraction of the dense solution's time: at 1,000 DOF every mode costs
about 0.45 s of LAPACK alone and fills a table nobody reads), and a note says so."""


def add_parsers(subparsers: Any) -> None:
    p = subparsers.add_parser("modal", help="eigenfrequencies, mode shapes, modal energies",
                              description="Modal analysis of a drivetrain model.")
    p.add_argument("model", metavar="MODEL", help="model file (.yaml, .toml or .json)")
    p.add_argument("--modes", type=positive_int, metavar="N",
                   help=f"number of lowest modes (default: every mode of a model up to "
                   f"{LIST_ALL_UP_TO} DOF, the 20 lowest of a larger one)")
    p.add_argument("--json", metavar="FILE", help="write the results as JSON ('-': stdout)")
    p.add_argument("--plot", metavar="FILE.png",
                   help="draw the mode shapes along the power path (several pages: FILE.png, "
                   "FILE-2.png, ...)")
    p.add_argument("--plot-modes", type=mode_list, metavar="LIST",
                   help="modes to draw, e.g. 2-7,13 (default: every flexible mode computed)")
    p.add_argument("--per-page", type=positive_int, default=6, metavar="N",
                   help="mode panels per page of the plot (default 6)")
    p.add_argument("--raw-angles", action="store_true",
                   help="draw raw angles, not referred to the driver's speed")
    p.add_argument("--convergence", action="store_true",
                   help="estimate each mode's discretisation error (re-solve with every shaft "
                   "element halved, Richardson extrapolation)")
    p.set_defaults(run=run_modal)

    c = subparsers.add_parser("check", help="validate a model file and summarise it",
                              description="Check a model file and print its summary: nodes, "
                              "speeds, mesh frequencies, the discretisation error of the "
                              "checked modes, and every warning.")
    c.add_argument("model", metavar="MODEL", help="model file (.yaml, .toml or .json)")
    c.add_argument("--json", metavar="FILE", help="write the summary as JSON ('-': stdout)")
    c.set_defaults(run=run_check)


def _shares(row, names, count=3) -> str:
    from ..analysis._modal import ranked_by_share

    order = ranked_by_share(row, names)[:count]
    return ", ".join(f"{names[i]} {percent(row[i])}" for i in order if row[i] >= 0.005)


def _damped_columns(damped: Any, i: int) -> str:
    if damped is None:
        return ""
    zeta, f_d = damped.damping_ratio[i], damped.damped_frequency_hz[i]
    if not np.isfinite(zeta):
        return f"  {'-':>8}  {'-':>10}"
    return f"  {100 * zeta:>8.3f}  {f_d:>10.3f}"


def modal_table(modes: Modes, damped: Any = None) -> str:
    """The modal table; with ``damped`` (:class:`torvib.DampedModes`) also each mode's
    damping ratio and damped natural frequency."""
    system = modes.system
    names = system.element_names
    rows = []
    for i, f in enumerate(modes.frequencies_hz):
        strain = ("rigid-body mode" if modes.rigid[i] else
                  "lost in round-off (see the warning)" if modes.unresolved[i]
                  else _shares(modes.strain_energy[i], names))
        rows.append((i + 1, f, strain, _shares(modes.kinetic_energy[i], names)))
    title = "strain energy (largest shares)"
    width = max([len(title)] + [len(r[2]) for r in rows])
    extra = "" if damped is None else f"  {'zeta [%]':>8}  {'f_d [Hz]':>10}"
    lines = [f"{system.model.name}: {system.n_dof} DOF, {len(system.elements)} elements, "
             f"{modes.solver} solver"
             + ("" if damped is None else f"; damped modes: {damped.method}"),
             f"{'mode':>4}  {'f [Hz]':>10}{extra}  {title:<{width}}  kinetic energy (largest "
             f"shares)"]
    lines += [f"{n:>4}  {f:>10.3f}{_damped_columns(damped, n - 1)}  {strain:<{width}}  "
              f"{kinetic}" for n, f, strain, kinetic in rows]
    return "\n".join(lines)


def modal_json(modes: Modes, damped: Any = None) -> dict[str, Any]:
    """The modal JSON; with ``damped`` also ``modes[].damping_ratio`` and
    ``modes[].damped_frequency_hz`` (null for rigid-body and overdamped modes)."""
    return add_damped(_modal_json(modes), damped)


def add_damped(data: dict[str, Any], damped: Any) -> dict[str, Any]:
    """``damped_modes`` and each mode's ``damping_ratio``, ``damped_frequency_hz`` added to
    the modal JSON (nothing where ``damped`` is None)."""
    if damped is not None:
        data["damped_modes"] = damped.method
        for i, mode in enumerate(data["modes"]):
            mode["damping_ratio"] = _finite(damped.damping_ratio[i])
            mode["damped_frequency_hz"] = _finite(damped.damped_frequency_hz[i])
    return data


def _modal_json(modes: Modes) -> dict[str, Any]:
    system = modes.system
    names = system.element_names
    return {
        "model": system.model.name,
        "solver": modes.solver,
        "conditioning": None if modes.conditioning is None else {
            "eigenvalue_ratio": modes.conditioning.ratio,
            "estimated_error": modes.conditioning.error,
            "round_off_hz": modes.conditioning.floor_hz},
        "dof_labels": list(system.dof_labels),
        "elements": [{"name": e.name, "kind": e.kind} for e in system.elements],
        "frequencies_hz": [float(f) for f in modes.frequencies_hz],
        "modes": [
            {
                "number": i + 1,
                "frequency_hz": float(modes.frequencies_hz[i]),
                "rigid": bool(modes.rigid[i]),
                "unresolved": bool(modes.unresolved[i]),
                "strain_energy": dict(zip(names, map(float, modes.strain_energy[i]),
                                          strict=True)),
                "kinetic_energy": dict(zip(names, map(float, modes.kinetic_energy[i]),
                                           strict=True)),
                "shape": [float(x) for x in modes.shapes[:, i]],
            }
            for i in range(len(modes.eigenvalues))
        ],
    }


def convergence_table(conv: Convergence) -> str:
    """The discretisation estimate, one line per mode."""
    lines = [f"discretisation error (every shaft element halved, Richardson extrapolation; "
             f"tolerance {100 * conv.tolerance:g} %):",
             f"{'mode':>4}  {'f [Hz]':>10}  {'halved [Hz]':>11}  {'converged [Hz]':>14}  "
             f"{'error':>8}  sections that hold it"]
    for k, n in enumerate(conv.modes):
        flag = "  (above the tolerance)" if abs(conv.relative_error[k]) > conv.tolerance else ""
        sections = ", ".join(s.removeprefix("shafts.") for s in conv.sections[k])
        lines.append(f"{n:>4}  {conv.frequencies_hz[k]:>10.3f}  {conv.refined_hz[k]:>11.3f}  "
                     f"{conv.extrapolated_hz[k]:>14.3f}  {100 * conv.relative_error[k]:>+7.3f}%"
                     f"  {sections}{flag}")
    return "\n".join(lines)


def convergence_json(conv: Convergence) -> list[dict[str, Any]]:
    return [{"mode": n, "frequency_hz": float(conv.frequencies_hz[k]),
             "halved_hz": float(conv.refined_hz[k]),
             "extrapolated_hz": float(conv.extrapolated_hz[k]),
             "relative_error": float(conv.relative_error[k]),
             "sections": list(conv.sections[k])} for k, n in enumerate(conv.modes)]


def run_modal(args: argparse.Namespace) -> int:
    from .. import assemble, load, modal

    system = assemble(load(args.model))
    if args.modes is not None and args.modes > system.n_free:
        # a clear note, not an error: every mode there is is given
        print(f"torvib: note: --modes {args.modes}: the model has only {system.n_free} modes "
              f"({system.n_free} independent degrees of freedom); all {system.n_free} are "
              f"given", file=sys.stderr)
    n_modes = args.modes
    if n_modes is None and system.n_free > LIST_ALL_UP_TO:
        from ..analysis._modal import SPARSE_DEFAULT_MODES

        n_modes = SPARSE_DEFAULT_MODES
        print(f"torvib: note: the {n_modes} lowest of {system.n_free} modes (a model above "
              f"{LIST_ALL_UP_TO} DOF); --modes N for more", file=sys.stderr)
    modes = modal(system, n_modes=n_modes)
    damped = _damped(modes)
    conv = None
    if args.convergence:
        from ..analysis._convergence import convergence

        conv = convergence(modes)  # no verdict depends on them here: the table flags them
    if args.json:
        data = add_damped(modal_json(modes), damped)
        if conv is not None:
            data["convergence"] = convergence_json(conv)
        write_json(data, args.json)
    if args.json != "-":
        out(modal_table(modes, damped), args)
        if conv is not None:
            out("\n" + convergence_table(conv), args)
    if args.plot:
        plot_modes(modes, args)
    return 0


def plot_modes(modes: Modes, args: argparse.Namespace) -> None:
    """Every requested mode shape, over as many pages as needed; say how many."""
    from .. import kinematics
    from ..errors import ModelError
    from ..plot import mode_shape_pages

    numbers = args.plot_modes
    if numbers:
        computed = len(modes.eigenvalues)
        if max(numbers) > computed:
            raise ModelError(f"--plot-modes: only modes 1..{computed} were computed, not "
                             f"{max(numbers)}")
    speeds = None
    if not args.raw_angles and modes.system.model.operation is not None:
        speeds = kinematics(modes.system)
    pages = mode_shape_pages(modes, numbers=numbers, speeds=speeds, per_page=args.per_page)
    names = save_pages(pages, args.plot)
    drawn = numbers or [i + 1 for i in range(len(modes.eigenvalues)) if not modes.rigid[i]]
    angles = "referred to the driver's speed" if speeds is not None else "raw angles"
    note(f"mode shapes: {len(drawn) or len(modes.eigenvalues)} modes on {len(names)} "
         f"page(s), {angles}: {', '.join(names)}")


def _damped(modes: Modes) -> Any:
    """The damped modes where the model has damping, else None (output unchanged)."""
    from ..analysis import damped_modes
    from ..fe import damping_matrices

    matrices = damping_matrices(modes.system)
    if not (matrices.has_viscous or matrices.has_hysteretic
            or modes.system.model.damping.has_modal):
        return None
    return damped_modes(modes, matrices=matrices)


def body_speeds(system: System, speeds: Kinematics) -> dict[str, float | None]:
    """Speed [rpm] of each shaft and rigid body (None: the driver does not turn it)."""
    rpm = speeds.speed_rpm()
    out: dict[str, float | None] = {}
    for i, label in enumerate(system.dof_labels):
        body = label.split(".")[0]
        if body not in out:
            out[body] = None if np.isnan(rpm[i]) else float(rpm[i])
    return out


def check_summary(system: System, speeds: Kinematics | None) -> str:
    model = system.model
    kinds: dict[str, int] = {}
    for e in system.elements:
        kinds[e.kind] = kinds.get(e.kind, 0) + 1
    n_shaft_elements = sum(s.n_elements for s in model.shafts.values())
    lines = [f"{model.name}: the model is valid",
             f"  degrees of freedom: {system.n_dof}   rigid-body modes: {system.n_rigid}",
             f"  shaft finite elements: {n_shaft_elements}   elements: "
             + ", ".join(f"{n} {k}" + ("" if n == 1 else "es" if k.endswith("h") else "s")
                         for k, n in kinds.items()),
             f"  total inertia: {float(system.m_values.sum()):.4g} kg*m^2 (not reflected through "
             f"the gears)"]
    for name, shaft in model.shafts.items():
        length = float(system.positions[name][-1])
        stations = ", ".join(f"{s}={k}" for s, k in shaft.stations.items())
        lines.append(f"  shaft {name}: {shaft.n_elements + 1} nodes, {1e3 * length:g} mm"
                     + (f", stations {stations}" if stations else ""))
    if speeds is not None:
        lines.append(f"  operation: driver {speeds.driver} at {speeds.driver_rpm:g} rpm"
                     + (f" (range {speeds.speed_range_rpm[0]:g}..{speeds.speed_range_rpm[1]:g}"
                        f" rpm)" if speeds.speed_range_rpm else ""))
        for body, value in body_speeds(system, speeds).items():
            text = "not driven" if value is None else f"{value:+.4g} rpm"
            lines.append(f"    speed of {body}: {text}")
        for name, f in speeds.mesh_frequency_hz().items():
            wheel = speeds.gear_speed_rpm(f"{name}.wheel")
            lines.append(f"    mesh {name}: not driven" if not np.isfinite(f) else
                         f"    mesh {name}: {f:.4g} Hz (wheel {wheel:+.4g} rpm)")
    return "\n".join(lines)


def _finite(value: float) -> float | None:
    return float(value) if np.isfinite(value) else None


def check_json(system: System, speeds: Kinematics | None,
               conv: Convergence) -> dict[str, Any]:
    """``torvib check --json``: nodes, speeds, mesh frequencies (None: not driven)."""
    rpm = speeds.speed_rpm() if speeds is not None else None
    data = {
        "model": system.model.name,
        "valid": True,
        "dof": system.n_dof,
        "rigid_modes": system.n_rigid,
        "nodes": [{"label": label, "speed_rpm": None if rpm is None else _finite(rpm[i])}
                  for i, label in enumerate(system.dof_labels)],
        "driver": speeds.driver if speeds is not None else None,
        "speed_rpm": speeds.driver_rpm if speeds is not None else None,
        "speed_range_rpm": list(speeds.speed_range_rpm)
        if speeds is not None and speeds.speed_range_rpm else None,
        "speeds_rpm": {} if speeds is None else body_speeds(system, speeds),
        "mesh_frequencies_hz": {} if speeds is None else
        {name: _finite(f) for name, f in speeds.mesh_frequency_hz().items()},
        "convergence": convergence_json(conv),
    }
    return data


def run_check(args: argparse.Namespace) -> int:
    import warnings

    from .. import assemble, kinematics, load
    from ..analysis._convergence import convergence, convergence_warnings
    from ..errors import ModelWarning

    model = load(args.model)
    system = assemble(model)
    speeds = None
    if model.operation is None:
        warnings.warn(ModelWarning("the model has no 'operation' section (driver and speed): "
                                   "modal and sensitivity work, but resonance and "
                                   "tune need one", path="operation", source=args.model),
                      stacklevel=1)
        from .. import modal

        modes = modal(system)
        numbers = None
        result = None
    else:
        from ..analysis._resonance import resonance

        speeds = kinematics(system)
        result = resonance(model)
        modes = result.modes
        numbers = [c.mode for c in result.checks]
    conv = convergence(modes, numbers=numbers)
    if result is not None:  # warnings for the modes a verdict depends on: the checked ones
        convergence_warnings(conv, resonance=result, source=args.model)
    if args.json:
        write_json(check_json(system, speeds, conv), args.json)
    if args.json != "-":
        what = "checked modes" if numbers is not None else "flexible modes"
        out(check_summary(system, speeds) + f"\n\n{what}: " + convergence_table(conv), args)
    return 0
