"""A YAML model file with changed values, written again from its round-trip tree: the
fallback where its text cannot be edited in place (:mod:`torvib.model._writer._yaml`).

Comments, order and merge keys are kept; the aliases are expanded and the layout is
re-indented as the file's.
"""

from __future__ import annotations

import copy
import io

from .._parameters import FIELD_KINDS
from ._values import format_value, split_path
from ._yaml import own_keys


def _indents(text: str) -> tuple[int, int, int]:
    """(mapping, sequence, offset) indentation of a block-style YAML text."""
    mapping = offset = None
    previous = None
    for raw in text.splitlines():
        stripped = raw.lstrip()
        if not stripped or stripped.startswith("#"):
            continue
        indent = len(raw) - len(stripped)
        if previous is not None and indent > previous[0] and previous[1].rstrip().endswith(":"):
            if stripped.startswith("- "):
                offset = indent - previous[0] if offset is None else offset
            elif mapping is None:
                mapping = indent - previous[0]
        previous = (indent, stripped)
    mapping = mapping or 2
    offset = offset or 0
    return mapping, offset + 2, offset


def _unshare(node, seen: set) -> None:
    """Replace every second occurrence of a node (a YAML alias) by a copy of it."""
    items = ([(k, node[k]) for k in node if k in own_keys(node)] if isinstance(node, dict)
             else list(enumerate(node)))
    for key, value in items:
        if key == "<<" or not isinstance(value, dict | list):
            continue
        if id(value) in seen:
            value = copy.deepcopy(value)
            node[key] = value
        seen.add(id(value))
        _unshare(value, seen)


def dumped(text: str, values: dict[str, float], steps: dict[str, float]) -> str:
    """Fallback: expand the aliases, set the values in the round-trip tree and dump it
    (comments, order and merge keys kept; the layout re-indented as the file's)."""
    from ruamel.yaml import YAML

    yaml = YAML()
    yaml.width = 4096
    mapping, sequence, offset = _indents(text)
    yaml.indent(mapping=mapping, sequence=sequence, offset=offset)
    doc = yaml.load(text)
    _unshare(doc, set())
    for path in values:
        keys = split_path(path)
        node = doc
        for key in keys[:-1]:
            node = node[key]
        written = node[keys[-1]]
        item, with_unit = format_value(values[path], FIELD_KINDS[keys[-1]], written,
                                       steps.get(path))
        node[keys[-1]] = item if with_unit else float(item)
    out = io.StringIO()
    yaml.dump(doc, out)
    return out.getvalue()
