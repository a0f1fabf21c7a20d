"""The ``tuning`` section: the parameters ``torvib tune`` may vary, and the modes and margin
it must clear."""

from __future__ import annotations

from ...errors import ModelError
from .. import _units as units
from .._reading import _limits as limits
from .._reading._readers import (
    Path,
    as_mapping,
    by_name,
    check_keys,
    describe,
    dotted,
    quantity_at,
)
from .._types import TuningSpec, Variable


def tuning(data: dict) -> TuningSpec:
    """The section of the top-level ``data`` (nothing to vary where it is absent)."""
    if data.get("tuning") is None:
        return TuningSpec()
    return _tuning(data["tuning"], ("tuning",))


def _variable(data, path: Path) -> Variable:
    """``[low, high]`` or ``{low, high, step, weight}``; bounds converted later (their unit
    follows from the parameter)."""
    if isinstance(data, list):
        if len(data) != 2:
            raise ModelError(f"expected [low, high], got {describe(data)}", path=dotted(path))
        return Variable(low=data[0], high=data[1])
    data = as_mapping(data, path, what="[low, high] or {low, high, step, weight}")
    check_keys(data, path, required=("low", "high"), optional=("step", "weight"))
    weight = limits.plain(data.get("weight", 1.0), "weight", path=dotted((*path, "weight")))
    return Variable(low=data["low"], high=data["high"], step=data.get("step"), weight=weight)


def _tuning(data, path: Path) -> TuningSpec:
    data = as_mapping(data, path)
    check_keys(data, path, optional=("vary", "modes", "margin"))
    modes = data.get("modes")
    if modes is not None:
        if not isinstance(modes, list) or any(
            isinstance(m, bool) or not isinstance(m, int) for m in modes
        ):
            raise ModelError(f"expected a list of mode numbers, got {describe(modes)}",
                             path=dotted((*path, "modes")))
        modes = tuple(limits.whole(m, "modes", path=dotted((*path, "modes", i)))
                      for i, m in enumerate(modes))
    return TuningSpec(vary=by_name(data, "vary", path, _variable), modes=modes,
                      margin=quantity_at(data, "margin", units.FRACTION, path))
