"""Data that remembers where it was written: mappings and lists with the line of each entry.

The YAML and JSON readers build them (:mod:`torvib.model._reading._files`); messages look the
line of a key path up with :func:`line_of` (a TOML file's data holds no lines).
"""

from __future__ import annotations


class Mapping(dict):
    """A dict that remembers the 1-based line of each key (YAML and JSON)."""

    lines: dict


class Sequence(list):
    """A list that remembers the 1-based line of each item (YAML and JSON)."""

    lines: list


def line_of(data: object, path: tuple) -> int | None:
    """The line of the deepest key of ``path`` that the data remembers, if any."""
    line = None
    node = data
    for key in path:
        if isinstance(node, Mapping) and key in node:
            line = node.lines.get(key, line)
            node = node[key]
        elif isinstance(node, Sequence) and isinstance(key, int) and 0 <= key < len(node):
            line = node.lines[key]
            node = node[key]
        else:
            break
    return line
