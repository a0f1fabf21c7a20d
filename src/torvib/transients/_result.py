"""The frozen results of a transient run."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..model._frozen import freeze_fields
from ..model._types import Model


@dataclass(frozen=True)
class ElementPeak:
    """What one element carried in the run (torques in N m, signed in the driving sense).

    ``max_torque`` / ``min_torque`` with their times [s] and the driver's speed then [rpm];
    ``reversals``: sign changes of the torque beyond 0.1 % of its peak; ``max_stress`` [Pa]:
    SCF |T|max (D/2) / Jp for a shaft section; ``damage_per_event`` (Miner) and
    ``allowable_events`` for a shaft section whose material has an S-N curve (None
    otherwise; ``allowable_events`` None also where no cycle does damage);
    ``final_torque`` at the end of the run.
    """

    name: str
    kind: str
    max_torque: float
    time_of_max_s: float
    speed_at_max_rpm: float
    min_torque: float
    time_of_min_s: float
    speed_at_min_rpm: float
    reversals: int
    final_torque: float
    max_stress: float | None = None
    damage_per_event: float | None = None
    allowable_events: float | None = None

    @property
    def peak_torque(self) -> float:
        """max(|max_torque|, |min_torque|) [N m]."""
        return max(abs(self.max_torque), abs(self.min_torque))


@dataclass(frozen=True)
class TransientCheck:
    """One limit check: ``criterion`` is ``rated_torque`` (a spring's peak torque [N m]),
    ``allowable_transient_shear_stress`` (a shaft section's peak stress [Pa]) or
    ``events_required`` (the allowable number of events); ``value`` against ``limit``."""

    element: str
    criterion: str
    value: float
    limit: float
    ok: bool


@dataclass(frozen=True, eq=False)
class Transient:
    """A transient run (:func:`torvib.transient`).

    Attributes
    ----------
    model : Model
    case : str or None
        The case of the ``transient`` section that was run (None: the section itself).
    times : numpy.ndarray
        Sample times [s] (the ``output_step``, and the final time).
    dof_labels : tuple of str
        Node labels (with the ground gears' node, where they turn).
    node_speeds_rpm : numpy.ndarray
        ``n_samples x n_dof`` [rpm].
    driver_speed_rpm : numpy.ndarray
        The driver's speed [rpm] at each sample.
    element_names, element_kinds : tuple of str
        The elements that carry torque (shaft sections, springs, gear meshes, dampers).
    element_torques : numpy.ndarray
        ``n_samples x n_elements`` [N m]: elastic plus own damping torque, signed in the
        driving sense; a shaft section's is that of its most loaded finite element.
    elements : tuple of ElementPeak
    checks : tuple of TransientCheck
    final_time_s : float
    stopped_by : str
        ``"until"`` or ``"duration"``.
    time_to_until_s : float or None
    reference_rpm : float
        The driver's synchronous (or operating) speed that ``until`` refers to.
    method : str
        The integration method, in words.
    damping : str
        How the damping was applied, in words (loss factors: equivalent viscous).
    cutoff_hz : float
        Highest eigenfrequency integrated dynamically; the modes above respond quasi-statically.
    modes_integrated, modes_total : int
    energy : dict
        Work in, kinetic, strain and dissipated energy at the end [J] (of the integrated
        modes) and the relative balance error.
    rtol : float
    loads : tuple of str
        The torque loads of the model's ``loads`` section that acted in the run.
    events_not_applied : tuple of str
        The events of the run that start at or after its end (a ``duration`` given to the
        call, or ``until`` reached first): they never acted, and the checks do not cover
        them.
    """

    model: Model
    case: str | None
    times: np.ndarray
    dof_labels: tuple[str, ...]
    node_speeds_rpm: np.ndarray
    driver_speed_rpm: np.ndarray
    element_names: tuple[str, ...]
    element_kinds: tuple[str, ...]
    element_torques: np.ndarray
    elements: tuple[ElementPeak, ...]
    checks: tuple[TransientCheck, ...]
    final_time_s: float
    stopped_by: str
    time_to_until_s: float | None
    reference_rpm: float
    method: str
    damping: str
    cutoff_hz: float
    modes_integrated: int
    modes_total: int
    energy: dict
    rtol: float
    loads: tuple[str, ...] = ()
    events_not_applied: tuple[str, ...] = ()

    def __post_init__(self) -> None:
        freeze_fields(self, "energy")

    @property
    def ok(self) -> bool:
        """Whether every check passed."""
        return all(c.ok for c in self.checks)

    def element(self, name: str) -> ElementPeak:
        """The peak record of one element by name."""
        for e in self.elements:
            if e.name == name:
                return e
        raise KeyError(name)

    def torque(self, name: str) -> np.ndarray:
        """The torque history [N m] of one element."""
        return self.element_torques[:, self.element_names.index(name)]
