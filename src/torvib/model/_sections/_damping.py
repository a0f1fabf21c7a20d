"""The ``damping`` section: modal damping ratios and Rayleigh factors of the whole train."""

from __future__ import annotations

from ...errors import ModelError
from .. import _units as units
from .._reading import _limits as limits
from .._reading._readers import Path, as_mapping, check_keys, describe, dotted, quantity_at
from .._types import Damping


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


def _modal(raw: object, where: Path) -> tuple[float | None, dict[int, float]]:
    """``modal``: one damping ratio for every mode, or ``{default, modes: {N: ratio}}``."""
    if not isinstance(raw, dict):
        return limits.quantity(raw, units.FRACTION, path=dotted(where)), {}
    check_keys(raw, where, optional=("default", "modes"))
    modal = quantity_at(raw, "default", units.FRACTION, where)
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
            modes[int(text)] = limits.quantity(ratio, units.FRACTION, path=dotted(key))
    return modal, modes
