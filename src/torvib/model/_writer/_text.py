"""A model file's text with changed parameter values, in any of the model formats, and its
atomic write: YAML edited in its text (or written again from its tree), TOML through
tomlkit, JSON and any change of format written from the data."""

from __future__ import annotations

import json
from pathlib import Path

from ...errors import ArgumentError
from .._parameters import FIELD_KINDS
from .._reading._files import read
from .._reading._safe_io import write_atomic
from ._values import format_value, split_path
from ._yaml import edited
from ._yaml_dump import dumped

_YAML = (".yaml", ".yml")


def model_text(source: str | Path, values: dict[str, float], *, suffix: str,
               header: str = "", steps: dict[str, float] | None = None) -> str:
    """The text of a model file with changed parameter values, in the syntax ``suffix`` names.

    Each value is written in the unit the file wrote it in ("160 mm" becomes "175 mm"),
    rounded to its step or to 6 significant digits; everything else is kept as the file has
    it where the format allows (YAML: comments, layout, anchors; TOML: comments and layout;
    JSON: the key order). A file of another format than the source is written from the data.

    Parameters
    ----------
    source : str or Path
        The model file to start from (it must still be a valid model file).
    values : dict[str, float]
        Full parameter path -> new value [SI] (the paths of :func:`torvib.parameters`).
    suffix : str
        The format to write: ``".yaml"``, ``".yml"``, ``".toml"`` or ``".json"``.
    header : str, optional
        Lines written as comments at the top (YAML and TOML).
    steps : dict[str, float], optional
        Path -> step [SI]: a stepped value is rounded to the step's decimals.

    Returns
    -------
    str
        The new file's text.

    Raises
    ------
    ArgumentError
        A suffix that names no model format.

    Examples
    --------
    >>> text = torvib.model_text("examples/mill-side-drive.yaml",
    ...                          {"shafts.input.sections.0.outer_diameter": 0.175},
    ...                          suffix=".yaml")
    >>> [line.strip() for line in text.splitlines() if "175 mm" in line]
    ['- {length: 200 mm, outer_diameter: 175 mm, elements: 2}']
    """
    if suffix not in (*_YAML, ".toml", ".json"):
        raise ArgumentError(f"cannot write a model as '{suffix}': use .yaml, .yml, .toml or "
                            f".json")
    steps = steps or {}
    source = Path(source)
    read(source)  # the source must still be a valid model file
    own = source.suffix.lower()
    text = source.read_text(encoding="utf-8")
    if suffix in _YAML and own in _YAML:
        body = edited(text, values, steps)
        if body is None:
            body = dumped(text, values, steps)
    elif suffix == ".toml" and own == ".toml":
        body = _toml_text(text, values, steps)
    else:
        body = _from_data(source, values, steps, suffix)
    if suffix == ".json":
        return body
    comment = "".join(f"# {line}\n" if line else "#\n" for line in header.splitlines())
    return comment + body


def write_model(source: str | Path, values: dict[str, float], target: str | Path, *,
                header: str = "", steps: dict[str, float] | None = None) -> None:
    """Write a model file with changed parameter values to ``target`` (format by its suffix).

    The text is :func:`torvib.model_text`'s; it is written to a temporary file beside the
    target and renamed over it, so a failed write leaves no half-written file.

    Parameters
    ----------
    source : str or Path
        The model file to start from.
    values : dict[str, float]
        Full parameter path -> new value [SI].
    target : str or Path
        The file to write; its suffix (``.yaml``, ``.yml``, ``.toml``, ``.json``) names the
        format.
    header : str, optional
        Lines written as comments at the top (YAML and TOML).
    steps : dict[str, float], optional
        Path -> step [SI]: a stepped value is rounded to the step's decimals.

    Returns
    -------
    None
        The target holds the new model file.

    Raises
    ------
    ArgumentError
        A target suffix that names no model format.
    ModelError
        The target cannot be written.

    Examples
    --------
    >>> import pathlib, tempfile
    >>> with tempfile.TemporaryDirectory() as folder:
    ...     target = pathlib.Path(folder) / "stiffer.json"
    ...     torvib.write_model("examples/mill-side-drive.yaml",
    ...                        {"springs.pencoflex.stiffness": 4.0e6}, target)
    ...     torvib.load(target).springs["pencoflex"].stiffness
    4000000.0
    """
    target = Path(target)
    text = model_text(source, values, suffix=target.suffix.lower(), header=header, steps=steps)
    write_atomic(target, text)  # a temporary file beside it, then a rename


def _toml_text(text: str, values: dict[str, float], steps: dict[str, float]) -> str:
    import tomlkit

    doc = tomlkit.parse(text)
    for path, value in values.items():
        keys = split_path(path)
        node = doc
        for key in keys[:-1]:
            node = node[key]
        written = node[keys[-1]]
        written = str(written) if isinstance(written, str) else written
        item, with_unit = format_value(value, FIELD_KINDS[keys[-1]], written, steps.get(path))
        node[keys[-1]] = item if with_unit else float(item)
    return tomlkit.dumps(doc)


def _plain(data):
    """Nested dicts and lists with no shared sub-objects (YAML aliases become copies)."""
    return json.loads(json.dumps(data))


def _set(data: dict, path: str, value: float, step: float | None) -> None:
    keys = split_path(path)
    node = data
    for key in keys[:-1]:
        node = node[key]
    written = node.get(keys[-1])
    item, with_unit = format_value(value, FIELD_KINDS[keys[-1]], written, step)
    node[keys[-1]] = item if with_unit else float(item)


def _no_nulls(data):
    if isinstance(data, dict):
        return {k: _no_nulls(v) for k, v in data.items() if v is not None}
    if isinstance(data, list):
        return [_no_nulls(v) for v in data]
    return data


def _from_data(source, values, steps, suffix: str) -> str:
    data = _plain(read(source))
    for path, value in values.items():
        _set(data, path, value, steps.get(path))
    if suffix in (".yaml", ".yml"):
        import yaml

        return yaml.safe_dump(data, sort_keys=False, allow_unicode=True, width=100,
                              default_flow_style=None)
    if suffix == ".json":
        return json.dumps(data, indent=2) + "\n"
    import tomli_w

    return tomli_w.dumps(_no_nulls(data))
