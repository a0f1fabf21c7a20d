"""Loading a model file: syntax, schema and units, values and references."""

from __future__ import annotations

import dataclasses
from pathlib import Path

from ..errors import ModelError
from . import _files as files
from ._origin import Origin
from ._parameters import convert_ranges, convert_tuning
from ._parse import model_from_dict
from ._types import Model
from ._validate import validate


def _line(data: dict, dotted_path: str | None) -> int | None:
    if not dotted_path:
        return None
    # only ASCII digits are list indices ("²".isdigit() holds, but int("²") fails)
    path = tuple(int(p) if p.isascii() and p.isdigit() else p for p in dotted_path.split("."))
    # Keys that are numbers in the file (sequence items) are ints; mapping keys stay strings.
    line = files.line_of(data, path)
    if line is None:
        line = files.line_of(data, tuple(str(p) for p in path))
    return line


def from_data(data: dict, *, source: str | None = None) -> Model:
    """A validated model from plain data (as read from a model file)."""
    origin = Origin(source=source, data=data)
    try:
        model = convert_tuning(convert_ranges(model_from_dict(data)))
        model = dataclasses.replace(model, origin=origin)
        validate(model)
    except ModelError as exc:
        line = _line(data, exc.path) or origin.line(exc.path)
        raise exc.located(source=source, line=line) from None
    return model


def load(path: str | Path) -> Model:
    """Read, check and build the model in a YAML, TOML or JSON model file.

    Raises
    ------
    ModelError
        One message naming the file, the key path, the line where known, and what is wrong.
    """
    return from_data(files.read(path), source=str(path))


def loads(text: str, *, format: str = "yaml", source: str = "<string>") -> Model:
    """As :func:`load`, from text in ``format`` (``"yaml"``, ``"toml"`` or ``"json"``)."""
    return from_data(files.parse_text(text, "." + format, source=source), source=source)
