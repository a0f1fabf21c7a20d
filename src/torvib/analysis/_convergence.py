"""Discretisation error of the eigenfrequencies (shaft elements), estimated by Richardson.

The consistent-mass two-node shaft element is O(h^2) in frequency: f_h = f + C h^2 + ...
(theory.md section 2; for a wave of wavenumber kappa, omega_h / omega = 1 + (kappa h)^2 / 24).
Re-solving with every shaft element halved gives f_{h/2}; the two eliminate C:

    f  ~  f_{h/2} + (f_{h/2} - f_h) / 3,     error of f_h  ~  (f_h - f) / f.

Modes of the two models are paired by shape (MAC on the nodes both share), not by number.
Sections to refine are those whose elements carry the most of a mode's element error:
energy share times (omega h / c)^2 / 24, with c = sqrt(G / rho).
"""

from __future__ import annotations

import math
import warnings
from dataclasses import dataclass

import numpy as np

from ..errors import ModelWarning
from ..fe._assembly import System, assemble
from ..model._discretise import doubled
from ..model._records import Tabular
from ._modal import Modes, modal
from ._pairing import mac

DEFAULT_TOLERANCE = 0.01
"""Relative frequency error (1 %) a checked mode may carry before a warning, where the model
sets no ``discretisation.max_frequency_error``: a tenth of the usual 10 % separation margin.
A mode whose verdict changes at the converged frequency gets a warning at any error."""


@dataclass(frozen=True, eq=False)
class Convergence(Tabular):
    """Estimated discretisation error of some modes.

    Attributes
    ----------
    modes : tuple of int
        1-based mode numbers estimated.
    frequencies_hz : numpy.ndarray
        f_h [Hz], the model as given.
    refined_hz : numpy.ndarray
        f_{h/2} [Hz], every shaft element halved (paired by shape).
    extrapolated_hz : numpy.ndarray
        Richardson's estimate of the converged frequency [Hz].
    relative_error : numpy.ndarray
        (f_h - f_extrapolated) / f_extrapolated: the error of the model as given.
    pairing_mac : numpy.ndarray
        MAC of each mode with its refined counterpart (on the shared nodes).
    sections : tuple of tuple of str
        Per mode, the shaft sections (``shafts.input.sections.1``) to refine, worst first.
    tolerance : float
        The relative error a mode may have (``discretisation.max_frequency_error``).
    """

    modes: tuple[int, ...]
    frequencies_hz: np.ndarray
    refined_hz: np.ndarray
    extrapolated_hz: np.ndarray
    relative_error: np.ndarray
    pairing_mac: np.ndarray
    sections: tuple[tuple[str, ...], ...]
    tolerance: float

    @property
    def exceeded(self) -> tuple[int, ...]:
        """The modes whose estimated error exceeds the tolerance."""
        return tuple(n for n, e in zip(self.modes, self.relative_error, strict=True)
                     if abs(e) > self.tolerance)

    def error_of(self, mode: int) -> float:
        """The estimated relative error of a 1-based mode."""
        return float(self.relative_error[self.modes.index(mode)])

    def __repr__(self) -> str:
        return self.short_repr()

    def summary(self) -> str:
        worst = float(np.max(np.abs(self.relative_error))) if self.modes else 0.0
        return (f"{len(self.modes)} modes, worst error {100 * worst:.3g} %, "
                f"{len(self.exceeded)} above {100 * self.tolerance:g} %")

    def records(self) -> list[dict]:
        """One row a mode."""
        return [{"mode": n, "frequency_hz": float(self.frequencies_hz[k]),
                 "halved_hz": float(self.refined_hz[k]),
                 "extrapolated_hz": float(self.extrapolated_hz[k]),
                 "relative_error": float(self.relative_error[k]),
                 "sections": ", ".join(self.sections[k])} for k, n in enumerate(self.modes)]


def _shared_rows(system: System, refined: System) -> np.ndarray:
    """Row of the refined model for each DOF of the original (the same physical node)."""
    model, index = system.model, refined.nodes.index
    rows = []
    for label in system.dof_labels:
        shaft, _, k = label.rpartition(".")
        if shaft in model.shafts:
            # node k of the original is node 2k of the doubled shaft
            rows.append(index[f"{shaft}.{2 * int(k)}"])
        else:
            rows.append(index[label])
    return np.array(rows, dtype=np.intp)


def _section_errors(modes: Modes, i: int) -> list[tuple[str, float]]:
    """(section element name, energy share x (omega h / c)^2 / 24) for mode index i."""
    model = modes.system.model
    omega = float(modes.omega[i])
    names = modes.system.element_names
    share = 0.5 * (modes.strain_energy[i] + modes.kinetic_energy[i])
    position = {name: e for e, name in enumerate(names)}
    out = []
    for shaft_name, shaft in model.shafts.items():
        material = model.materials[shaft.material]
        c = math.sqrt(material.shear_modulus / material.density)
        for index, section in enumerate(shaft.sections):
            name = f"{shaft_name}.sections.{index}"
            h = section.length / section.elements
            out.append((name, float(share[position[name]]) * (omega * h / c) ** 2 / 24.0))
    return sorted(out, key=lambda x: (-x[1], x[0]))


def _to_refine(modes: Modes, i: int) -> tuple[str, ...]:
    errors = _section_errors(modes, i)
    total = sum(e for _, e in errors)
    if total <= 0:
        return ()
    picked, covered = [], 0.0
    for name, e in errors:
        if covered >= 0.8 * total or len(picked) == 3:
            break
        picked.append(f"shafts.{name}")
        covered += e
    return tuple(picked)


def convergence(modes: Modes, *, numbers=None, tolerance: float | None = None) -> Convergence:
    """Estimate the discretisation error of modes by re-solving with elements doubled.

    Parameters
    ----------
    modes
        The modes of the model as given (:func:`torvib.modal`).
    numbers
        1-based modes to estimate; default every flexible mode computed.
    tolerance
        Relative error allowed; default the model's ``discretisation.max_frequency_error``,
        else :data:`DEFAULT_TOLERANCE`.

    Returns
    -------
    Convergence
    """
    system = modes.system
    if tolerance is None:
        tolerance = system.model.max_frequency_error or DEFAULT_TOLERANCE
    if numbers is None:
        numbers = [int(n) for n in modes.numbers if not modes.rigid[n - 1]]
    numbers = tuple(int(n) for n in numbers)
    refined_system = assemble(doubled(system.model))
    count = min(refined_system.n_dof, max([*numbers, 0]) + 2 * refined_system.n_rigid + 8)
    refined = modal(refined_system, n_modes=max(count, 1))
    rows = _shared_rows(system, refined_system)
    index = np.array(numbers, dtype=np.intp) - 1
    values = mac(modes.shapes[:, index], refined.shapes[rows, :], system.mass)
    values[:, refined.rigid] = 0.0
    # Each mode's counterpart: the assignment of largest total MAC (as in tuning).
    from scipy.optimize import linear_sum_assignment  # slow to import: only here

    f_h = modes.frequencies_hz[index]
    counterpart = np.zeros(len(index), dtype=np.intp)
    picked_rows, picked_cols = linear_sum_assignment(-values)
    counterpart[picked_rows] = picked_cols
    f_half = refined.frequencies_hz[counterpart]
    extrapolated = f_half + (f_half - f_h) / 3.0
    with np.errstate(divide="ignore", invalid="ignore"):
        error = np.where(extrapolated > 0, (f_h - extrapolated) / extrapolated, 0.0)
    sections = tuple(_to_refine(modes, i) for i in index)
    return Convergence(modes=numbers, frequencies_hz=f_h, refined_hz=f_half,
                       extrapolated_hz=extrapolated, relative_error=error,
                       pairing_mac=values[np.arange(len(index)), counterpart],
                       sections=sections, tolerance=float(tolerance))


def _verdict_changes(resonance, mode: int, frequency_hz: float) -> bool:
    """Whether a checked mode's verdict differs at another frequency (the converged one)."""
    from ._resonance import passes, separation_margin

    check = resonance.check_of(mode)
    if check is None:
        return False
    exc = resonance.excitations
    shift = frequency_hz - check.frequency_hz
    margins = separation_margin(check.low_hz + shift, check.high_hz + shift, exc.low_hz,
                                exc.high_hz)
    ok = bool(np.all(passes(margins, resonance.separation_margin)))
    return ok != check.ok


def convergence_warnings(result: Convergence, *, resonance=None,
                         source: str | None = None) -> None:
    """Issue a :class:`~torvib.errors.ModelWarning` per mode whose estimated error exceeds
    the tolerance, or (given the ``resonance`` check) whose verdict changes at the converged
    frequency; each names the sections to refine."""
    for k, n in enumerate(result.modes):
        error = float(result.relative_error[k])
        flips = resonance is not None and _verdict_changes(resonance, n,
                                                           float(result.extrapolated_hz[k]))
        if abs(error) <= result.tolerance and not flips:
            continue
        sections = result.sections[k]
        refine = (", ".join(s.removeprefix("shafts.") for s in sections)
                  if sections else "the shafts")
        why = ("; its verdict changes at the converged frequency" if flips else "")
        warnings.warn(ModelWarning(
            f"mode {n} ({result.frequencies_hz[k]:.2f} Hz) is not converged: with every "
            f"shaft element halved it moves to {result.refined_hz[k]:.2f} Hz, an estimated "
            f"discretisation error of {100 * error:+.2f} % (tolerance "
            f"{100 * result.tolerance:g} %){why}; refine {refine} (more 'elements', or "
            f"'elements: auto')",
            path=(sections[0] + ".elements") if sections else None, source=source),
            stacklevel=2)
