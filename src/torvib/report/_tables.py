"""The report's tables as plain rows (numbers kept exact beside their display text)."""

from __future__ import annotations

from collections.abc import Sequence
from typing import TYPE_CHECKING

import numpy as np

from ..fe._elements import mesh_block, shaft_element
from ..plot._excitations import margin_text

if TYPE_CHECKING:
    from ..analysis import Excitations, Modes, Resonance
    from ..fe import Kinematics, System


def cell(value: float | None, text: str | None = None, *, digits: int = 4) -> dict:
    """A numeric table cell: the exact value (``data-value``) and its display text."""
    if value is None or not np.isfinite(value):
        return {"value": None, "text": text or "-"}
    return {"value": repr(float(value)), "text": text if text is not None
            else f"{value:.{digits}g}"}


def written(raw: dict | None, key: str, default: str = "-") -> str:
    """A value as the model file writes it (a string with its unit, or a plain number)."""
    if not isinstance(raw, dict) or key not in raw:
        return default
    value = raw[key]
    return str(value) if isinstance(value, str) else f"{value:g}"


def _raw(data: dict | None, *keys):
    for key in keys:
        if isinstance(data, dict):
            data = data.get(key)
        elif isinstance(data, list) and isinstance(key, int) and key < len(data):
            data = data[key]
        else:
            return None
    return data


def mass_elastic(system: System, speeds: Kinematics | None, data: dict | None) -> list[dict]:
    """One row per element: as written, speed ratio, J and k, and both referred to the
    driver's speed (J_ref = J (n/n_ref)^2, k_ref = k (n/n_ref)^2, API 684)."""
    model = system.model
    nodes = system.nodes
    ratio = None if speeds is None else speeds.ratio
    rows = []

    def speed(dof):
        return None if ratio is None else float(ratio[dof])

    def row(name, kind, text, n_ratio, inertia=None, stiffness=None):
        r2 = None if n_ratio is None or not np.isfinite(n_ratio) else n_ratio ** 2
        rows.append({"name": name, "kind": kind, "written": text,
                     "ratio": cell(n_ratio, None if n_ratio is None else f"{n_ratio:.5g}"),
                     "inertia": cell(inertia), "stiffness": cell(stiffness),
                     "inertia_ref": cell(None if inertia is None or r2 is None
                                         else inertia * r2),
                     "stiffness_ref": cell(None if stiffness is None or r2 is None
                                           else stiffness * r2)})

    for name, shaft in model.shafts.items():
        material = model.materials[shaft.material]
        first = nodes.shaft_offsets[name]
        for index, section in enumerate(shaft.sections):
            raw = _raw(data, "shafts", name, "sections", index)
            k_e, m_e = shaft_element(material, section)
            n = section.elements
            # n equal elements in series: k = k_e / n; J = 6 m_e n (m_e = rho J_p l_e / 6)
            text = (f"L {written(raw, 'length')}, OD {written(raw, 'outer_diameter')}"
                    + (f", ID {written(raw, 'inner_diameter')}" if section.inner_diameter
                       else "") + f", {n} element" + ("s" if n > 1 else ""))
            row(f"{name}.sections.{index}", "shaft section", text, speed(first),
                inertia=6.0 * m_e * n, stiffness=k_e / n)
            first += n
    for name, disk in model.disks.items():
        raw = _raw(data, "disks", name)
        ref = name if disk.at is None else disk.at[0]
        at = "" if disk.at is None else " at " + ", ".join(disk.at)
        row(name, "disk", f"{written(raw, 'inertia')}{at}",
            speed(nodes.resolve(ref, path=f"disks.{name}")), inertia=disk.inertia)
    for name, spring in model.springs.items():
        raw = _raw(data, "springs", name)
        end = next(r for r in spring.between if r != "ground")
        row(name, "spring", f"{written(raw, 'stiffness')} between "
            + " and ".join(spring.between), speed(nodes.resolve(end, path=f"springs.{name}")),
            stiffness=spring.stiffness)
    for name, damper in getattr(model, "dampers", {}).items():
        raw = _raw(data, "dampers", name)
        end = next(r for r in damper.between if r != "ground")
        row(name, "damper", f"c {written(raw, 'coefficient')} between "
            + " and ".join(damper.between), speed(nodes.resolve(end, path=f"dampers.{name}")))
    for name, mesh in model.gear_meshes.items():
        raw = _raw(data, "gear_meshes", name)
        parts = [f"z {mesh.pinion.teeth}:{mesh.wheel.teeth}"]
        for key, label in (("normal_module", "m_n"), ("face_width", "b"),
                           ("stiffness_per_width", "c'"), ("mesh_stiffness", "k")):
            if isinstance(raw, dict) and key in raw:
                parts.append(f"{label} {written(raw, key)}")
        n_ratio = None if speeds is None else speeds.gear_ratio[f"{name}.pinion"]
        row(name, "gear mesh" + (" (internal)" if mesh.kind == "internal" else ""),
            ", ".join(parts), n_ratio, stiffness=float(mesh_block(mesh)[0, 0]))
    return rows


def shares(row: np.ndarray, names: Sequence[str], count: int = 3) -> str:
    order = np.argsort(row)[::-1][:count]
    return ", ".join(f"{names[i]} {100 * row[i]:.0f} %" for i in order if row[i] >= 0.005)


def natural_frequencies(modes: Modes, numbers: Sequence[int]) -> list[dict]:
    names = modes.element_names
    out = []
    for n in numbers:
        i = n - 1
        out.append({"mode": n, "frequency": cell(float(modes.frequencies_hz[i]),
                                                 f"{modes.frequencies_hz[i]:.3f}"),
                    "rigid": bool(modes.rigid[i]),
                    "strain": "rigid-body mode" if modes.rigid[i]
                    else shares(modes.strain_energy[i], names),
                    "kinetic": shares(modes.kinetic_energy[i], names)})
    return out


def speeds_table(system: System, speeds: Kinematics,
                 exc: Excitations | None) -> tuple[list[dict], list[dict]]:
    """Speeds of every body and frequencies of every mesh, at both ends of the range."""
    low, high = exc.speed_range_rpm if exc is not None else (speeds.driver_rpm,) * 2
    bodies, seen = [], set()
    for i, label in enumerate(system.dof_labels):
        body = label.split(".")[0]
        if body in seen:
            continue
        seen.add(body)
        r = float(speeds.ratio[i])
        bodies.append({"name": body, "ratio": cell(r, f"{r:.5g}"),
                       "low": cell(r * low, f"{r * low:.1f}"),
                       "high": cell(r * high, f"{r * high:.1f}")})
    meshes = []
    for name, teeth in speeds.mesh_teeth.items():
        f_lo = speeds.mesh_frequency_hz(low)[name]
        f_hi = speeds.mesh_frequency_hz(high)[name]
        meshes.append({"name": name, "teeth": teeth, "low": cell(f_lo, f"{f_lo:.2f}"),
                       "high": cell(f_hi, f"{f_hi:.2f}")})
    return bodies, meshes


def margin_rows(result: Resonance) -> list[dict]:
    rows = []
    for c in result.checks:
        band = (f"{c.low_hz:.3f}" if c.low_hz == c.high_hz
                else f"{c.low_hz:.3f}..{c.high_hz:.3f}")
        rows.append({"mode": c.mode, "frequency": cell(c.frequency_hz, band),
                     "excitation": c.nearest_excitation,
                     "excitation_hz": cell(c.excitation_hz, f"{c.excitation_hz:.3f}"),
                     "margin": cell(c.margin, margin_text(c.margin)),
                     "ok": c.ok,
                     "dominant": ", ".join(f"{n} {100 * s:.0f} %" for n, s in c.dominant
                                           if s >= 0.005)})
    return rows
