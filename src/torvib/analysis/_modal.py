"""Undamped modal analysis (theory.md section 5): (K - lambda M) v = 0.

Small models are solved densely (all modes: LAPACK's Cholesky reduction and divide and conquer,
through NumPy up to :data:`SPARSE_FROM` DOF and ``scipy.linalg.eigh`` above); large ones by sparse
shift-invert Lanczos (``scipy.sparse.linalg.eigsh``) for the lowest modes. Rigid-body modes
(one per part not tied to the frame, lambda = 0) come from the model's topology, not from
the round-off of a zero eigenvalue, so their count is exact and K may be singular.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from functools import cached_property

import numpy as np
from numpy.typing import ArrayLike

from ..errors import ArgumentError, ModelError
from ..fe._assembly import System
from ..model._frozen import freeze_arrays
from ..model._origin import located, warn
from ..model._records import Tabular
from ._conditioning import ERROR_LIMIT, Conditioning, conditioning, diagnosis

DENSE_LIMIT = 1500
"""Largest model [DOF] solved densely when the solver is chosen automatically."""

SPARSE_FROM = 300
"""Smallest model [DOF] solved sparsely when only a few lowest modes are asked for."""

SPARSE_DEFAULT_MODES = 20
"""Modes computed for a model above :data:`DENSE_LIMIT` when no count is asked for."""

DENSE_MAX = 4000
"""Largest model [DOF] ever solved densely: K and M take 128 MB each, and eigh minutes."""

SPARSE_MEMORY = 1e9
"""Memory [bytes] the Lanczos vectors of a sparse solution may take (n_dof x (2k + 1))."""


SPARSE_MAX_MODES = 500
"""Most modes of a sparse solution (ARPACK's work grows as n (2k)^2: 500 modes of 4,000 DOF
take seconds, of 100,000 DOF a minute)."""


def max_modes(n_dof: int) -> int:
    """Most modes :func:`modal` computes for a model of ``n_dof`` DOF, within its limits.

    All modes up to :data:`DENSE_MAX` DOF; above, at most :data:`SPARSE_MAX_MODES` and as
    many as the Lanczos vectors of the sparse solver hold in :data:`SPARSE_MEMORY`.
    """
    if n_dof <= DENSE_MAX:
        return n_dof
    return max(1, min(n_dof - 2, SPARSE_MAX_MODES,
                      int((SPARSE_MEMORY / (8.0 * n_dof) - 1) // 2)))


@dataclass(frozen=True, eq=False)
class Modes(Tabular):
    """Eigen-solution of a model. Modes are numbered from 1, rigid-body modes included.

    Attributes
    ----------
    system : System
        The assembled model the modes belong to.
    eigenvalues : numpy.ndarray
        lambda = Omega^2 [rad^2/s^2], ascending; exactly 0 for rigid-body modes.
    shapes : numpy.ndarray
        ``n_dof x n_modes``, mass-normalised: V^T M V = I.
    rigid : numpy.ndarray of bool
        True for rigid-body modes.
    solver : str
        ``"dense"`` or ``"sparse"``.
    conditioning : Conditioning or None
        lambda_max / lambda_1, the estimated error of the lowest flexible frequency and the
        modes lost in round-off (for a dense solution of every mode; None otherwise). A
        :class:`~torvib.errors.ModelWarning` names the cause where the error exceeds
        :data:`~torvib.analysis._conditioning.ERROR_LIMIT`.
    strain_energy, kinetic_energy : numpy.ndarray
        ``n_modes x n_elements``: share of each element in the mode's strain energy
        v^T K_e v / lambda and kinetic energy v^T M_e v (each row sums to 1; the strain row
        of a rigid-body mode is 0). Computed on first use.
    """

    system: System
    eigenvalues: np.ndarray
    shapes: np.ndarray
    rigid: np.ndarray
    solver: str
    conditioning: Conditioning | None = None

    @property
    def unresolved(self) -> np.ndarray:
        """Flexible modes lost in the solver's round-off (computed at about 0 Hz)."""
        if self.conditioning is None:
            return np.zeros(len(self.eigenvalues), dtype=bool)
        return self.conditioning.unresolved

    def __post_init__(self) -> None:
        freeze_arrays(self, "eigenvalues", "shapes", "rigid")

    def __repr__(self) -> str:
        return self.short_repr()

    def summary(self) -> str:
        f = self.frequencies_hz
        return (f"{len(f)} modes of {self.system.model.name!r} ({self.system.n_dof} DOF), "
                f"{f[0]:.4g} .. {f[-1]:.4g} Hz, {self.solver} solver")

    def records(self) -> list[dict]:
        """One row a mode: number, frequency, rigid, the largest strain and kinetic shares."""
        out = []
        for i, f in enumerate(self.frequencies_hz):
            strain = self.dominant(i + 1, count=1)
            kinetic = self.dominant(i + 1, energy="kinetic", count=1)
            out.append({"mode": i + 1, "frequency_hz": float(f), "rigid": bool(self.rigid[i]),
                        "strain_energy_largest": strain[0][0] if strain else "",
                        "kinetic_energy_largest": kinetic[0][0] if kinetic else ""})
        return out

    @cached_property
    def strain_energy(self) -> np.ndarray:
        energy = self.system.element_energies(self.shapes, "strain")
        with np.errstate(divide="ignore", invalid="ignore"):
            return np.where(self.rigid[:, None], 0.0, energy / self.eigenvalues[:, None])

    @cached_property
    def kinetic_energy(self) -> np.ndarray:
        return self.system.element_energies(self.shapes, "kinetic")

    @property
    def omega(self) -> np.ndarray:
        """Angular eigenfrequencies Omega [rad/s]."""
        return np.sqrt(np.maximum(self.eigenvalues, 0.0))

    @property
    def frequencies_hz(self) -> np.ndarray:
        """Eigenfrequencies f = Omega / (2 pi) [Hz]."""
        return self.omega / (2.0 * np.pi)

    @property
    def numbers(self) -> np.ndarray:
        """Mode numbers 1..n."""
        return np.arange(1, len(self.eigenvalues) + 1)

    @property
    def element_names(self) -> tuple[str, ...]:
        return self.system.element_names

    def dominant(self, mode: int, *, energy: str = "strain", count: int = 3) -> list:
        """The ``count`` elements with the largest share of a mode's energy.

        ``mode`` is the 1-based mode number; ``energy`` is ``"strain"`` or ``"kinetic"``.
        Returns ``[(element name, share), ...]``, largest first, zero shares left out.
        """
        shares = (self.strain_energy if energy == "strain" else self.kinetic_energy)[mode - 1]
        order = ranked_by_share(shares, self.element_names)[:count]
        return [(self.element_names[i], float(shares[i])) for i in order if shares[i] > 0]


def ranked_by_share(shares: ArrayLike, names: Sequence[str]) -> list[int]:
    """Indices of ``shares`` largest first; shares equal to 1e-9 (twins such as girth_a and
    girth_b, equal but for round-off) in the order of their names, so that every run lists
    them alike."""
    shares = np.asarray(shares, dtype=float)
    scale = float(np.max(np.abs(shares))) if shares.size else 0.0
    key = np.round(shares / scale, 9) if scale > 0 else shares
    by_name = np.empty(len(shares), dtype=np.intp)  # each name's place in name order
    by_name[np.argsort(np.asarray(names, dtype=str), kind="stable")] = np.arange(len(shares))
    return np.lexsort((by_name, -key)).tolist()


def _rigid_basis(system: System, mass=None) -> np.ndarray:
    """M-orthonormal rigid-body shapes (disjoint parts are M-orthogonal already)."""
    shapes = system.rigid_shapes
    if shapes.shape[1] == 0:
        return shapes
    mass = system.mass if mass is None else mass
    norms = np.sqrt(np.einsum("ij,ij->j", shapes, mass @ shapes))
    return shapes / norms


def _dense(system: System, n_modes: int):
    k, m = system.dense()
    if system.constrained:  # rigid joints: K_r = T^T K T, M_r = T^T M T
        k, m = system.reduce(k), system.reduce(m)
    if system.n_free <= SPARSE_FROM:  # every mode, the lowest kept: cheaper than SciPy's import
        values, vectors = _eigh_small(k, m)
        return values[:n_modes], vectors[:, :n_modes]
    import scipy.linalg

    if n_modes == system.n_free:
        return scipy.linalg.eigh(k, m, driver="gvd", check_finite=False)
    return scipy.linalg.eigh(k, m, subset_by_index=(0, n_modes - 1), driver="gvx",
                             check_finite=False)


def _eigh_small(k: np.ndarray, m: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """K v = lambda M v by the steps of LAPACK's sygvd, through NumPy: M = L L^T, the
    standard problem of the congruence L^-1 K L^-T by divide and conquer (syevd), v = L^-T y.

    A small model then needs no SciPy, whose import costs more than the whole analysis.
    NumPy has no triangular solve, so L^-1 is formed once (a congruence with it, never the
    unsymmetric M^-1 K): three products instead of three LU solves, as fast as sygvd for a
    few hundred DOF and as accurate (the same spread of the lowest eigenvalues over random
    DOF orderings, and the same error as sygvd against 50-digit arithmetic on a model whose
    inertias span eight decades). M must be positive definite (LinAlgError if not).
    """
    lower_inverse = np.linalg.inv(np.linalg.cholesky(m))
    a = lower_inverse @ k @ lower_inverse.T
    values, y = np.linalg.eigh((a + a.T) / 2)
    return values, lower_inverse.T @ y


SPARSE_START_SEED = 20261218
"""Seed of the sparse eigensolver's start vector (repeatable runs)."""


def _sparse(system: System, n_modes: int):
    from scipy.sparse.linalg import eigsh

    # Shift slightly below zero: K - sigma M is then positive definite even where K is
    # singular (free parts); the shift is tiny against the lowest flexible eigenvalue of any
    # practical model, so shift-invert still converges fast.
    k, m = system.stiffness, system.mass
    if system.constrained:  # rigid joints: K_r = T^T K T, M_r = T^T M T
        k, m = system.reduce(k), system.reduce(m)
    diag_ratio = k.diagonal() / m.diagonal()
    sigma = -1e-12 * float(np.max(diag_ratio))
    # A start vector from a seeded generator: the same model gives the same digits on every
    # run (ARPACK's own start is random), and a generic vector has a part along every mode
    # (a vector of ones would be the rigid-body mode of a chain, orthogonal to the rest).
    start = np.random.default_rng(SPARSE_START_SEED).uniform(-1.0, 1.0, k.shape[0])
    values, vectors = eigsh(k.tocsc(), k=n_modes, M=m.tocsc(), sigma=sigma, which="LM",
                            v0=start)
    order = np.argsort(values)
    return values[order], vectors[:, order]


@located
def modal(system: System, *, n_modes: int | None = None, solver: str = "auto") -> Modes:
    """Eigenfrequencies, mass-normalised mode shapes and modal energies of a model.

    Parameters
    ----------
    system : System
        The assembled model (:func:`torvib.assemble`).
    n_modes : int, optional
        Number of lowest modes, rigid-body modes included; default all modes for a model
        solved densely, :data:`SPARSE_DEFAULT_MODES` otherwise.
    solver : str
        ``"auto"``: dense for all modes up to :data:`DENSE_LIMIT` DOF, for a count of modes up
        to :data:`SPARSE_FROM` DOF or when more than a quarter of the modes are asked for;
        sparse otherwise. Or ``"dense"``, ``"sparse"``.

    Returns
    -------
    Modes
        The eigenvalues lambda = Omega^2 [rad^2/s^2] ascending (``frequencies_hz`` [Hz]),
        the mass-normalised shapes (V^T M V = I, largest entry positive), which modes are
        rigid-body modes (exactly 0), the solver, the conditioning of a dense solution and
        each element's share of every mode's strain and kinetic energy (theory.md
        sections 5 and 8).

    Raises
    ------
    ArgumentError
        An unknown solver or a count below 1.
    ModelError
        More modes than torvib's memory limits allow for a model of that size.

    Examples
    --------
    >>> modes = torvib.modal(torvib.assemble(torvib.load("examples/mill-side-drive.yaml")))
    >>> [round(float(f), 3) for f in modes.frequencies_hz[:3]]
    [7.146, 54.929, 180.256]
    >>> modes.solver, len(modes.eigenvalues)
    ('dense', 54)
    >>> [name for name, share in modes.dominant(1, count=2)]   # most of its strain energy
    ['pencoflex', 'intermediate.sections.1']
    """
    n = system.n_free  # independent DOFs (fewer than n_dof with rigid joints)
    solver, n_modes = _solver_and_count(n, n_modes, solver)
    values, vectors = (_dense if solver == "dense" else _sparse)(system, n_modes)
    n_rigid = min(system.n_rigid, n_modes)
    values = np.array(values, dtype=float)
    vectors = np.array(vectors, dtype=float)
    if system.constrained:
        vectors = system.expand(vectors)  # every node, the joined ones moving as one
    values[:n_rigid] = 0.0
    if n_rigid:
        # a small model keeps to the dense M it has (no scipy.sparse); from a few hundred
        # DOF the sparse products are far cheaper (M @ V dense is n^3)
        mass = system.dense()[1] if solver == "dense" and n <= SPARSE_FROM else system.mass
        _exact_rigid_modes(system, vectors, n_rigid, mass)
    rigid = np.zeros(n_modes, dtype=bool)
    rigid[:n_rigid] = True
    # A sign convention makes shapes comparable across runs: largest entry positive.
    peaks = vectors[np.argmax(np.abs(vectors), axis=0), np.arange(n_modes)]
    vectors = vectors * np.where(peaks < 0, -1.0, 1.0)
    cond = None
    if solver == "dense" and n_modes == n:  # the whole spectrum: lambda_max is known
        cond = conditioning(values, rigid, n, float(values[-1]))
        if cond.error > ERROR_LIMIT:
            message, path = diagnosis(system, cond)
            warn(message, model=system.model, path=path)
    return Modes(system=system, eigenvalues=values, shapes=vectors, rigid=rigid,
                 solver=solver, conditioning=cond)


def _solver_and_count(n: int, n_modes: int | None, solver: str) -> tuple[str, int]:
    """The solver (``"dense"`` or ``"sparse"``) and the count of modes for a model of ``n``
    independent DOFs, within torvib's memory limits."""
    if solver not in ("auto", "dense", "sparse"):
        raise ArgumentError(f"solver must be 'auto', 'dense' or 'sparse', not {solver!r}")
    if n_modes is not None and not 1 <= n_modes:
        raise ArgumentError(f"n_modes must be 1 or more, not {n_modes}")
    if solver == "auto":
        # All modes of a small model: dense. A few lowest modes: shift-invert Lanczos pays
        # off from a few hundred DOF on (a 1,000-DOF chain: 5 ms against 70 ms dense).
        if n_modes is None:
            small = n <= DENSE_LIMIT
        else:
            small = n <= SPARSE_FROM or n_modes > n // 4
        solver = "dense" if small else "sparse"
    if n_modes is None:
        n_modes = n if solver == "dense" else SPARSE_DEFAULT_MODES
    n_modes = min(n_modes, n)
    if solver == "sparse" and n_modes >= n - 1:
        solver = "dense"
    if solver == "dense" and n > DENSE_MAX and n_modes <= max_modes(n):
        solver = "sparse"  # too large for a dense solution, and few enough modes for Lanczos
    if n_modes > max_modes(n) or (solver == "dense" and n > DENSE_MAX):
        raise ModelError(f"{n_modes} modes of a model of {n} DOF would take more memory "
                         f"than torvib allows: at most {max_modes(n)} modes of it are "
                         f"computed (dense solutions up to {DENSE_MAX} DOF)")
    return solver, n_modes


def _exact_rigid_modes(system: System, vectors: np.ndarray, n_rigid: int, mass) -> None:
    """Put the exact rigid-body shapes (from the topology) in the first ``n_rigid`` columns
    of ``vectors`` and M-orthonormalise the flexible ones against them, in place."""
    rigid_basis = _rigid_basis(system, mass)
    vectors[:, :n_rigid] = rigid_basis[:, :n_rigid]
    # The solver's flexible modes carry round-off along the (exactly known) null space
    # of K; removing it keeps V^T M V = I to machine precision.
    flexible = vectors[:, n_rigid:]
    flexible -= rigid_basis @ (rigid_basis.T @ (mass @ flexible))
    flexible /= np.sqrt(np.einsum("ij,ij->j", flexible, mass @ flexible))
