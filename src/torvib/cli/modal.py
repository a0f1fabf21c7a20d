"""``torvib modal`` and ``torvib check``."""

from __future__ import annotations

import numpy as np

from .common import note, out, percent, positive_int, save_pages, write_json


def add_parsers(subparsers) -> None:
    p = subparsers.add_parser("modal", help="eigenfrequencies, mode shapes, modal energies",
                              description="Modal analysis of a drivetrain model.")
    p.add_argument("model", metavar="MODEL", help="model file (.yaml, .toml or .json)")
    p.add_argument("--modes", type=positive_int, metavar="N",
                   help="number of lowest modes (default: all for a small model, 20 for a "
                   "large one)")
    p.add_argument("--json", metavar="FILE", help="write the results as JSON ('-': stdout)")
    p.add_argument("--plot", metavar="FILE.png",
                   help="draw the mode shapes along the power path (several pages: FILE.png, "
                   "FILE-2.png, ...)")
    p.add_argument("--plot-modes", metavar="LIST",
                   help="modes to draw, e.g. 2-7,13 (default: every flexible mode computed)")
    p.add_argument("--per-page", type=positive_int, default=6, metavar="N",
                   help="mode panels per page of the plot (default 6)")
    p.add_argument("--raw-angles", action="store_true",
                   help="draw raw angles, not referred to the driver's speed")
    p.set_defaults(run=run_modal)

    c = subparsers.add_parser("check", help="validate a model file and summarise it",
                              description="Check a model file and print its summary.")
    c.add_argument("model", metavar="MODEL", help="model file (.yaml, .toml or .json)")
    c.set_defaults(run=run_check)


def _shares(row, names, count=3) -> str:
    order = np.argsort(row)[::-1][:count]
    return ", ".join(f"{names[i]} {percent(row[i])}" for i in order if row[i] >= 0.005)


def modal_table(modes) -> str:
    system = modes.system
    names = system.element_names
    rows = []
    for i, f in enumerate(modes.frequencies_hz):
        strain = ("rigid-body mode" if modes.rigid[i]
                  else _shares(modes.strain_energy[i], names))
        rows.append((i + 1, f, strain, _shares(modes.kinetic_energy[i], names)))
    title = "strain energy (largest shares)"
    width = max([len(title)] + [len(r[2]) for r in rows])
    lines = [f"{system.model.name}: {system.n_dof} DOF, {len(system.elements)} elements, "
             f"{modes.solver} solver",
             f"{'mode':>4}  {'f [Hz]':>10}  {title:<{width}}  kinetic energy (largest shares)"]
    lines += [f"{n:>4}  {f:>10.3f}  {strain:<{width}}  {kinetic}"
              for n, f, strain, kinetic in rows]
    return "\n".join(lines)


def modal_json(modes) -> dict:
    system = modes.system
    names = system.element_names
    return {
        "model": system.model.name,
        "solver": modes.solver,
        "dof_labels": list(system.dof_labels),
        "elements": [{"name": e.name, "kind": e.kind} for e in system.elements],
        "frequencies_hz": [float(f) for f in modes.frequencies_hz],
        "modes": [
            {
                "number": i + 1,
                "frequency_hz": float(modes.frequencies_hz[i]),
                "rigid": bool(modes.rigid[i]),
                "strain_energy": dict(zip(names, map(float, modes.strain_energy[i]),
                                          strict=True)),
                "kinetic_energy": dict(zip(names, map(float, modes.kinetic_energy[i]),
                                           strict=True)),
                "shape": [float(x) for x in modes.shapes[:, i]],
            }
            for i in range(len(modes.eigenvalues))
        ],
    }


def run_modal(args) -> int:
    from .. import assemble, load, modal

    system = assemble(load(args.model))
    modes = modal(system, n_modes=args.modes)
    if args.json:
        write_json(modal_json(modes), args.json)
    if args.json != "-":
        out(modal_table(modes), args)
    if args.plot:
        plot_modes(modes, args)
    return 0


def plot_modes(modes, args) -> None:
    """Every requested mode shape, over as many pages as needed; say how many."""
    from .. import kinematics
    from ..errors import ModelError
    from ..plot import mode_shape_pages
    from .sensitivity import _mode_list

    numbers = None
    if args.plot_modes:
        import argparse

        try:
            numbers = _mode_list(args.plot_modes)
        except argparse.ArgumentTypeError as exc:
            raise ModelError(f"--plot-modes: {exc}") from None
        computed = len(modes.eigenvalues)
        if max(numbers) > computed:
            raise ModelError(f"--plot-modes {args.plot_modes}: only modes 1..{computed} were "
                             "computed")
    speeds = None
    if not args.raw_angles and modes.system.model.operation is not None:
        speeds = kinematics(modes.system)
    pages = mode_shape_pages(modes, numbers=numbers, speeds=speeds, per_page=args.per_page)
    names = save_pages(pages, args.plot)
    drawn = numbers or [i + 1 for i in range(len(modes.eigenvalues)) if not modes.rigid[i]]
    angles = "referred to the driver's speed" if speeds is not None else "raw angles"
    note(f"mode shapes: {len(drawn) or len(modes.eigenvalues)} modes on {len(names)} "
        f"page(s), {angles}: {', '.join(names)}")


def check_summary(system, speeds) -> str:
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
             f"  total inertia: {float(system.mass.sum()):.4g} kg*m^2 (not reflected through "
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
        rpm = speeds.speed_rpm()
        seen = set()
        for i, label in enumerate(system.dof_labels):
            body = label.split(".")[0]
            if body in seen:
                continue
            seen.add(body)
            value = "not driven" if np.isnan(rpm[i]) else f"{rpm[i]:+.4g} rpm"
            lines.append(f"    speed of {body}: {value}")
        for name, f in speeds.mesh_frequency_hz().items():
            wheel = speeds.gear_speed_rpm(f"{name}.wheel")
            lines.append(f"    mesh {name}: {f:.4g} Hz (wheel {wheel:+.4g} rpm)")
    return "\n".join(lines)


def run_check(args) -> int:
    from .. import assemble, kinematics, load

    model = load(args.model)
    system = assemble(model)
    speeds = kinematics(system) if model.operation is not None else None
    out(check_summary(system, speeds), args)
    return 0
