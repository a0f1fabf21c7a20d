"""``torvib modal`` and ``torvib check``."""

from __future__ import annotations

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


def _damped_columns(damped, i: int) -> str:
    if damped is None:
        return ""
    zeta, f_d = damped.damping_ratio[i], damped.damped_frequency_hz[i]
    if not np.isfinite(zeta):
        return f"  {'-':>8}  {'-':>10}"
    return f"  {100 * zeta:>8.3f}  {f_d:>10.3f}"


def modal_table(modes, damped=None) -> str:
    """The modal table; with ``damped`` (:class:`torvib.DampedModes`) also each mode's
    damping ratio and damped natural frequency."""
    system = modes.system
    names = system.element_names
    rows = []
    for i, f in enumerate(modes.frequencies_hz):
        strain = ("rigid-body mode" if modes.rigid[i]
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


def _finite(value) -> float | None:
    return float(value) if np.isfinite(value) else None


def modal_json(modes, damped=None) -> dict:
    """The modal JSON; with ``damped`` also ``modes[].damping_ratio`` and
    ``modes[].damped_frequency_hz`` (null for rigid-body and overdamped modes)."""
    data = _modal_json(modes)
    if damped is not None:
        data["damped_modes"] = damped.method
        for i, mode in enumerate(data["modes"]):
            mode["damping_ratio"] = _finite(damped.damping_ratio[i])
            mode["damped_frequency_hz"] = _finite(damped.damped_frequency_hz[i])
    return data


def _modal_json(modes) -> dict:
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
    damped = _damped(modes)
    if args.json:
        write_json(modal_json(modes, damped), args.json)
    if args.json != "-":
        out(modal_table(modes, damped), args)
    if args.plot:
        from ..plot import mode_shapes

        save_figure(mode_shapes(modes), args.plot)
    return 0


def _damped(modes):
    """The damped modes where the model has damping, else None (output unchanged)."""
    from ..analysis import damped_modes
    from ..fe import damping_matrices

    matrices = damping_matrices(modes.system)
    if not (matrices.has_viscous or matrices.has_hysteretic
            or modes.system.model.damping.has_modal):
        return None
    return damped_modes(modes, matrices=matrices)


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
