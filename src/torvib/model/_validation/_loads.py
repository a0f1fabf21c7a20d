"""Checks of the ``loads`` section: each load's node or mesh and its amplitudes."""

from __future__ import annotations

import math

from ...errors import ModelError
from .._nodes import Nodes
from .._types import Model, TorqueLoad
from ._values import check_positive


def check_loads(model: Model, nodes: Nodes) -> None:
    """Each load: a torque at a node with a degree of freedom, or a transmission error of
    a mesh, and its amplitudes."""
    for name, load in model.loads.items():
        path = f"loads.{name}"
        if isinstance(load, TorqueLoad):
            mesh = _ground_gear(model, load.at)
            if mesh is not None:
                raise ModelError(f"'{load.at}' is a gear on the ground (the frame): it has no "
                                 f"degree of freedom to load", path=f"{path}.at")
            nodes.resolve(load.at, path=f"{path}.at")
            check_positive(load.frequency_hz, f"{path}.frequency", "frequency")
            check_positive(load.order, f"{path}.order", "order")
            _torque(load.torque, f"{path}.torque")
            continue
        if load.mesh not in model.gear_meshes:
            mesh = _ground_gear(model, load.mesh)
            if mesh is not None:
                raise ModelError(f"'{load.mesh}' is the gear on the ground of mesh '{mesh}': a "
                                 f"transmission error belongs to a mesh; write 'mesh: {mesh}' "
                                 f"(it loads the pinion, the wheel on the frame has no degree "
                                 f"of freedom)", path=f"{path}.mesh")
            known = ", ".join(model.gear_meshes) or "none defined"
            raise ModelError(f"unknown gear mesh '{load.mesh}' (gear meshes: {known})",
                             path=f"{path}.mesh")
        for i, amplitude in enumerate(load.amplitudes):
            check_positive(amplitude, f"{path}.transmission_error.{i}", "transmission error",
                           allow_zero=True)


def _ground_gear(model: Model, ref: str) -> str | None:
    """The mesh whose ground gear ``ref`` names (``girth_a.wheel``), if any."""
    mesh, _, role = ref.rpartition(".")
    if mesh in model.gear_meshes and role in ("pinion", "wheel"):
        if getattr(model.gear_meshes[mesh], role).ground:
            return mesh
    return None


def _torque(torque, path: str) -> None:
    if torque.speeds_rpm is not None:
        for i, (n, t) in enumerate(zip(torque.speeds_rpm, torque.values, strict=True)):
            check_positive(n, f"{path}.speeds.{i}", "speed", allow_zero=True)
            check_positive(t, f"{path}.values.{i}", "torque", allow_zero=True)
            if i and n <= torque.speeds_rpm[i - 1]:
                raise ModelError("the table's speeds must rise from one entry to the next",
                                 path=f"{path}.speeds.{i}")
        return
    where = f"{path}.value" if torque.at_speed_rpm is not None else path
    check_positive(torque.value, where, "torque amplitude", allow_zero=True)
    check_positive(torque.at_speed_rpm, f"{path}.at_speed", "reference speed")
    if not math.isfinite(torque.exponent):
        raise ModelError("the exponent must be a finite number", path=f"{path}.exponent")
