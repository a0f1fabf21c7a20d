"""Eigenfrequency bands over parameter ranges, exact at the corners of the range box.

A parameter known only within bounds (a rubber coupling's dynamic stiffness, a mesh stiffness)
turns each eigenfrequency into a band. The model is re-analysed exactly at every corner of the
box of ranges (2^k analyses for k ranged parameters, no first-order extrapolation), and each
corner's modes are paired with the nominal ones by shape (MAC, :func:`torvib.pair_modes`):
close modes may swap order across the box, and a band follows a physical mode, not a number.

Corners give the exact extremes wherever a frequency is monotone in each parameter over its
range. For a pure stiffness or a pure inertia the k-th eigenvalue is (raising a stiffness adds
a positive semi-definite term to K and can only raise every eigenvalue, raising an inertia only
lower it: Courant-Fischer), so the corners bound every ordered eigenvalue exactly; a mode
followed by shape through a veering, or a parameter that moves both K and M (a shaft
diameter), can, rarely, have an extreme inside the box.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass, field

import numpy as np

from ..errors import ModelError
from ..fe._assembly import assemble
from ..model._frozen import FrozenDict, freeze_fields
from ..model._origin import located
from ..model._parameters import resolve, with_values
from ._modal import Modes, modal
from ._pairing import paired_mac

MAX_RANGES = 8
"""Most ranged parameters analysed at all corners (2^8 = 256 exact analyses)."""


@dataclass(frozen=True, eq=False)
class FrequencyBands:
    """Each mode's eigenfrequency band over the parameter ranges.

    Attributes
    ----------
    nominal_hz : numpy.ndarray
        Eigenfrequencies [Hz] of the model as given (for reference: with ranges, the band
        comes from the corners only).
    low_hz, high_hz : numpy.ndarray
        Band edges [Hz] of every mode (the nominal frequency where there are no ranges).
    ranges : dict
        Full parameter path -> (low, high) [SI].
    corners : tuple of dict
        Parameter values [SI] at each corner, in the order of ``corner_hz``.
    corner_hz : numpy.ndarray
        ``n_corners x n_modes``: the frequency of each nominal mode at each corner (NaN where a
        corner has no counterpart).
    min_mac : numpy.ndarray
        Per mode, the lowest MAC of its pairing over the corners (1 where there are no
        ranges); well below 1 says the mode changes shape across the box.
    """

    nominal_hz: np.ndarray
    low_hz: np.ndarray
    high_hz: np.ndarray
    ranges: dict[str, tuple[float, float]] = field(default_factory=FrozenDict)
    corners: tuple[dict[str, float], ...] = ()
    corner_hz: np.ndarray = field(default_factory=lambda: np.zeros((0, 0)))
    min_mac: np.ndarray = field(default_factory=lambda: np.zeros(0))

    def __post_init__(self) -> None:
        freeze_fields(self, "ranges", "corners")
        object.__setattr__(self, "corners", tuple(FrozenDict(c) for c in self.corners))

    @property
    def n_analyses(self) -> int:
        """Exact re-analyses made (one per corner)."""
        return len(self.corners)


def fixed_bands(modes: Modes) -> FrequencyBands:
    """Bands of zero width: the eigenfrequencies themselves (a model without ranges).

    Parameters
    ----------
    modes : Modes
        The modes (:func:`torvib.modal`).

    Returns
    -------
    FrequencyBands
        ``low_hz`` = ``high_hz`` = ``nominal_hz``, the eigenfrequencies [Hz]; no corners.

    Examples
    --------
    >>> modes = torvib.modal(torvib.assemble(torvib.load("examples/mill-side-drive.yaml")))
    >>> bands = torvib.fixed_bands(modes)
    >>> round(float(bands.low_hz[0]), 3), round(float(bands.high_hz[0]), 3), bands.n_analyses
    (7.146, 7.146, 0)
    """
    f = modes.frequencies_hz
    return FrequencyBands(nominal_hz=f, low_hz=f.copy(), high_hz=f.copy(),
                          corner_hz=np.zeros((0, len(f))), min_mac=np.ones(len(f)))


def _full_paths(model, ranges: dict) -> dict[str, tuple[float, float]]:
    out = {}
    for name, (low, high) in ranges.items():
        where = f"resonance.ranges.{name}"
        path = resolve(model, name, path=where).path
        if not low <= high:
            raise ModelError(f"low bound {low:g} is above the high bound {high:g}", path=where)
        out[path] = (float(low), float(high))
    return out


def _corner_error(exc: ModelError, values: dict[str, float], model) -> ModelError:
    """A corner that is no valid model, named by the range that makes it so."""
    from ..model._parameters import resolve

    def text(path: str, value: float) -> str:
        from ..model._units import in_display_unit

        number, unit = in_display_unit(value, resolve(model, path).kind)
        return f"{path} = {number:g} {unit}"

    culprit = next((p for p in values if exc.path and (exc.path == p or p.startswith(
        exc.path.rpartition(".")[0] + "."))), next(iter(values)))
    corner = ", ".join(text(p, v) for p, v in values.items())
    where = f" at '{exc.path}'" if exc.path and exc.path != culprit else ""
    return ModelError(f"the corner ({corner}) of the parameter ranges is not a valid "
                      f"model{where}: {exc.message}", path=f"resonance.ranges.{culprit}")


def corner_values(ranges: dict[str, tuple[float, float]]) -> list[dict[str, float]]:
    """Every corner of the box of ranges: 2^k parameter sets (fewer where low == high)."""
    axes = [sorted({low, high}) for low, high in ranges.values()]
    return [dict(zip(ranges, values, strict=True)) for values in itertools.product(*axes)]


def _paired(reference: Modes, other: Modes) -> tuple[np.ndarray, np.ndarray]:
    """Frequency and MAC of the counterpart of each reference mode in ``other``."""
    index, quality = paired_mac(reference, other)
    f = np.full(len(index), np.nan)
    found = index >= 0
    f[found] = other.frequencies_hz[index[found]]
    return f, quality


@located
def frequency_bands(modes: Modes, ranges: dict[str, tuple[float, float]], *,
                    max_ranges: int = MAX_RANGES) -> FrequencyBands:
    """Eigenfrequency bands from exact analyses at every corner of the parameter ranges.

    Parameters
    ----------
    modes : Modes
        The nominal modes (their model gives every parameter not in ``ranges``).
    ranges : dict
        Parameter path (full, or short where unique) -> (low, high) [SI].
    max_ranges : int
        Most ranged parameters accepted: the corners grow as 2^k. Beyond it the analysis
        refuses rather than sample the box and miss an extreme.

    Returns
    -------
    FrequencyBands
        Band [Hz] of each nominal mode = [min, max] of its paired frequency over the corners,
        with the corners' parameter values, every corner's frequencies and each mode's
        lowest MAC over its pairings.

    Raises
    ------
    ModelError
        More than ``max_ranges`` ranges, an unknown parameter, or a corner that is not a valid
        model (e.g. an inner diameter above the outer one).

    Examples
    --------
    The conveyor's tyre coupling lies within 45-85 kN m/rad: two corners.

    >>> model = torvib.load("examples/variable-speed-conveyor.yaml")
    >>> modes = torvib.modal(torvib.assemble(model))
    >>> bands = torvib.frequency_bands(modes, {"tyre_coupling.stiffness": (45e3, 85e3)})
    >>> bands.n_analyses, round(float(bands.low_hz[3]), 1), round(float(bands.high_hz[3]), 1)
    (2, 54.7, 69.4)
    """
    if not ranges:
        return fixed_bands(modes)
    model = modes.system.model
    ranges = _full_paths(model, ranges)
    if len(ranges) > max_ranges:
        raise ModelError(
            f"{len(ranges)} parameter ranges would need 2^{len(ranges)} = "
            f"{2 ** len(ranges)} exact analyses; at most {max_ranges} ranges are analysed at "
            f"their corners. Keep the ranges of the parameters that move the modes of "
            f"interest (see their sensitivities) and give the others fixed values",
            path="resonance.ranges")
    corners = corner_values(ranges)
    n_modes = len(modes.eigenvalues)
    corner_hz = np.empty((len(corners), n_modes))
    quality = np.empty((len(corners), n_modes))
    for i, values in enumerate(corners):
        try:
            system = assemble(with_values(model, values))
        except ModelError as exc:
            raise _corner_error(exc, values, model) from None
        other = modal(system, n_modes=n_modes, solver=modes.solver)
        corner_hz[i], quality[i] = _paired(modes, other)
    return FrequencyBands(nominal_hz=modes.frequencies_hz, low_hz=np.nanmin(corner_hz, axis=0),
                          high_hz=np.nanmax(corner_hz, axis=0), ranges=ranges,
                          corners=tuple(corners), corner_hz=corner_hz,
                          min_mac=quality.min(axis=0))
