"""A model with changed parameter values: the one way a design parameter is set."""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

from .._blanks import update_blanks
from .._types import Model
from ._groups import expand_groups
from ._parameter import GROUPS


def _replace(obj: Any, segments: list[str], value: float | complex) -> Any:
    head, rest = segments[0], segments[1:]
    if isinstance(obj, dict):
        new = dict(obj)
        new[head] = _replace(obj[head], rest, value) if rest else value
        return new
    if isinstance(obj, tuple):
        i = int(head)
        return (*obj[:i], _replace(obj[i], rest, value) if rest else value, *obj[i + 1:])
    current = getattr(obj, head)
    return dataclasses.replace(obj, **{head: _replace(current, rest, value) if rest else value})


def with_values(model: Model, values: Mapping[str, float | complex]) -> Model:
    """A copy of ``model`` with the parameters at the given full paths set.

    A group (``parameter_groups.NAME``) scales its members by value / its first member's
    value; a gear blank's inertia (``inertia: auto``) follows its gear's new geometry. The
    copy is not validated (:func:`torvib.validate`).

    Parameters
    ----------
    model : Model
        The model to start from (left as it is: models are frozen).
    values : Mapping[str, float or complex]
        Full parameter path -> new value [SI] (complex values for complex-step
        derivatives); the paths are those of :func:`torvib.parameters`.

    Returns
    -------
    Model
        The changed copy.

    Examples
    --------
    >>> model = torvib.load("examples/mill-side-drive.yaml")
    >>> stiffer = torvib.with_values(model, {"springs.pencoflex.stiffness": 4.0e6})
    >>> stiffer.springs["pencoflex"].stiffness, model.springs["pencoflex"].stiffness
    (4000000.0, 2500000.0)
    """
    if model.parameter_groups and any(p.startswith(GROUPS + ".") for p in values):
        values = expand_groups(model, values)
    for path, value in values.items():
        model = _replace(model, path.split("."), value)
    if model.gear_blanks and values:
        model = update_blanks(model)
    return model
