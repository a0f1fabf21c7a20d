"""Coordinate triplets of the global matrices and of the element torque rows, element by element.

A triplet (row, column) of a matrix holds one of its element's coefficients times a fixed
pattern factor (k_e times +1 or -1 for a shaft element, m_e times 2 or 1, ...), so that the
positions and factors (a :class:`Pattern`) depend on the drivetrain's layout only and a change
of parameter values recomputes the few coefficients alone. The builders here collect the
triplets of one matrix element after element, in the order of the model's elements.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from numpy.typing import ArrayLike


@dataclass(frozen=True, eq=False)
class Pattern:
    """Triplets of one global matrix: value = coefficient[coefficient] * pattern.

    ``span[e]`` is the (start, stop) slice of element e's triplets; ``nonempty`` the
    elements with triplets and ``starts`` their first triplets (for ``np.add.reduceat``);
    ``flat`` = rows * n + cols (for dense accumulation); ``diagonal`` the triplets on the
    diagonal.
    """

    rows: np.ndarray
    cols: np.ndarray
    coefficient: np.ndarray
    pattern: np.ndarray
    span: tuple[tuple[int, int], ...]
    nonempty: np.ndarray
    starts: np.ndarray
    flat: np.ndarray
    diagonal: np.ndarray


class PatternBuilder:
    """Collects (row, col, coefficient index, pattern) per element for one matrix."""

    def __init__(self) -> None:
        self.parts: list[tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]] = []
        self.n_coef = 0

    def add(self, rows: Any, cols: Any, coef_offsets: ArrayLike, pattern: ArrayLike,
            n_coef: int) -> None:
        """The next element's triplets at DOF ``rows``, ``cols`` (integer sequences);
        ``coef_offsets`` count from its first coefficient, and it has ``n_coef``
        coefficients."""
        rows = np.asarray(rows, dtype=np.intp)
        self.parts.append((rows, np.asarray(cols, dtype=np.intp),
                           self.n_coef + np.asarray(coef_offsets, dtype=np.intp),
                           np.asarray(pattern, dtype=float)))
        self.n_coef += n_coef

    def empty(self, n_coef: int = 0) -> None:
        """The next element has no triplets here (but maybe coefficients of this matrix)."""
        self.parts.append((np.zeros(0, np.intp),) * 3 + (np.zeros(0),))
        self.n_coef += n_coef

    def build(self, n_dof: int) -> Pattern:
        lengths = [len(p[0]) for p in self.parts]
        stops = np.cumsum(lengths)
        starts = stops - lengths
        rows, cols, coef, pattern = (np.concatenate([p[i] for p in self.parts])
                                     for i in range(4))
        nonempty = np.flatnonzero(np.array(lengths) > 0)
        return Pattern(rows, cols, coef, pattern,
                       tuple(zip(starts.tolist(), stops.tolist(), strict=True)), nonempty,
                       starts[nonempty], rows * n_dof + cols, np.flatnonzero(rows == cols))


def pair(i: np.ndarray, j: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Rows and columns of [[a, b], [b, a]] blocks at node pairs (i, j)."""
    return np.concatenate([i, j, i, j]), np.concatenate([i, j, j, i])


def add_two_node(builder: PatternBuilder, ends: Sequence[int | None]) -> None:
    """[[1, -1], [-1, 1]] between two DOFs, or 1 on the diagonal where one end is ground
    (None): a spring's or a damper's one coefficient."""
    if None in ends:
        dof = ends[0] if ends[1] is None else ends[1]
        builder.add([dof], [dof], [0], [1.0], 1)
    else:
        rows, cols = pair(np.array([ends[0]]), np.array([ends[1]]))
        builder.add(rows, cols, np.zeros(4), [1.0, 1.0, -1.0, -1.0], 1)


class TorqueBuilder:
    """Torque rows of the elements: elastic (over K coefficients), viscous (over C ones)."""

    def __init__(self) -> None:
        self.tk, self.tc = PatternBuilder(), PatternBuilder()
        self.element: list[int] = []
        self.spans: list[tuple[int, int]] = []

    def add(self, element: int, n_rows: int, elastic: tuple | int | None = None,
            viscous: tuple | int | None = None) -> None:
        """``elastic``/``viscous``: (local rows, cols, coefficient offsets, pattern, n_coef),
        or the number of the element's coefficients (of K, of C) that give no torque."""
        start = len(self.element)
        for builder, part in ((self.tk, elastic), (self.tc, viscous)):
            if part is None or isinstance(part, int):
                builder.empty(part or 0)
            else:
                rows, cols, offsets, pattern, n_coef = part
                builder.add(start + np.asarray(rows, dtype=np.intp), cols, offsets, pattern,
                            n_coef)
        self.element.extend([element] * n_rows)
        self.spans.append((start, start + n_rows))

    def two_node(self, element: int, ends: Sequence[int | None], n_coef_k: int | None,
                 n_coef_c: int | None) -> None:
        """One row: coefficient x (x_b - x_a), or x at the one end off the frame."""
        if None in ends:
            dof = ends[0] if ends[1] is None else ends[1]
            part = ([0], [dof], [0], [1.0])
        else:
            part = ([0, 0], [ends[0], ends[1]], [0, 0], [-1.0, 1.0])
        self.add(element, 1, None if n_coef_k is None else (*part, n_coef_k),
                 None if n_coef_c is None else (*part, n_coef_c))
