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
from collections.abc import Iterable
from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from ..errors import ModelWarning
from ..fe._assembly import System, assemble
from ..model._discretise import doubled
from ..model._records import Tabular
from ._modal import Modes, modal
from ._pairing import mac

if TYPE_CHECKING:
    from ._resonance_result import Resonance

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
    picked: list[str] = []
    covered = 0.0
    for name, e in errors:
        if covered >= 0.8 * total or len(picked) == 3:
            break
        picked.append(f"shafts.{name}")
        covered += e
    return tuple(picked)


def _greedy_pairs(score: np.ndarray) -> np.ndarray:
    """For each row, a distinct column: the highest remaining score first."""
    counterpart = np.zeros(score.shape[0], dtype=np.intp)
    rows_done: set[int] = set()
    cols_done: set[int] = set()
    for flat in np.argsort(-score, axis=None, kind="stable"):
        row, col = divmod(int(flat), score.shape[1])
        if row in rows_done or col in cols_done:
            continue
        counterpart[row] = col
        rows_done.add(row)
        cols_done.add(col)
        if len(rows_done) == score.shape[0]:
            break
    return counterpart


def convergence(modes: Modes, *, numbers: Iterable[int] | None = None,
                tolerance: float | None = None) -> Convergence:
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
    weight = system.dense()[1] if modes.solver == "dense" else system.mass  # no sparse M
    values = mac(modes.shapes[:, index], refined.shapes[rows, :], weight)
    values[:, refined.rigid] = 0.0
    # Each mode's counterpart: pairs taken greedily, best score first (the pairs of a halved
    # element are sharp, MAC near 1, so a full assignment would add nothing but the import
    # of scipy.optimize, which `torvib check` would pay at every start). Sampled at the
    # shared nodes, a refined mode k and its alias (2 n - k on a doubled uniform shaft) have
    # the same shape, MAC 1 for both: the nearer frequency breaks such ties, with a penalty
    # far below any real difference in MAC.
    f_h = modes.frequencies_hz[index]
    with np.errstate(divide="ignore", invalid="ignore"):
        distance = np.abs(np.log(refined.frequencies_hz[None, :] / f_h[:, None]))
    score = values - 1e-3 * np.where(np.isfinite(distance), distance, 1e3)
    counterpart = _greedy_pairs(score)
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
    from ._margins import passes, separation_margin

    check = resonance.check_of(mode)
    if check is None:
        return False
    exc = resonance.excitations
    shift = frequency_hz - check.frequency_hz
    margins = separation_margin(check.low_hz + shift, check.high_hz + shift, exc.low_hz,
                                exc.high_hz)
    ok = bool(np.all(passes(margins, resonance.separation_margin)))
    return ok != check.ok


def convergence_warnings(result: Convergence, *, resonance: Resonance | None = None,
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
            f"mode {n} ({result.frequencies_hz[k]:.6g} Hz) is not converged: with every "
            f"shaft element halved it moves to {result.refined_hz[k]:.6g} Hz, an estimated "
            f"discretisation error of {100 * error:+.2f} % (tolerance "
            f"{100 * result.tolerance:g} %){why}; refine {refine} (more 'elements', or "
            f"'elements: auto')",
            path=(sections[0] + ".elements") if sections else None, source=source),
            stacklevel=2)
