"""Pairing modes of two variants of a model by shape (modal assurance criterion).

As a parameter changes, two close modes can swap order ("veering"); comparing modes by
number then compares different physical modes. MAC_ij = (a_i^T W b_j)^2 /
((a_i^T W a_i)(b_j^T W b_j)) with W the mass matrix of the reference model.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from ._modal import Modes


def mac(a: np.ndarray, b: np.ndarray, weight: Any = None) -> np.ndarray:
    """Modal assurance criterion between the columns of ``a`` and of ``b``.

    Parameters
    ----------
    a, b : numpy.ndarray
        ``n_dof x n_a`` and ``n_dof x n_b`` mode shapes.
    weight : matrix, optional
        Symmetric weighting (the mass matrix); identity if omitted.

    Returns
    -------
    numpy.ndarray
        ``n_a x n_b`` values in [0, 1].
    """
    wb = b if weight is None else weight @ b
    wa = a if weight is None else weight @ a
    cross = a.T @ wb
    norm_a = np.einsum("ij,ij->j", a, wa)
    norm_b = np.einsum("ij,ij->j", b, wb)
    with np.errstate(divide="ignore", invalid="ignore"):
        out = cross**2 / np.outer(norm_a, norm_b)
    return np.nan_to_num(out)


def paired_mac(reference: Modes, other: Modes) -> tuple[np.ndarray, np.ndarray]:
    """For each mode of ``reference``, the index of its counterpart in ``other`` and the MAC
    of the pair.

    Both are :class:`torvib.Modes` of models with the same DOFs. The assignment maximises
    the total MAC (Hungarian method); a reference mode left without a counterpart (the other
    result has fewer modes) gets index -1 and MAC 0.
    """
    from scipy.optimize import linear_sum_assignment  # scipy.optimize is slow to import

    values = mac(reference.shapes, other.shapes, reference.system.mass)
    rows, cols = linear_sum_assignment(-values)
    index = np.full(reference.shapes.shape[1], -1, dtype=np.intp)
    index[rows] = cols
    quality = np.zeros(len(index))
    quality[rows] = values[rows, cols]
    return index, quality


def pair_modes(reference: Modes, other: Modes) -> np.ndarray:
    """For each mode of ``reference``, the index of its counterpart in ``other`` (-1: none);
    see :func:`paired_mac`."""
    return paired_mac(reference, other)[0]
