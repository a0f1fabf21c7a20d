"""From the integrated modal state to the run's outputs: element torques and node speeds.

An element's torque is that of its own stiffness and damping (dynamics.md 5): with the
static correction, T = E (Phi_r q + G_res T_f) + D q', E the elastic torque rows, D the
damping rows (its viscous damping, and its loss factor as eta / omega_e times E), G_res the
residual flexibility at the forced DOFs and T_f the torques there; signed in the driving
sense, so that an element carries positive torque where the driver's torque accelerates the
train. Between samples, a short re-integration on a fine grid (:func:`window`) refines peaks.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from ..fe._damping import TorqueRows, torque_rows
from ._damping import RunDamping
from ._integrator import Equations, Solver, integrate
from ._reduce import Reduction
from ._setup import Setup
from ._sources import RPM

WINDOW_POINTS = 41
"""Points of the fine grid a window re-integrates over two sample intervals."""


@dataclass(frozen=True, eq=False)
class ElementTorques:
    """The element torque rows of the integrated state: T = q E_q + T_f E_f + q' D (rows
    ``rows``), times ``sense`` (+1 or -1 per row, the driving sense)."""

    rows: TorqueRows
    elastic: np.ndarray
    residual: np.ndarray
    damping: np.ndarray
    sense: np.ndarray

    def at(self, q: np.ndarray, v: np.ndarray, forces: np.ndarray) -> np.ndarray:
        """Row torques [N m] (``n x n_rows``) of modal coordinates q, speeds v and forced
        torques ``forces`` at n times."""
        torques = q @ self.elastic.T + forces @ self.residual.T + v @ self.damping.T
        return torques * self.sense[None, :]


def element_torques(setup: Setup, damping: RunDamping) -> ElementTorques:
    """The element torque rows of a run's integrated modes, with their driving sense."""
    system, red = setup.system, setup.reduction
    phi = red.shapes
    rows = torque_rows(system, damping.matrices)
    omega_e = damping.omega_e[rows.element]
    with np.errstate(divide="ignore", invalid="ignore"):
        row_scale = np.where(np.isfinite(omega_e) & (rows.loss_factor > 0),
                             rows.loss_factor / omega_e, 0.0)
    elastic = np.asarray(rows.elastic @ phi)
    residual = np.asarray(rows.elastic @ red.residual)
    row_damping = np.asarray(rows.viscous @ phi) + row_scale[:, None] * elastic
    row_damping[:, red.rigid] = 0.0  # damping acts on the vibration alone (_damping.py)
    sense = _driving_sense(rows, red, int(setup.sources.dofs[0]), len(system.element_names))
    return ElementTorques(rows=rows, elastic=elastic, residual=residual, damping=row_damping,
                          sense=sense[rows.element])


def _driving_sense(rows: TorqueRows, red: Reduction, driver: int, n_elements: int,
                   ) -> np.ndarray:
    """+1 or -1 per element: the sign that makes its torque positive where the driver's
    torque (at forced DOF 0, ``driver``) accelerates the train (or, tied to the frame,
    loads it statically)."""
    slot = 0  # the driver is the first forced DOF
    flex = ~red.rigid
    x = red.shapes[:, flex] @ (red.shapes[driver, flex] / red.eigenvalues[flex])
    x = x + red.residual[:, slot]
    t = rows.elastic @ x
    out = np.ones(n_elements)
    for e, (start, stop) in enumerate(rows.spans):
        if stop > start:
            values = t[start:stop]
            big = values[int(np.argmax(np.abs(values)))]
            if abs(big) > 1e-9 * max(np.max(np.abs(t)), 1e-300) and big < 0:
                out[e] = -1.0
    return out


@dataclass(frozen=True, eq=False)
class Sampled:
    """The run at its output times.

    Attributes
    ----------
    times : numpy.ndarray
        The output times [s].
    states : numpy.ndarray
        ``n_samples x (2 r + 2)``: the integrated states there.
    q, v : numpy.ndarray
        ``n_samples x r``: the modal coordinates (drift added back) and their speeds.
    torques : numpy.ndarray
        ``n_samples x n_rows``: the element torque rows [N m], in the driving sense.
    speeds_rpm : numpy.ndarray
        ``n_samples x n_dof``: every node's speed [rpm].
    """

    times: np.ndarray
    states: np.ndarray
    q: np.ndarray
    v: np.ndarray
    torques: np.ndarray
    speeds_rpm: np.ndarray


def forced_torques(eq: Equations, phi_f: np.ndarray, times: np.ndarray, q: np.ndarray,
                   v: np.ndarray) -> np.ndarray:
    """The torques [N m] at the forced DOFs (``n x n_forced``) at n times and states."""
    return np.array([eq.sources.torques(t, phi_f @ qi, phi_f @ vi)
                     for t, qi, vi in zip(times, q, v, strict=True)])


def sampled(eq: Equations, setup: Setup, out: ElementTorques, times: np.ndarray,
            states: np.ndarray) -> Sampled:
    """The outputs of the integrated ``states`` at their ``times``."""
    r = eq.r
    q, v = eq.angles(times, states), states[:, r:2 * r]
    forces = forced_torques(eq, setup.phi_f, times, q, v)
    return Sampled(times=times, states=states, q=q, v=v, torques=out.at(q, v, forces),
                   speeds_rpm=v @ setup.reduction.shapes.T / RPM)


@dataclass(frozen=True, eq=False)
class Window:
    """A re-integration on a fine grid: ``times`` [s], row ``torques`` [N m] and the
    driver's speed ``driver_rpm`` there."""

    times: np.ndarray
    torques: np.ndarray
    driver_rpm: np.ndarray


def windows(eq: Equations, solver: Solver, setup: Setup, out: ElementTorques,
            run: Sampled) -> Callable[[int], Window | None]:
    """``window(k)``: the run re-integrated from sample k - 1 to k + 1 on a fine grid (None
    where that interval is empty); each window is integrated once."""
    made: dict[int, Window | None] = {}
    phi_f, driver_row = setup.phi_f, setup.reduction.shapes[setup.driver]
    times, states, r = run.times, run.states, eq.r

    def refine(k: int) -> Window | None:
        a, b = times[max(k - 1, 0)], times[min(k + 1, len(times) - 1)]
        if b <= a:
            return None
        grid = np.linspace(a, b, WINDOW_POINTS)
        # one state per grid point (integrate), a breakpoint inside the window or not
        _, zs, _ = integrate(eq, solver, a, b, states[max(k - 1, 0)], grid)
        qs, vs = eq.angles(grid, zs), zs[:, r:2 * r]
        fs = forced_torques(eq, phi_f, grid, qs, vs)
        return Window(times=grid, torques=out.at(qs, vs, fs), driver_rpm=vs @ driver_row / RPM)

    def window(k: int) -> Window | None:
        if k not in made:
            made[k] = refine(k)
        return made[k]

    return window
