"""The ``resonance`` section: margin, mesh harmonics, running orders, fixed excitations and
orders of the resonance check, and the parameter ranges of its frequency bands."""

from __future__ import annotations

from collections.abc import Callable

from ...errors import ModelError
from .. import _units as units
from .._reading import _limits as limits
from .._reading._readers import (
    Path,
    as_mapping,
    as_name,
    check_keys,
    describe,
    dotted,
    node_refs,
    plausible_quantity,
    quantity_at,
    whole_at,
)
from .._types import Excitation, Order, ResonanceSpec


def resonance(data: dict) -> ResonanceSpec:
    """The section of the top-level ``data`` (the defaults where it is absent)."""
    if data.get("resonance") is None:
        return ResonanceSpec()
    return _resonance(data["resonance"], ("resonance",))


def _frequencies(data, path: Path) -> dict[str, Excitation]:
    """One fixed excitation, or several where ``frequency`` is a list (a VFD's fixed
    switching lines): ``{frequency: [300 Hz, 600 Hz]}`` -> ``NAME 300 Hz``, ``NAME 600 Hz``."""
    name = str(path[-1])
    if isinstance(data, dict) and isinstance(data.get("frequency"), list):
        check_keys(data, path, required=("frequency",), optional=("harmonics",))
        items = data["frequency"]
        if not items:
            raise ModelError("expected at least one frequency", path=dotted((*path, "frequency")))
        harmonics = whole_at(data, "harmonics", path, 1)
        out = {}
        for i, item in enumerate(items):
            f = quantity_at({"frequency": item}, "frequency", units.FREQUENCY, path)
            if f"{name} {f:g} Hz" in out:
                raise ModelError(f"{f:g} Hz is listed twice",
                                 path=dotted((*path, "frequency", i)))
            out[f"{name} {f:g} Hz"] = Excitation(frequency_hz=f, harmonics=harmonics)
        return out
    return {name: _excitation(data, path)}


def _excitation(data, path: Path) -> Excitation:
    if isinstance(data, dict):
        check_keys(data, path, required=("frequency",), optional=("harmonics",))
        return Excitation(frequency_hz=quantity_at(data, "frequency", units.FREQUENCY, path),
                          harmonics=whole_at(data, "harmonics", path, 1))
    return Excitation(frequency_hz=plausible_quantity(data, units.FREQUENCY, key="frequency",
                                                      where=dotted(path)))


def _order_number(value, path: Path) -> float:
    """An order or a harmonic: a plain number within the limits of an order."""
    return limits.plain(value, "order", path=dotted(path))


def _orders(data, path: Path) -> dict[str, Order]:
    """An order entry, expanded into one :class:`Order` per line.

    - ``{of, order: 12}``: one line, named after the entry;
    - ``{of, order: [0.5, 1, 1.5]}``: a line per order, ``NAME 0.5x``...;
    - ``{of, order: 0.5, harmonics: 24}``: orders 0.5, 1, ... 12 (k x order, k = 1..24);
    - ``{of, poles: 4, harmonics: [6, 12]}`` (a VFD): multiples h of the supply frequency
      n p / 120, i.e. orders h p / 2 of the node's speed, ``NAME x6``...; ``harmonics: N``
      for h = 1..N.
    """
    name = str(path[-1])
    data = as_mapping(data, path, what="a mapping {of: NODE, order: NUMBER}")
    check_keys(data, path, required=("of",), optional=("order", "harmonics", "poles"))
    of = node_refs(data["of"], (*path, "of"))[0]
    if ("order" in data) == ("poles" in data):
        raise ModelError("give 'order' (orders of the speed) or 'poles' (a VFD's supply "
                         "harmonics), one of them", path=dotted((*path, "order")))
    harmonics = data.get("harmonics")
    if "poles" in data:
        poles = whole_at(data, "poles", path)
        if poles is None or poles < 2 or poles % 2:
            raise ModelError(f"poles must be an even whole number of 2 or more, got "
                             f"{data['poles']!r}", path=dotted((*path, "poles")))
        if isinstance(harmonics, list):
            steps = [_order_number(h, (*path, "harmonics", i)) for i, h in enumerate(harmonics)]
        else:
            steps = [float(k) for k in range(1, (whole_at(data, "harmonics", path, 1) or 1) + 1)]
        return {f"{name} x{h:g}": Order(of=of, order=h * poles / 2.0) for h in steps}
    order = data["order"]
    if isinstance(order, list):
        if harmonics is not None:
            raise ModelError("give a list of orders or 'harmonics', not both",
                             path=dotted((*path, "harmonics")))
        if not order:
            raise ModelError("expected at least one order", path=dotted((*path, "order")))
        values = [_order_number(o, (*path, "order", i)) for i, o in enumerate(order)]
    else:
        base = _order_number(order, (*path, "order"))
        if harmonics is None:
            return {name: Order(of=of, order=base)}
        count = whole_at(data, "harmonics", path)
        if count is None or count < 1:
            raise ModelError("harmonics must be 1 or more", path=dotted((*path, "harmonics")))
        values = [k * base for k in range(1, count + 1)]
    out = {}
    for value in values:
        key = f"{name} {value:g}x"
        if key in out:
            raise ModelError(f"order {value:g} is listed twice", path=dotted((*path, "order")))
        out[key] = Order(of=of, order=value)
    return out


def _expanded(data: dict, key: str, path: Path, build: Callable) -> dict:
    """As :func:`~torvib.model._reading._readers.by_name`, where ``build`` returns several
    named items per entry."""
    if key not in data or data[key] is None:
        return {}
    section = as_mapping(data[key], (*path, key), what=f"a mapping of {key} by name")
    out: dict = {}
    for name, item in section.items():
        for sub, value in build(item, (*path, key, name)).items():
            if sub in out:
                raise ModelError(f"'{sub}' is named twice", path=dotted((*path, key, name)))
            out[sub] = value
    return out


def _resonance(data, path: Path) -> ResonanceSpec:
    data = as_mapping(data, path)
    check_keys(data, path, optional=("mesh_harmonics", "separation_margin", "running_orders",
                                     "frequencies", "orders", "max_frequency", "ranges"))
    orders = _running_orders(data, path)
    ranges = _ranges(data, path)
    return ResonanceSpec(
        mesh_harmonics=whole_at(data, "mesh_harmonics", path, ResonanceSpec.mesh_harmonics),
        separation_margin=quantity_at(data, "separation_margin", units.FRACTION, path,
                                      ResonanceSpec.separation_margin),
        running_orders=tuple(float(o) for o in orders),
        frequencies=_expanded(data, "frequencies", path, _frequencies),
        orders=_expanded(data, "orders", path, _orders),
        max_frequency_hz=quantity_at(data, "max_frequency", units.FREQUENCY, path),
        ranges=ranges,
    )


def _running_orders(data: dict, path: Path) -> list[float]:
    """``running_orders``: orders of every body's own speed (1x and 2x by default)."""
    orders = data.get("running_orders", list(ResonanceSpec.running_orders))
    if not isinstance(orders, list) or any(
        isinstance(o, bool) or not isinstance(o, int | float) for o in orders
    ):
        raise ModelError(f"expected a list of numbers, got {describe(orders)}",
                         path=dotted((*path, "running_orders")))
    if len(orders) > limits.MAX_RUNNING_ORDERS:
        raise ModelError(f"{len(orders)} running orders; at most {limits.MAX_RUNNING_ORDERS}",
                         path=dotted((*path, "running_orders")))
    return [limits.plain(o, "running_orders", path=dotted((*path, "running_orders", i)))
            for i, o in enumerate(orders)]


def _ranges(data: dict, path: Path) -> dict[str, tuple]:
    """``ranges``: parameter name -> [low, high] as written (converted to SI once the
    parameter, and so its kind, is known)."""
    ranges: dict[str, tuple] = {}
    if data.get("ranges") is None:
        return ranges
    raw = as_mapping(data["ranges"], (*path, "ranges"),
                     what="a mapping of parameter paths to [low, high]")
    for name, bounds in raw.items():
        where = (*path, "ranges", name)
        if not isinstance(bounds, list) or len(bounds) != 2:
            raise ModelError(f"expected [low, high], got {describe(bounds)}",
                             path=dotted(where))
        ranges[as_name(name, where)] = tuple(bounds)
    return ranges
