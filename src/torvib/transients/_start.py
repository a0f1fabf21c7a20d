"""The initial state of a transient run: at rest, or running steadily (``start: running``).

A running start turns every node at its operating speed and twists the train statically
under the steady torques (the motor's, the resisting ones; harmonic loads and events left
out); a synchronous motor then holds its static torque, from ``operation.power`` or from the
balance of the other torques, and acts as a spring and damper against its rotating field.
"""

from __future__ import annotations

import dataclasses
import warnings
from dataclasses import dataclass

import numpy as np

from ..errors import ModelError, ModelWarning
from ..model._types import Model, TransientSpec
from ._setup import Setup
from ._sources import RPM, Sources


@dataclass(frozen=True, eq=False)
class Start:
    """The state a run starts from.

    Attributes
    ----------
    sources : Sources
        The run's torques (in a running start with the synchronous motor's static torque
        and rotor angle).
    state : numpy.ndarray
        z0 = [q0, q0', 0, 0]: the modal coordinates, their speeds and the two energy states.
    drift : numpy.ndarray or None
        The steady rotation q = drift t of the rigid-body coordinates in a running start
        [1/s] (None: a start from rest).
    """

    sources: Sources
    state: np.ndarray
    drift: np.ndarray | None = None


def initial_state(model: Model, spec: TransientSpec, setup: Setup) -> Start:
    """The state the run starts from, and its sources as they act from it."""
    red = setup.reduction
    r = red.n_kept
    z0 = np.zeros(2 * r + 2)
    if spec.start != "running":
        return Start(sources=setup.sources, state=z0)
    op = model.operation
    assert op is not None  # validation: a running start has operation.speed
    sources = _running(setup.sources, spec, model, setup)
    omega0 = np.nan_to_num(setup.ratio) * float(op.nominal_rpm) * RPM
    w_f0 = omega0[sources.dofs]
    # the static state carries the steady torques: harmonic loads and events excluded
    steady = dataclasses.replace(sources, loads=(), steps=(), faults=())
    force0 = steady.torques(0.0, np.zeros(len(sources.dofs)), w_f0)
    phi_f = setup.phi_f
    flex = ~red.rigid
    q0 = np.zeros(r)
    q0[flex] = (phi_f[:, flex].T @ force0) / red.eigenvalues[flex]
    v0 = red.shapes.T @ (setup.system.mass @ omega0)
    _warn_unbalanced(phi_f[:, ~flex], force0)
    z0[:r], z0[r:2 * r] = q0, v0
    sources = dataclasses.replace(sources, motor_angle0=float((phi_f @ q0)[
        sources.motor_slot]) if sources.motor_slot is not None else 0.0)
    return Start(sources=sources, state=z0, drift=np.where(red.rigid, z0[r:2 * r], 0.0))


def _warn_unbalanced(phi_rigid: np.ndarray, force0: np.ndarray) -> None:
    """Warn where the steady torques accelerate a rigid-body mode: no steady start."""
    rigid_force = phi_rigid.T @ force0
    scale = np.sum(np.abs(force0 * phi_rigid.T), axis=1) if phi_rigid.shape[1] else []
    for j, (f, s) in enumerate(zip(rigid_force, scale, strict=True)):
        if s > 0 and abs(f) > 1e-3 * s:
            warnings.warn(ModelWarning(
                f"the torques at the running state do not balance ({100 * abs(f) / s:.2g} "
                f"% of their sum, rigid-body mode {j + 1}): the train does not start "
                f"steady", path="transient.start"), stacklevel=5)  # the frame calling transient()


def _running(sources: Sources, spec: TransientSpec, model: Model, setup: Setup) -> Sources:
    """Sources for a start from the steady running state: a synchronous motor gives the
    static torque (from operation.power, else the balance of the other torques)."""
    m = spec.motor
    op = model.operation
    if m is None or m.kind != "synchronous":
        return sources
    assert op is not None  # validation: a running start has operation.speed
    driver = setup.driver
    omega = np.nan_to_num(setup.ratio) * float(op.nominal_rpm) * RPM
    if m.synchronous_rpm is not None and abs(op.nominal_rpm - m.synchronous_rpm) > \
            1e-6 * m.synchronous_rpm:
        raise ModelError(f"a synchronous motor runs at its synchronous speed "
                         f"{m.synchronous_rpm:g} rpm, but operation.speed is "
                         f"{op.nominal_rpm:g} rpm", path="transient.start")
    if op.power is not None:
        torque = op.power / omega[driver]
    else:
        w_f = omega[sources.dofs]
        other = dataclasses.replace(sources, motor=None).torques(
            0.0, np.zeros(len(sources.dofs)), w_f)
        if setup.system.n_rigid == 0:
            raise ModelError("a 'running' start of a synchronous motor in a train tied to the "
                             "frame needs operation.power (the static torque)",
                             path="transient.start")
        torque = -float(other @ w_f) / omega[driver]
    return dataclasses.replace(sources, static_motor_torque=float(torque))
