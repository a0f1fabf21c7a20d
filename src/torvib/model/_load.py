"""Loading a model file: syntax, schema and units, values and references."""

from __future__ import annotations

import dataclasses
import warnings
from pathlib import Path

from ..errors import ModelError, ModelWarning
from . import _units as units
from ._blanks import with_blanks
from ._connectivity import layout_warnings
from ._discretise import auto_elements
from ._origin import Origin
from ._parameters import convert_groups, convert_ranges, convert_tuning
from ._parse import explicit_units, model_from_dict
from ._reading._files import parse_text, read
from ._reading._lines import line_of
from ._types import Model
from ._validate import validate


def _line(data: dict, dotted_path: str | None) -> int | None:
    if not dotted_path:
        return None
    # only ASCII digits are list indices ("²".isdigit() holds, but int("²") fails)
    path = tuple(int(p) if p.isascii() and p.isdigit() else p for p in dotted_path.split("."))
    # Keys that are numbers in the file (sequence items) are ints; mapping keys stay strings.
    line = line_of(data, path)
    if line is None:
        line = line_of(data, tuple(str(p) for p in path))
    return line


def from_data(data: dict, *, source: str | None = None) -> Model:
    """A validated model from plain data (as read from a model file).

    Warnings (implausible values, loose parts) are issued as located
    :class:`~torvib.errors.ModelWarning`: with the file and line of their key. The model
    carries its origin (file and lines), so that later stages locate their messages too.
    """
    origin = Origin(source=source, data=data)
    with warnings.catch_warnings(record=True) as recorded:
        warnings.simplefilter("always", ModelWarning)
        try:
            with units.explicit(explicit_units(data)):
                model = convert_tuning(convert_ranges(convert_groups(model_from_dict(data))))
            model = dataclasses.replace(model, origin=origin)
            nodes = validate(model)
            layout_warnings(model, nodes)
            refined = with_blanks(auto_elements(model, nodes))
            if refined is not model:
                model = refined
                validate(model)
        except ModelError as exc:
            line = _line(data, exc.path) or origin.line(exc.path)
            raise exc.located(source=source, line=line) from None
    for w in recorded:
        message = w.message
        if isinstance(message, ModelWarning):
            message = message.located(source=source, line=_line(data, message.path)
                                      or origin.line(message.path))
            warnings.warn(message, stacklevel=3)
        else:
            warnings.warn_explicit(message, w.category, w.filename, w.lineno)
    return model


def load(path: str | Path) -> Model:
    """Read, check and build the model in a YAML, TOML or JSON model file.

    Raises
    ------
    ModelError
        One message naming the file, the key path, the line where known, and what is wrong.
    """
    return from_data(read(path), source=str(path))


def loads(text: str, *, format: str = "yaml", source: str = "<string>") -> Model:
    """As :func:`load`, from text in ``format`` (``"yaml"``, ``"toml"`` or ``"json"``)."""
    return from_data(parse_text(text, "." + format, source=source), source=source)
