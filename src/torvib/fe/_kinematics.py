"""Operating speeds of every node and the frequency of every gear mesh (theory.md section 4).

Speeds follow from the driver's speed through the teeth ratios: n_w = -s n_p z_p / z_w,
signed in the common absolute sense of rotation (s = +1 external, -1 internal). Mesh
frequency f_z = z_p |n_p| / 60 [Hz, n in rpm].
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ModelError
from ..model._frozen import freeze_arrays, freeze_fields
from ..model._origin import located
from ..model._types import SpeedRange
from ._assembly import System
from ._elements import teeth_ratio
from ._graph import propagate


@dataclass(frozen=True, eq=False)
class Kinematics:
    """Speeds as ratios to the driver's speed, and the driver's speed.

    Compares by identity (it holds an array); the mappings are read-only.

    Attributes
    ----------
    driver : str
        Reference of the driving node.
    driver_rpm : float
        Driver speed [rpm] (the top of the range for a variable-speed drive).
    speed_range_rpm : tuple of float or None
        (min, max) [rpm] for a variable-speed drive.
    ratio : numpy.ndarray
        Speed of every DOF divided by the driver's speed (NaN for a node that the driver
        does not turn).
    gear_ratio : dict
        ``"mesh.pinion"`` / ``"mesh.wheel"`` -> speed ratio of that gear (a gear on the
        ground, such as a mill's girth gear, turns with the mill).
    mesh_teeth : dict
        Mesh name -> teeth of its pinion (the mesh frequency is z_p |n_p| / 60).
    """

    driver: str
    driver_rpm: float
    speed_range_rpm: tuple[float, float] | None
    ratio: np.ndarray
    gear_ratio: dict[str, float]
    mesh_teeth: dict[str, int]

    def __post_init__(self) -> None:
        freeze_fields(self, "gear_ratio", "mesh_teeth")
        freeze_arrays(self, "ratio")

    def speed_rpm(self, driver_rpm: float | None = None) -> np.ndarray:
        """Signed speed [rpm] of every DOF at a driver speed (default: the operating one)."""
        return self.ratio * (self.driver_rpm if driver_rpm is None else driver_rpm)

    def gear_speed_rpm(self, gear: str, driver_rpm: float | None = None) -> float:
        """Signed speed [rpm] of ``"mesh.pinion"`` or ``"mesh.wheel"``."""
        return self.gear_ratio[gear] * (self.driver_rpm if driver_rpm is None else driver_rpm)

    def mesh_frequency_hz(self, driver_rpm: float | None = None) -> dict[str, float]:
        """Tooth-mesh frequency f_z = z_p |n_p| / 60 [Hz] of every mesh."""
        return {name: teeth * abs(self.gear_speed_rpm(f"{name}.pinion", driver_rpm)) / 60.0
                for name, teeth in self.mesh_teeth.items()}


@located
def kinematics(system: System, *, driver_rpm: float | None = None) -> Kinematics:
    """Speeds of all nodes and gears from the model's ``operation`` section.

    Parameters
    ----------
    system : System
        The assembled model (:func:`torvib.assemble`).
    driver_rpm : float, optional
        Driver speed [rpm]; default the model's operating speed (top of its range).

    Returns
    -------
    Kinematics
        Every DOF's speed per driver speed (``ratio``, signed: n_w = -s n_p z_p / z_w
        across a mesh, theory.md section 4; NaN where the driver does not turn it), every
        mesh gear's ratio, the driver speed [rpm] and the speed range; ``speed_rpm()``,
        ``gear_speed_rpm()`` and ``mesh_frequency_hz()`` (f_z = z_p |n_p| / 60 [Hz]).

    Raises
    ------
    ModelError
        The model has no ``operation`` section, or its meshes lock the train.

    Examples
    --------
    >>> speeds = torvib.kinematics(torvib.assemble(torvib.load("examples/mill-side-drive.yaml")))
    >>> speeds.driver_rpm
    990.0
    >>> round(speeds.gear_speed_rpm("girth_a.wheel"), 2)     # the mill, on the girth gears
    -15.06
    >>> {name: round(f, 1) for name, f in speeds.mesh_frequency_hz().items()}
    {'stage_1': 445.5, 'stage_2a': 123.5, 'stage_2b': 123.5, 'girth_a': 57.2, 'girth_b': 57.2}
    """
    model = system.model
    op = model.operation
    if op is None:
        raise ModelError("the model has no 'operation' section (driver and speed)",
                         path="operation")
    driver = system.nodes.resolve(op.driver, path="operation.driver")
    by_body = propagate(system.n_bodies, list(system.mesh_links), int(system.body[driver]),
                        what="teeth ratios")
    ratio = by_body[system.body]
    gear_ratio, mesh_teeth = {}, {}
    for name, mesh in model.gear_meshes.items():
        p, w = system.layout.mesh_dofs[name]
        across = teeth_ratio(mesh)
        r_p = ratio[p] if p is not None else ratio[w] / across
        r_w = ratio[w] if w is not None else ratio[p] * across
        gear_ratio[f"{name}.pinion"] = float(r_p)
        gear_ratio[f"{name}.wheel"] = float(r_w)
        mesh_teeth[name] = mesh.pinion.teeth
    speed = op.speed_rpm
    if isinstance(speed, SpeedRange):
        speed_range = (speed.min, speed.max)
    else:
        speed_range = None
    return Kinematics(driver=op.driver, driver_rpm=op.nominal_rpm if driver_rpm is None
                      else float(driver_rpm), speed_range_rpm=speed_range, ratio=ratio,
                      gear_ratio=gear_ratio, mesh_teeth=mesh_teeth)
