"""The ``materials`` section: shear modulus, density, damping and limits of each material
(the continuous vibratory amplitude ``allowable_shear_stress``, the transient peak
``allowable_transient_shear_stress``), with its S-N curve in shear (``fatigue``) for the
transient fatigue check."""

from __future__ import annotations

from .. import _units as units
from .._reading._readers import (
    Path,
    as_mapping,
    by_name,
    check_keys,
    finite_at,
    quantity_at,
)
from .._types import Fatigue, Material


def materials(data: dict) -> dict[str, Material]:
    """The section of the top-level ``data``: name -> :class:`Material` (empty if absent)."""
    return by_name(data, "materials", (), _material)


def _material(data, path: Path) -> Material:
    data = as_mapping(data, path)
    check_keys(data, path, required=("shear_modulus", "density"),
               optional=("loss_factor", "allowable_shear_stress",
                         "allowable_transient_shear_stress", "fatigue"))
    return Material(
        shear_modulus=quantity_at(data, "shear_modulus", units.MODULUS, path),
        density=quantity_at(data, "density", units.DENSITY, path),
        loss_factor=quantity_at(data, "loss_factor", units.FRACTION, path, 0.0),
        allowable_shear_stress=quantity_at(data, "allowable_shear_stress", units.STRESS, path),
        fatigue=_fatigue(data["fatigue"], (*path, "fatigue"))
        if data.get("fatigue") is not None else None,
        allowable_transient_shear_stress=quantity_at(data, "allowable_transient_shear_stress",
                                                     units.STRESS, path),
    )


def _fatigue(data: object, path: Path) -> Fatigue:
    """A material's ``fatigue`` mapping: its S-N curve in shear."""
    data = as_mapping(data, path, what="{stress_amplitude, cycles, exponent, ultimate_strength}")
    check_keys(data, path, required=("stress_amplitude", "cycles", "exponent", "ultimate_strength"))
    return Fatigue(stress_amplitude=quantity_at(data, "stress_amplitude", units.STRESS, path),
                   cycles=finite_at(data, "cycles", path),
                   exponent=finite_at(data, "exponent", path),
                   ultimate_strength=quantity_at(data, "ultimate_strength", units.STRESS, path))
