"""The ``shafts`` section: each shaft's material, its prismatic sections and named stations."""

from __future__ import annotations

from ...errors import ModelError
from .. import _units as units
from .._reading._readers import (
    Path,
    as_mapping,
    as_name,
    by_name,
    check_keys,
    describe,
    dotted,
    name_at,
    present,
    quantity_at,
    whole_at,
)
from .._types import Section, Shaft


def shafts(data: dict, *, auto: bool = False) -> dict[str, Shaft]:
    """The section of the top-level ``data``: name -> :class:`Shaft` (empty if absent).

    ``auto``: a section that gives no ``elements`` is ``elements: auto`` (a model with a
    ``discretisation`` section).
    """
    return by_name(data, "shafts", (), lambda item, path: _shaft(item, path, auto))


def _section(data, path: Path, auto_default: bool) -> Section:
    data = as_mapping(data, path)
    check_keys(data, path, required=("length", "outer_diameter"),
               optional=("inner_diameter", "elements", "stress_concentration"))
    auto = data.get("elements") == "auto"
    return Section(
        length=quantity_at(data, "length", units.LENGTH, path),
        outer_diameter=quantity_at(data, "outer_diameter", units.LENGTH, path),
        inner_diameter=quantity_at(data, "inner_diameter", units.LENGTH, path, 0.0),
        elements=1 if auto else whole_at(data, "elements", path, 1),
        auto=auto or ("elements" not in data and auto_default),
        stress_concentration=quantity_at(data, "stress_concentration", units.FRACTION, path, 1.0),
    )


def _shaft(data, path: Path, auto_default: bool) -> Shaft:
    data = as_mapping(data, path)
    check_keys(data, path, required=("material", "sections"), optional=("stations",))
    sections = data["sections"]
    if not isinstance(sections, list) or not sections:
        raise ModelError(f"expected a non-empty list of sections, got {describe(sections)}",
                         path=dotted((*path, "sections")))
    stations = {}
    if data.get("stations") is not None:
        raw = as_mapping(data["stations"], (*path, "stations"),
                         what="a mapping of station names to node numbers")
        for name in raw:
            stations[as_name(name, (*path, "stations"))] = present(
                whole_at(raw, name, (*path, "stations"), field="stations"), name,
                (*path, "stations"))
    return Shaft(
        material=present(name_at(data, "material", path), "material", path),
        sections=tuple(_section(s, (*path, "sections", i), auto_default)
                       for i, s in enumerate(sections)),
        stations=stations,
    )
