"""The resonance check: every flexible mode against every excitation, by the margin rule.

:func:`resonance` runs the whole analysis of a model: its excitations over the operating
speeds (:func:`torvib.excitations`), enough modes to pass the cut-off, their bands over the
parameter ranges (:func:`torvib.frequency_bands`) and the check. :func:`check` is the check
alone, a few array operations on a set of modes (the rule: :mod:`torvib.analysis._margins`),
so that a tuning loop re-checks each candidate's modes against the same excitations cheaply.

Modes above the cut-off (``resonance.max_frequency``; default (1 + m) times the highest
excitation, above which no mode can fail) are left out and listed; rigid-body modes are never
checked.
"""

from __future__ import annotations

import numpy as np

from ..errors import ArgumentError, ModelError
from ..fe._assembly import System, assemble
from ..model._origin import located
from ..model._types import Model
from ..model._validation._values import margin_problem
from ._bands import FrequencyBands, fixed_bands, frequency_bands
from ._excitations import Excitations, excitations
from ._margins import above_cutoff, default_max_frequency_hz, passes, separation_margin
from ._modal import DENSE_LIMIT, SPARSE_DEFAULT_MODES, Modes, max_modes, modal
from ._resonance_result import LeftOut, ModeCheck, Resonance


def _mode_check(number, bands, excitations, row, separation, dominant) -> ModeCheck:
    """The verdict of mode ``number`` from its ``row`` of margins: its nearest excitation."""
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


def _checked_or_left_out(modes: Modes, excitations: Excitations,
                         above: np.ndarray) -> tuple[list[LeftOut], list[int]]:
    """(the modes left out with their reason, the 1-based numbers of the modes to check)."""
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
    return left_out, numbers


@located
def check(modes: Modes, excitations: Excitations, *, margin: float | None = None,
          max_frequency_hz: float | None = None,
          bands: FrequencyBands | None = None) -> Resonance:
    """Check every flexible mode's separation from every excitation.

    Cheap (array operations only): a tuning loop calls it on each candidate's modes with the
    same ``excitations``.

    Parameters
    ----------
    modes : Modes
        The modes to check (:func:`torvib.modal`).
    excitations : Excitations
        The excitation lines (:func:`torvib.excitations`).
    margin : float, optional
        The separation margin m [-], a fraction (0.10 for 10 %); default the model's
        ``resonance.separation_margin``.
    max_frequency_hz : float, optional
        Cut-off [Hz]; default the model's ``resonance.max_frequency``, else (1 + m) x the
        highest excitation.
    bands : FrequencyBands, optional
        Each mode's band over parameter ranges (:func:`torvib.frequency_bands`);
        default the eigenfrequencies themselves.

    Returns
    -------
    Resonance
        ``checks`` (one :class:`~torvib.ModeCheck` per checked mode: its nearest excitation,
        signed margin and verdict), ``margins`` against every excitation, the modes
        ``left_out`` and why, ``ok`` (every checked mode passes and the check is complete).

    Raises
    ------
    ModelError
        The model's margin is outside [0, 1) or its cut-off is not positive.
    ArgumentError
        The same of the arguments.

    Examples
    --------
    >>> system = torvib.assemble(torvib.load("examples/mill-side-drive.yaml"))
    >>> result = torvib.check(torvib.modal(system), torvib.excitations(system))
    >>> first = result.checks[0]
    >>> first.mode, round(first.frequency_hz, 3), first.nearest_excitation, first.ok
    (1, 7.146, 'output_a/output_b 2x', True)
    >>> [c.mode for c in result.violations]
    [2, 3, 5, 6, 12, 13]
    >>> torvib.check(result.modes, result.excitations, margin=0.03).ok
    False
    """
    separation, cutoff, default = _settings(modes.system.model, excitations, margin,
                                            max_frequency_hz)
    bands = fixed_bands(modes) if bands is None else bands
    above = above_cutoff(bands, excitations, separation, cutoff, default)
    left_out, numbers = _checked_or_left_out(modes, excitations, above)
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
    model : Model
        The drivetrain.
    margin : float, optional
        The separation margin m [-], a fraction (``resonance.separation_margin``, default
        0.10).
    speed_rpm : float, optional
        A fixed driver speed [rpm] instead of ``operation.speed``.
    speed_range_rpm : tuple of float, optional
        A driver speed range (min, max) [rpm] instead of ``operation.speed``.
    max_frequency_hz : float, optional
        Cut-off [Hz] (``resonance.max_frequency``; default (1 + m) x the highest excitation).
    ranges : dict, optional
        Parameter path -> (low, high) [SI] (``resonance.ranges``); ``{}`` for none.
    n_modes : int, optional
        Modes to compute; default enough to pass the cut-off.

    Returns
    -------
    Resonance
        The check of every flexible mode (see :func:`check`), its ``excitations``, the
        ``modes`` and their ``bands`` over the parameter ranges.

    Raises
    ------
    ModelError
        No ``operation`` section, too many ranges, or an invalid corner model.
    ArgumentError
        A margin outside [0, 1), a cut-off or a speed that is not positive.

    Examples
    --------
    The conveyor's tyre coupling is known within 45-85 kN m/rad: its modes are bands.

    >>> result = torvib.resonance(torvib.load("examples/variable-speed-conveyor.yaml"))
    >>> print(result.summary())
    2 of 7 checked modes violate the 10 % margin (13 excitations, cut-off 1045 Hz)
    >>> c = result.check_of(4)
    >>> round(c.low_hz, 1), round(c.high_hz, 1), c.nearest_excitation, round(c.margin, 3)
    (54.7, 69.4, 'motor/input 2x', 0.095)
    """
    system = assemble(model)
    exc = excitations(system, speed_rpm=speed_rpm, speed_range_rpm=speed_range_rpm)
    _, cutoff, _ = _settings(model, exc, margin, max_frequency_hz)
    modes = _modes_up_to(system, cutoff, n_modes)
    bands = frequency_bands(modes, model.resonance.ranges if ranges is None else ranges)
    return check(modes, exc, margin=margin, max_frequency_hz=max_frequency_hz, bands=bands)
