"""Separation-margin check of the eigenfrequencies against the excitations (API 613/617/684).

Every flexible mode must lie outside the band [f_lo (1 - m), f_hi (1 + m)] of every
excitation, where [f_lo, f_hi] is the excitation's band over the operating speed range (one
frequency at a fixed speed) and m the separation margin. The margin of a mode against one
excitation is the signed fraction

    margin = (f_n - f_e) / f_e,

with f_e the point of the excitation band nearest the mode: negative where the mode lies below
the excitation, 0 where the mode lies inside the band. With parameter ranges the mode itself is
a band [f_n,lo, f_n,hi] (:func:`torvib.frequency_bands`) and the margin is taken between the nearest
edges (0 where the bands overlap). A mode passes when |margin| > m: a margin of exactly m puts
the mode on the edge of the closed band and fails.

Modes above the cut-off (``resonance.max_frequency``; default (1 + m) times the highest
excitation, above which no mode can fail) are left out and listed; rigid-body modes are never
checked.

The pieces are separate so that a tuning loop can re-check cheaply: the excitations depend on
teeth and speeds only (:func:`torvib.excitations`), and :func:`check` is a few array operations
on a new set of modes.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike

from ..errors import ArgumentError, ModelError
from ..fe._assembly import System, assemble
from ..model._origin import located
from ..model._records import Tabular
from ..model._types import Model
from ..model._validation._values import margin_problem
from ._bands import FrequencyBands, fixed_bands, frequency_bands
from ._excitations import Excitations, excitations
from ._modal import DENSE_LIMIT, SPARSE_DEFAULT_MODES, Modes, max_modes, modal

MARGIN_DEFINITION = (
    "margin = (f_n - f_e) / f_e, signed (negative: the mode lies below the excitation), f_e "
    "the point of the excitation's band over the operating speeds nearest the mode (the "
    "nearest edges of both bands where the mode has a band over parameter ranges), 0 where "
    "the bands overlap; a mode passes when |margin| > m, i.e. it lies outside "
    "[f_lo (1 - m), f_hi (1 + m)]; a margin of exactly m fails"
)


def separation_margin(mode_low_hz: ArrayLike, mode_high_hz: ArrayLike, exc_low_hz: ArrayLike,
                      exc_high_hz: ArrayLike) -> np.ndarray:
    """Signed separation margin between mode bands and excitation bands (broadcasting).

    Parameters
    ----------
    mode_low_hz, mode_high_hz : array_like
        Edges of each mode's band [Hz] (equal for a single frequency).
    exc_low_hz, exc_high_hz : array_like
        Edges of each excitation's band [Hz] (equal at a fixed speed).

    Returns
    -------
    numpy.ndarray
        (f_n,lo - f_hi) / f_hi where the mode lies above, (f_n,hi - f_lo) / f_lo where it lies
        below (negative), 0 where the bands overlap.
    """
    a, b, lo, hi = np.broadcast_arrays(*(np.asarray(x, dtype=float) for x in
                                         (mode_low_hz, mode_high_hz, exc_low_hz, exc_high_hz)))
    out = np.zeros(a.shape)
    above = a > hi
    below = b < lo
    # Division only where the branch applies: an excitation band may start at 0 Hz (a speed
    # range from standstill), and nothing lies below it.
    np.divide(a - hi, hi, out=out, where=above)
    np.divide(b - lo, lo, out=out, where=below)
    return out


def passes(margin: ArrayLike, separation: float) -> np.ndarray:
    """True where |margin| > m (a margin of exactly m fails)."""
    return np.abs(margin) > separation


@dataclass(frozen=True)
class ModeCheck:
    """The check of one mode against its nearest excitation.

    Attributes
    ----------
    mode : int
        1-based mode number.
    frequency_hz : float
        Eigenfrequency [Hz] of the model as given.
    low_hz, high_hz : float
        The mode's band [Hz] over the parameter ranges (both equal ``frequency_hz`` without).
    nearest_excitation : str
        Name of the excitation with the smallest |margin| (the first of several at 0).
    excitation_index : int
        Its index in ``Resonance.excitations.lines``.
    excitation_hz : float
        The point [Hz] of that excitation's band nearest the mode.
    excitation_low_hz, excitation_high_hz : float
        That excitation's band [Hz] over the operating speeds.
    margin : float
        Signed margin against it (a fraction; see :data:`MARGIN_DEFINITION`).
    ok : bool
        |margin| > separation margin.
    dominant : tuple of (str, float)
        Elements with the largest shares of the mode's strain energy.
    """

    mode: int
    frequency_hz: float
    low_hz: float
    high_hz: float
    nearest_excitation: str
    excitation_index: int
    excitation_hz: float
    excitation_low_hz: float
    excitation_high_hz: float
    margin: float
    ok: bool
    dominant: tuple[tuple[str, float], ...]


@dataclass(frozen=True)
class LeftOut:
    """A mode not checked; ``reason``: ``"rigid-body mode"``, ``"above the cut-off"``,
    ``"no excitations"`` (the model has none to check against) or ``"lost in round-off"``
    (an ill-conditioned model: the mode's frequency carries no digit, and the check is
    incomplete)."""

    mode: int
    frequency_hz: float
    reason: str


@dataclass(frozen=True, eq=False)
class Resonance(Tabular):
    """Result of a resonance check.

    Attributes
    ----------
    excitations : Excitations
        The excitation lines and the operating speed(s).
    separation_margin : float
        m, a fraction.
    max_frequency_hz : float
        Cut-off [Hz]: modes whose band lies wholly above it are left out.
    max_frequency_default : bool
        True where the cut-off is the default (1 + m) x the highest excitation.
    checks : tuple of ModeCheck
        One per checked mode, in mode order.
    margins : numpy.ndarray
        ``len(checks) x len(excitations)``: signed margin of every checked mode against every
        excitation.
    left_out : tuple of LeftOut
        Rigid-body modes and modes above the cut-off.
    modes : Modes
        The nominal modes.
    bands : FrequencyBands
        Each mode's band over the parameter ranges (zero width without ranges).
    complete : bool
        False where fewer modes were computed than reach the cut-off (a sparse solution with
        too few modes): modes above the highest computed one are unchecked.
    """

    excitations: Excitations
    separation_margin: float
    max_frequency_hz: float
    max_frequency_default: bool
    checks: tuple[ModeCheck, ...]
    margins: np.ndarray
    left_out: tuple[LeftOut, ...]
    modes: Modes
    bands: FrequencyBands
    complete: bool

    definition = MARGIN_DEFINITION

    def __repr__(self) -> str:
        return self.short_repr()

    def summary(self) -> str:
        return (f"{len(self.violations)} of {len(self.checks)} checked modes violate the "
                f"{100 * self.separation_margin:g} % margin "
                f"({len(self.excitations)} excitations, cut-off {self.max_frequency_hz:.4g} Hz)")

    def records(self) -> list[dict]:
        """One row a checked mode, in mode order."""
        return [{"mode": c.mode, "frequency_hz": c.frequency_hz,
                 "nearest_excitation": c.nearest_excitation, "excitation_hz": c.excitation_hz,
                 "margin": c.margin, "ok": c.ok} for c in self.checks]

    @property
    def violations(self) -> tuple[ModeCheck, ...]:
        """The checks that fail, in mode order."""
        return tuple(c for c in self.checks if not c.ok)

    @property
    def ok(self) -> bool:
        """True when every checked mode keeps the margin (and the check is complete)."""
        return self.complete and not self.violations

    def check_of(self, mode: int) -> ModeCheck | None:
        """The check of a 1-based mode number, None where it was left out."""
        for c in self.checks:
            if c.mode == mode:
                return c
        return None


def default_max_frequency_hz(excitations: Excitations, separation: float) -> float:
    """(1 + m) x the highest excitation [Hz]: no mode above it can break the margin."""
    if len(excitations) == 0:
        return 0.0
    return float((1.0 + separation) * np.max(excitations.high_hz))


def _mode_check(number, bands, excitations, row, separation, dominant) -> ModeCheck:
    j = int(np.argmin(np.abs(row)))
    line = excitations.lines[j]
    i = number - 1
    nominal = float(bands.nominal_hz[i])
    if row[j] > 0:
        f_e = line.high_hz
    elif row[j] < 0:
        f_e = line.low_hz
    else:
        f_e = float(np.clip(nominal, line.low_hz, line.high_hz))
    return ModeCheck(mode=number, frequency_hz=nominal, low_hz=float(bands.low_hz[i]),
                     high_hz=float(bands.high_hz[i]), nearest_excitation=line.name,
                     excitation_index=j, excitation_hz=float(f_e), excitation_low_hz=line.low_hz,
                     excitation_high_hz=line.high_hz, margin=float(row[j]),
                     ok=bool(passes(row[j], separation)), dominant=tuple(dominant))


def _settings(model: Model, excitations: Excitations, margin, max_frequency_hz):
    """(m, cut-off [Hz], whether the cut-off is the default): arguments over the model's."""
    spec = model.resonance
    separation = spec.separation_margin if margin is None else margin
    problem = margin_problem(separation)
    if problem is not None:
        if margin is None:
            raise ModelError(problem, path="resonance.separation_margin")
        raise ArgumentError(problem)
    cutoff = spec.max_frequency_hz if max_frequency_hz is None else max_frequency_hz
    if cutoff is None:
        return float(separation), default_max_frequency_hz(excitations, separation), True
    if not cutoff > 0:
        message = f"the cut-off frequency must be positive, got {cutoff:g} Hz"
        if max_frequency_hz is None:
            raise ModelError(message, path="resonance.max_frequency")
        raise ArgumentError(message)
    return float(separation), float(cutoff), False


def _above(bands: FrequencyBands, excitations: Excitations, separation: float, cutoff: float,
           default: bool) -> np.ndarray:
    """Modes above the cut-off (the whole band above it)."""
    if not default or len(excitations) == 0:
        return bands.low_hz > cutoff
    # The default cut-off (1 + m) f_max, judged by the margin from the highest line itself:
    # a mode exactly m above it is on the band's edge, fails, and must not be left out by a
    # rounding of the product (1 + m) f_max.
    top = int(np.argmax(excitations.high_hz))
    line = excitations.lines[top]
    return separation_margin(bands.low_hz, bands.high_hz, line.low_hz, line.high_hz) \
        > separation


@located
def check(modes: Modes, excitations: Excitations, *, margin: float | None = None,
          max_frequency_hz: float | None = None,
          bands: FrequencyBands | None = None) -> Resonance:
    """Check every flexible mode's separation from every excitation.

    Cheap (array operations only): a tuning loop calls it on each candidate's modes with the
    same ``excitations``.

    Parameters
    ----------
    modes
        The modes to check (:func:`torvib.modal`).
    excitations
        The excitation lines (:func:`torvib.excitations`).
    margin
        The separation margin m, a fraction (0.10 for 10 %); default the model's
        ``resonance.separation_margin``.
    max_frequency_hz
        Cut-off [Hz]; default the model's ``resonance.max_frequency``, else (1 + m) x the
        highest excitation.
    bands
        Each mode's band over parameter ranges (:func:`torvib.frequency_bands`);
        default the eigenfrequencies themselves.

    Returns
    -------
    Resonance
    """
    separation, cutoff, default = _settings(modes.system.model, excitations, margin,
                                            max_frequency_hz)
    bands = fixed_bands(modes) if bands is None else bands
    above = _above(bands, excitations, separation, cutoff, default)
    left_out, numbers = [], []
    for i, f in enumerate(modes.frequencies_hz):
        if modes.rigid[i]:
            left_out.append(LeftOut(i + 1, float(f), "rigid-body mode"))
        elif modes.unresolved[i]:  # no digit: neither "ok" nor "FAIL" can be said of it
            left_out.append(LeftOut(i + 1, float(f), "lost in round-off"))
        elif len(excitations) == 0:
            left_out.append(LeftOut(i + 1, float(f), "no excitations"))
        elif above[i]:
            left_out.append(LeftOut(i + 1, float(f), "above the cut-off"))
        else:
            numbers.append(i + 1)
    index = np.array(numbers, dtype=np.intp) - 1
    margins = separation_margin(bands.low_hz[index, None], bands.high_hz[index, None],
                                excitations.low_hz[None, :], excitations.high_hz[None, :])
    checks = tuple(_mode_check(n, bands, excitations, margins[k], separation,
                               modes.dominant(n, count=2)) for k, n in enumerate(numbers))
    computed_all = len(modes.eigenvalues) == modes.system.n_free
    complete = (computed_all or float(np.max(bands.low_hz)) > cutoff) and \
        not modes.unresolved.any()
    return Resonance(excitations=excitations, separation_margin=separation,
                     max_frequency_hz=cutoff, max_frequency_default=default, checks=checks,
                     margins=margins, left_out=tuple(left_out), modes=modes, bands=bands,
                     complete=complete)


def _modes_up_to(system: System, cutoff_hz: float, n_modes: int | None) -> Modes:
    """Modes reaching past the cut-off: all for a dense model, more and more for a sparse one."""
    if n_modes is not None or system.n_free <= DENSE_LIMIT:
        return modal(system, n_modes=n_modes)
    count = SPARSE_DEFAULT_MODES
    most = max_modes(system.n_free)  # beyond: incomplete, and the result says so
    while True:
        modes = modal(system, n_modes=min(count, most))
        if modes.frequencies_hz[-1] > cutoff_hz or count >= min(system.n_free, most):
            return modes
        count *= 2


@located
def resonance(model: Model, *, margin: float | None = None,
              speed_rpm: float | None = None,
              speed_range_rpm: tuple[float, float] | None = None,
              max_frequency_hz: float | None = None,
              ranges: dict[str, tuple[float, float]] | None = None,
              n_modes: int | None = None) -> Resonance:
    """Resonance analysis of a model: excitations, mode bands, separation margins.

    Every option defaults to the model's ``operation`` and ``resonance`` sections.

    Parameters
    ----------
    model
        The drivetrain.
    margin
        The separation margin m, a fraction (``resonance.separation_margin``, default 0.10).
    speed_rpm, speed_range_rpm
        A fixed driver speed [rpm] or a range (min, max) [rpm] instead of ``operation.speed``.
    max_frequency_hz
        Cut-off [Hz] (``resonance.max_frequency``; default (1 + m) x the highest excitation).
    ranges
        Parameter path -> (low, high) [SI] (``resonance.ranges``); ``{}`` for none.
    n_modes
        Modes to compute; default enough to pass the cut-off.

    Returns
    -------
    Resonance

    Raises
    ------
    ModelError
        No ``operation`` section, too many ranges, or an invalid corner model.
    ArgumentError
        A margin outside [0, 1), a cut-off or a speed that is not positive.
    """
    system = assemble(model)
    exc = excitations(system, speed_rpm=speed_rpm, speed_range_rpm=speed_range_rpm)
    _, cutoff, _ = _settings(model, exc, margin, max_frequency_hz)
    modes = _modes_up_to(system, cutoff, n_modes)
    bands = frequency_bands(modes, model.resonance.ranges if ranges is None else ranges)
    return check(modes, exc, margin=margin, max_frequency_hz=max_frequency_hz, bands=bands)


@dataclass(frozen=True)
class Crossing:
    """Where a speed-proportional excitation line meets a mode (Campbell diagram).

    ``speed_rpm`` is the driver speed [rpm] at which the line reaches the mode's frequency
    ``frequency_hz`` [Hz]; ``in_range`` says whether it lies in the operating range.
    """

    mode: int
    excitation: str
    speed_rpm: float
    frequency_hz: float
    in_range: bool


def crossings(result: Resonance, *, max_speed_rpm: float | None = None) -> tuple[Crossing, ...]:
    """Every crossing of a checked mode with a speed-proportional line up to a speed.

    Parameters
    ----------
    result
        A resonance check.
    max_speed_rpm
        Highest driver speed [rpm] to look at; default the top of the operating range.

    Returns
    -------
    tuple of Crossing
        Sorted by speed. Modes are independent of the speed (no gyroscopic term in the
        torsional equations), so the line ``f = c n`` meets mode f_n at n = f_n / c.
    """
    low, high = result.excitations.speed_range_rpm
    top = high if max_speed_rpm is None else max_speed_rpm
    out = []
    for c in result.checks:
        for line in result.excitations.lines:
            if not line.moves_with_speed:
                continue
            speed = (c.frequency_hz - line.fixed_hz) / line.hz_per_rpm
            if 0 < speed <= top:
                out.append(Crossing(c.mode, line.name, float(speed), c.frequency_hz,
                                    bool(low <= speed <= high)))
    return tuple(sorted(out, key=lambda x: (x.speed_rpm, x.mode, x.excitation)))
