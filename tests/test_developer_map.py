"""docs/developer.md's module map names every module of src/torvib, and only modules that exist.

The map is the fenced block under "## The modules": one line a module, its path below
``src/torvib/`` first (``model/_reading/_files.py``), then what it holds. A module added
without a line, or a line left behind by a module removed, fails here.
"""

from __future__ import annotations

import re
from pathlib import Path

from .conftest import ROOT

PACKAGE = ROOT / "src" / "torvib"
MAP_HEADING = "## The modules"
PATH = re.compile(r"^\s*(?P<path>[\w/]+\.pyi?)\s+\S")


def map_block(text: str) -> str:
    """The first fenced block after the map's heading."""
    after = text.split(MAP_HEADING, 1)[1]
    return after.split("```", 2)[1]


def mapped(text: str) -> list[str]:
    """The module paths the map names, in order."""
    return [m.group("path") for line in map_block(text).splitlines()
            if (m := PATH.match(line))]


def modules(package: Path = PACKAGE) -> set[str]:
    """Every module below the package but the packages' own __init__ files."""
    return {p.relative_to(package).as_posix() for p in package.rglob("*.py")
            if p.name != "__init__.py"}


def test_the_map_names_every_module_once():
    names = mapped((ROOT / "docs" / "developer.md").read_text(encoding="utf-8"))
    assert sorted(set(modules()) - set(names)) == [], "modules missing from the map"
    assert sorted(set(names) - modules()) == [], "the map names modules that do not exist"
    assert len(names) == len(set(names)), "a module named twice"


def test_the_map_check_can_fail(tmp_path):
    (tmp_path / "fe").mkdir()
    (tmp_path / "fe" / "_a.py").write_text("")
    (tmp_path / "fe" / "__init__.py").write_text("")
    text = "# x\n\n## The modules\n\n```\nfe/_a.py   one\nfe/_gone.py   two\n```\n"
    assert mapped(text) == ["fe/_a.py", "fe/_gone.py"]
    assert modules(tmp_path) == {"fe/_a.py"}
