"""Type hints on every public function (the public API and the command's helpers), and the
py.typed marker that tells type checkers to use them. mypy itself runs in .ci/run."""

import ast
from pathlib import Path

PACKAGE = Path(__file__).resolve().parents[1] / "src" / "torvib"


def _untyped_public_functions() -> list[str]:
    """Functions without an underscore (methods of public classes included; nested functions
    and members of private classes count as private) lacking a hint on an argument or the
    return. Modules named ``_x.py`` hold the public API, so module names do not count."""
    found = []

    def visit(node: ast.AST, path: Path, private: bool, in_class: bool) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.FunctionDef | ast.AsyncFunctionDef):
                args = child.args
                params = args.posonlyargs + args.args + args.kwonlyargs
                if in_class and params and params[0].arg in ("self", "cls"):
                    params = params[1:]
                params += [a for a in (args.vararg, args.kwarg) if a is not None]
                typed = child.returns is not None and all(p.annotation is not None
                                                          for p in params)
                public = not private and (not child.name.startswith("_")
                                          or child.name == "__init__")
                if public and not typed:
                    found.append(f"{path.relative_to(PACKAGE)}:{child.lineno} {child.name}")
                visit(child, path, True, False)
            elif isinstance(child, ast.ClassDef):
                visit(child, path, private or child.name.startswith("_"), True)

    for path in sorted(PACKAGE.rglob("*.py")):
        visit(ast.parse(path.read_text(encoding="utf-8")), path, False, False)
    return found


def test_every_public_function_has_type_hints():
    assert _untyped_public_functions() == []


def test_the_package_is_marked_as_typed():
    assert (PACKAGE / "py.typed").is_file()
