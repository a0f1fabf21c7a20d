"""The frozen results of the forced response: per element, per check, per contribution."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..fe._static import StaticTorques
from ._loads import HarmonicLoad


@dataclass(frozen=True)
class Contribution:
    """One excitation's share of an element's torque at a speed.

    ``torque_amplitude`` [N m] is |T_j| at the element's critical row (the finite element
    where the combined torque is largest); ``phase_deg`` its phase.
    """

    load: str
    harmonic: int
    order: float | None
    frequency_hz: float
    torque_amplitude: float
    phase_deg: float


@dataclass(frozen=True, eq=False)
class ElementResponse:
    """Vibratory torque of one element over the speeds (arrays: one value per speed).

    Attributes
    ----------
    name, kind : str
        As in modal energies; kind ``"shaft section"``, ``"spring"``, ``"gear mesh"`` or
        ``"damper"``.
    torque_amplitude : numpy.ndarray
        Sum over distinct frequencies of |T_f| [N m] (largest over a section's elements).
    torque_peak : numpy.ndarray or None
        Peak of the synthesised waveform [N m], where the frequencies are multiples of one
        fundamental.
    max_torque_amplitude, speed_at_max_rpm : float
        The maximum over the speed range and the driver speed there; refined over a range:
        the largest local maximum searched from every resonance crossing, torque-table
        breakpoint and local maximum of the evaluated speeds (dynamics.md section 3).
    max_torque_peak : float or None
        The waveform peak at ``speed_at_max_rpm``.
    static_torque : float or None
        |static torque| [N m] from the power (pinion torque for a mesh).
    stress_amplitude, max_stress_amplitude
        Shear stress amplitude tau = SCF |T| (D/2) / Jp [Pa] (shaft sections).
    force_amplitude, max_force_amplitude
        Mesh force amplitude [N] (gear meshes).
    limit : float or None
        The element's limit: allowable shear stress [Pa] (shaft sections), rated vibratory
        torque [N m] (springs), static pinion torque [N m] (gear meshes: a vibratory torque
        at or above it reverses the tooth load).
    contributions : tuple of Contribution
        At ``speed_at_max_rpm``, largest first.
    """

    name: str
    kind: str
    torque_amplitude: np.ndarray
    torque_peak: np.ndarray | None
    max_torque_amplitude: float
    speed_at_max_rpm: float
    max_torque_peak: float | None
    static_torque: float | None
    stress_amplitude: np.ndarray | None
    max_stress_amplitude: float | None
    force_amplitude: np.ndarray | None
    max_force_amplitude: float | None
    limit: float | None
    contributions: tuple[Contribution, ...]

    @property
    def utilisation(self) -> float | None:
        """Max vibratory stress (or torque) over its limit; None without a limit."""
        if self.limit is None:
            return None
        value = self.max_stress_amplitude if self.kind == "shaft section" else \
            self.max_torque_amplitude
        return None if value is None else float(value / self.limit)

    def relative(self) -> np.ndarray | None:
        """Stress (or torque) over the limit at every speed; None without a limit."""
        if self.limit is None:
            return None
        series = self.stress_amplitude if self.kind == "shaft section" else \
            self.torque_amplitude
        return None if series is None else np.asarray(series) / self.limit


@dataclass(frozen=True)
class LimitCheck:
    """One check of an element against its limit (``ok`` False: the check fails)."""

    element: str
    criterion: str
    value: float
    limit: float
    ok: bool
    speed_rpm: float


@dataclass(frozen=True)
class ResonanceCrossing:
    """An excitation line meeting a damped natural frequency within the speed range."""

    excitation: str
    mode: int
    frequency_hz: float
    speed_rpm: float


@dataclass(frozen=True, eq=False)
class Response:
    """Steady-state forced response over the driver speeds (:func:`torvib.response`).

    Attributes
    ----------
    model : str
        The model's name.
    speeds_rpm : numpy.ndarray
        Driver speeds [rpm] of the sweep (the refined maxima lie between them).
    elements : tuple of ElementResponse
    checks : tuple of LimitCheck
    excitations : tuple of HarmonicLoad
    crossings : tuple of ResonanceCrossing
    static : StaticTorques or None
    solver : str
        How Z(omega) x = F was solved (and where frequencies were re-solved by a direct LU
        because their residual exceeded 1e-10, how many).
    residual_max : float
        The worst relative residual ||Z x - F|| / ||F|| [-] of all solutions the response
        took (its backward error: the relative error of a torque is at most about
        cond(Z) times it).
    damping : str
        The damping in the model, and how modes not computed are treated under modal damping.
    undamped : bool
        True where the model has no damping (the response is undamped).
    refined : bool
        Whether the maxima were refined between the speeds (a sweep over a range).
    """

    model: str
    speeds_rpm: np.ndarray
    elements: tuple[ElementResponse, ...]
    checks: tuple[LimitCheck, ...]
    excitations: tuple[HarmonicLoad, ...]
    crossings: tuple[ResonanceCrossing, ...]
    static: StaticTorques | None
    solver: str
    damping: str
    undamped: bool
    refined: bool
    residual_max: float = float("nan")

    def element(self, name: str) -> ElementResponse:
        """The response of the element ``name``."""
        for e in self.elements:
            if e.name == name:
                return e
        raise KeyError(name)

    @property
    def passed(self) -> bool:
        return all(c.ok for c in self.checks)

