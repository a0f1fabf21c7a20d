"""Where a model came from, so that a problem found after loading names its file and line.

A model loaded from a file carries an :class:`Origin` (the file and its data with the line
of every key). Stages after loading (assembly, kinematics, excitations, bands, sensitivities,
tuning) raise :class:`~torvib.errors.ModelError` with a key path only; :func:`located` turns
such an error into one with the file and the line, and :func:`warn` does the same for a
:class:`~torvib.errors.ModelWarning`.
"""

from __future__ import annotations

import functools
import warnings
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, TypeVar, cast

from ..errors import ModelError, ModelWarning

F = TypeVar("F", bound=Callable[..., Any])
E = TypeVar("E", ModelError, ModelWarning)


@dataclass(frozen=True, eq=False)
class Origin:
    """The source of a loaded model: file name and the data read from it (with lines)."""

    source: str | None
    data: object = None

    def line(self, dotted_path: str | None) -> int | None:
        """The line of the deepest key of a dotted key path the file holds, if known.

        A key that itself holds dots (a parameter path under ``resonance.ranges`` or
        ``tuning.vary``) is matched whole.
        """
        if not dotted_path or self.data is None:
            return None
        from ._reading._lines import Mapping, Sequence

        parts = dotted_path.split(".")
        node, line, i = self.data, None, 0
        while i < len(parts):
            if isinstance(node, Mapping):
                for j in range(len(parts), i, -1):  # the longest key first
                    key = ".".join(parts[i:j])
                    found = _key(node, key)
                    if found is not _MISSING:
                        line = node.lines.get(found, line)
                        node, i = node[found], j
                        break
                else:
                    # a parameter under its short name (``stage_1.face_width``)
                    rest = ".".join(parts[i:])
                    for k in node:
                        if isinstance(k, str) and "." in k and rest.endswith("." + k):
                            return node.lines.get(k, line)
                    return line
            elif isinstance(node, Sequence):
                part = parts[i]
                if not (part.isascii() and part.isdigit()) or int(part) >= len(node):
                    return line
                line = node.lines[int(part)]
                node, i = node[int(part)], i + 1
            else:
                return line
        return line

    def locate(self, error: E) -> E:
        """``error`` (a ModelError or ModelWarning) with this file and its line filled in."""
        if error.source:
            return error
        return error.located(source=self.source, line=self.line(error.path))


_MISSING = object()


def _key(node: dict, key: str):
    if key in node:
        return key
    for k in node:  # keys that YAML read as numbers (stations: {1: ...})
        if not isinstance(k, str) and str(k) == key:
            return k
    return _MISSING


def origin_of(obj: object) -> Origin | None:
    """The origin of a model, or of the model behind a System, Modes or result object."""
    for _ in range(4):
        origin = getattr(obj, "origin", None)
        if isinstance(origin, Origin):
            return origin
        for attribute in ("model", "system", "modes"):
            inner = getattr(obj, attribute, None)
            if inner is not None:
                obj = inner
                break
        else:
            return None
    return None


def located(func: F) -> F:
    """Decorator: a ModelError raised by ``func`` names the file and line of the model (the
    first argument: a Model, or an object that holds one)."""
    @functools.wraps(func)
    def wrapper(first, *args, **kwargs):
        try:
            return func(first, *args, **kwargs)
        except ModelError as exc:
            origin = origin_of(first)
            if origin is None or exc.source:
                raise
            raise origin.locate(exc) from None

    return cast(F, wrapper)


def warn(message: str, *, model: object = None, path: str | None = None,
         stacklevel: int = 2) -> None:
    """Issue a ModelWarning, located in the model's file where the model has an origin."""
    warning = ModelWarning(message, path=path)
    origin = origin_of(model) if model is not None else None
    if origin is not None:
        warning = origin.locate(warning)
    warnings.warn(warning, stacklevel=stacklevel + 1)
