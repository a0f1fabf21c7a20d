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
        ``n_dof x n_a`` and ``n_dof x n_b`` mode shapes [rad, any scale].
    weight : matrix, optional
        Symmetric weighting (the mass matrix [kg m^2], dense or sparse); identity if omitted.

    Returns
    -------
    numpy.ndarray
        ``n_a x n_b`` values in [0, 1]: MAC_ij = (a_i^T W b_j)^2 / ((a_i^T W a_i)
        (b_j^T W b_j)), 1 for shapes that are multiples of each other, 0 for W-orthogonal
        ones (and where a shape is zero).

    Examples
    --------
    Mass-normalised modes are M-orthogonal: their MAC matrix is the identity.

    >>> system = torvib.assemble(torvib.load("examples/mill-side-drive.yaml"))
    >>> shapes = torvib.modal(system).shapes[:, :3]
    >>> torvib.mac(shapes, shapes, system.mass).round(6)
    array([[1., 0., 0.],
           [0., 1., 0.],
           [0., 0., 1.]])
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

    The assignment maximises the total MAC, weighted by the reference's mass matrix
    (Hungarian method); a reference mode left without a counterpart (the other result has
    fewer modes) gets index -1 and MAC 0.

    Parameters
    ----------
    reference : Modes
        The modes to find counterparts of.
    other : Modes
        The modes of a variant of the model with the same DOFs (other parameter values).

    Returns
    -------
    tuple of numpy.ndarray
        (index, mac): the 0-based index in ``other`` of each reference mode's counterpart
        (-1: none), and the MAC [-] of each pair (0: none).

    Examples
    --------
    The mill with its flexible coupling twice as stiff: the modes keep their order, and
    their shapes change a little.

    >>> model = torvib.load("examples/mill-side-drive.yaml")
    >>> modes = torvib.modal(torvib.assemble(model))
    >>> stiffer = torvib.with_values(model, {"springs.pencoflex.stiffness":
    ...                                      2 * model.springs["pencoflex"].stiffness})
    >>> index, quality = torvib.paired_mac(modes, torvib.modal(torvib.assemble(stiffer)))
    >>> index[:4], quality[:4].round(2)
    (array([0, 1, 2, 3]), array([1.  , 0.99, 0.99, 0.98]))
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
    """For each mode of ``reference``, the index of its counterpart in ``other`` by shape.

    Parameters
    ----------
    reference : Modes
        The modes to find counterparts of.
    other : Modes
        The modes of a variant of the model with the same DOFs.

    Returns
    -------
    numpy.ndarray of int
        The 0-based index in ``other`` of each reference mode's counterpart, -1 where there
        is none (see :func:`paired_mac`, which gives the MAC of each pair too).

    Examples
    --------
    >>> model = torvib.load("examples/mill-side-drive.yaml")
    >>> modes = torvib.modal(torvib.assemble(model))
    >>> stiffer = torvib.with_values(model, {"springs.pencoflex.stiffness":
    ...                                      2 * model.springs["pencoflex"].stiffness})
    >>> torvib.pair_modes(modes, torvib.modal(torvib.assemble(stiffer)))[:4]
    array([0, 1, 2, 3])
    """
    return paired_mac(reference, other)[0]
