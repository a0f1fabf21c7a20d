"""The result of :func:`torvib.sensitivity`: df/dp of chosen modes by chosen parameters.

Relative sensitivities S = (d f / d p) p / f (paper eq. 25), the clusters of close modes and
their rotated shapes, and the ranking of parameters per mode (theory.md section 6).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from ..analysis._modal import Modes
from ..errors import ArgumentError
from ..model._parameters import Parameter, ParameterColumns
from ..model._records import Tabular
from ._clusters import Cluster


@dataclass(frozen=True, eq=False)
class Sensitivity(ParameterColumns, Tabular):
    """Sensitivities of chosen modes to chosen parameters.

    Attributes
    ----------
    modes : Modes
        The reference modal solution.
    numbers : numpy.ndarray
        1-based mode numbers of the rows.
    parameters : tuple of Parameter
        The parameters of the columns (path, value [SI], kind).
    derivatives : numpy.ndarray
        ``n_modes x n_parameters``: d f / d p [Hz per SI unit of p] (eq. 24).
    clusters : tuple of Cluster
        Clusters holding at least one of the rows.
    method : str
        ``"analytic"``, ``"forward"``, ``"central"`` or ``"complex-step"``.
    step : float or None
        Relative step of a numerical method.
    cluster_tol : float
        Relative frequency gap used to find clusters.
    """

    modes: Modes
    numbers: np.ndarray
    parameters: tuple[Parameter, ...]
    derivatives: np.ndarray
    clusters: tuple[Cluster, ...]
    method: str
    step: float | None
    cluster_tol: float

    def __repr__(self) -> str:
        return self.short_repr()

    def summary(self) -> str:
        return (f"{len(self.numbers)} modes x {len(self.parameters)} parameters, "
                f"{self.method}")

    def records(self) -> list[dict]:
        """One row a (mode, parameter), each mode's largest |relative| first."""
        out = []
        for row, number in enumerate(self.numbers):
            for j in self.ranked(int(number)):
                p = self.parameters[j]
                out.append({"mode": int(number), "frequency_hz": float(self.frequencies_hz[row]),
                            "parameter": p.path, "value": p.value, "unit": p.unit,
                            "display": p.text(), "derivative": float(self.derivatives[row, j]),
                            "relative": float(self.relative[row, j])})
        return out

    @property
    def units(self) -> tuple[str, ...]:
        return tuple(p.unit for p in self.parameters)

    @property
    def frequencies_hz(self) -> np.ndarray:
        return self.modes.frequencies_hz[self.numbers - 1]

    @property
    def rigid(self) -> np.ndarray:
        return self.modes.rigid[self.numbers - 1]

    @property
    def eigenvalue_derivatives(self) -> np.ndarray:
        """d lambda / d p = 8 pi^2 f d f / d p [rad^2/s^2 per SI unit] (eq. 23)."""
        return 8.0 * np.pi**2 * self.frequencies_hz[:, None] * self.derivatives

    @property
    def unresolved(self) -> np.ndarray:
        """True for rows whose mode is lost in the solver's round-off (no sensitivity: 0)."""
        return self.modes.unresolved[self.numbers - 1]

    @property
    def relative(self) -> np.ndarray:
        """S = (d f / d p) p / f (eq. 25); 0 for rigid-body modes and modes lost in
        round-off."""
        none = self.rigid | self.unresolved
        f = np.where(none, 1.0, self.frequencies_hz)
        return np.where(none[:, None], 0.0, self.derivatives * self.values / f[:, None])

    @property
    def clustered(self) -> np.ndarray:
        """True for rows whose mode is in a cluster."""
        inside = {n for c in self.clusters for n in c.numbers}
        return np.array([int(n) in inside for n in self.numbers], dtype=bool)

    def cluster_of(self, number: int) -> Cluster | None:
        """The cluster holding mode ``number`` (1-based), if any."""
        return next((c for c in self.clusters if number in c.numbers), None)

    def row(self, number: int) -> int:
        """Row index of mode ``number`` (1-based)."""
        hits = np.flatnonzero(self.numbers == number)
        if not len(hits):
            raise ArgumentError(f"mode {number} is not in this result (modes: "
                                f"{', '.join(map(str, self.numbers.tolist()))})")
        return int(hits[0])

    def ranked(self, number: int, *, top: int | None = None) -> np.ndarray:
        """Parameter indices of mode ``number``, largest |relative sensitivity| first (equal
        ones, to 1e-9, by name)."""
        from ..analysis._modal import ranked_by_share

        order = np.array(ranked_by_share(np.abs(self.relative[self.row(number)]), self.names),
                         dtype=np.intp)
        return order[:top]

    def rotated_shapes(self, number: int, parameter: int) -> np.ndarray:
        """Mode shapes of the cluster of ``number`` rotated for parameter index ``parameter``.

        Returns ``n_dof x m`` (mass-normalised), column k belonging to the k-th derivative.
        """
        cluster = self.cluster_of(number)
        if cluster is None or cluster.rotations is None:
            raise ArgumentError(f"mode {number} has no rotated shapes: it is not in a cluster, "
                             f"or the method is not analytic")
        shapes = self.modes.shapes[:, np.array(cluster.numbers) - 1]
        return shapes @ cluster.rotations[parameter]
