"""The package layout: each stage imports only the stages below it.

Ranks, bottom up: errors < model < fe < analysis < sensitivities < tuning < forced <
transients < plot < report < cli. A module may import its own stage and any lower one; an
import inside a function counts as much as one at the top of the file.
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "torvib"
RANK = {name: i for i, name in enumerate([
    "errors", "model", "fe", "analysis", "sensitivities", "tuning", "forced", "transients",
    "plot", "report", "cli"])}


def _stage(parts: tuple[str, ...]) -> str | None:
    """The stage of a module given by its parts below ``torvib`` (None for the top)."""
    return parts[0] if parts and parts[0] in RANK else None


def _imports(path: Path) -> list[tuple[int, tuple[str, ...]]]:
    """(line, parts below torvib) of every torvib module the file imports."""
    module = path.relative_to(PACKAGE).with_suffix("").parts
    package = module[:-1] if path.name != "__init__.py" else module[:-1]
    found = []
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.ImportFrom):
            if node.level:
                base = package[: len(package) - (node.level - 1)]
                target = base + tuple((node.module or "").split(".")) if node.module else base
                names = [target + (a.name,) for a in node.names] if not node.module else [target]
            elif node.module and node.module.split(".")[0] == "torvib":
                names = [tuple(node.module.split(".")[1:])]
            else:
                continue
            found += [(node.lineno, tuple(p for p in n if p)) for n in names]
        elif isinstance(node, ast.Import):
            found += [(node.lineno, tuple(a.name.split(".")[1:])) for a in node.names
                      if a.name.split(".")[0] == "torvib"]
    return found


def _violations() -> list[str]:
    bad = []
    # the stubs too: a package's __init__.pyi names what its __init__.py loads on first use
    for path in sorted([*PACKAGE.rglob("*.py"), *PACKAGE.rglob("*.pyi")]):
        own = _stage(path.relative_to(PACKAGE).with_suffix("").parts)
        if own is None:  # torvib/__init__.py and __main__.py sit on top of everything
            continue
        for line, target in _imports(path):
            stage = _stage(target)
            if stage is not None and RANK[stage] > RANK[own]:
                bad.append(f"{path.relative_to(PACKAGE)}:{line} ({own}) imports "
                           f"{'.'.join(target)} ({stage})")
    return bad


def test_every_module_belongs_to_a_stage():
    loose = [p.name for p in PACKAGE.glob("*.py")
             if p.stem not in RANK and p.name not in ("__init__.py", "__main__.py")]
    folders = [p.name for p in PACKAGE.iterdir() if p.is_dir() and p.name != "__pycache__"]
    assert loose == []
    assert set(folders) <= set(RANK)


def test_no_stage_imports_a_higher_one():
    assert _violations() == []


def test_the_check_finds_an_upward_import(tmp_path, monkeypatch):
    # The check must be able to fail: a model module that imports the FE stage is caught.
    fake = tmp_path / "torvib"
    (fake / "model").mkdir(parents=True)
    (fake / "fe").mkdir()
    (fake / "model" / "_bad.py").write_text("from ..fe._assembly import assemble\n")
    (fake / "fe" / "_ok.py").write_text("from ..model import Model\n")
    monkeypatch.setattr(__import__(__name__, fromlist=["PACKAGE"]), "PACKAGE", fake)
    assert _violations() == ["model/_bad.py:1 (model) imports fe._assembly (fe)"]


@pytest.mark.parametrize("name", sorted(RANK))
def test_no_public_function_shadows_a_subpackage(name):
    import importlib

    import torvib

    if (PACKAGE / name).is_dir():
        subpackage = importlib.import_module(f"torvib.{name}")
        assert getattr(torvib, name) is subpackage
