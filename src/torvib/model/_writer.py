"""Writing a model file with changed parameter values (the tuned model of ``torvib tune``).

The original file is kept as it is, and only the changed values are replaced, each in the
unit the user wrote it in ("190 mm" becomes "263.743 mm"), rounded to the variable's step or
else to 6 significant digits:

- YAML: the file is read with ruamel.yaml (round-trip mode) only to find where each value
  sits; the values are then replaced in the text itself, so comments, order, layout, quotes,
  anchors, aliases and merge keys stay byte for byte. A value that an anchor shares with a
  twin that keeps its value is written where it is used (the merging mapping gets its own
  key); where a whole aliased node would have to differ, that alias alone is expanded.
- TOML: tomlkit, which keeps comments and layout, replaces the values.
- JSON has no comments: it is written again with the file's key order.

A file of another format than the source (``-o tuned.toml`` from a YAML model) is written
from the data.
"""

from __future__ import annotations

import copy
import io
import json
import math
from pathlib import Path
from typing import Any, cast

from ..errors import ArgumentError
from . import _units as units
from ._parameters import FIELD_KINDS
from ._reading._files import read
from ._reading._safe_io import write_atomic


def _unit_of(written: object) -> str:
    if not isinstance(written, str):
        return ""
    return units.written_unit(written)[1]


def _number(value: float, digits: int) -> str:
    text = f"{value:.{digits}g}"
    mantissa, e, exponent = text.partition("e")
    if e and "." not in mantissa:
        text = f"{mantissa}.0e{exponent}"  # a YAML 1.1 float needs a dot
    return text


def format_value(value: float, kind: units.Kind, written: object,
                 step: float | None = None) -> tuple[str, bool]:
    """``value`` [SI] as the file writes it: (text, whether it carries a unit).

    In the unit of ``written`` (the value as the file had it: ``"190 mm"`` or a plain
    number), rounded to ``step``'s decimals where given, else to 6 significant digits. A
    value that has 6 significant digits in SI (as tuning rounds them) is kept exactly, with
    more digits where the unit is no power of ten of SI: the file holds the model judged.
    """
    unit = _unit_of(written)
    factor = 1.0
    if unit:
        try:
            factor = float(units.registry().Quantity(1.0, unit).to(kind.si_unit).magnitude)
        except Exception:  # a unit pint reads only with the kind's rules: write SI
            unit = ""
    shown = value / factor
    text = None
    if step is not None and step > 0:
        step_shown = step / factor
        decimals = max(0, -math.floor(math.log10(step_shown) + 1e-9)) if step_shown < 1 else 0
        candidate = f"{shown:.{decimals}f}"
        if abs(float(candidate) * factor - value) <= 1e-9 * abs(value):
            text = candidate
    if text is None:
        text = _number(shown, 6)
        if value == float(f"{value:.6g}"):
            # a value tuning already rounded in SI (and judged so): keep it exactly, where
            # the file's unit is no power of ten of SI (deg) with more digits
            for digits in range(6, 18):
                text = _number(shown, digits)
                if abs(float(text) * factor - value) <= 1e-12 * abs(value):
                    break
    return (f"{text} {unit}" if unit else text), bool(unit)


# --- YAML -------------------------------------------------------------------------------

def _own_keys(mapping) -> set:
    return set(getattr(mapping, "_ok", mapping.keys()))


def _merged(mapping) -> list:
    sources = getattr(mapping, "merge", None) or []
    return [s[1] if isinstance(s, tuple) else s for s in sources]


def _owner(mapping, key):
    """The mapping that holds ``key`` itself (``mapping`` or a merge source)."""
    if key in _own_keys(mapping):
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


def _split(path: str) -> tuple:
    return tuple(int(p) if p.isdigit() else p for p in path.split("."))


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
    tuned = {_split(p): v for p, v in values.items()}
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
            own = [k for k in parent if k in _own_keys(parent) and k != "<<"]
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
    items = ([(k, node[k]) for k in node if k in _own_keys(node)] if isinstance(node, dict)
             else list(enumerate(node)))
    for key, value in items:
        if key == "<<" or not isinstance(value, dict | list):
            continue
        if id(value) in seen:
            value = copy.deepcopy(value)
            node[key] = value
        seen.add(id(value))
        _unshare(value, seen)


def _yaml_dump(text: str, values: dict[str, float], steps: dict[str, float]) -> str:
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
        keys = _split(path)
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


# --- TOML and JSON ------------------------------------------------------------------------

def _toml_text(text: str, values: dict[str, float], steps: dict[str, float]) -> str:
    import tomlkit

    doc = tomlkit.parse(text)
    for path, value in values.items():
        keys = _split(path)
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
    keys = _split(path)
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


def written_values(source: str | Path, values: dict[str, float],
                   steps: dict[str, float] | None = None) -> dict[str, tuple[str, str]]:
    """Path -> (value as the file has it, tuned value as it will be written)."""
    steps = steps or {}
    data = read(source)
    out = {}
    for path, value in values.items():
        node = data
        for key in _split(path)[:-1]:
            node = node[key]
        written = node[_split(path)[-1]]
        old = written if isinstance(written, str) else f"{written:g}"
        out[path] = (old, format_value(value, FIELD_KINDS[_split(path)[-1]], written,
                                       steps.get(path))[0])
    return out


_YAML = (".yaml", ".yml")


def model_text(source: str | Path, values: dict[str, float], *, suffix: str,
               header: str = "", steps: dict[str, float] | None = None) -> str:
    """The text of ``source`` with the parameters at full paths ``values`` [SI] replaced,
    in the syntax that ``suffix`` names (``.yaml``, ``.yml``, ``.toml`` or ``.json``).

    ``steps`` (path -> step [SI]) rounds a stepped value to the step's decimals; ``header``
    lines become comments at the top (YAML and TOML).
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
        body = None
        current = text
        for _ in range(20):  # each round writes out one alias that must differ
            try:
                body = _yaml_text(current, values, steps)
                break
            except _Alias as error:
                try:
                    current = _expanded_alias(current, error)
                except _Fallback:
                    break
            except _Fallback:
                break
        if body is None:
            body = _yaml_dump(text, values, steps)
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
    """Write ``source`` with changed parameter values to ``target`` (format by suffix)."""
    target = Path(target)
    text = model_text(source, values, suffix=target.suffix.lower(), header=header, steps=steps)
    write_atomic(target, text)  # a temporary file beside it, then a rename


