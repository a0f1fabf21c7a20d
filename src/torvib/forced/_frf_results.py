"""The frozen result of a frequency response (:func:`torvib.frf`) and its peaks."""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from ..model._frozen import FrozenDict, freeze_fields


@dataclass(frozen=True)
class FrfPeak:
    """The largest value of one curve of a frequency response.

    Attributes
    ----------
    name : str
        The element, or the named node (a disk, the driver, the loaded node).
    value : float
        The peak: torque per unit torque [-] of an element, receptance |x / T| [rad/(N m)]
        of a node.
    frequency_hz : float
        Where it lies [Hz]; between the frequencies of the result where it was refined.
    """

    name: str
    value: float
    frequency_hz: float


def _empty() -> np.ndarray:
    return np.zeros(0)


@dataclass(frozen=True, eq=False)
class FrequencyResponse:
    """Receptance and element torques per unit harmonic torque at one node.

    Attributes
    ----------
    input : str
        The node loaded.
    frequencies_hz : numpy.ndarray
        The frequencies [Hz], ascending for a sweep: its grid with the damped natural
        frequencies in range added.
    labels : tuple of str
        DOF labels.
    receptance : numpy.ndarray
        Complex ``n_dof x n_freq`` [rad/(N m)].
    element_names, element_kinds : tuple of str
    torque_per_unit_torque : numpy.ndarray
        ``n_elements x n_freq``: largest |T| over each element's rows per unit torque [-].
    solver : str
        How Z(omega) x = F was solved (as :attr:`Response.solver`).
    residual_max : float
        The worst relative residual ||Z x - F|| / ||F|| [-] over the frequencies.
    natural_frequencies_hz : numpy.ndarray
        The natural frequencies [Hz] added to a sweep (damped where the damped modes were
        solved, up to 600 DOF); empty for frequencies given one by one.
    natural_modes : tuple of int
        Their mode numbers.
    undamped : bool
        True where the model has no damping (then no natural frequency that the loaded node
        excites lies in a sweep: it is refused).
    named_nodes : dict of str to str
        The named outputs, name -> DOF label: the driver, every disk (at its first node) and
        the loaded node.
    node_peaks : tuple of FrfPeak
        The peak receptance of each named node.
    element_peaks : tuple of FrfPeak
        The peak torque per unit torque of each element (in ``element_names`` order).
    refined : bool
        Whether the peaks were refined between the frequencies (a sweep): exact however
        coarse the grid; otherwise they are the largest values at the frequencies given.
    """

    input: str
    frequencies_hz: np.ndarray
    labels: tuple[str, ...]
    receptance: np.ndarray
    element_names: tuple[str, ...]
    element_kinds: tuple[str, ...]
    torque_per_unit_torque: np.ndarray
    solver: str
    residual_max: float = float("nan")
    natural_frequencies_hz: np.ndarray = field(default_factory=_empty)
    natural_modes: tuple[int, ...] = ()
    undamped: bool = False
    named_nodes: dict[str, str] = field(default_factory=FrozenDict)
    node_peaks: tuple[FrfPeak, ...] = ()
    element_peaks: tuple[FrfPeak, ...] = ()
    refined: bool = False

    def __post_init__(self) -> None:
        freeze_fields(self, "named_nodes", "natural_modes", "node_peaks", "element_peaks")

    def node(self, name: str) -> np.ndarray:
        """The complex receptance [rad/(N m)] of a named node or a DOF label over the
        frequencies."""
        label = self.named_nodes.get(name, name)
        if label not in self.labels:
            raise KeyError(name)
        return self.receptance[self.labels.index(label)]
