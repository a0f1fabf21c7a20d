"""The ``operation`` section: the driver, its speed or speed range, the power and where it
leaves the train, and the line frequency of a motor fed from the grid."""

from __future__ import annotations

from .. import _units as units
from .._reading import _limits as limits
from .._reading._readers import (
    Path,
    as_mapping,
    check_keys,
    dotted,
    node_refs,
    quantity_at,
)
from .._types import Operation, SpeedRange


def operation(data: dict) -> Operation | None:
    """The section of the top-level ``data`` (None where the model has none)."""
    return _operation(data["operation"], ("operation",)) if "operation" in data else None


def _operation(data, path: Path) -> Operation:
    data = as_mapping(data, path)
    check_keys(data, path, required=("driver", "speed"),
               optional=("power", "absorbed", "line_frequency"))
    speed = data["speed"]
    if isinstance(speed, dict):
        check_keys(speed, (*path, "speed"), required=("min", "max"))
        speed_rpm = SpeedRange(
            min=quantity_at(speed, "min", units.SPEED, (*path, "speed")),
            max=quantity_at(speed, "max", units.SPEED, (*path, "speed")),
        )
    else:
        speed_rpm = quantity_at(data, "speed", units.SPEED, path)
    absorbed = {}
    if data.get("absorbed") is not None:
        raw = as_mapping(data["absorbed"], (*path, "absorbed"),
                         what="a mapping of nodes to their shares of the power (e.g. 60 %)")
        for node in raw:
            absorbed[str(node)] = limits.quantity(raw[node], units.FRACTION,
                                                  path=dotted((*path, "absorbed", node)))
    return Operation(driver=node_refs(data["driver"], (*path, "driver"))[0], speed_rpm=speed_rpm,
                     power=quantity_at(data, "power", units.POWER, path), absorbed=absorbed,
                     line_frequency_hz=quantity_at(data, "line_frequency", units.FREQUENCY,
                                                   path))
