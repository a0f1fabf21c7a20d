"""The ``discretisation`` section: the frequency error allowed from the shaft elements
(``elements: auto`` for every section that gives no count)."""

from __future__ import annotations

from .. import _units as units
from .._discretise import DEFAULT_MAX_FREQUENCY_ERROR
from .._reading._readers import as_mapping, check_keys, quantity_at


def max_frequency_error(data: dict) -> float | None:
    """``discretisation.max_frequency_error`` of the top-level ``data`` (the default where the
    section gives none; None where there is no section)."""
    if data.get("discretisation") is None:
        return None
    section = as_mapping(data["discretisation"], ("discretisation",))
    check_keys(section, ("discretisation",), optional=("max_frequency_error",))
    return quantity_at(section, "max_frequency_error", units.FRACTION, ("discretisation",),
                       DEFAULT_MAX_FREQUENCY_ERROR)
