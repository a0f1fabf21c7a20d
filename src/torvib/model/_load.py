"""Loading a model file: the input pipeline, file -> data -> Model -> validated.

1. reading (:mod:`torvib.model._reading`): the file's syntax, into plain data with the line
   of every key, within the limits of an input;
2. parsing (:func:`torvib.model_from_dict`, the section parsers of
   :mod:`torvib.model._sections`): key names, types and unit strings, into the schema's
   dataclasses (:mod:`torvib.model._types`) in SI;
3. resolving the names the file gives by parameter (groups, ranges, tuning bounds:
   :mod:`torvib.model._parameters`);
4. validation (:func:`torvib.validate`): values and references; then the derived parts (the
   elements of ``elements: auto``, gear blanks), validated again where they changed.

Every problem is one :class:`~torvib.errors.ModelError` naming the file, the key path and
its line; warnings are located the same way.
"""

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


def load(path: str | Path) -> Model:
    """Read, check and build the model in a YAML, TOML or JSON model file.

    Parameters
    ----------
    path : str or Path
        The model file (``.yaml``, ``.yml``, ``.toml`` or ``.json``; see
        ``docs/model-file.md``).

    Returns
    -------
    Model
        The validated model, its values in SI (speeds in rpm); it carries its origin (file
        and lines), so that later stages locate their messages in the file too.

    Raises
    ------
    ModelError
        One message naming the file, the key path, the line where known, and what is wrong.

    Warns
    -----
    ModelWarning
        Implausible values (a length of 15 m meant as 15 mm) and loose parts, located in the
        file.

    Examples
    --------
    >>> model = torvib.load("examples/mill-side-drive.yaml")
    >>> model.name
    'Cement mill side drive, 6 MW (representative)'
    >>> model.operation.driver, model.operation.nominal_rpm
    ('motor', 990.0)
    """
    return from_data(read(path), source=str(path))


def loads(text: str, *, format: str = "yaml", source: str = "<string>") -> Model:
    """As :func:`torvib.load`, from the text of a model file.

    Parameters
    ----------
    text : str
        The model file's text.
    format : str, optional
        Its syntax: ``"yaml"`` (the default), ``"toml"`` or ``"json"``.
    source : str, optional
        The name messages give the text (``"<string>"`` by default).

    Returns
    -------
    Model
        The validated model, its values in SI (speeds in rpm).

    Raises
    ------
    ModelError
        One message naming the source, the key path, the line where known, and what is
        wrong.

    Examples
    --------
    >>> model = torvib.loads('''
    ... name: motor and fan
    ... disks:
    ...   motor: {inertia: 12 kg*m^2}
    ...   fan: {inertia: 30 kg*m^2}
    ... springs:
    ...   coupling: {between: [motor, fan], stiffness: 0.25 MN*m/rad}
    ... ''')
    >>> model.springs["coupling"].between
    ('motor', 'fan')
    >>> torvib.loads('{"name": "empty", "disks": {"motor": {"inertia": -1}}}', format="json")
    Traceback (most recent call last):
    ...
    torvib.errors.ModelError: <string>:1, key 'disks.motor.inertia': ... got -1
    """
    return from_data(parse_text(text, "." + format, source=source), source=source)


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
            model = _built(data, origin)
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


def _built(data: dict, origin: Origin) -> Model:
    """Parse, resolve the names given by parameter, validate, derive the refined parts."""
    with units.explicit(explicit_units(data)):
        model = convert_tuning(convert_ranges(convert_groups(model_from_dict(data))))
    model = dataclasses.replace(model, origin=origin)
    nodes = validate(model)
    layout_warnings(model, nodes)
    refined = with_blanks(auto_elements(model, nodes))
    if refined is not model:
        model = refined
        validate(model)
    return model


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
