"""Design parameters: every numeric input of a model, addressed by its key path.

A path is the value's key path in the model file (``gear_meshes.stage_1.face_width``,
``shafts.input.sections.2.outer_diameter``, ``materials.steel.shear_modulus``); the short
form without the group (``stage_1.face_width``) is accepted where it is unique. Teeth are
whole numbers and not continuous parameters. The room's modules:

- :mod:`._parameter`: one :class:`Parameter` (path, value, kind, the file's unit);
- :mod:`._catalogue`: a model's parameters in file order (remembered per layout), and the
  one a name names;
- :mod:`._groups`: parameter groups, one variable scaling several parameters alike;
- :mod:`._values`: a model with changed parameter values;
- :mod:`._bounds`: bounds the file gives by parameter name, converted once it is known.

This package is the room's face: other modules import its names from here.
"""

from ._bounds import check_start, convert_ranges, convert_tuning
from ._catalogue import parameters, resolve
from ._groups import convert_groups, expand_groups, group_members
from ._parameter import FIELD_KINDS, GROUPS, Parameter, ParameterColumns
from ._values import with_values

__all__ = [
    "FIELD_KINDS",
    "GROUPS",
    "Parameter",
    "ParameterColumns",
    "check_start",
    "convert_groups",
    "convert_ranges",
    "convert_tuning",
    "expand_groups",
    "group_members",
    "parameters",
    "resolve",
    "with_values",
]
