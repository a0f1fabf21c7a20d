"""Checks of single values: positive numbers, loss factors, damping ratios, margins and
tuning bounds. Every check of the room uses them, and the stages that take such a value as
an argument (a margin, a variable's bounds) ask them what is wrong with it."""

from __future__ import annotations

import math

from ...errors import ModelError
from .._reading._limits import short
from .._types import Variable


def positive_problem(value: object, what: str, *, allow_zero: bool = False) -> str | None:
    """What is wrong with a value that must be a positive (or non-negative) number."""
    if value is None:
        return None
    if (isinstance(value, bool) or not isinstance(value, int | float)
            or (isinstance(value, int) and abs(value) > 1e300) or not math.isfinite(value)):
        return f"{what} must be a finite number, got {short(value)}"
    if value < 0 or (value == 0 and not allow_zero):
        bound = "zero or more" if allow_zero else "positive"
        return f"{what} must be {bound}, got {value:g}"
    return None


def check_positive(value: object, path: str, what: str, *, allow_zero: bool = False) -> None:
    """Refuse a value that is not a positive number (zero too, with ``allow_zero``); None
    passes (a value not given)."""
    problem = positive_problem(value, what, allow_zero=allow_zero)
    if problem is not None:
        raise ModelError(problem, path=path)


MAX_LOSS_FACTOR = 2.0
"""Largest loss factor eta read (relative damping psi = 2 pi eta up to 4 pi). Steel has some
1e-4, elastomer couplings 0.1 to 0.2, the most lossy viscoelastic layers about 1; an eta of
1e14 made the transient equations so stiff that the run never ended."""


def check_loss(value: float | None, path: str, *, relative: bool = False) -> None:
    """A loss factor eta (or, ``relative``, psi = 2 pi eta): zero or more, and physical."""
    what = "relative damping" if relative else "loss factor"
    check_positive(value, path, what, allow_zero=True)
    most = 2 * math.pi * MAX_LOSS_FACTOR if relative else MAX_LOSS_FACTOR
    if value is not None and value > most:
        raise ModelError(f"a {what} lies in 0..{most:.3g} (eta up to {MAX_LOSS_FACTOR:g}, "
                         f"psi = 2 pi eta), got {value:g}", path=path)


def variable_problem(v: Variable) -> tuple[str, str] | None:
    """(field, what is wrong) for bounds, step or weight of a tuning variable; None if good.

    0 < low < high, a positive step with a multiple within the bounds, a positive weight.
    """
    for field, what in (("low", "low bound"), ("high", "high bound"), ("step", "step"),
                        ("weight", "weight")):
        problem = positive_problem(getattr(v, field), what)
        if problem is not None:
            return field, problem
    if v.low >= v.high:
        return "low", f"low bound {v.low:g} must be below the high bound {v.high:g}"
    if v.step is not None and math.floor(v.high / v.step) * v.step < v.low - 1e-12 * v.high:
        return "step", f"no multiple of the step {v.step:g} lies within [{v.low:g}, {v.high:g}]"
    return None


def margin_problem(margin: object) -> str | None:
    """What is wrong with a separation margin (None for a fraction in [0, 1))."""
    if isinstance(margin, bool) or not isinstance(margin, int | float) or not 0 <= margin < 1:
        shown = f"{margin:g}" if isinstance(margin, int | float) else repr(margin)
        return (f"separation margin must lie in [0 %, 100 %), got {shown} (a plain number is a "
                f"fraction: write 0.1 or '10 %')")
    return None


def check_margin(margin: object, path: str) -> None:
    """Refuse a separation margin that is no fraction in [0, 1)."""
    problem = margin_problem(margin)
    if problem is not None:
        raise ModelError(problem, path=path)


def check_damping_ratio(value: float, path: str) -> None:
    """Refuse a damping ratio outside [0, 1)."""
    if not 0 <= value < 1:
        raise ModelError(f"a damping ratio lies in [0, 1) (0 % to below 100 %), got {value:g} "
                         f"(a plain number is a fraction: write 0.015 or '1.5 %')", path=path)
