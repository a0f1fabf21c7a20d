"""Hostile model files, generated into a folder: each must end in one error line, exit 2.

Shared by tests/test_hostile_files.py and benchmarks/hostile.py (which times them).
"""

from __future__ import annotations

import os
from pathlib import Path

VALID_HEAD = "materials:\n  steel: {shear_modulus: 80.8 GPa, density: 7850 kg/m^3}\n"


def alias_bomb(levels: int = 9, where: str = "name") -> str:
    """A billion-laughs YAML: level k is a list of nine aliases of level k - 1."""
    lines = ['a0: &a0 ["lol"]']
    for k in range(1, levels + 1):
        refs = ", ".join([f"*a{k - 1}"] * 9)
        lines.append(f"a{k}: &a{k} [{refs}]")
    body = "\n".join(f"  {line}" for line in lines)
    if where == "name":
        return f"x-anchors:\n{body}\nname: *a{levels}\n"
    return f"name: bomb\nresonance:\n  running_orders: *a{levels}\nx-anchors:\n{body}\n"


def alias_bomb_in_values(levels: int = 9) -> str:
    """The bomb where a list is allowed in the schema (``running_orders``)."""
    lines = ["name: bomb", "anchors:"]
    lines.append('  - &a0 ["lol"]')
    for k in range(1, levels + 1):
        lines.append(f"  - &a{k} [{', '.join([f'*a{k - 1}'] * 9)}]")
    lines.append(f"resonance: {{running_orders: *a{levels}}}")
    return "\n".join(lines) + "\n"


def nested(fmt: str, depth: int = 10_000) -> str:
    if fmt == "yaml":
        return "name: deep\nshafts: " + "[" * depth + "]" * depth + "\n"
    if fmt == "json":
        return '{"name": "deep", "shafts": ' + "[" * depth + "]" * depth + "}"
    return "name = 'deep'\nshafts = " + "[" * depth + "]" * depth + "\n"


def make_hostile(folder: Path) -> dict[str, Path]:
    """Write every hostile file into ``folder``; return name -> path."""
    folder.mkdir(parents=True, exist_ok=True)
    files: dict[str, Path] = {}

    def put(name: str, text: str | bytes) -> None:
        path = folder / name
        if isinstance(text, bytes):
            path.write_bytes(text)
        else:
            path.write_text(text, encoding="utf-8")
        files[name] = path

    put("bomb-name.yaml", alias_bomb(9, "name"))
    put("bomb-values.yaml", alias_bomb_in_values(9))
    put("bomb-level6.yaml", alias_bomb(6, "name"))
    put("recursive-alias.yaml", "name: loop\nshafts: &s [*s]\n")
    for fmt in ("yaml", "json", "toml"):
        put(f"nested-10000.{fmt}", nested(fmt))
    put("nested-200.yaml", nested("yaml", 200))
    put("block-nested.yaml", "name: deep\n" + "".join(" " * i + f"k{i}:\n" for i in range(600)))
    big = folder / "big-50MB.yaml"
    with open(big, "wb") as stream:  # a sparse file: 50 MB long, no disk used
        stream.write(b"name: big\n")
        stream.truncate(50_000_000)
    files[big.name] = big
    put("binary.yaml", bytes(range(256)) * 64)
    put("utf16.yaml", ("name: utf16\n" + VALID_HEAD).encode("utf-16"))
    put("latin1.yaml", "name: caf\xe9\n".encode("latin-1"))
    put("complex-key.yaml", "name: x\ndisks:\n  ? [a, b]\n  : {inertia: 1}\n")
    put("huge-integer.yaml", "name: x\ndisks:\n  d: {inertia: " + "1" * 400 + "}\n")
    put("100000-digits.yaml", "name: x\ndisks:\n  d: {inertia: " + "9" * 100_000 + "}\n")
    put("100000-digits.json", '{"name": "x", "disks": {"d": {"inertia": ' + "9" * 100_000
        + "}}}")
    put("digits-in-unit.yaml", "name: x\ndisks:\n  d: {inertia: '" + "9" * 500 + " kg*m^2'}\n")
    put("power-unit.yaml", "name: x\ndisks:\n  d: {inertia: '10 ** 10 ** 10 kg*m^2'}\n")
    put("long-key.yaml", "name: x\n" + "k" * 200_000 + ": 1\n")
    put("long-key.json", '{"name": "x", "' + "k" * 200_000 + '": 1}')
    put("long-text.toml", "name = '" + "n" * 200_000 + "'\n")
    dev = folder / "zero.yaml"
    if os.path.exists("/dev/zero"):
        dev.symlink_to("/dev/zero")
        files[dev.name] = dev
    fifo = folder / "fifo.yaml"
    if hasattr(os, "mkfifo"):
        os.mkfifo(fifo)
        files[fifo.name] = fifo
    directory = folder / "folder.yaml"
    directory.mkdir()
    files[directory.name] = directory
    return files
