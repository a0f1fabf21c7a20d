"""Reading model files (YAML, TOML, JSON) into plain data, with the line of every key.

Only the syntax is handled here; :func:`torvib.model_from_dict` turns the data into a
:class:`~torvib.model.Model`.
"""

from __future__ import annotations

import functools
import re
from pathlib import Path
from typing import Any

from ...errors import ModelError
from ._limits import MAX_DEPTH, check_data, short_text
from ._lines import Mapping, Sequence
from ._safe_io import read_model_text


def _construct_mapping(loader, node) -> Mapping:
    import yaml  # loaded already: this runs inside a YAML load

    seen: dict = {}
    for key_node, _ in node.value:
        if key_node.tag == "tag:yaml.org,2002:merge":
            continue
        if not isinstance(key_node, yaml.ScalarNode):  # a complex key (`? [a, b]`)
            raise ModelError(f"a key must be a name, not a "
                             f"{'list' if isinstance(key_node, yaml.SequenceNode) else 'mapping'}",
                             line=key_node.start_mark.line + 1)
        key = loader.construct_object(key_node)
        if key in seen:
            raise ModelError(
                f"duplicate key '{key}' (first on line {seen[key]})",
                line=key_node.start_mark.line + 1,
            )
        seen[key] = key_node.start_mark.line + 1
    loader.flatten_mapping(node)
    data = Mapping()
    data.lines = {}
    for key_node, value_node in node.value:
        key = loader.construct_object(key_node)
        data[key] = loader.construct_object(value_node, deep=True)
        data.lines[key] = key_node.start_mark.line + 1
    return data


def _construct_sequence(loader, node) -> Sequence:
    data = Sequence(loader.construct_object(item, deep=True) for item in node.value)
    data.lines = [item.start_mark.line + 1 for item in node.value]
    return data


@functools.cache
def _loader(c_parser: bool = True):
    """A safe YAML loader that records lines and refuses duplicate keys (anchors and ``<<``
    work): on libyaml's C parser where PyYAML has it (several times faster), else on the
    pure-Python one. Both give the nodes' ``start_mark``, so the lines are the same.
    PyYAML is imported here, on the first YAML file (a TOML or JSON model never needs it).
    """
    import yaml

    base = (getattr(yaml, "CSafeLoader", None) if c_parser else None) or yaml.SafeLoader

    class Loader(base):  # type: ignore[valid-type, misc]
        pass

    Loader.add_constructor("tag:yaml.org,2002:map", _construct_mapping)
    Loader.add_constructor("tag:yaml.org,2002:seq", _construct_sequence)
    return Loader


def _read_json(text: str):
    """JSON with the line of every key and item (Python's own scanner, its object and
    array parsers wrapped to record where each value starts), duplicate keys refused."""
    import bisect
    import json  # with the first JSON file: every other command's start-up is spared it
    from json import decoder as _decoder
    from json import scanner as _scanner

    # json's own scanner parts, which typeshed does not declare
    decoder: Any = _decoder
    scanner: Any = _scanner

    newlines = [i for i, c in enumerate(text) if c == "\n"]

    def line(index: int) -> int:
        return bisect.bisect_left(newlines, index) + 1

    def recording(scan_once, positions):
        def scan(string, index):
            positions.append(index)
            return scan_once(string, index)
        return scan

    def parse_object(s_and_end, strict, scan_once, object_hook, object_pairs_hook, memo=None,
                     _w=decoder.WHITESPACE.match, _ws=decoder.WHITESPACE_STR):
        positions: list[int] = []
        pairs, end = decoder.JSONObject(s_and_end, strict, recording(scan_once, positions),
                                        None, list, memo, _w, _ws)
        data = Mapping()
        data.lines = {}
        for (key, value), at in zip(pairs, positions, strict=True):
            if key in data:
                raise ModelError(f"duplicate key '{key}' (first on line {data.lines[key]})",
                                 line=line(at))
            data[key] = value
            data.lines[key] = line(at)
        return data, end

    def parse_array(s_and_end, scan_once, _w=decoder.WHITESPACE.match):
        positions: list[int] = []
        values, end = decoder.JSONArray(s_and_end, recording(scan_once, positions), _w)
        data = Sequence(values)
        data.lines = [line(at) for at in positions[:len(values)]]
        return data, end

    parser: Any = json.JSONDecoder()
    parser.parse_object = parse_object
    parser.parse_array = parse_array
    parser.scan_once = scanner.py_make_scanner(parser)
    try:
        return parser.decode(text)
    except json.JSONDecodeError as exc:
        raise ModelError(f"malformed JSON: {exc.msg}", line=exc.lineno) from None


def read(path: str | Path) -> dict:
    """Read a model file into nested dicts and lists.

    Raises
    ------
    ModelError
        Missing or unreadable file, unknown suffix, malformed syntax, duplicate keys, an
        empty file or a file whose top level is not a mapping.
    """
    path = Path(path)
    # suffix, kind (regular file) and size are checked before a byte is read
    text = read_model_text(path)
    return parse_text(text, path.suffix.lower(), source=str(path))


def _read_toml(text: str) -> dict:
    import tomllib  # with the first TOML file

    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ModelError(f"malformed TOML: {short_text(str(exc), 200)}") from None


def parse_text(text: str, suffix: str, *, source: str) -> dict:
    """As :func:`read`, from text whose format the file suffix names (``.yaml``...)."""
    try:
        if suffix in (".yaml", ".yml"):
            data = _read_yaml(text)
        elif suffix == ".toml":
            data = _read_toml(text)
        elif suffix == ".json":
            data = _read_json(text) if text.strip() else None
        else:
            raise ModelError(
                f"unknown model file type '{suffix}': use .yaml, .yml, .toml or .json"
            )
    except ModelError as exc:
        raise exc.located(source=source, line=None) from None
    except RecursionError:
        # the parsers recurse per level; a file this deep is no model (limit: MAX_DEPTH)
        raise ModelError(f"the file nests far deeper than {MAX_DEPTH} levels",
                         source=source) from None
    except ValueError as exc:  # e.g. an integer of more than 4300 digits
        raise ModelError(f"cannot read the file: {short_text(str(exc), 200)}",
                         source=source) from None
    if data is None or data == {}:
        raise ModelError("the file is empty: a model needs at least a name and shafts or disks",
                         source=source)
    if not isinstance(data, dict):
        raise ModelError(
            f"the top level must be a mapping of keys (name, shafts, ...), not a "
            f"{type(data).__name__}",
            source=source,
        )
    check_data(data, source=source)  # depth, expanded size, lengths: before any other work
    return data


_BRACKETS = re.compile(r"[\[\]{}]")
_FLOW_DEPTH = 256
"""Bracket depth from which a YAML text is refused unparsed (PyYAML's scanner is quadratic
in the depth of flow collections). Far above MAX_DEPTH, so a bracket inside a quoted text
never trips it; the depth check of the parsed data applies MAX_DEPTH itself."""


def _flow_depth_exceeds(text: str, limit: int) -> bool:
    depth = 0
    for match in _BRACKETS.finditer(text):
        depth += 1 if match.group() in "[{" else -1
        if depth > limit:
            return True
    return False


def _read_yaml(text: str, *, c_parser: bool = True):
    if _flow_depth_exceeds(text, _FLOW_DEPTH):
        raise ModelError(f"the file nests far deeper than {MAX_DEPTH} levels")
    loader = _loader(c_parser)
    import yaml

    try:
        return yaml.load(text, Loader=loader)  # noqa: S506 - a SafeLoader
    except yaml.MarkedYAMLError as exc:
        mark = exc.problem_mark or exc.context_mark
        problem = exc.problem or "syntax error"
        raise ModelError(
            f"malformed YAML: {problem}" + (f" ({exc.context})" if exc.context else ""),
            line=mark.line + 1 if mark else None,
        ) from None
    except yaml.YAMLError as exc:
        raise ModelError(f"malformed YAML: {exc}") from None
