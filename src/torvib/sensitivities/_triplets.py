"""Which triplets of the assembly a parameter's derivative touches, and the sparse
``parameter x triplet`` matrix built from them.

Every element owns a contiguous run of the assembly's triplets (``layout.k.span``,
``layout.m.span``, :mod:`torvib.fe._layout`). A (parameter, element) pair multiplies its
element's run by one logarithmic derivative; a gear mesh's entries are differentiated entry by
entry (:func:`mesh_triplets`). Both derivative paths (:mod:`._planned`, :mod:`._general`)
gather their entries with the helpers here.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np

from ..fe._assembly import System


def element_index(system: System) -> dict[str, int]:
    """Element name -> its index in the layout (the row of ``span``)."""
    return {name: e for e, name in enumerate(system.layout.names)}


def mesh_triplets(system: System, index: dict[str, int],
                  name: str) -> tuple[range, list[bool], list[bool], list[float]]:
    """A mesh's K triplets: their range, whether row and column are the wheel, values."""
    layout = system.layout
    start, stop = layout.k.span[index[name]]
    pinion = layout.mesh_dofs[name][0]
    return (range(start, stop), (layout.k.rows[start:stop] != pinion).tolist(),
            (layout.k.cols[start:stop] != pinion).tolist(),
            system.k_values[start:stop].tolist())


def pair_triplets(span: Any, element: Sequence[int]) -> tuple[np.ndarray, np.ndarray]:
    """(count, triplets) of (parameter, element) pairs: the number of triplets of each pair's
    element and, pair after pair, the indices of those triplets."""
    spans = np.asarray(span, dtype=np.intp).reshape(-1, 2)[np.asarray(element, dtype=np.intp)]
    starts, n = spans[:, 0], spans[:, 1] - spans[:, 0]
    # pair i covers the triplets starts[i] .. starts[i] + n[i] - 1
    triplet = np.repeat(starts - (np.cumsum(n) - n), n) + np.arange(int(n.sum()))
    return n, triplet


def by_parameter(nonzero: np.ndarray, rows: np.ndarray,
                 n_params: int) -> tuple[np.ndarray, np.ndarray]:
    """(kept entries, CSR indptr): the nonzero entries ordered by their parameter ``rows``.

    A CSR matrix is then built straight from them (no duplicates: within a parameter the
    triplets are distinct).
    """
    keep = np.flatnonzero(nonzero)
    keep = keep[np.argsort(rows[keep], kind="stable")]
    indptr = np.concatenate([[0], np.cumsum(np.bincount(rows[keep], minlength=n_params))])
    return keep, indptr
