"""Writing a model file with changed parameter values (the tuned model of ``torvib tune``).

The original file is read again and only the changed values are replaced, each in the unit
the user wrote it in ("190 mm" becomes "263.6 mm"), so that the tuned file reads like the
original. YAML anchors and merge keys are expanded (a value tuned in one branch must not
change its twin), comments are not kept.
"""

from __future__ import annotations

import json
from pathlib import Path

from ..errors import ArgumentError
from . import _files as files
from . import _units as units
from ._parameters import FIELD_KINDS
from ._safe_io import write_atomic


def _plain(data):
    """Nested dicts and lists with no shared sub-objects (YAML aliases become copies)."""
    return json.loads(json.dumps(data))


def _set(data: dict, path: str, value: float) -> None:
    keys = path.split(".")
    node = data
    for key in keys[:-1]:
        node = node[int(key)] if isinstance(node, list) else node[key]
    last = keys[-1]
    written = node.get(last)
    text = (units.in_unit_of(value, FIELD_KINDS[last], written)
            if isinstance(written, str) else None)
    node[last] = text if text is not None else float(value)


def model_text(source: str | Path, values: dict[str, float], *, suffix: str,
               header: str = "") -> str:
    """The text of ``source`` with the parameters at full paths ``values`` [SI] replaced,
    in the syntax that ``suffix`` names (``.yaml``, ``.yml``, ``.toml`` or ``.json``)."""
    data = _plain(files.read(source))
    for path, value in values.items():
        _set(data, path, value)
    comment = "".join(f"# {line}\n" for line in header.splitlines())
    if suffix in (".yaml", ".yml"):
        import yaml  # imported on use: a model that is only read never needs the dumper

        return comment + yaml.safe_dump(data, sort_keys=False, allow_unicode=True, width=100,
                                        default_flow_style=None)
    if suffix == ".json":
        return json.dumps(data, indent=2) + "\n"
    if suffix == ".toml":
        import tomli_w

        return comment + tomli_w.dumps(_no_nulls(data))
    raise ArgumentError(f"cannot write a model as '{suffix}': use .yaml, .yml, .toml or .json")


def _no_nulls(data):
    if isinstance(data, dict):
        return {k: _no_nulls(v) for k, v in data.items() if v is not None}
    if isinstance(data, list):
        return [_no_nulls(v) for v in data]
    return data


def write_model(source: str | Path, values: dict[str, float], target: str | Path, *,
                header: str = "") -> None:
    """Write ``source`` with changed parameter values to ``target`` (format by suffix)."""
    target = Path(target)
    text = model_text(source, values, suffix=target.suffix.lower(), header=header)
    write_atomic(target, text)  # a temporary file beside it, then a rename
