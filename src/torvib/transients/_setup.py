"""The set-up of a transient run: the system, its driver, the sources and the reduced basis.

The driver is the motor's node, else ``operation.driver``, else the first forced node; its
reference speed (synchronous, else operating) sets the scale of ``until`` and of the sign
band of resisting torques. The modes are integrated up to a cutoff of
:data:`CUTOFF_FACTOR` times the highest forcing frequency, at least
:data:`CUTOFF_FLOOR_HZ` (``modes_up_to`` overrides it); the rest respond quasi-statically
(:mod:`torvib.transients._reduce`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ModelError
from ..fe._assembly import System
from ..fe._kinematics import kinematics
from ..model._types import Model, TransientSpec
from ._reduce import Reduction, prepare, reduce
from ._sources import Sources, build_sources

CUTOFF_FACTOR = 5.0
"""Default cutoff: this many times the highest forcing frequency ..."""

CUTOFF_FLOOR_HZ = 500.0
"""... and at least this [Hz]."""


@dataclass(frozen=True, eq=False)
class Setup:
    """What a run integrates.

    Attributes
    ----------
    system : System
        The assembled model (with its turning ground gears).
    driver : int
        The driver's DOF.
    reference_rpm : float
        The driver's reference speed [rpm] (synchronous, else operating, else 1).
    ratio : numpy.ndarray
        Speed of every DOF per driver speed (NaN where the driver does not turn it).
    sources : Sources
        The torques, at the forced DOFs (the driver's first).
    forcing_hz : float
        The highest frequency of the torques [Hz].
    reduction : Reduction
        The integrated modes and the static correction of the others.
    """

    system: System
    driver: int
    reference_rpm: float
    ratio: np.ndarray
    sources: Sources
    forcing_hz: float
    reduction: Reduction

    @property
    def phi_f(self) -> np.ndarray:
        """The integrated modes' rows at the forced DOFs (``n_forced x r``)."""
        return self.reduction.shapes[self.sources.dofs]


def set_up(model: Model, spec: TransientSpec) -> Setup:
    """Assemble the run's system, find its driver, collect its sources and reduce it."""
    system = prepare(model)
    if spec.start == "running" and system.n_rigid == 0:
        raise ModelError("a 'running' start needs a train free to turn, but this one is tied "
                         "to the frame (springs or gears on the ground); a driven machine "
                         "modelled as the frame turns with 'ground_gears'",
                         path="transient.start")

    def resolve(ref: str, path: str) -> int:
        return system.nodes.resolve(ref, path=path)

    op = model.operation
    driver = None
    if spec.motor is not None and spec.motor.at is not None:
        driver = resolve(spec.motor.at, "transient.motor.at")
    elif op is not None:
        driver = resolve(op.driver, "operation.driver")
    reference_rpm = _reference_rpm(spec, model)
    ratio = _ratio(system, driver) if driver is not None else np.full(system.n_dof, np.nan)
    sources = build_sources(spec, model, resolve, driver=driver, ratio=ratio,
                            reference_rpm=reference_rpm)
    if not len(sources.dofs):
        raise ModelError("the run has no torque: give a motor, resisting torques or events",
                         path="transient")
    if driver is None:
        driver = int(sources.dofs[0])
    max_rpm = reference_rpm * max(1.0, spec.until_speed or 1.0)
    forcing_hz = sources.forcing_frequency_hz(max_rpm)
    cutoff = spec.modes_up_to_hz or max(CUTOFF_FACTOR * forcing_hz, CUTOFF_FLOOR_HZ)
    return Setup(system=system, driver=driver, reference_rpm=reference_rpm, ratio=ratio,
                 sources=sources, forcing_hz=forcing_hz,
                 reduction=reduce(system, sources.dofs, cutoff))


def _reference_rpm(spec: TransientSpec, model: Model) -> float:
    """The driver's reference speed [rpm]: the motor's synchronous speed, else the
    operating speed, else 1."""
    motor = spec.motor
    if motor is not None and motor.synchronous_rpm is not None:
        return motor.synchronous_rpm
    if model.operation is not None and model.operation.speed_rpm is not None:
        return float(model.operation.nominal_rpm)
    return 1.0


def _ratio(system: System, driver: int) -> np.ndarray:
    """Speed of every DOF per driver speed (NaN where the driver does not turn it)."""
    if system.model.operation is not None:
        return kinematics(system).ratio
    shapes = system.rigid_shapes
    for j in range(shapes.shape[1]):
        if shapes[driver, j] != 0:
            ratio = shapes[:, j] / shapes[driver, j]
            return np.where(ratio != 0, ratio, np.nan)
    return np.full(system.n_dof, np.nan)
