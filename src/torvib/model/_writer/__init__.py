"""Writing a model file with changed parameter values (the tuned model of ``torvib tune``).

The original file is kept as it is, and only the changed values are replaced, each in the
unit the user wrote it in ("190 mm" becomes "263.743 mm"), rounded to the variable's step or
else to 6 significant digits. The room's modules:

- :mod:`._values`: a value as the file writes it (unit, rounding);
- :mod:`._yaml`: a YAML file edited in its text, byte for byte but for the values;
- :mod:`._yaml_dump`: the fallback, a YAML file written again from its round-trip tree;
- :mod:`._text`: the text in any format (TOML through tomlkit, JSON and a change of format
  from the data), and its atomic write.

This package is the room's face: other modules import its names from here.
"""

from ._text import model_text, write_model
from ._values import format_value, written_values

__all__ = ["format_value", "model_text", "write_model", "written_values"]
