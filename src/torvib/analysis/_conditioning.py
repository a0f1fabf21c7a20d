"""Conditioning of the eigenproblem: how many digits the lowest modes keep, and why.

A dense symmetric eigen-solver computes every eigenvalue of (K, M) with an absolute error of
about eps * lambda_max (eps = 2.2e-16), so the lowest flexible mode keeps a relative error of
about

    e_1 = (eps / 2) * lambda_max / lambda_1        (f ~ sqrt(lambda): half of lambda's)

A near-massless node or a spring far stiffer than the rest makes lambda_max / lambda_1 huge:
a disk of 1e-18 kg m^2 between two springs, or a "rigid" coupling of 1e20 N m/rad, and the
lowest modes lose every digit (they may come out at 0 Hz). torvib warns when e_1 exceeds
:data:`ERROR_LIMIT`, names the node or element that sets lambda_max (the largest ratio
K_ii / M_ii), and offers the remedy that works: a rigid joint (``rigid: true`` on a spring,
a constraint that merges the two nodes' DOFs, not a huge number).

Modes whose eigenvalue lies within the solver's round-off of zero (lambda <= n eps
lambda_max) and that are not rigid-body modes by topology are *unresolved*: their frequency
carries no information, and the resonance check leaves them out and says it is incomplete.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..fe._assembly import System

EPS = float(np.finfo(float).eps)

ERROR_LIMIT = 1e-4
"""Estimated relative error of the lowest flexible frequency above which torvib warns."""

NEAR_MASSLESS = 1e-6
"""A node whose inertia is below this fraction of the median node inertia is 'near-massless'."""


@dataclass(frozen=True)
class Conditioning:
    """How well the eigenproblem is conditioned.

    Attributes
    ----------
    ratio : float
        lambda_max / lambda_1 (inf where the lowest flexible eigenvalue is not positive).
    error : float
        Estimated relative error of the lowest flexible frequency, (eps / 2) * ratio.
    unresolved : numpy.ndarray of bool
        Flexible modes whose eigenvalue is within round-off of zero.
    floor_hz : float
        The frequency of that round-off, sqrt(n eps lambda_max) / (2 pi) [Hz]: a flexible
        mode below it carries no digit.
    """

    ratio: float
    error: float
    unresolved: np.ndarray
    floor_hz: float = 0.0


def conditioning(eigenvalues: np.ndarray, rigid: np.ndarray, n_free: int,
                 lambda_max: float) -> Conditioning:
    """The conditioning of a solution whose highest eigenvalue is ``lambda_max``."""
    flexible = ~rigid
    floor = n_free * EPS * max(lambda_max, 0.0)
    unresolved = flexible & (eigenvalues <= floor)
    resolved = eigenvalues[flexible & ~unresolved]
    floor_hz = float(np.sqrt(floor) / (2.0 * np.pi))
    if not flexible.any() or lambda_max <= 0:
        return Conditioning(ratio=1.0, error=0.0, unresolved=unresolved, floor_hz=floor_hz)
    if unresolved.any() or not len(resolved):
        return Conditioning(ratio=float("inf"), error=float("inf"), unresolved=unresolved,
                            floor_hz=floor_hz)
    ratio = float(lambda_max / resolved[0])
    return Conditioning(ratio=ratio, error=0.5 * EPS * ratio, unresolved=unresolved,
                        floor_hz=floor_hz)


def _element_at(system: System, dof: int) -> tuple[str, str, float]:
    """(kind, name, value) of the element with the largest diagonal stiffness at a node."""
    best = ("", "", 0.0)
    for element in system.elements:
        t = element.stiffness
        on = (t.rows == dof) & (t.cols == dof)
        if on.any():
            value = float(np.max(np.abs(t.values[on])))
            if value > best[2]:
                best = (element.kind, element.name, value)
    return best


def diagnosis(system: System, cond: Conditioning) -> tuple[str, str | None]:
    """The warning's text and key path: what is ill-conditioned, where, and the remedy."""
    k = system.stiffness.diagonal()
    m = system.mass.diagonal()
    if system.constrained:  # joined nodes: one DOF each
        t = system.constraint
        k, m = (t.T @ k), (t.T @ m)
    with np.errstate(divide="ignore", invalid="ignore"):
        local = np.where(m > 0, k / m, np.inf)
    index = int(np.argmax(local))
    node = int(system.layout.representative[index]) if system.constrained else index
    label = system.dof_labels[node]
    if cond.unresolved.any():
        numbers = np.flatnonzero(cond.unresolved) + 1
        listed = ", ".join(map(str, numbers[:5])) + (" ..." if len(numbers) > 5 else "")
        what = (f"{'modes' if len(numbers) > 1 else 'mode'} {listed} "
                f"{'are' if len(numbers) > 1 else 'is'} lost in the solver's round-off "
                f"(flexible modes below {cond.floor_hz:.3g} Hz carry no digit)")
    else:
        what = (f"the lowest flexible frequency may be off by about {100 * cond.error:.2g} % "
                f"(eigenvalue ratio lambda_max / lambda_1 = {cond.ratio:.3g})")
    median = float(np.median(m[m > 0])) if np.any(m > 0) else 0.0
    if median > 0 and m[index] < NEAR_MASSLESS * median:
        path = f"disks.{label}.inertia" if label in system.model.disks else (
            f"shafts.{label.rpartition('.')[0]}" if "." in label else None)
        return (f"ill-conditioned eigenproblem: {what}. Node '{label}' carries almost no "
                f"inertia ({m[index]:.3g} kg*m^2 against a median of {median:.3g} kg*m^2). "
                f"Remedy: if it moves with a neighbour, join them by a rigid joint (a spring "
                f"with 'rigid: true' and no stiffness: the two nodes move as one) or put its "
                f"inertia 'at' that node; if it is a massless link between two springs, "
                f"replace them by one (in series: 1/k = 1/k_1 + 1/k_2)", path)
    kind, name, value = _element_at(system, node)
    if kind == "spring":
        return (f"ill-conditioned eigenproblem: {what}. Spring '{name}' ({value:.3g} N*m/rad) "
                f"is far stiffer than the rest of the train. Remedy: if it is meant to be "
                f"rigid, write 'rigid: true' instead of its stiffness (a constraint: its two "
                f"nodes move as one)", f"springs.{name}.stiffness")
    group = {"shaft section": "shafts", "gear mesh": "gear_meshes"}.get(kind)
    return (f"ill-conditioned eigenproblem: {what}. The stiffest spot is node '{label}'"
            + (f" ({kind} '{name}', {value:.3g} N*m/rad)" if kind else "")
            + ". Remedy: check the element's values; a part meant to be rigid is best joined "
            "by a spring with 'rigid: true'", f"{group}.{name}" if group else None)
