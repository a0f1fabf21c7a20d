"""The ``damping`` section: modal damping ratios and Rayleigh factors of the whole train."""

from __future__ import annotations

import warnings

from ...errors import ModelError, ModelWarning
from .. import _units as units
from .._reading import _limits as limits
from .._reading._readers import Path, as_mapping, check_keys, describe, dotted, quantity_at
from .._types import Damping

PLAUSIBLE_DAMPING_RATIO = 0.30
"""Largest plausible modal damping ratio [-]: drivetrains show 0.5 % to some 10 % of
critical damping, up to about 30 % in a mode that a torsional damper is tuned to. A ratio
above (up to the refused 100 %) is read as written and warned about: a plain 0.6 is 60 %."""


def damping(data: dict) -> Damping:
    """The section of the top-level ``data`` (no damping where it is absent)."""
    if data.get("damping") is None:
        return Damping()
    return _damping(data["damping"], ("damping",))


def _damping(data, path: Path) -> Damping:
    data = as_mapping(data, path)
    check_keys(data, path, optional=("modal", "rayleigh"))
    modal: float | None = None
    modes: dict[int, float] = {}
    if data.get("modal") is not None:
        modal, modes = _modal(data["modal"], (*path, "modal"))
    a = b = 0.0
    if data.get("rayleigh") is not None:
        where = (*path, "rayleigh")
        raw = as_mapping(data["rayleigh"], where, what="a mapping {mass: A 1/s, stiffness: B s}")
        check_keys(raw, where, optional=("mass", "stiffness"))
        a = quantity_at(raw, "mass", units.RATE, where, 0.0)
        b = quantity_at(raw, "stiffness", units.TIME, where, 0.0)
    return Damping(modal=modal, modal_modes=modes, rayleigh_mass=a, rayleigh_stiffness=b)


def _ratio(value: object, where: Path) -> float:
    """A modal damping ratio [-], with a warning where it is implausibly large (the range
    [0, 1) is the validation's)."""
    ratio = limits.quantity(value, units.FRACTION, path=dotted(where))
    if PLAUSIBLE_DAMPING_RATIO < ratio < 1:
        hint = (f"; a plain number is a fraction: did you mean '{value:g} %'?"
                if isinstance(value, int | float) and not isinstance(value, bool) else "")
        warnings.warn(ModelWarning(
            f"a modal damping ratio of {100 * ratio:g} % is implausible: drivetrains show "
            f"0.5 % to some 10 % of critical damping, up to about "
            f"{100 * PLAUSIBLE_DAMPING_RATIO:g} % in a mode that a torsional damper is tuned "
            f"to{hint}", path=dotted(where)), stacklevel=2)
    return ratio


def _modal(raw: object, where: Path) -> tuple[float | None, dict[int, float]]:
    """``modal``: one damping ratio for every mode, or ``{default, modes: {N: ratio}}``."""
    if not isinstance(raw, dict):
        return _ratio(raw, where), {}
    check_keys(raw, where, optional=("default", "modes"))
    modal = _ratio(raw["default"], (*where, "default")) if "default" in raw else None
    modes: dict[int, float] = {}
    if raw.get("modes") is not None:
        table = as_mapping(raw["modes"], (*where, "modes"),
                           what="a mapping of mode numbers to damping ratios")
        for number, ratio in table.items():
            key = (*where, "modes", number)
            text = str(number).strip()
            if isinstance(number, bool) or not text.isdigit() or int(text) < 1:
                raise ModelError(f"expected a mode number (1, 2, ...), got "
                                 f"{describe(number)}", path=dotted(key))
            # a mode number beyond the degrees of freedom names no mode of any model read
            modes[limits.whole(int(text), "modes", path=dotted(key))] = _ratio(ratio, key)
    return modal, modes
