"""Checks of the operating point: its speeds, the power and where it leaves the train (a free
train must say so; one tied to the frame has its reaction there)."""

from __future__ import annotations

from ...errors import ModelError
from .._nodes import Nodes
from .._types import GROUND, Model, SpeedRange
from ._values import check_positive


def check_speeds(model: Model) -> None:
    """The operating speed or speed range, and the line frequency."""
    op = model.operation
    if op is None:
        return
    if isinstance(op.speed_rpm, SpeedRange):
        check_positive(op.speed_rpm.min, "operation.speed.min", "speed", allow_zero=True)
        check_positive(op.speed_rpm.max, "operation.speed.max", "speed")
        if op.speed_rpm.min >= op.speed_rpm.max:
            raise ModelError(f"min {op.speed_rpm.min:g} rpm must be below max "
                             f"{op.speed_rpm.max:g} rpm", path="operation.speed.min")
    else:
        check_positive(op.speed_rpm, "operation.speed", "speed")
    check_positive(op.line_frequency_hz, "operation.line_frequency", "line frequency")


def check_power(model: Model, nodes: Nodes) -> None:
    """The power, the shares ``absorbed`` at their nodes, and a reaction for a free train."""
    op = model.operation
    if op is None:
        return
    check_positive(op.power, "operation.power", "power")
    if op.absorbed and op.power is None:
        raise ModelError("'absorbed' shares need the driver's 'power'", path="operation.absorbed")
    for ref, share in op.absorbed.items():
        path = f"operation.absorbed.{ref}"
        nodes.resolve(ref, path=path)
        if not 0 < share <= 1:
            raise ModelError(f"a share of the power lies in (0 %, 100 %], got {share:g}",
                             path=path)
    if op.absorbed and abs(sum(op.absorbed.values()) - 1.0) > 1e-6:
        raise ModelError(f"the absorbed shares sum to {100 * sum(op.absorbed.values()):.6g} %, "
                         f"not 100 %", path="operation.absorbed")
    if op.power is not None and not op.absorbed:
        driver = nodes.resolve(op.driver, path="operation.driver")
        if not _grounded(model, nodes, driver):
            raise ModelError("the driven train is free (not tied to the frame): say where the "
                             "power leaves it with 'absorbed: {NODE: SHARE, ...}'",
                             path="operation.power")


def _grounded(model: Model, nodes: Nodes, start: int) -> bool:
    """Whether the part of the train that holds DOF ``start`` is tied to the frame through
    springs or gear meshes (static torques then have a reaction)."""
    joined: dict[int, list[int]] = {}

    def join(a, b):
        joined.setdefault(a, []).append(b)
        joined.setdefault(b, []).append(a)

    for name, shaft in model.shafts.items():
        first = nodes.shaft_offsets[name]
        for k in range(shaft.n_elements):
            join(first + k, first + k + 1)
    ground = -1
    for spring in model.springs.values():
        a, b = (ground if r == GROUND else nodes.resolve(r, path="springs")
                for r in spring.between)
        join(a, b)
    for mesh in model.gear_meshes.values():
        p, w = (ground if g.ground else nodes.resolve(g.at, path="gear_meshes")
                for g in (mesh.pinion, mesh.wheel))
        join(p, w)
    seen, stack = {start}, [start]
    while stack:
        for there in joined.get(stack.pop(), ()):
            if there not in seen:
                seen.add(there)
                stack.append(there)
    return ground in seen
