"""Frequency response functions: every node's receptance and every element's torque per
unit harmonic torque at one node (dynamics.md section 2).

A sweep gets the damped natural frequencies in its range added (:mod:`._frf_grid`), and the
peak of every element and named node is refined between its frequencies by the bounded
search of the response's maxima (:func:`._peaks.refine`), so that the peaks do not depend on
the grid.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from typing import Any

import numpy as np

from ..errors import ModelWarning
from ..fe._assembly import System
from ..model._origin import located
from ..model._types import Model
from ._engine import Engine
from ._frf_grid import Asked, asked, natural_modes, refuse_exact, refuse_undamped, with_natural
from ._frf_results import FrequencyResponse, FrfPeak
from ._inputs import system_of
from ._peaks import refine as refine_maxima


def named_nodes(system: System, node: str) -> dict[str, int]:
    """The named outputs, name -> DOF: the driver, every disk (its first node) and the loaded
    node, in that order, each name once."""
    model, nodes = system.model, system.nodes
    named: dict[str, int] = {}
    if model.operation is not None and model.operation.driver:
        driver = model.operation.driver
        named[driver] = nodes.resolve(driver, path="operation.driver")
    for name, disk in model.disks.items():
        if name not in named:
            named[name] = nodes.index[name] if disk.at is None else \
                nodes.resolve(disk.at[0], path=f"disks.{name}.at")
    dof = nodes.resolve(node, path="--frf")
    if node not in named and dof not in named.values():
        named[node] = dof
    return named


class _Curves:
    """The element torques and the named nodes' receptances (``named``: name -> DOF) per unit
    torque at ``dof``, at any frequency (cached: the peak searches of several curves share
    their first steps)."""

    def __init__(self, engine: Engine, dof: int, named: dict[str, int]) -> None:
        self.engine, self.dof, self.names = engine, dof, named
        self.named = list(named.values())
        self._cache: dict[float, np.ndarray] = {}

    def solve(self, f: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """(receptance ``n_dof x len(f)``, element torques ``n_elements x len(f)``)."""
        engine = self.engine
        omega = 2 * np.pi * f
        loads = np.zeros((engine.system.n_dof, len(f)), dtype=complex)
        loads[self.dof] = 1.0
        x = engine.solve(omega, loads)
        return x, engine.per_element(np.abs(engine.rows.torques(x, omega)))

    def values(self, x: np.ndarray, torque: np.ndarray) -> np.ndarray:
        """Every curve: the element torques, then the named nodes' |x|."""
        return np.vstack([torque, np.abs(x[self.named])])

    def at(self, f: np.ndarray) -> np.ndarray:
        """Every curve at the frequencies ``f`` [Hz], ``(n_curves, len(f))``, each frequency
        solved once (the peak search probes a frequency more than once)."""
        keys = [float(v) for v in np.atleast_1d(f)]
        new = [k for k in dict.fromkeys(keys) if k not in self._cache]
        if new:
            x, torque = self.solve(np.array(new))
            for k, column in zip(new, self.values(x, torque).T, strict=True):
                self._cache[k] = column
        return np.column_stack([self._cache[k] for k in keys])


def _peaks(f: np.ndarray, values: np.ndarray, at: Callable[[np.ndarray], np.ndarray] | None,
           added: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """(peak, frequency there) of every curve: refined by ``at`` where given, searching from
    every sampled local maximum and from every natural frequency ``added`` to the grid."""
    if at is None or len(f) < 2:
        return values.max(axis=1), f[np.argmax(values, axis=1)]
    marks = np.flatnonzero(np.isin(f, added))
    return refine_maxima(at, f, values, marks)


def _warn_incomplete(engine: Engine, high: float) -> None:
    """Warn where the computed modes end below a sweep's top: peaks above may be missed."""
    modes = engine.modes
    if len(modes.eigenvalues) == engine.system.n_free:
        return
    top = float(modes.frequencies_hz[-1])
    if top < high:
        warnings.warn(ModelWarning(
            f"only the lowest {len(modes.eigenvalues)} modes are computed (up to {top:.4g} "
            f"Hz): the natural frequencies above, up to the sweep's {high:g} Hz, are not on "
            f"the grid (peaks may fall between its frequencies; under modal damping those "
            f"modes are undamped); give n_modes to compute more"), stacklevel=3)


def _frequencies(engine: Engine, dof: int, node: str, wanted: Asked, refined: bool
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(frequencies to solve [Hz], mode numbers and natural frequencies added [Hz]): where
    ``refined``, those of the modes in range that have damping, after refusing an undamped
    mode that ``node`` excites; and any frequency on an undamped mode refused."""
    f = wanted.values
    numbers, added = np.zeros(0, dtype=int), np.zeros(0)
    if refined:
        low, high = wanted.sweep or (float(f.min()), float(f.max()))
        found = natural_modes(engine, dof, low, high)
        refuse_undamped(found, node, (low, high), engine.undamped)
        numbers, added = found.numbers[~found.undamped], found.frequency_hz[~found.undamped]
        f = with_natural(f if wanted.sweep else np.unique(f), added)
        _warn_incomplete(engine, high)
    refuse_exact(f, natural_modes(engine, dof, float(f.min()), float(f.max()), damped=False))
    return f, numbers, added


def _result(curves: _Curves, node: str, f: np.ndarray, refined: bool, numbers: np.ndarray,
            added: np.ndarray) -> FrequencyResponse:
    """The response at ``f`` [Hz] with every curve's peak (refined between the frequencies
    where ``refined``), the modes ``numbers`` and natural frequencies ``added`` [Hz]."""
    engine, named = curves.engine, curves.names
    system = engine.system
    x, torque = curves.solve(f)
    best, where = _peaks(f, curves.values(x, torque), curves.at if refined else None,
                         np.asarray(added, dtype=float))
    names = tuple(system.element_names[e] for e in engine.elements)
    peaks = [FrfPeak(n, float(v), float(w))
             for n, v, w in zip([*names, *named], best, where, strict=True)]
    return FrequencyResponse(
        input=node, frequencies_hz=f, labels=system.dof_labels, receptance=x,
        element_names=names, element_kinds=tuple(system.layout.kinds[e] for e in engine.elements),
        torque_per_unit_torque=torque, solver=engine.solver_text,
        residual_max=engine.log.residual_max, natural_frequencies_hz=added,
        natural_modes=tuple(int(n) for n in numbers), undamped=engine.undamped,
        named_nodes={name: system.dof_labels[d] for name, d in named.items()},
        element_peaks=tuple(peaks[:len(names)]), node_peaks=tuple(peaks[len(names):]),
        refined=refined)


@located
def frf(system_or_model: System | Model, node: str, frequencies_hz: Any, *,
        method: str = "auto", n_modes: int | None = None,
        refine: bool | None = None) -> FrequencyResponse:
    """Receptance and element torques per unit harmonic torque at one node.

    Solves Z(omega) x = e_node, Z = K + i H + i omega C - omega^2 M, as :func:`torvib.response`
    does (same damping, same solvers, each solution checked by its residual; dynamics.md
    section 2). Receptance reciprocity holds: Z is complex symmetric. A sweep gets the damped
    natural frequencies in its range added and its peaks refined between the frequencies.

    Parameters
    ----------
    system_or_model : System or Model
        A model (assembled here) or an assembled system.
    node : str
        The node the unit torque acts on (a disk, or ``shaft.i``).
    frequencies_hz : array_like or tuple
        Frequencies [Hz], each finite and above 0 Hz: an array (evaluated as given), or a
        sweep ``(low, high, n)`` of n evenly spaced frequencies.
    method : str
        The solver, as in :func:`torvib.response`.
    n_modes : int, optional
        Undamped modes to compute (modal damping, modal superposition).
    refine : bool, optional
        Add the natural frequencies within the frequencies' range and refine each curve's
        peak between them; default True for a sweep, False for an array.

    Returns
    -------
    FrequencyResponse
        The complex receptance x / T [rad/(N m)] of every DOF at every frequency, each
        element's largest torque per unit torque [-], the natural frequencies added [Hz], the
        peak of every element and named node (driver, disks) with its frequency, the solver
        and its worst residual.

    Raises
    ------
    ModelError
        No such node; a sweep over, or a frequency on, the natural frequency of an undamped
        mode that ``node`` excites (its receptance is infinite).
    ArgumentError
        A frequency not finite or at or below 0 Hz; a bad sweep (low, high, n).

    Examples
    --------
    One inertia J = 2 kg m^2 on a spring k = 8e5 N m/rad, loss factor 0.05: at its natural
    frequency k |x| / T = 1 / eta.

    >>> model = torvib.model_from_dict({"name": "one", "disks": {"j": {"inertia": 2.0}},
    ...     "springs": {"k": {"between": ["j", "ground"], "stiffness": 8e5,
    ...                       "loss_factor": 0.05}}})
    >>> h = torvib.frf(model, "j", [(8e5 / 2.0) ** 0.5 / (2 * 3.141592653589793)])
    >>> f"{8e5 * abs(h.receptance[0, 0]):.6g}", h.residual_max < 1e-10
    ('20', True)

    A sweep of the mill finds the first peak between frequencies 0.5 Hz apart:

    >>> mill = torvib.load("examples/mill-side-drive.yaml")
    >>> h = torvib.frf(mill, "motor", (1.0, 20.0, 39))
    >>> peak = h.element_peaks[h.element_names.index("intermediate.sections.2")]
    >>> f"{peak.value:.3g} at {peak.frequency_hz:.3g} Hz", h.natural_modes
    ('50 at 7.15 Hz', (1,))
    """
    system = system_of(system_or_model)
    dof = system.nodes.resolve(node, path="--frf")
    wanted = asked(frequencies_hz)
    engine = Engine(system, method=method, n_modes=n_modes, need_loads=False)
    refined = wanted.sweep is not None if refine is None else bool(refine)
    f, numbers, added = _frequencies(engine, dof, node, wanted, refined)
    named = named_nodes(system, node)
    return _result(_Curves(engine, dof, named), node, f, refined, numbers, added)
