"""Plain data (from a model file or a Python dict) to a :class:`~torvib.model.Model`.

This is the input boundary: key names, types and unit strings are checked and converted
here, and every problem is reported with its key path. Values are checked (sizes, references)
afterwards by :func:`torvib.validate.validate`, the same for file and Python-built models.
"""

from __future__ import annotations

from collections.abc import Callable

from ..errors import ModelError
from . import _limits as limits
from . import _units as units
from ._types import (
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
    Spring,
    TuningSpec,
    Variable,
)

Path = tuple


def dotted(path: Path) -> str:
    return ".".join(str(p) for p in path)


def _mapping(data: object, path: Path, *, what: str = "a mapping of keys") -> dict:
    if not isinstance(data, dict):
        raise ModelError(f"expected {what}, got {_describe(data)}", path=dotted(path))
    return data


def _describe(value: object) -> str:
    if value is None:
        return "nothing (an empty value)"
    return f"{type(value).__name__} {limits.short(value)}"  # bounded: aliases, long texts


def _keys(data: dict, path: Path, *, required: tuple = (), optional: tuple = ()) -> None:
    allowed = set(required) | set(optional)
    for key in data:
        if key not in allowed:
            raise ModelError(
                f"unknown key '{limits.short_text(key)}'; allowed here: "
                f"{', '.join(sorted(allowed))}",
                path=dotted((*path, key)),
            )
    for key in required:
        if key not in data:
            raise ModelError(f"missing key '{key}'", path=dotted((*path, key)))


def _value(data: dict, key: str, kind: units.Kind, path: Path, default=None):
    if key not in data:
        return default
    return limits.quantity(data[key], kind, path=dotted((*path, key)))


def _integer(data: dict, key: str, path: Path, default=None, *, field: str | None = None
             ) -> int | None:
    """A whole number, finite and within its range (:data:`limits.WHOLE_RANGES`)."""
    if key not in data:
        return default
    return limits.whole(data[key], field or key, path=dotted((*path, key)))


def _name(key: object, path: Path) -> str:
    """A mapping key as a name (text, or a number written as a key)."""
    if isinstance(key, bool) or not isinstance(key, str | int | float):
        raise ModelError(f"expected a name as the key, got {_describe(key)}",
                         path=dotted(path))
    if isinstance(key, int) and abs(key) > 10**40:
        raise ModelError(f"expected a name as the key, got the number {limits.short(key)}",
                         path=dotted(path))
    return str(key)


def _string(data: dict, key: str, path: Path, default=None) -> str | None:
    if key not in data:
        return default
    value = data[key]
    if isinstance(value, bool) or not isinstance(value, str | int):
        raise ModelError(f"expected a name, got {_describe(value)}", path=dotted((*path, key)))
    return _name(value, (*path, key))


def _named(data: dict, key: str, path: Path, build: Callable) -> dict:
    """Parse a mapping ``name -> item`` with ``build(item, path)``."""
    if key not in data or data[key] is None:
        return {}
    section = _mapping(data[key], (*path, key), what=f"a mapping of {key} by name")
    out = {}
    for name, item in section.items():
        out[_name(name, (*path, key))] = build(item, (*path, key, name))
    return out


def _material(data, path: Path) -> Material:
    data = _mapping(data, path)
    _keys(data, path, required=("shear_modulus", "density"))
    return Material(
        shear_modulus=_value(data, "shear_modulus", units.MODULUS, path),
        density=_value(data, "density", units.DENSITY, path),
    )


def _section(data, path: Path) -> Section:
    data = _mapping(data, path)
    _keys(data, path, required=("length", "outer_diameter"),
          optional=("inner_diameter", "elements"))
    return Section(
        length=_value(data, "length", units.LENGTH, path),
        outer_diameter=_value(data, "outer_diameter", units.LENGTH, path),
        inner_diameter=_value(data, "inner_diameter", units.LENGTH, path, 0.0),
        elements=_integer(data, "elements", path, 1),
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
            stations[_name(name, (*path, "stations"))] = _integer(
                raw, name, (*path, "stations"), field="stations")
    return Shaft(
        material=_string(data, "material", path),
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
    _keys(data, path, required=("inertia",), optional=("at",))
    at = _nodes(data["at"], (*path, "at")) if "at" in data else None
    return Disk(inertia=_value(data, "inertia", units.INERTIA, path), at=at)


def _spring(data, path: Path) -> Spring:
    data = _mapping(data, path)
    _keys(data, path, required=("between",), optional=("stiffness", "rigid"))
    between = _nodes(data["between"], (*path, "between"))
    if len(between) != 2:
        raise ModelError(f"expected two nodes (one may be 'ground'), got {len(between)}",
                         path=dotted((*path, "between")))
    rigid = data.get("rigid", False)
    if not isinstance(rigid, bool):
        raise ModelError(f"expected true or false, got {_describe(rigid)}",
                         path=dotted((*path, "rigid")))
    if rigid and "stiffness" in data:
        raise ModelError("a rigid joint has no stiffness: give 'stiffness' or 'rigid: true', "
                         "not both", path=dotted((*path, "stiffness")))
    if not rigid and "stiffness" not in data:
        raise ModelError("missing key 'stiffness' (or 'rigid: true' for a joint that turns "
                         "both nodes as one)", path=dotted((*path, "stiffness")))
    return Spring(between=between, rigid=rigid,
                  stiffness=_value(data, "stiffness", units.TORSIONAL_STIFFNESS, path))


def _gear(data, path: Path) -> Gear:
    data = _mapping(data, path)
    _keys(data, path, required=("teeth",), optional=("at", "radius", "ground"))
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
    return Gear(
        teeth=_integer(data, "teeth", path),
        at=at[0] if at else None,
        radius=_value(data, "radius", units.LENGTH, path),
        ground=ground,
    )


_MESH_KEYS = ("kind", "normal_module", "pressure_angle", "helix_angle", "mesh_stiffness",
              "stiffness_per_width", "face_width")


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
    )


def _operation(data, path: Path) -> Operation:
    data = _mapping(data, path)
    _keys(data, path, required=("driver", "speed"))
    speed = data["speed"]
    if isinstance(speed, dict):
        _keys(speed, (*path, "speed"), required=("min", "max"))
        speed_rpm = SpeedRange(
            min=_value(speed, "min", units.SPEED, (*path, "speed")),
            max=_value(speed, "max", units.SPEED, (*path, "speed")),
        )
    else:
        speed_rpm = _value(data, "speed", units.SPEED, path)
    return Operation(driver=_nodes(data["driver"], (*path, "driver"))[0], speed_rpm=speed_rpm)


def _excitation(data, path: Path) -> Excitation:
    if isinstance(data, dict):
        _keys(data, path, required=("frequency",), optional=("harmonics",))
        return Excitation(frequency_hz=_value(data, "frequency", units.FREQUENCY, path),
                          harmonics=_integer(data, "harmonics", path, 1))
    return Excitation(frequency_hz=limits.quantity(data, units.FREQUENCY, path=dotted(path)))


def _order(data, path: Path) -> Order:
    data = _mapping(data, path, what="a mapping {of: NODE, order: NUMBER}")
    _keys(data, path, required=("of", "order"))
    order = limits.plain(data["order"], "order", path=dotted((*path, "order")))
    return Order(of=_nodes(data["of"], (*path, "of"))[0], order=order)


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
        running_orders=tuple(orders),
        frequencies=_named(data, "frequencies", path, _excitation),
        orders=_named(data, "orders", path, _order),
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
             "resonance", "tuning")


def model_from_dict(data: dict) -> Model:
    """Build a model from plain data laid out as a model file (see ``docs/model-file.md``).

    Values may be SI numbers or unit strings. The result is not yet validated: use
    :func:`torvib.load` or :func:`torvib.validate.validate`.
    """
    data = _mapping(data, (), what="a mapping at the top level")
    _keys(data, (), required=("name",), optional=TOP_LEVEL)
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
    )
    return model
