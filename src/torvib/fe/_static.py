"""Static torques from the transmitted power, through the gears (dynamics.md section 4).

The driver's power P at its speed n gives the driver torque T = P / (2 pi n / 60). In a train
tied to the frame (a mill's girth gear), K phi = F with F that torque. In a free train the
power leaves at the ``absorbed`` nodes, node i taking -share_i P / omega_i (omega_i signed,
so that sum T_i omega_i = 0), and K phi = F is solved with one angle of each free part
fixed. The element torques follow from the torque rows.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..errors import ModelError
from ..model._types import Operation
from ._assembly import System
from ._damping import TorqueRows, torque_rows
from ._kinematics import kinematics


@dataclass(frozen=True, eq=False)
class StaticTorques:
    """Static state under the transmitted power.

    Attributes
    ----------
    driver_rpm : float
        Driver speed [rpm] of the state.
    power : float
        Driver power [W].
    load : numpy.ndarray
        Static torque applied at every DOF [N m] (driver +, absorbers -).
    angles : numpy.ndarray
        Static twist angles [rad] (one DOF of each free part held at 0).
    row_torques : numpy.ndarray
        Torque of every torque row [N m] (see :class:`~torvib.fe.TorqueRows`).
    element_torques : dict
        Element name -> the row torque of largest magnitude, signed [N m] (shaft sections,
        springs, gear meshes: the pinion torque; dampers carry none).
    """

    driver_rpm: float
    power: float
    load: np.ndarray
    angles: np.ndarray
    row_torques: np.ndarray
    element_torques: dict[str, float]


def static_torques(system: System, *, power: float | None = None,
                   driver_rpm: float | None = None,
                   rows: TorqueRows | None = None) -> StaticTorques | None:
    """Static torques in every element from ``operation.power`` (and ``absorbed``).

    Parameters
    ----------
    system : System
        The assembled model (:func:`torvib.assemble`).
    power : float, optional
        Driver power [W]; default the model's ``operation.power`` (None there: returns None).
    driver_rpm : float, optional
        Driver speed [rpm]; default the operating speed (the top of a range).
    rows : TorqueRows, optional
        The element torque rows (:func:`torvib.torque_rows`), if already built.

    Returns
    -------
    StaticTorques or None
        The driver speed [rpm] and power [W], the static load [N m] at every DOF, the twist
        angles [rad], the torque of every torque row and, per element, its signed static
        torque [N m] (a mesh: its pinion torque) (dynamics.md section 4). None where the
        model has no ``operation`` section or no power.

    Raises
    ------
    ModelError
        A node that absorbs power is not turned by the driver.

    Examples
    --------
    >>> system = torvib.assemble(torvib.load("examples/mill-side-drive.yaml"))
    >>> static = torvib.static_torques(system)
    >>> static.driver_rpm, static.power
    (990.0, 6000000.0)
    >>> round(static.element_torques["motor_shaft"] / 1e3, 2)   # -P / omega [kN m]
    -57.87
    >>> round(static.element_torques["girth_a"] / 1e3, 1)       # one of the two branches
    158.6
    """
    op = system.model.operation
    if op is None:
        return None
    power = op.power if power is None else power
    if power is None:
        return None
    speeds = kinematics(system, driver_rpm=driver_rpm)
    load = _power_load(system, op, float(power), speeds.speed_rpm() * np.pi / 30.0)
    angles = _static_angles(system, load)
    if rows is None:
        rows = torque_rows(system)
    row_torques = rows.elastic @ angles
    return StaticTorques(driver_rpm=speeds.driver_rpm, power=float(power), load=load,
                         angles=angles, row_torques=row_torques,
                         element_torques=_element_torques(system, rows, row_torques))


def _power_load(system: System, op: Operation, power: float, omega: np.ndarray) -> np.ndarray:
    """The torque [N m] at every DOF: P / omega at the driver, -share P / omega_i at each
    absorbing node (omega signed [rad/s]), so that the powers balance."""
    nodes = system.nodes
    load = np.zeros(system.n_dof)
    driver = nodes.resolve(op.driver, path="operation.driver")
    load[driver] += power / omega[driver]
    for ref, share in op.absorbed.items():
        i = nodes.resolve(ref, path=f"operation.absorbed.{ref}")
        if not np.isfinite(omega[i]) or omega[i] == 0:
            raise ModelError(f"node '{ref}' is not turned by the driver: it cannot absorb "
                             f"power", path=f"operation.absorbed.{ref}")
        load[i] -= share * power / omega[i]
    return load


def _static_angles(system: System, load: np.ndarray) -> np.ndarray:
    """phi [rad] from K phi = F; in a free train with one DOF of each free part held at 0."""
    k = system.stiffness.tocsc()
    free = np.ones(system.n_dof, dtype=bool)
    balanced = load.copy()
    if system.n_rigid:
        shapes = system.rigid_shapes
        m_shapes = system.mass @ shapes
        # Round-off and teeth against pitch-radius ratios leave a tiny imbalance; it is
        # taken as inertial (d'Alembert) load rather than as a reaction at the fixed node.
        for j in range(shapes.shape[1]):
            r = shapes[:, j]
            balanced -= m_shapes[:, j] * (r @ balanced) / (r @ m_shapes[:, j])
            free[int(np.argmax(np.abs(r)))] = False
    angles = np.zeros(system.n_dof)
    from scipy.sparse.linalg import spsolve

    angles[free] = spsolve(k[free][:, free], balanced[free])
    return angles


def _element_torques(system: System, rows: TorqueRows, row_torques: np.ndarray,
                     ) -> dict[str, float]:
    """Element name -> its row torque of largest magnitude, signed (dampers carry none)."""
    element_torques = {}
    for e, (start, stop) in enumerate(rows.spans):
        if stop > start and system.layout.kinds[e] != "damper":
            values = row_torques[start:stop]
            element_torques[system.element_names[e]] = float(
                values[int(np.argmax(np.abs(values)))])
    return element_torques
