"""Which parameters and modes a sensitivity computation covers.

Parameters are chosen by full or short path, modes by 1-based number; the modes computed are
those chosen plus every cluster of close modes that holds one of them (:mod:`._clusters`):
a clustered mode's derivative is one of its cluster's.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..analysis._modal import Modes
from ..errors import ArgumentError
from ..model._parameters import Parameter, parameters, resolve
from ..model._types import Model
from ._clusters import find_clusters


def choose_parameters(model: Model, names: Sequence[str] | None) -> tuple[Parameter, ...]:
    """Parameters by full or short path (default all), duplicates dropped.

    Raises
    ------
    ArgumentError
        A name that is no parameter of the model, or an ambiguous short name.
    """
    if names is None:
        return parameters(model)
    chosen = [resolve(model, name) for name in names]
    return tuple({p.path: p for p in chosen}.values())


def choose_modes(modes: Modes, numbers: Sequence[int] | None) -> np.ndarray:
    """0-based indices of 1-based mode numbers, in the order given.

    The default is every mode; for a partial solution (the lowest modes of a large model)
    every mode but the highest, whose upper neighbour, and so whether it is in a cluster,
    is unknown.

    Raises
    ------
    ArgumentError
        A mode number outside 1..n, or the highest mode of a partial solution.
    """
    n = len(modes.eigenvalues)
    partial = n < modes.system.n_free
    if numbers is None:
        return np.arange(n - 1 if partial else n)
    index = []
    for number in numbers:
        if not 1 <= int(number) <= n:
            raise ArgumentError(f"mode {number} does not exist: the modes are numbered 1..{n}")
        if partial and int(number) == n:
            raise ArgumentError(f"mode {n} is the highest of the {n} modes computed: whether it "
                             f"has a close neighbour is unknown; compute more modes")
        if int(number) - 1 not in index:
            index.append(int(number) - 1)
    return np.array(index, dtype=np.intp)


@dataclass(frozen=True, eq=False)
class Needed:
    """Which modes a computation needs: the rows plus the clusters they belong to."""

    needed: np.ndarray
    groups: tuple[np.ndarray, ...]


def needed_modes(modes: Modes, index: np.ndarray, tol: float) -> Needed:
    """The modes of ``index`` (0-based) and the clusters (relative gap ``tol``) that hold any
    of them.

    Raises
    ------
    ArgumentError
        A cluster that reaches the highest mode of a partial solution.
    """
    wanted = np.zeros(len(modes.eigenvalues), dtype=bool)
    wanted[index] = True
    found = find_clusters(modes, tol=tol)
    if found and not wanted.all():
        hit = np.logical_or.reduceat(wanted[np.concatenate(found)],
                                     np.cumsum([0] + [len(g) for g in found[:-1]]))
        found = tuple(g for g, h in zip(found, hit.tolist(), strict=True) if h)
    groups = found
    top = len(modes.eigenvalues) - 1
    for g in groups:
        if top < modes.system.n_free - 1 and top in g:  # (a full solution has no such top)
            raise ArgumentError(f"the cluster of modes {', '.join(str(i + 1) for i in g)} "
                             f"reaches the highest mode computed and may go on: compute "
                             f"more modes")
    if groups:
        wanted[np.concatenate(groups)] = True
    return Needed(np.flatnonzero(wanted), groups)
