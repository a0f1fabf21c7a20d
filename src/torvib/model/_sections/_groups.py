"""The ``parameter_groups`` section: design variables that scale several parameters alike."""

from __future__ import annotations

from ...errors import ModelError
from .._reading._readers import as_mapping, describe, dotted


def parameter_groups(data: dict) -> dict[str, tuple[str, ...]]:
    """``parameter_groups``: NAME -> a glob (``"springs.crank_*.stiffness"``) or a list of
    paths and globs; matched against the parameters once the model is built."""
    if data.get("parameter_groups") is None:
        return {}
    raw = as_mapping(data["parameter_groups"], ("parameter_groups",),
                     what="a mapping of group names to a glob or a list of parameter paths")
    out = {}
    for name, value in raw.items():
        path = ("parameter_groups", name)
        items = value if isinstance(value, list) else [value]
        if not items or any(not isinstance(i, str) or not i.strip() for i in items):
            raise ModelError(f"expected a parameter path or glob, or a list of them, got "
                             f"{describe(value)}", path=dotted(path))
        out[str(name)] = tuple(i.strip() for i in items)
    return out
