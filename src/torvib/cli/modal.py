"""``torvib modal`` and ``torvib check``."""

from __future__ import annotations

import sys

import numpy as np

from .common import out, percent, positive_int, save_figure, write_json


def add_parsers(subparsers) -> None:
    p = subparsers.add_parser("modal", help="eigenfrequencies, mode shapes, modal energies",
                              description="Modal analysis of a drivetrain model.")
    p.add_argument("model", metavar="MODEL", help="model file (.yaml, .toml or .json)")
    p.add_argument("--modes", type=positive_int, metavar="N",
                   help="number of lowest modes (default: all for a small model, 20 for a "
                   "large one)")
    p.add_argument("--json", metavar="FILE", help="write the results as JSON ('-': stdout)")
    p.add_argument("--plot", metavar="FILE.png", help="draw the mode shapes along each shaft")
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
        strain = ("rigid-body mode" if modes.rigid[i] else
                  "lost in round-off (see the warning)" if modes.unresolved[i]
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


def run_modal(args) -> int:
    from .. import assemble, load, modal

    system = assemble(load(args.model))
    if args.modes is not None and args.modes > system.n_free:
        # a clear note, not an error: every mode there is is given
        print(f"torvib: note: --modes {args.modes}: the model has only {system.n_free} modes "
              f"({system.n_free} independent degrees of freedom); all {system.n_free} are "
              f"given", file=sys.stderr)
    modes = modal(system, n_modes=args.modes)
    if args.json:
        write_json(modal_json(modes), args.json)
    if args.json != "-":
        out(modal_table(modes), args)
    if args.plot:
        from ..plot import mode_shapes

        save_figure(mode_shapes(modes), args.plot)
    return 0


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
