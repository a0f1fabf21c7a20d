"""The harmonic excitations of a model's ``loads`` section, one per load and harmonic.

Each excitation has a frequency f = fixed_hz + hz_per_rpm |n| over the driver speed n, a
load vector F (complex amplitudes at DOFs, phases included) and, for a transmission error, a
correction of its mesh's torque:

- a torque at a node: F = T(n_node) e^{i phase} at that node, at a fixed frequency or at
  ``order`` times the node's speed (speeds of the node it acts on);
- a transmission error e_h of mesh harmonic h (dynamics.md section 2): with the mesh
  deformation delta = cos(alpha) cos(beta) (r_p phi_p + s r_w phi_w) - e and the complex
  mesh force k (1 + i eta) delta, the load k (1 + i eta) e_h cos(alpha) cos(beta) (r_p, s r_w)
  on the pinion and wheel DOFs at f = h z_p |n_p| / 60, and the mesh's pinion torque
  k (1 + i eta) cos(alpha) cos(beta) r_p delta: the torque row gives the angles' part, the
  excitation adds -k (1 + i eta) cos(alpha) cos(beta) r_p e.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from ..errors import ModelError
from ..fe import _elements as el
from ..fe._assembly import System
from ..fe._kinematics import Kinematics
from ..model._geometry import gear_radii, line_of_action_factor
from ..model._types import SpeedTorque, TorqueLoad


@dataclass(frozen=True, eq=False)
class HarmonicLoad:
    """One harmonic excitation (a load and one of its harmonics).

    Attributes
    ----------
    load : str
        The load's name.
    harmonic : int
        Mesh harmonic of a transmission error; 1 for a torque.
    order : float or None
        Order of the node's speed (a torque at an order), else None.
    fixed_hz, hz_per_rpm : float
        f = fixed_hz + hz_per_rpm |n_driver|.
    dofs : numpy.ndarray
        DOFs the load acts on.
    unit_load : numpy.ndarray
        Complex load at ``dofs`` per unit amplitude (phase included) [N m per unit].
    amplitude : SpeedTorque or float
        Torque amplitude [N m] as a function of the node's speed, or the TE amplitude [m].
    speed_ratio : float
        Speed of the node a torque acts on over the driver speed (1 for a TE).
    mesh_row : int or None
        Torque row of the mesh of a TE.
    row_correction : complex
        Added to that row's torque per unit amplitude [N m per m].
    """

    load: str
    harmonic: int
    order: float | None
    fixed_hz: float
    hz_per_rpm: float
    dofs: np.ndarray
    unit_load: np.ndarray
    amplitude: SpeedTorque | float
    speed_ratio: float = 1.0
    mesh_row: int | None = None
    row_correction: complex = 0.0

    def frequency_hz(self, driver_rpm: Any) -> Any:
        return self.fixed_hz + self.hz_per_rpm * np.abs(np.asarray(driver_rpm, dtype=float))

    def amplitude_at(self, driver_rpm: Any) -> Any:
        """Load amplitude at driver speed(s) [N m, or m for a TE]."""
        if isinstance(self.amplitude, SpeedTorque):
            return self.amplitude.at(self.speed_ratio * np.asarray(driver_rpm, dtype=float))
        return np.full(np.shape(driver_rpm), float(self.amplitude))

    @property
    def name(self) -> str:
        if self.mesh_row is not None:
            return f"{self.load} x{self.harmonic}"
        return self.load


def check_load_speed(load: TorqueLoad, ratio: float | None, *, path: str, needs: str) -> None:
    """Refuse a load whose angle or amplitude follows a speed its node does not have: an
    order, or a speed-dependent torque, where no speed is known (``ratio`` None: the model
    lacks ``needs``) or at a node the driver does not turn (``ratio`` not finite). The forced
    response and the transient run refuse it alike."""
    if load.order is None and load.torque.constant:
        return
    if ratio is None:
        raise ModelError(f"a load at an order or with a speed-dependent torque needs {needs}",
                         path=path)
    if not np.isfinite(ratio):
        raise ModelError(f"node '{load.at}' is not turned by the driver: it has no speed for "
                         f"the load's order or torque", path=path)


def excitations(system: System, speeds: Kinematics | None, rows_of_mesh: dict[str, int]
                ) -> tuple[HarmonicLoad, ...]:
    """The excitations of the model's loads.

    ``rows_of_mesh`` maps a mesh name to its torque row. ``speeds`` may be None only when
    every load is a torque at a fixed frequency.
    """
    model = system.model
    out = []
    for name, load in model.loads.items():
        path = f"loads.{name}"
        if isinstance(load, TorqueLoad):
            dof = system.nodes.resolve(load.at, path=f"{path}.at")
            ratio = 1.0
            if speeds is not None:
                ratio = float(speeds.ratio[dof])
            check_load_speed(load, None if speeds is None else ratio, path=path,
                             needs="the 'operation' section")
            out.append(HarmonicLoad(
                load=name, harmonic=1, order=load.order,
                fixed_hz=load.frequency_hz or 0.0,
                hz_per_rpm=0.0 if load.order is None else load.order * abs(ratio) / 60.0,
                dofs=np.array([dof]), unit_load=np.array([np.exp(1j * load.phase)]),
                amplitude=load.torque, speed_ratio=ratio))
            continue
        mesh = model.gear_meshes[load.mesh]
        if speeds is None:
            raise ModelError("a transmission error needs the 'operation' section (the mesh "
                             "frequency follows from the speed)", path=path)
        p, w = system.layout.mesh_dofs[load.mesh]
        r_p, r_w = (float(r) for r in gear_radii(mesh))
        g = float(line_of_action_factor(mesh))
        k = float(el.mesh_stiffness(mesh))
        s = el.mesh_sign(mesh)
        # the complex mesh stiffness k (1 + i eta) acts on the whole deformation delta, the
        # transmission error's part -e included (H holds eta K_G for the angles' part)
        k_loss = k * (1 + 1j * mesh.loss_factor)
        dofs: list[int] = []
        factors: list[complex] = []
        for gear_dof, factor in ((p, r_p), (w, s * r_w)):
            if gear_dof is not None:
                dofs.append(int(gear_dof))
                factors.append(k_loss * g * factor)
        phase = np.exp(1j * load.phase)
        f_z = mesh.pinion.teeth * abs(speeds.gear_ratio[f"{load.mesh}.pinion"]) / 60.0
        for h, e in enumerate(load.amplitudes, start=1):
            out.append(HarmonicLoad(
                load=name, harmonic=h, order=None, fixed_hz=0.0, hz_per_rpm=h * f_z,
                dofs=np.array(dofs), unit_load=np.array(factors) * phase, amplitude=e,
                mesh_row=rows_of_mesh[load.mesh],
                row_correction=-k_loss * g * r_p * phase))
    return tuple(out)
