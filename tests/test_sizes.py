"""Room sizes: no module of src/torvib over 400 lines and no function over 80.

A module past ~400 lines usually holds two ideas, a function past 80 several steps (the
style guide's rule). ``ALLOWED`` names the few exceptions, each with its reason; it may
shrink, never grow (a test holds it at five entries at most).
"""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "torvib"
MODULE_LINES = 400
FUNCTION_LINES = 80

ALLOWED: dict[str, str] = {}
"""``path`` (below torvib/) or ``path:function`` -> why it stays longer."""


def _modules() -> list[Path]:
    return sorted(PACKAGE.rglob("*.py"))


def long_modules(package: Path = PACKAGE) -> list[str]:
    """Modules over MODULE_LINES lines, as ``path (n lines)``."""
    out = []
    for path in sorted(package.rglob("*.py")):
        rel = path.relative_to(package).as_posix()
        n = len(path.read_text().splitlines())
        if n > MODULE_LINES and rel not in ALLOWED:
            out.append(f"{rel} ({n} lines)")
    return out


def long_functions(package: Path = PACKAGE) -> list[str]:
    """Functions and methods over FUNCTION_LINES lines (decorators to last line)."""
    out = []
    for path in sorted(package.rglob("*.py")):
        rel = path.relative_to(package).as_posix()
        for node in ast.walk(ast.parse(path.read_text(), str(path))):
            if isinstance(node, ast.FunctionDef | ast.AsyncFunctionDef):
                first = min([node.lineno, *(d.lineno for d in node.decorator_list)])
                n = (node.end_lineno or node.lineno) - first + 1
                if n > FUNCTION_LINES and f"{rel}:{node.name}" not in ALLOWED:
                    out.append(f"{rel}:{node.name} ({n} lines)")
    return out


def test_no_module_is_too_long():
    assert long_modules() == []


def test_no_function_is_too_long():
    assert long_functions() == []


def test_the_allow_list_stays_short_and_explained():
    assert len(ALLOWED) <= 5
    assert all(len(reason) > 20 for reason in ALLOWED.values())
    names = {p.relative_to(PACKAGE).as_posix() for p in _modules()}
    # every entry names a module that exists (a stale entry would hide a new long room)
    assert all(key.partition(":")[0] in names for key in ALLOWED)


def test_the_checks_can_fail(tmp_path):
    # A module of 401 lines with a function of 81 is caught by both checks.
    body = "\n".join(f"    x{i} = {i}" for i in range(80))
    (tmp_path / "long.py").write_text("def f():\n" + body + "\n" + "\n" * 320)
    assert long_modules(tmp_path) == ["long.py (401 lines)"]
    assert long_functions(tmp_path) == ["long.py:f (81 lines)"]
