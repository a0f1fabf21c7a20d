"""Plain data (from a model file or a Python dict) to a :class:`~torvib.model.Model`.

This is the input boundary: key names, types and unit strings are checked and converted
here, and every problem is reported with its key path. Values are checked (sizes, references)
afterwards by :func:`torvib.validate`, the same for file and Python-built models.
"""

from __future__ import annotations

import contextvars
import dataclasses
from collections.abc import Callable

from ..errors import ModelError
from . import _limits as limits
from . import _units as units
from ._reading import Path, dotted, plausible_quantity
from ._reading import as_mapping as _mapping
from ._reading import as_name as _name
from ._reading import by_name as _named
from ._reading import check_keys as _keys
from ._reading import describe as _describe
from ._reading import name_at as _string
from ._reading import number_at as _number_at
from ._reading import present as _required
from ._reading import quantity_at as _value
from ._reading import whole_at as _integer
from ._types import (
    Damper,
    Damping,
    Disk,
    Excitation,
    Gear,
    GearMesh,
    Material,
    Model,
    Operation,
    Order,
    ResonanceSpec,
    Section,
    Shaft,
    SpeedRange,
    SpeedTorque,
    Spring,
    TorqueLoad,
    TransmissionError,
    TuningSpec,
    Variable,
)


def _material(data, path: Path) -> Material:
    data = _mapping(data, path)
    _keys(data, path, required=("shear_modulus", "density"),
          optional=("loss_factor", "allowable_shear_stress", "fatigue"))
    return Material(
        shear_modulus=_value(data, "shear_modulus", units.MODULUS, path),
        density=_value(data, "density", units.DENSITY, path),
        loss_factor=_value(data, "loss_factor", units.FRACTION, path, 0.0),
        allowable_shear_stress=_value(data, "allowable_shear_stress", units.STRESS, path),
        fatigue=_fatigue(data["fatigue"], (*path, "fatigue"))
        if data.get("fatigue") is not None else None,
    )


def _section(data, path: Path) -> Section:
    data = _mapping(data, path)
    _keys(data, path, required=("length", "outer_diameter"),
          optional=("inner_diameter", "elements", "stress_concentration"))
    auto = data.get("elements") == "auto"
    return Section(
        length=_value(data, "length", units.LENGTH, path),
        outer_diameter=_value(data, "outer_diameter", units.LENGTH, path),
        inner_diameter=_value(data, "inner_diameter", units.LENGTH, path, 0.0),
        elements=1 if auto else _integer(data, "elements", path, 1),
        auto=auto or ("elements" not in data and _AUTO_DEFAULT.get()),
        stress_concentration=_value(data, "stress_concentration", units.FRACTION, path, 1.0),
    )


def _shaft(data, path: Path) -> Shaft:
    data = _mapping(data, path)
    _keys(data, path, required=("material", "sections"), optional=("stations",))
    sections = data["sections"]
    if not isinstance(sections, list) or not sections:
        raise ModelError(f"expected a non-empty list of sections, got {_describe(sections)}",
                         path=dotted((*path, "sections")))
    stations = {}
    if data.get("stations") is not None:
        raw = _mapping(data["stations"], (*path, "stations"),
                       what="a mapping of station names to node numbers")
        for name in raw:
            stations[_name(name, (*path, "stations"))] = _required(
                _integer(raw, name, (*path, "stations"), field="stations"), name,
                (*path, "stations"))
    return Shaft(
        material=_required(_string(data, "material", path), "material", path),
        sections=tuple(_section(s, (*path, "sections", i)) for i, s in enumerate(sections)),
        stations=stations,
    )


def _nodes(value, path: Path) -> tuple[str, ...]:
    items = value if isinstance(value, list) else [value]
    out = []
    for i, item in enumerate(items):
        if isinstance(item, bool) or not isinstance(item, str):
            where = (*path, i) if isinstance(value, list) else path
            raise ModelError(f"expected a node reference such as 'input.8' or 'motor', "
                             f"got {_describe(item)}", path=dotted(where))
        out.append(item.strip())
    if not out:
        raise ModelError("expected at least one node", path=dotted(path))
    return tuple(out)


def _disk(data, path: Path) -> Disk:
    data = _mapping(data, path)
    _keys(data, path, required=("inertia",), optional=("at", "damping"))
    at = _nodes(data["at"], (*path, "at")) if "at" in data else None
    return Disk(inertia=_value(data, "inertia", units.INERTIA, path), at=at,
                damping=_value(data, "damping", units.DAMPING, path, 0.0))


def _between(data: dict, path: Path) -> tuple[str, str]:
    between = _nodes(data["between"], (*path, "between"))
    if len(between) != 2:
        raise ModelError(f"expected two nodes (one may be 'ground'), got {len(between)}",
                         path=dotted((*path, "between")))
    return between


_SPRING_DAMPING = ("loss_factor", "relative_damping", "damping", "rated_vibratory_torque")


def _spring(data, path: Path) -> Spring:
    data = _mapping(data, path)
    _keys(data, path, required=("between",), optional=("stiffness", "rigid", *_SPRING_DAMPING,
                                                     "rated_torque"))
    rigid = data.get("rigid", False)
    if not isinstance(rigid, bool):
        raise ModelError(f"expected true or false, got {_describe(rigid)}",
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
                  stiffness=_value(data, "stiffness", units.TORSIONAL_STIFFNESS, path),
                  loss_factor=_value(data, "loss_factor", units.FRACTION, path),
                  relative_damping=_value(data, "relative_damping", units.FRACTION, path),
                  damping=_value(data, "damping", units.DAMPING, path, 0.0),
                  rated_vibratory_torque=_value(data, "rated_vibratory_torque", units.TORQUE,
                                                path),
                  rated_torque=_value(data, "rated_torque", units.TORQUE, path))


def _damper(data, path: Path) -> Damper:
    data = _mapping(data, path)
    _keys(data, path, required=("between", "coefficient"))
    return Damper(between=_between(data, path),
                  coefficient=_value(data, "coefficient", units.DAMPING, path))


def _gear(data, path: Path) -> Gear:
    data = _mapping(data, path)
    _keys(data, path, required=("teeth",),
          optional=("at", "radius", "ground", "inertia", "rim", "material"))
    rim = None
    if "inertia" in data:
        if data["inertia"] != "auto":
            raise ModelError(f"a gear's inertia is 'auto' (from its geometry), got "
                             f"{_describe(data['inertia'])}; give a fixed inertia as a disk at "
                             f"the gear's node", path=dotted((*path, "inertia")))
        rim = 1.0
        if "rim" in data:
            rim = _number_at(data, "rim", path, 1.0)
            if not 0 < rim <= 1:
                raise ModelError(f"the rim factor (the blank's inertia over a solid disk's) "
                                 f"lies in (0, 1], got {rim:g}", path=dotted((*path, "rim")))
    elif "rim" in data or "material" in data:
        raise ModelError("'rim' and 'material' belong to a gear with 'inertia: auto'",
                         path=dotted((*path, "inertia")))
    ground = data.get("ground", False)
    if not isinstance(ground, bool):
        raise ModelError(f"expected true or false, got {_describe(ground)}",
                         path=dotted((*path, "ground")))
    if ground and "at" in data:
        raise ModelError("a gear is either 'at' a node or on the 'ground', not both",
                         path=dotted((*path, "at")))
    if not ground and "at" not in data:
        raise ModelError("missing key 'at' (or 'ground: true' for a gear fixed to the frame)",
                         path=dotted((*path, "at")))
    at = _nodes(data["at"], (*path, "at")) if "at" in data else None
    if at is not None and len(at) != 1:
        raise ModelError("a gear sits at one node", path=dotted((*path, "at")))
    if rim is not None and ground:
        raise ModelError("a gear on the ground has no node to carry an inertia",
                         path=dotted((*path, "inertia")))
    return Gear(
        teeth=_required(_integer(data, "teeth", path), "teeth", path),
        at=at[0] if at else None,
        radius=_value(data, "radius", units.LENGTH, path),
        ground=ground,
        rim=rim,
        material=_string(data, "material", path),
    )


_MESH_KEYS = ("kind", "normal_module", "pressure_angle", "helix_angle", "mesh_stiffness",
              "stiffness_per_width", "face_width", "loss_factor")


def _mesh(data, path: Path) -> GearMesh:
    data = _mapping(data, path)
    _keys(data, path, required=("pinion", "wheel"), optional=_MESH_KEYS)
    kind = _string(data, "kind", path, "external")
    if kind not in ("external", "internal"):
        raise ModelError(f"kind must be 'external' or 'internal', got {kind!r}",
                         path=dotted((*path, "kind")))
    return GearMesh(
        pinion=_gear(data["pinion"], (*path, "pinion")),
        wheel=_gear(data["wheel"], (*path, "wheel")),
        kind=kind,
        normal_module=_value(data, "normal_module", units.LENGTH, path),
        pressure_angle=_value(data, "pressure_angle", units.ANGLE, path,
                              GearMesh.pressure_angle),
        helix_angle=_value(data, "helix_angle", units.ANGLE, path, 0.0),
        mesh_stiffness=_value(data, "mesh_stiffness", units.LINEAR_STIFFNESS, path),
        stiffness_per_width=_value(data, "stiffness_per_width", units.STIFFNESS_PER_WIDTH, path),
        face_width=_value(data, "face_width", units.LENGTH, path),
        loss_factor=_value(data, "loss_factor", units.FRACTION, path, 0.0),
    )


def _operation(data, path: Path) -> Operation:
    data = _mapping(data, path)
    _keys(data, path, required=("driver", "speed"), optional=("power", "absorbed"))
    speed = data["speed"]
    if isinstance(speed, dict):
        _keys(speed, (*path, "speed"), required=("min", "max"))
        speed_rpm = SpeedRange(
            min=_value(speed, "min", units.SPEED, (*path, "speed")),
            max=_value(speed, "max", units.SPEED, (*path, "speed")),
        )
    else:
        speed_rpm = _value(data, "speed", units.SPEED, path)
    absorbed = {}
    if data.get("absorbed") is not None:
        raw = _mapping(data["absorbed"], (*path, "absorbed"),
                       what="a mapping of nodes to their shares of the power (e.g. 60 %)")
        for node in raw:
            absorbed[str(node)] = limits.quantity(raw[node], units.FRACTION,
                                                  path=dotted((*path, "absorbed", node)))
    return Operation(driver=_nodes(data["driver"], (*path, "driver"))[0], speed_rpm=speed_rpm,
                     power=_value(data, "power", units.POWER, path), absorbed=absorbed)


def _damping(data, path: Path) -> Damping:
    data = _mapping(data, path)
    _keys(data, path, optional=("modal", "rayleigh"))
    modal, modes = None, {}
    if data.get("modal") is not None:
        raw = data["modal"]
        where = (*path, "modal")
        if isinstance(raw, dict):
            _keys(raw, where, optional=("default", "modes"))
            modal = _value(raw, "default", units.FRACTION, where)
            if raw.get("modes") is not None:
                table = _mapping(raw["modes"], (*where, "modes"),
                                 what="a mapping of mode numbers to damping ratios")
                for number, ratio in table.items():
                    key = (*where, "modes", number)
                    text = str(number).strip()
                    if isinstance(number, bool) or not text.isdigit() or int(text) < 1:
                        raise ModelError(f"expected a mode number (1, 2, ...), got "
                                         f"{_describe(number)}", path=dotted(key))
                    modes[int(text)] = limits.quantity(ratio, units.FRACTION, path=dotted(key))
        else:
            modal = limits.quantity(raw, units.FRACTION, path=dotted(where))
    a = b = 0.0
    if data.get("rayleigh") is not None:
        where = (*path, "rayleigh")
        raw = _mapping(data["rayleigh"], where, what="a mapping {mass: A 1/s, stiffness: B s}")
        _keys(raw, where, optional=("mass", "stiffness"))
        a = _value(raw, "mass", units.RATE, where, 0.0)
        b = _value(raw, "stiffness", units.TIME, where, 0.0)
    return Damping(modal=modal, modal_modes=modes, rayleigh_mass=a, rayleigh_stiffness=b)


def speed_torque(data: object, path: Path) -> SpeedTorque:
    """A torque amplitude: a number or unit string, ``{value, at_speed, exponent}`` or a
    table ``{speeds: [...], values: [...]}``."""
    if not isinstance(data, dict):
        return SpeedTorque(value=limits.quantity(data, units.TORQUE, path=dotted(path)))
    if "speeds" in data or "values" in data:
        _keys(data, path, required=("speeds", "values"))
        lists = {}
        for key, kind in (("speeds", units.SPEED), ("values", units.TORQUE)):
            raw = data[key]
            if not isinstance(raw, list) or len(raw) < 2:
                raise ModelError(f"expected a list of two or more {key}, got {_describe(raw)}",
                                 path=dotted((*path, key)))
            lists[key] = tuple(limits.quantity(v, kind, path=dotted((*path, key, i)))
                               for i, v in enumerate(raw))
        if len(lists["speeds"]) != len(lists["values"]):
            raise ModelError(f"{len(lists['speeds'])} speeds but {len(lists['values'])} "
                             f"values: the table needs one torque per speed",
                             path=dotted((*path, "values")))
        return SpeedTorque(speeds_rpm=lists["speeds"], values=lists["values"])
    _keys(data, path, required=("value",), optional=("at_speed", "exponent"))
    if "exponent" in data and "at_speed" not in data:
        raise ModelError("an 'exponent' needs the reference speed 'at_speed' of the value",
                         path=dotted((*path, "at_speed")))
    return SpeedTorque(value=_value(data, "value", units.TORQUE, path),
                       at_speed_rpm=_value(data, "at_speed", units.SPEED, path),
                       exponent=float(_number_at(data, "exponent", path, 0.0) or 0.0))


def _load(data, path: Path) -> TorqueLoad | TransmissionError:
    data = _mapping(data, path, what="a load: {mesh, transmission_error} or {at, torque, "
                    "frequency or order}")
    phase = _value(data, "phase", units.ANGLE, path, 0.0)
    if "mesh" in data or "transmission_error" in data:
        _keys(data, path, required=("mesh", "transmission_error"), optional=("phase",))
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
        return TransmissionError(mesh=_nodes(data["mesh"], (*path, "mesh"))[0],
                                 amplitudes=amplitudes, phase=phase)
    _keys(data, path, required=("at", "torque"), optional=("frequency", "order", "phase"))
    if ("frequency" in data) == ("order" in data):
        raise ModelError("give either 'frequency' (a fixed frequency) or 'order' (of the "
                         "speed of the node it acts on)", path=dotted((*path, "frequency")))
    return TorqueLoad(at=_nodes(data["at"], (*path, "at"))[0],
                      torque=speed_torque(data["torque"], (*path, "torque")),
                      frequency_hz=_value(data, "frequency", units.FREQUENCY, path),
                      order=_number_at(data, "order", path), phase=phase)


def _frequencies(data, path: Path) -> dict[str, Excitation]:
    """One fixed excitation, or several where ``frequency`` is a list (a VFD's fixed
    switching lines): ``{frequency: [300 Hz, 600 Hz]}`` -> ``NAME 300 Hz``, ``NAME 600 Hz``."""
    name = str(path[-1])
    if isinstance(data, dict) and isinstance(data.get("frequency"), list):
        _keys(data, path, required=("frequency",), optional=("harmonics",))
        items = data["frequency"]
        if not items:
            raise ModelError("expected at least one frequency", path=dotted((*path, "frequency")))
        harmonics = _integer(data, "harmonics", path, 1)
        out = {}
        for i, item in enumerate(items):
            f = _value({"frequency": item}, "frequency", units.FREQUENCY, path)
            if f"{name} {f:g} Hz" in out:
                raise ModelError(f"{f:g} Hz is listed twice",
                                 path=dotted((*path, "frequency", i)))
            out[f"{name} {f:g} Hz"] = Excitation(frequency_hz=f, harmonics=harmonics)
        return out
    return {name: _excitation(data, path)}


def _excitation(data, path: Path) -> Excitation:
    if isinstance(data, dict):
        _keys(data, path, required=("frequency",), optional=("harmonics",))
        return Excitation(frequency_hz=_value(data, "frequency", units.FREQUENCY, path),
                          harmonics=_integer(data, "harmonics", path, 1))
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
    data = _mapping(data, path, what="a mapping {of: NODE, order: NUMBER}")
    _keys(data, path, required=("of",), optional=("order", "harmonics", "poles"))
    of = _nodes(data["of"], (*path, "of"))[0]
    if ("order" in data) == ("poles" in data):
        raise ModelError("give 'order' (orders of the speed) or 'poles' (a VFD's supply "
                         "harmonics), one of them", path=dotted((*path, "order")))
    harmonics = data.get("harmonics")
    if "poles" in data:
        poles = _integer(data, "poles", path)
        if poles is None or poles < 2 or poles % 2:
            raise ModelError(f"poles must be an even whole number of 2 or more, got "
                             f"{data['poles']!r}", path=dotted((*path, "poles")))
        if isinstance(harmonics, list):
            steps = [_order_number(h, (*path, "harmonics", i)) for i, h in enumerate(harmonics)]
        else:
            steps = [float(k) for k in range(1, (_integer(data, "harmonics", path, 1) or 1) + 1)]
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
        count = _integer(data, "harmonics", path)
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
    """As :func:`_named`, where ``build`` returns several named items per entry."""
    if key not in data or data[key] is None:
        return {}
    section = _mapping(data[key], (*path, key), what=f"a mapping of {key} by name")
    out: dict = {}
    for name, item in section.items():
        for sub, value in build(item, (*path, key, name)).items():
            if sub in out:
                raise ModelError(f"'{sub}' is named twice", path=dotted((*path, key, name)))
            out[sub] = value
    return out


def _resonance(data, path: Path) -> ResonanceSpec:
    data = _mapping(data, path)
    _keys(data, path, optional=("mesh_harmonics", "separation_margin", "running_orders",
                                "frequencies", "orders", "max_frequency", "ranges"))
    orders = data.get("running_orders", list(ResonanceSpec.running_orders))
    if not isinstance(orders, list) or any(
        isinstance(o, bool) or not isinstance(o, int | float) for o in orders
    ):
        raise ModelError(f"expected a list of numbers, got {_describe(orders)}",
                         path=dotted((*path, "running_orders")))
    if len(orders) > limits.MAX_RUNNING_ORDERS:
        raise ModelError(f"{len(orders)} running orders; at most {limits.MAX_RUNNING_ORDERS}",
                         path=dotted((*path, "running_orders")))
    orders = [limits.plain(o, "running_orders", path=dotted((*path, "running_orders", i)))
              for i, o in enumerate(orders)]
    ranges = {}
    if data.get("ranges") is not None:
        raw = _mapping(data["ranges"], (*path, "ranges"),
                       what="a mapping of parameter paths to [low, high]")
        for name, bounds in raw.items():
            where = (*path, "ranges", name)
            if not isinstance(bounds, list) or len(bounds) != 2:
                raise ModelError(f"expected [low, high], got {_describe(bounds)}",
                                 path=dotted(where))
            ranges[_name(name, where)] = tuple(bounds)  # converted once the parameter is known
    return ResonanceSpec(
        mesh_harmonics=_integer(data, "mesh_harmonics", path, ResonanceSpec.mesh_harmonics),
        separation_margin=_value(data, "separation_margin", units.FRACTION, path,
                                 ResonanceSpec.separation_margin),
        running_orders=tuple(float(o) for o in orders),
        frequencies=_expanded(data, "frequencies", path, _frequencies),
        orders=_expanded(data, "orders", path, _orders),
        max_frequency_hz=_value(data, "max_frequency", units.FREQUENCY, path),
        ranges=ranges,
    )


def _variable(data, path: Path) -> Variable:
    """``[low, high]`` or ``{low, high, step, weight}``; bounds converted later (their unit
    follows from the parameter)."""
    if isinstance(data, list):
        if len(data) != 2:
            raise ModelError(f"expected [low, high], got {_describe(data)}", path=dotted(path))
        return Variable(low=data[0], high=data[1])
    data = _mapping(data, path, what="[low, high] or {low, high, step, weight}")
    _keys(data, path, required=("low", "high"), optional=("step", "weight"))
    weight = limits.plain(data.get("weight", 1.0), "weight", path=dotted((*path, "weight")))
    return Variable(low=data["low"], high=data["high"], step=data.get("step"), weight=weight)


def _tuning(data, path: Path) -> TuningSpec:
    data = _mapping(data, path)
    _keys(data, path, optional=("vary", "modes", "margin"))
    modes = data.get("modes")
    if modes is not None:
        if not isinstance(modes, list) or any(
            isinstance(m, bool) or not isinstance(m, int) for m in modes
        ):
            raise ModelError(f"expected a list of mode numbers, got {_describe(modes)}",
                             path=dotted((*path, "modes")))
        modes = tuple(limits.whole(m, "modes", path=dotted((*path, "modes", i)))
                      for i, m in enumerate(modes))
    return TuningSpec(vary=_named(data, "vary", path, _variable), modes=modes,
                      margin=_value(data, "margin", units.FRACTION, path))


TOP_LEVEL = ("name", "materials", "shafts", "disks", "springs", "gear_meshes", "operation",
             "resonance", "tuning", "dampers", "damping", "loads", "units", "discretisation",
             "parameter_groups", "transient")

#: True while a model with a ``discretisation`` section is parsed: sections that give no
#: ``elements`` are then ``auto``.
_AUTO_DEFAULT: contextvars.ContextVar[bool] = contextvars.ContextVar("torvib_auto",
                                                                     default=False)

DEFAULT_MAX_FREQUENCY_ERROR = 0.001
"""The tolerance of ``elements: auto`` where no ``discretisation.max_frequency_error`` is
given: 0.1 % relative frequency error at the analysis cut-off."""


def _discretisation(data: dict) -> float | None:
    if data.get("discretisation") is None:
        return None
    section = _mapping(data["discretisation"], ("discretisation",))
    _keys(section, ("discretisation",), optional=("max_frequency_error",))
    return _value(section, "max_frequency_error", units.FRACTION, ("discretisation",),
                  DEFAULT_MAX_FREQUENCY_ERROR)


def explicit_units(data: object) -> bool:
    """True where a model file says ``units: explicit`` (every dimensioned value needs its
    unit); the default ``units: si`` reads plain numbers in SI (speeds in rpm)."""
    if not isinstance(data, dict) or "units" not in data:
        return False
    value = data["units"]
    if value not in ("explicit", "si"):
        raise ModelError(f"units must be 'explicit' (every value with its unit) or 'si' "
                         f"(plain numbers in SI units, the default), got {_describe(value)}",
                         path="units")
    return value == "explicit"


def _fatigue(data, path):
    # the transient stage's classes load with the first model that has such a section
    from . import _transient

    return _transient.fatigue(data, path)


def _transient(data):
    from . import _transient

    return _transient.transient(data)


def model_from_dict(data: dict) -> Model:
    """Build a model from plain data laid out as a model file (see ``docs/model-file.md``).

    Values may be SI numbers or unit strings. The result is not yet validated: use
    :func:`torvib.load` or :func:`torvib.validate`.
    """
    data = _mapping(data, (), what="a mapping at the top level")
    _keys(data, (), required=("name",), optional=TOP_LEVEL)
    with units.explicit(explicit_units(data)), units.recording() as written:
        tolerance = _discretisation(data)
        token = _AUTO_DEFAULT.set(tolerance is not None)
        try:
            model = _model(data)
        finally:
            _AUTO_DEFAULT.reset(token)
    return dataclasses.replace(model, written_units=written, max_frequency_error=tolerance)


def _groups(data: dict) -> dict[str, tuple[str, ...]]:
    """``parameter_groups``: NAME -> a glob (``"springs.crank_*.stiffness"``) or a list of
    paths and globs; matched against the parameters once the model is built."""
    if data.get("parameter_groups") is None:
        return {}
    raw = _mapping(data["parameter_groups"], ("parameter_groups",),
                   what="a mapping of group names to a glob or a list of parameter paths")
    out = {}
    for name, value in raw.items():
        path = ("parameter_groups", name)
        items = value if isinstance(value, list) else [value]
        if not items or any(not isinstance(i, str) or not i.strip() for i in items):
            raise ModelError(f"expected a parameter path or glob, or a list of them, got "
                             f"{_describe(value)}", path=dotted(path))
        out[str(name)] = tuple(i.strip() for i in items)
    return out


def _model(data: dict) -> Model:
    name = data["name"]
    if not isinstance(name, str) or not name.strip():
        raise ModelError(f"expected the model's name as text, got {_describe(name)}",
                         path="name")
    model = Model(
        name=name.strip(),
        materials=_named(data, "materials", (), _material),
        shafts=_named(data, "shafts", (), _shaft),
        disks=_named(data, "disks", (), _disk),
        springs=_named(data, "springs", (), _spring),
        gear_meshes=_named(data, "gear_meshes", (), _mesh),
        operation=_operation(data["operation"], ("operation",)) if "operation" in data else None,
        resonance=_resonance(data["resonance"], ("resonance",))
        if data.get("resonance") is not None else ResonanceSpec(),
        tuning=_tuning(data["tuning"], ("tuning",))
        if data.get("tuning") is not None else TuningSpec(),
        dampers=_named(data, "dampers", (), _damper),
        damping=_damping(data["damping"], ("damping",))
        if data.get("damping") is not None else Damping(),
        loads=_named(data, "loads", (), _load),
        parameter_groups=_groups(data),
        transient=_transient(data["transient"])
        if data.get("transient") is not None else None,
    )
    return model
