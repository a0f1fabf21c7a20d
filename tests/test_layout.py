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


def _module_of(path: Path, package: Path) -> tuple[str, ...]:
    parts = path.relative_to(package).with_suffix("").parts
    return parts[:-1] if parts[-1] == "__init__" else parts


def _import_graph(package: Path) -> dict[tuple[str, ...], set[tuple[str, ...]]]:
    """Module -> the torvib modules it imports (anywhere in the file, TYPE_CHECKING too).

    ``from .x import name`` points at module ``x``; ``from . import _y`` at ``_y`` where that
    is a module, else at the package. A package's stub (``__init__.pyi``) counts as the
    package.
    """
    files = [*package.rglob("*.py"), *package.rglob("*.pyi")]
    modules = {_module_of(p, package) for p in files}
    graph: dict[tuple[str, ...], set[tuple[str, ...]]] = {}
    for path in files:
        own = _module_of(path, package)
        pkg = own if path.stem == "__init__" else own[:-1]
        edges = graph.setdefault(own, set())
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            targets: list[tuple[str, ...]] = []
            if isinstance(node, ast.ImportFrom):
                if node.level:
                    base = pkg[: len(pkg) - (node.level - 1)]
                    target = base + tuple(p for p in (node.module or "").split(".") if p)
                elif node.module and node.module.split(".")[0] == "torvib":
                    target = tuple(node.module.split(".")[1:])
                else:
                    continue
                targets = [target + (a.name,) if target + (a.name,) in modules else target
                           for a in node.names]
            elif isinstance(node, ast.Import):
                targets = [tuple(a.name.split(".")[1:]) for a in node.names
                           if a.name.split(".")[0] == "torvib"]
            edges.update(t for t in targets if t != own and t in modules)
    return graph


def _circles(package: Path) -> list[list[str]]:
    """The import circles: strongly connected groups of two or more modules (Tarjan)."""
    graph = _import_graph(package)
    index: dict = {}
    low: dict = {}
    stack: list = []
    on_stack: set = set()
    found: list[list[str]] = []

    def visit(v) -> None:
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph.get(v, ())):
            if w not in index:
                visit(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            group = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                group.append(".".join(w) or "torvib")
                if w == v:
                    break
            if len(group) > 1:
                found.append(sorted(group))

    for v in sorted(graph):
        if v not in index:
            visit(v)
    return sorted(found)


def test_no_import_circle_anywhere():
    # Inside a stage too: a circle means two modules that are one idea, or a missing lower
    # module that both should import.
    assert _circles(PACKAGE) == []


def test_the_circle_check_can_fail(tmp_path):
    fake = tmp_path / "torvib"
    (fake / "model").mkdir(parents=True)
    (fake / "model" / "__init__.py").write_text("")
    (fake / "model" / "_a.py").write_text("from ._b import x\n")
    (fake / "model" / "_b.py").write_text("def f():\n    from . import _a\n")
    (fake / "model" / "_c.py").write_text("from ._a import y\n")
    assert _circles(fake) == [["model._a", "model._b"]]
