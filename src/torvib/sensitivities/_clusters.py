"""Clusters of repeated and close eigenvalues, and the derivatives over their eigenspace.

Modes whose frequencies lie within a relative gap ``tol`` (f_{i+1} - f_i <= tol f_{i+1},
chained) form a cluster (theory.md section 6, paper ref. [13]); see
:mod:`torvib.sensitivities._analytic`.
"""

from __future__ import annotations

import functools
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..analysis._modal import Modes
from ..errors import ArgumentError
from ._options import CLUSTER_TOL


@dataclass(frozen=True, eq=False)
class Cluster:
    """Modes with repeated or close eigenvalues, treated together.

    Attributes
    ----------
    numbers : tuple of int
        1-based mode numbers, ascending.
    rotations : numpy.ndarray or None
        ``P x m x m`` (analytic method only): for parameter j, the columns of
        ``rotations[j]`` combine the cluster's mode shapes into the shapes that the modes
        continue into as p_j increases, in the order of the derivatives.
    """

    numbers: tuple[int, ...]
    rotations: np.ndarray | None = None


def find_clusters(modes: Modes, *, tol: float = CLUSTER_TOL) -> tuple[np.ndarray, ...]:
    """Groups of 0-based mode indices with close frequencies (two or more modes each).

    Neighbouring flexible modes i < i+1 belong together where f_{i+1} - f_i <= tol f_{i+1};
    groups chain. Rigid-body modes are left out (their derivative is 0 in any case).

    Parameters
    ----------
    modes : Modes
        A modal solution (:func:`torvib.modal`).
    tol : float
        Relative frequency gap [-]; 0 groups exactly equal frequencies only.

    Returns
    -------
    tuple of numpy.ndarray
        One array of ascending 0-based mode indices per cluster, in frequency order.

    Raises
    ------
    ArgumentError
        A negative ``tol``.

    Examples
    --------
    The mill's modes 20 and 21 (0-based 19 and 20) are 2e-5 apart:

    >>> modes = torvib.modal(torvib.assemble(torvib.load("examples/mill-side-drive.yaml")))
    >>> torvib.find_clusters(modes)[0].tolist()
    [19, 20]
    """
    if tol < 0:
        raise ArgumentError(f"the cluster tolerance must be 0 or more, not {tol}")
    flexible = np.flatnonzero(~modes.rigid)
    f = modes.frequencies_hz[flexible]
    edges = np.concatenate([[0], np.flatnonzero(np.diff(f) > tol * f[1:]) + 1, [len(f)]])
    return tuple(flexible[start:stop] for start, stop in zip(edges[:-1], edges[1:], strict=True)
                 if stop - start > 1)


def clusters(modes: Modes, *, tol: float = CLUSTER_TOL) -> tuple[tuple[int, ...], ...]:
    """Clusters of repeated or close eigenvalues, as tuples of 1-based mode numbers.

    As :func:`find_clusters`: neighbouring flexible modes belong together where
    f_{i+1} - f_i <= tol f_{i+1}, chained.

    Parameters
    ----------
    modes : Modes
        A modal solution (:func:`torvib.modal`).
    tol : float
        Relative frequency gap [-]; 0 groups exactly equal frequencies only.

    Returns
    -------
    tuple of tuple of int
        The 1-based mode numbers of each cluster, ascending, in frequency order.

    Examples
    --------
    >>> modes = torvib.modal(torvib.assemble(torvib.load("examples/mill-side-drive.yaml")))
    >>> torvib.clusters(modes)[0]
    (20, 21)
    """
    return tuple(tuple(int(i) + 1 for i in g) for g in find_clusters(modes, tol=tol))


def _eigh(d: np.ndarray):
    """Ascending eigenvalues and eigenvectors of stacked symmetric matrices ``... x m x m``.

    Pairs (the common cluster: two identical branches) in closed form: LAPACK's call per
    2 x 2 matrix would cost more than all the other sensitivity work together.
    """
    if d.shape[-1] != 2:
        return np.linalg.eigh(d)
    a, b, c = d[..., 0, 0], d[..., 1, 1], d[..., 0, 1]
    mean, radius = 0.5 * (a + b), np.hypot(0.5 * (a - b), c)
    theta = 0.5 * np.arctan2(2.0 * c, a - b)  # direction of the larger eigenvalue
    cos, sin = np.cos(theta), np.sin(theta)
    vectors = np.empty(d.shape)
    vectors[..., 0, 0], vectors[..., 1, 0] = -sin, cos
    vectors[..., 0, 1], vectors[..., 1, 1] = cos, sin
    values = np.empty(d.shape[:-1])
    values[..., 0], values[..., 1] = mean - radius, mean + radius
    return values, vectors


def _upper(size: int) -> tuple[np.ndarray, np.ndarray]:
    """np.triu_indices(size), by hand: NumPy's costs more than a pair's whole D."""
    a = np.repeat(np.arange(size), np.arange(size, 0, -1))
    return a, np.concatenate([np.arange(i, size) for i in range(size)])


def _frozen(array: np.ndarray) -> np.ndarray:
    array.setflags(write=False)  # shared by every call with the same clusters
    return array


@functools.lru_cache(maxsize=64)
def _bookkeeping(groups: tuple[tuple[int, ...], ...]):
    """Index arrays of a set of clusters (0-based mode indices), built once per set.

    Returns ``(first, second, by_size)``: the pairs of :func:`cluster_pairs`, and per cluster
    size ``(clusters of that size, a, b, columns of their D entries among the pairs)``. It
    depends on the clusters' members only, which are the key.
    """
    upper = {size: _upper(size) for size in {len(g) for g in groups}}
    empty = np.zeros(0, dtype=np.intp)
    members = [np.asarray(g, dtype=np.intp) for g in groups]
    first = np.concatenate([empty, *(g[upper[len(g)][0]] for g in members)])
    second = np.concatenate([empty, *(g[upper[len(g)][1]] for g in members)])
    offsets = np.cumsum([0] + [len(g) * (len(g) + 1) // 2 for g in groups])
    by_size = []
    for size in sorted(upper):
        which = [i for i, g in enumerate(groups) if len(g) == size]
        a, b = upper[size]
        columns = (offsets[which][:, None] + np.arange(len(a))).ravel()
        by_size.append((size, tuple(which), _frozen(a), _frozen(b), _frozen(columns)))
    return _frozen(first), _frozen(second), tuple(by_size)


def _key(groups) -> tuple[tuple[int, ...], ...]:
    return tuple(tuple(np.asarray(g).tolist()) for g in groups)


def cluster_pairs(groups: Sequence[np.ndarray]) -> tuple[np.ndarray, np.ndarray]:
    """0-based mode indices (a, b), a <= b, of every entry of every cluster's D, in order."""
    first, second, _ = _bookkeeping(_key(groups))
    return first, second


def eigenspace_derivatives(groups: Sequence[np.ndarray], dk: np.ndarray, dm: np.ndarray,
                           lam: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """Derivatives of repeated eigenvalues over their eigenspaces (theory.md section 6).

    Parameters
    ----------
    groups
        Clusters as arrays of 0-based mode indices.
    dk, dm
        ``P x n_pairs``: v_a^T (dK/dp) v_b and v_a^T (dM/dp) v_b for the pairs of
        :func:`cluster_pairs`.
    lam
        Eigenvalues of all modes.

    Returns
    -------
    list of (numpy.ndarray, numpy.ndarray)
        Per cluster of m modes ``(mu, rotations)``: ``mu`` is ``P x m``, the eigenvalues of
        (D_j)_ab = v_a^T (dK/dp_j - (lambda_a + lambda_b)/2 dM/dp_j) v_b ascending
        [rad^2/s^2 per SI unit]; ``rotations`` is ``P x m x m``, their eigenvectors
        (V @ rotations[j] are the rotated shapes).
    """
    first, second, by_size = _bookkeeping(_key(groups))
    entries = dk - 0.5 * (lam[first] + lam[second]) * dm
    out: list = [None] * len(groups)
    for size, which, a, b, columns in by_size:
        d = np.zeros((len(which), dk.shape[0], size, size))
        d[:, :, a, b] = entries[:, columns].reshape(-1, len(which), len(a)).transpose(1, 0, 2)
        d[:, :, b, a] = d[:, :, a, b]
        mu, q = _eigh(d)  # one batched solution per cluster size
        for k, i in enumerate(which):
            out[i] = (mu[k], q[k])
    return out
