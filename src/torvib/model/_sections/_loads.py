"""The ``loads`` section: harmonic torques at nodes and transmission errors of meshes."""

from __future__ import annotations

from ...errors import ModelError
from .. import _units as units
from .._reading import _limits as limits
from .._reading._readers import (
    Path,
    as_mapping,
    by_name,
    check_keys,
    dotted,
    node_refs,
    plausible_quantity,
    quantity_at,
    speed_torque,
)
from .._types import TorqueLoad, TransmissionError


def loads(data: dict) -> dict[str, TorqueLoad | TransmissionError]:
    """The section of the top-level ``data``: name -> load (empty if absent)."""
    return by_name(data, "loads", (), _load)


def _load(data, path: Path) -> TorqueLoad | TransmissionError:
    data = as_mapping(data, path, what="a load: {mesh, transmission_error} or {at, torque, "
                      "frequency or order}")
    phase = quantity_at(data, "phase", units.ANGLE, path, 0.0)
    if "mesh" in data or "transmission_error" in data:
        check_keys(data, path, required=("mesh", "transmission_error"), optional=("phase",))
        raw = data["transmission_error"]
        if not isinstance(raw, list):
            raw = [raw]
        if not raw:
            raise ModelError("expected the amplitudes of mesh harmonics 1, 2, ... (e.g. "
                             "[4 um, 1.5 um])", path=dotted((*path, "transmission_error")))
        if len(raw) > limits.MAX_HARMONICS:
            raise ModelError(f"{len(raw)} amplitudes: at most {limits.MAX_HARMONICS} mesh "
                             f"harmonics are read", path=dotted((*path, "transmission_error")))
        amplitudes = tuple(
            plausible_quantity(v, units.TRANSMISSION_ERROR, key="transmission_error",
                               where=dotted((*path, "transmission_error", i)))
            for i, v in enumerate(raw))
        return TransmissionError(mesh=node_refs(data["mesh"], (*path, "mesh"))[0],
                                 amplitudes=amplitudes, phase=phase)
    check_keys(data, path, required=("at", "torque"), optional=("frequency", "order", "phase"))
    if ("frequency" in data) == ("order" in data):
        raise ModelError("give either 'frequency' (a fixed frequency) or 'order' (of the "
                         "speed of the node it acts on)", path=dotted((*path, "frequency")))
    # an order within the limits of every order (resonance.orders): 1e-3 .. 1e3
    order = (limits.plain(data["order"], "order", path=dotted((*path, "order")))
             if "order" in data else None)
    return TorqueLoad(at=node_refs(data["at"], (*path, "at"))[0],
                      torque=speed_torque(data["torque"], (*path, "torque")),
                      frequency_hz=quantity_at(data, "frequency", units.FREQUENCY, path),
                      order=order, phase=phase)
