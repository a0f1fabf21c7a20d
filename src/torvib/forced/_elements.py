"""One element's result of the forced response: its stress and force factors, limit,
contributions at its speed of maximum, and the checks against the limits."""

from __future__ import annotations

import numpy as np

from ..fe._assembly import System
from ..fe._static import StaticTorques
from ..model._geometry import gear_radii, line_of_action_factor, shear_stress_factor
from ..model._refs import ElementRef
from ._engine import Engine
from ._results import Contribution, ElementResponse, LimitCheck


def _factors(system: System, e: int) -> tuple[float | None, float | None, float | None]:
    """(stress per torque [1/m^3], force per torque [1/m], limit) of element e."""
    model = system.model
    name, kind = system.element_names[e], system.layout.kinds[e]
    if kind == "shaft section":
        ref = ElementRef.parse(name)
        shaft, section = ref.shaft(model), ref.shaft_section(model)
        assert shaft is not None and section is not None  # the layout names real sections
        return (shear_stress_factor(section), None,
                model.materials[shaft.material].allowable_shear_stress)
    if kind == "gear mesh":
        mesh = model.gear_meshes[name]
        r_p = float(gear_radii(mesh)[0])
        g = float(line_of_action_factor(mesh))
        return None, 1.0 / (g * r_p), None
    if kind == "spring":
        return None, None, model.springs[name].rated_vibratory_torque
    return None, None, None


def _contributions(engine: Engine, torques: np.ndarray, speed: float) -> list[Contribution]:
    """Each excitation's torque at one row (``torques``: one per excitation) at ``speed``,
    largest first; equal ones (symmetric branches) in a stable order, by load."""
    out = []
    for j, x in enumerate(engine.excitations):
        t = torques[j]
        if abs(t) > 0:
            out.append(Contribution(
                load=x.load, harmonic=x.harmonic, order=x.order,
                frequency_hz=float(x.frequency_hz(speed)), torque_amplitude=float(abs(t)),
                phase_deg=float(np.degrees(np.angle(t)))))
    out.sort(key=lambda c: (-float(f"{c.torque_amplitude:.9g}"), c.load, c.harmonic))
    return out


def element_response(engine: Engine, e: int, best: float, best_at: float,
                     amplitude: np.ndarray, peak: np.ndarray | None,
                     static: StaticTorques | None, torques: np.ndarray, row_amp: np.ndarray,
                     max_peak: float | None) -> ElementResponse:
    """One element's result; ``torques`` ``(n_rows, n_excitations)`` and ``row_amp`` are
    those at its speed of maximum ``best_at``."""
    system = engine.system
    name, kind = system.element_names[e], system.layout.kinds[e]
    stress, force, limit = _factors(system, e)
    start, stop = engine.rows.spans[e]
    critical = start + int(np.argmax(row_amp[start:stop]))
    static_torque = None
    if static is not None and name in static.element_torques:
        static_torque = abs(static.element_torques[name])
    if kind == "gear mesh" and static_torque:
        limit = static_torque      # the torque-reversal threshold of the pinion torque
    return ElementResponse(
        name=name, kind=kind, torque_amplitude=amplitude, torque_peak=peak,
        max_torque_amplitude=float(best), speed_at_max_rpm=float(best_at),
        max_torque_peak=max_peak,
        static_torque=static_torque,
        stress_amplitude=None if stress is None else amplitude * stress,
        max_stress_amplitude=None if stress is None else float(best * stress),
        force_amplitude=None if force is None else amplitude * force,
        max_force_amplitude=None if force is None else float(best * force),
        limit=limit,
        contributions=tuple(_contributions(engine, torques[critical], best_at)))


def element_checks(elements: list[ElementResponse]) -> list[LimitCheck]:
    """The check of every element that has a limit: shaft stress, spring torque, no torque
    reversal in a mesh."""
    out = []
    for r in elements:
        if r.kind == "shaft section" and r.limit is not None and \
                r.max_stress_amplitude is not None:
            out.append(LimitCheck(r.name, "shear stress amplitude <= allowable_shear_stress",
                                  r.max_stress_amplitude, r.limit,
                                  r.max_stress_amplitude <= r.limit, r.speed_at_max_rpm))
        elif r.kind == "spring" and r.limit is not None:
            out.append(LimitCheck(r.name, "vibratory torque <= rated_vibratory_torque",
                                  r.max_torque_amplitude, r.limit,
                                  r.max_torque_amplitude <= r.limit, r.speed_at_max_rpm))
        elif r.kind == "gear mesh" and r.static_torque:
            out.append(LimitCheck(r.name, "vibratory pinion torque < static (no torque "
                                  "reversal)", r.max_torque_amplitude, r.static_torque,
                                  r.max_torque_amplitude < r.static_torque, r.speed_at_max_rpm))
    return out
