"""A YAML model file with changed values, edited in its text: comments, order, layout,
quotes, anchors, aliases and merge keys stay byte for byte.

The file is read with ruamel.yaml (round-trip mode) only to find where each value sits; the
values are then replaced in the text itself. A value that an anchor shares with a twin that
keeps its value is written where it is used (the merging mapping gets its own key); where a
whole aliased node would have to differ, that alias alone is expanded. Where the text cannot
be edited so, :func:`edited` gives None and the file is written again from its tree
(:mod:`torvib.model._writer._yaml_dump`).
"""

from __future__ import annotations

import json
from typing import Any, cast

from .._parameters import FIELD_KINDS
from ._values import format_value, split_path


def edited(text: str, values: dict[str, float], steps: dict[str, float]) -> str | None:
    """The YAML ``text`` with the parameters at full paths ``values`` [SI] replaced (None
    where the text cannot be edited in place)."""
    current = text
    for _ in range(20):  # each round writes out one alias that must differ
        try:
            return _yaml_text(current, values, steps)
        except _Alias as error:
            try:
                current = _expanded_alias(current, error)
            except _Fallback:
                return None
        except _Fallback:
            return None
    return None


def own_keys(mapping: Any) -> set:
    """The keys a round-trip mapping holds itself (not through a merge key)."""
    return set(getattr(mapping, "_ok", mapping.keys()))


def _merged(mapping) -> list:
    sources = getattr(mapping, "merge", None) or []
    return [s[1] if isinstance(s, tuple) else s for s in sources]


def _owner(mapping, key):
    """The mapping that holds ``key`` itself (``mapping`` or a merge source)."""
    if key in own_keys(mapping):
        return mapping
    for source in _merged(mapping):
        if key in source:
            return _owner(source, key)
    return mapping


def _leaves(node, path=()):
    """(path, parent, key) of every design-parameter value in a round-trip YAML tree."""
    if isinstance(node, dict):
        for key in node:
            if key == "<<":
                continue
            value = node[key]
            if isinstance(value, dict | list):
                yield from _leaves(value, (*path, key))
            elif key in FIELD_KINDS and not isinstance(value, bool):
                yield (*path, key), node, key
    elif isinstance(node, list):
        for i, value in enumerate(node):
            if isinstance(value, dict | list):
                yield from _leaves(value, (*path, i))


class _Fallback(Exception):
    """The text cannot be edited in place."""


class _Alias(Exception):
    """Two paths read one aliased node but must differ: that alias is to be expanded."""

    def __init__(self, doc, first: tuple, second: tuple) -> None:
        super().__init__()
        self.doc, self.first, self.second = doc, first, second


def _expanded_alias(text: str, error: _Alias) -> str:
    """The text with the alias that two paths share written out as a copy of its anchored
    block (block mappings only; anything else is a :class:`_Fallback`)."""
    def trail(path):
        node, out = error.doc, []
        for key in path:
            out.append((node, key))
            node = node[key]
        return out

    pairs = zip(trail(error.first), trail(error.second), strict=False)
    for (pa, ka), (pb, kb) in pairs:
        if pa[ka] is pb[kb] and (pa is not pb or ka != kb):
            break
    else:
        raise _Fallback
    (anchored, a_key), (alias, b_key) = sorted(
        [(pa, ka), (pb, kb)], key=lambda x: x[0].lc.key(x[1]))
    node = anchored[a_key]
    flow = isinstance(node, dict) and cast(Any, node).fa.flow_style()  # ruamel's CommentedMap
    if not isinstance(node, dict) or flow or isinstance(anchored, list):
        raise _Fallback
    lines = text.splitlines(keepends=True)
    key_line, key_col = anchored.lc.key(a_key)
    block = []
    for line in lines[key_line + 1:]:
        stripped = line.strip()
        if stripped and not stripped.startswith("#") and len(line) - len(line.lstrip()) <= key_col:
            break
        block.append(line)
    while block and (not block[-1].strip() or block[-1].strip().startswith("#")):
        block.pop()
    # ruamel gives an alias the position of its anchor: the token follows the key
    alias_line, key_at = alias.lc.key(b_key)
    alias_col = lines[alias_line].find("*", key_at)
    if alias_col < 0 or any("&" in b or " *" in b or ": *" in b for b in block):
        raise _Fallback
    shift = alias.lc.key(b_key)[1] - key_col
    if shift < 0 and any(b.strip() and not b.startswith(" " * -shift) for b in block):
        raise _Fallback
    copied = [(" " * shift + b if shift >= 0 else b[-shift:]) if b.strip() else b
              for b in block]
    head = lines[alias_line][:alias_col].rstrip()
    rest = lines[alias_line][alias_col:].split(None, 1)
    comment = "   " + rest[1].rstrip("\r\n") if len(rest) > 1 and rest[1].startswith("#") \
        else ""
    lines[alias_line:alias_line + 1] = [head + comment + "\n", *copied]
    return "".join(lines)


def _scalar_end(line: str, col: int, flow: bool) -> int:
    if line[col] in "\"'":
        quote = line[col]
        i = col + 1
        while i < len(line):
            if quote == '"' and line[i] == "\\":
                i += 2
                continue
            if line[i] == quote:
                if quote == "'" and line[i + 1:i + 2] == "'":
                    i += 2
                    continue
                return i + 1
            i += 1
        raise _Fallback
    stops = [len(line.rstrip("\r\n"))]
    comment = line.find(" #", col)
    if comment >= 0:
        stops.append(comment)
    if flow:
        for ch in ",}]":
            k = line.find(ch, col)
            if k >= 0:
                stops.append(k)
    end = min(stops)
    while end > col and line[end - 1] in " \t":
        end -= 1
    return end


def _quoted_like(original: str, text: str) -> str:
    if original[:1] == '"':
        return json.dumps(text)
    if original[:1] == "'":
        return "'" + text.replace("'", "''") + "'"
    return text


def _yaml_text(text: str, values: dict[str, float], steps: dict[str, float]) -> str:
    from ruamel.yaml import YAML

    doc = YAML().load(text)
    lines = text.splitlines(keepends=True)
    tuned = {split_path(p): v for p, v in values.items()}
    groups: dict[tuple, list] = {}
    for path, parent, key in _leaves(doc):
        owner = _owner(parent, key)
        groups.setdefault((id(owner), key), []).append((path, parent, owner))
    replace: dict[tuple[int, int], tuple[int, str]] = {}
    inserts: list[tuple[int, str]] = []

    def new_text(path, written) -> str:
        dotted = ".".join(map(str, path))
        return format_value(tuned[path], FIELD_KINDS[path[-1]], written, steps.get(dotted))[0]

    def token(mapping, key) -> tuple[int, int, int]:
        line, col = mapping.lc.value(key)
        return line, col, _scalar_end(lines[line], col, mapping.fa.flow_style())

    for (_, key), members in groups.items():
        if not any(path in tuned for path, _, _ in members):
            continue
        owner = members[0][2]
        holder = [m for m in members if m[1] is owner]
        # The paths that read the value through the owner itself (one, or aliases of it)
        owner_values = {tuned.get(path) for path, _, _ in holder}
        if len(owner_values) > 1:
            raise _Alias(doc, holder[0][0], holder[1][0])
        owner_value = owner_values.pop() if holder else None
        line, col, end = token(owner, key)
        original = lines[line][col:end]
        if owner_value is not None:
            replace[(line, col)] = (end, _quoted_like(original, new_text(holder[0][0],
                                                                         owner[key])))
        for path, parent, _ in members:
            # None: the value as it is (not tuned)
            if parent is owner or tuned.get(path) == owner_value:
                continue
            # An inheriting mapping gets its own key: the tuned value, or its old one.
            own = [k for k in parent if k in own_keys(parent) and k != "<<"]
            if parent.fa.flow_style() or not own:
                raise _Fallback
            at_line, at_col = parent.lc.key(own[0])
            item = (_quoted_like(original, new_text(path, owner[key])) if path in tuned
                    else original)
            inserts.append((at_line, " " * at_col + f"{key}: {item}\n"))
    for (line, col), (end, item) in sorted(replace.items(), reverse=True):
        lines[line] = lines[line][:col] + item + lines[line][end:]
    for line, item in sorted(inserts, reverse=True):
        lines.insert(line, item)
    return "".join(lines)
