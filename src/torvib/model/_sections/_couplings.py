"""The ``springs`` and ``dampers`` sections: elements between two nodes (one may be the
ground): couplings and rigid joints, viscous dampers."""

from __future__ import annotations

from ...errors import ModelError
from .. import _units as units
from .._reading._readers import (
    Path,
    as_mapping,
    by_name,
    check_keys,
    describe,
    dotted,
    node_refs,
    quantity_at,
)
from .._types import Damper, Spring


def springs(data: dict) -> dict[str, Spring]:
    """The ``springs`` section of the top-level ``data``: name -> :class:`Spring`."""
    return by_name(data, "springs", (), _spring)


def dampers(data: dict) -> dict[str, Damper]:
    """The ``dampers`` section of the top-level ``data``: name -> :class:`Damper`."""
    return by_name(data, "dampers", (), _damper)


def _between(data: dict, path: Path) -> tuple[str, str]:
    between = node_refs(data["between"], (*path, "between"))
    if len(between) != 2:
        raise ModelError(f"expected two nodes (one may be 'ground'), got {len(between)}",
                         path=dotted((*path, "between")))
    return between


_SPRING_DAMPING = ("loss_factor", "relative_damping", "damping", "rated_vibratory_torque")


def _spring(data, path: Path) -> Spring:
    data = as_mapping(data, path)
    check_keys(data, path, required=("between",),
               optional=("stiffness", "rigid", *_SPRING_DAMPING, "rated_torque"))
    rigid = data.get("rigid", False)
    if not isinstance(rigid, bool):
        raise ModelError(f"expected true or false, got {describe(rigid)}",
                         path=dotted((*path, "rigid")))
    if rigid:
        for key in ("stiffness", *_SPRING_DAMPING):
            if key in data:
                raise ModelError(f"a rigid joint has no stiffness and no damping: give "
                                 f"'{key}' or 'rigid: true', not both", path=dotted((*path, key)))
        if "rated_torque" in data:
            raise ModelError("a rigid joint carries no computed torque: 'rated_torque' needs "
                             "a stiffness", path=dotted((*path, "rated_torque")))
        return Spring(between=_between(data, path), stiffness=None, rigid=True)
    if "stiffness" not in data:
        raise ModelError("missing key 'stiffness' (or 'rigid: true' for a joint that turns "
                         "both nodes as one)", path=dotted((*path, "stiffness")))
    if "loss_factor" in data and "relative_damping" in data:
        raise ModelError("give either 'loss_factor' (eta) or 'relative_damping' (psi = 2 pi "
                         "eta), not both", path=dotted((*path, "relative_damping")))
    return Spring(between=_between(data, path),
                  stiffness=quantity_at(data, "stiffness", units.TORSIONAL_STIFFNESS, path),
                  loss_factor=quantity_at(data, "loss_factor", units.FRACTION, path),
                  relative_damping=quantity_at(data, "relative_damping", units.FRACTION, path),
                  damping=quantity_at(data, "damping", units.DAMPING, path, 0.0),
                  rated_vibratory_torque=quantity_at(data, "rated_vibratory_torque", units.TORQUE,
                                                     path),
                  rated_torque=quantity_at(data, "rated_torque", units.TORQUE, path))


def _damper(data, path: Path) -> Damper:
    data = as_mapping(data, path)
    check_keys(data, path, required=("between", "coefficient"))
    return Damper(between=_between(data, path),
                  coefficient=quantity_at(data, "coefficient", units.DAMPING, path))
