"""Plain data (from a model file or a Python dict) to a :class:`~torvib.model.Model`.

The input boundary's second step (file -> data -> Model -> validated): each top-level
section goes to its parser in :mod:`torvib.model._sections`, which checks key names, types
and unit strings and reports every problem with its key path; the top-level keys that are
no section (``name``, ``units``) are read here. Values are checked (sizes, references)
afterwards by :func:`torvib.validate`, the same for file and Python-built models.
"""

from __future__ import annotations

import dataclasses

from ..errors import ModelError
from . import _units as units
from ._reading._readers import as_mapping, check_keys, describe
from ._sections._couplings import dampers, springs
from ._sections._damping import damping
from ._sections._discretisation import max_frequency_error
from ._sections._disks import disks
from ._sections._groups import parameter_groups
from ._sections._loads import loads
from ._sections._materials import materials
from ._sections._meshes import gear_meshes
from ._sections._operation import operation
from ._sections._resonance import resonance
from ._sections._shafts import shafts
from ._sections._transient import transient
from ._sections._tuning import tuning
from ._types import Model

TOP_LEVEL = ("name", "materials", "shafts", "disks", "springs", "gear_meshes", "operation",
             "resonance", "tuning", "dampers", "damping", "loads", "units", "discretisation",
             "parameter_groups", "transient")


def model_from_dict(data: dict) -> Model:
    """Build a model from plain data laid out as a model file (see ``docs/model-file.md``).

    Values may be SI numbers (speeds in rpm) or unit strings (``"190 mm"``). The result is
    not yet validated: :func:`torvib.load` validates, or call :func:`torvib.validate`.

    Parameters
    ----------
    data : dict
        The model as nested dicts and lists, keyed as a model file (``name``, ``materials``,
        ``shafts``, ``disks``, ``springs``, ``gear_meshes``, ``operation``...).

    Returns
    -------
    Model
        The frozen model, its values in SI; ``written_units`` holds the unit each value was
        written in (key path -> unit, for display).

    Raises
    ------
    ModelError
        An unknown or missing key, a value of the wrong type or unit, with its key path.

    Examples
    --------
    >>> data = {"name": "motor and fan",
    ...         "disks": {"motor": {"inertia": "12 kg*m^2"}, "fan": {"inertia": 30}},
    ...         "springs": {"coupling": {"between": ["motor", "fan"],
    ...                                  "stiffness": "0.25 MN*m/rad"}}}
    >>> model = torvib.model_from_dict(data)
    >>> model.springs["coupling"].stiffness
    250000.0
    >>> model.written_units["disks.motor.inertia"]
    'kg*m^2'
    """
    data = as_mapping(data, (), what="a mapping at the top level")
    check_keys(data, (), required=("name",), optional=TOP_LEVEL)
    with units.explicit(explicit_units(data)), units.recording() as written:
        tolerance = max_frequency_error(data)
        # with a discretisation section, a section that gives no elements is 'auto'
        model = _model(data, auto=tolerance is not None)
    return dataclasses.replace(model, written_units=written, max_frequency_error=tolerance)


def explicit_units(data: object) -> bool:
    """True where a model file says ``units: explicit`` (every dimensioned value needs its
    unit); the default ``units: si`` reads plain numbers in SI (speeds in rpm)."""
    if not isinstance(data, dict) or "units" not in data:
        return False
    value = data["units"]
    if value not in ("explicit", "si"):
        raise ModelError(f"units must be 'explicit' (every value with its unit) or 'si' "
                         f"(plain numbers in SI units, the default), got {describe(value)}",
                         path="units")
    return value == "explicit"


def _model(data: dict, *, auto: bool) -> Model:
    """The sections in the file's order (the first problem found is the one reported)."""
    name = data["name"]
    if not isinstance(name, str) or not name.strip():
        raise ModelError(f"expected the model's name as text, got {describe(name)}",
                         path="name")
    return Model(
        name=name.strip(),
        materials=materials(data),
        shafts=shafts(data, auto=auto),
        disks=disks(data),
        springs=springs(data),
        gear_meshes=gear_meshes(data),
        operation=operation(data),
        resonance=resonance(data),
        tuning=tuning(data),
        dampers=dampers(data),
        damping=damping(data),
        loads=loads(data),
        parameter_groups=parameter_groups(data),
        transient=transient(data),
    )
