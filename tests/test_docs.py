"""The documentation runs: every torvib name in README.md and docs/*.md resolves, every Python
code block runs, and printed results match what the docs show.

Blocks are found generically (any file added to docs/ is covered):

- every fenced block marked ``python`` runs, the blocks of one file in order and in one
  namespace, in a scratch folder where ``examples/`` points at the repository's examples
  (files the examples write land there, not in the repository);
- a block preceded by the line ``<!-- no-test -->`` is skipped (for code that truly cannot
  run here, such as one that needs a browser); the marker is visible in the source;
- a top-level ``print(...)`` with a comment on its line states the expected output: the
  comment must match what is printed, where ``...`` after digits stands for further digits
  (the number must agree to the digits shown, within one unit of the last) and a lone
  ``...`` for anything (more items of a list);
- every dotted name ``torvib.x.y`` in any code (fenced blocks, of any language, and inline
  ``code``) must resolve, as an attribute or a module, the way it is written.
"""

from __future__ import annotations

import ast
import contextlib
import importlib
import io
import re
from pathlib import Path

import pytest

from .conftest import ROOT

DOCS = [ROOT / "README.md", *sorted((ROOT / "docs").glob("*.md"))]
SKIP_MARKER = "<!-- no-test -->"

FENCE = re.compile(r"^(?P<indent> *)```(?P<info>[^\n`]*)\n(?P<body>.*?)^(?P=indent)```\s*$",
                   re.S | re.M)
INLINE = re.compile(r"`([^`\n]+)`")
DOTTED = re.compile(r"(?<![\w./-])torvib(?:\.[A-Za-z_]\w*)+")
NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"


def blocks(path: Path) -> list[tuple[int, str, str, bool]]:
    """(line, language, code, skipped) of every fenced block of a Markdown file."""
    text = path.read_text(encoding="utf-8")
    out = []
    for match in FENCE.finditer(text):
        line = text.count("\n", 0, match.start()) + 1
        before = text[:match.start()].rstrip().rpartition("\n")[2].strip()
        indent = len(match.group("indent"))
        body = "\n".join(row[indent:] for row in match.group("body").splitlines())
        out.append((line, match.group("info").strip().lower(), body, before == SKIP_MARKER))
    return out


def python_blocks(path: Path) -> list[tuple[int, str]]:
    return [(line, code) for line, lang, code, skipped in blocks(path)
            if lang in ("python", "py") and not skipped]


def dotted_names(path: Path) -> set[str]:
    """Every ``torvib.x.y`` written in the code of a Markdown file."""
    text = path.read_text(encoding="utf-8")
    code = [body for _, _, body, _ in blocks(path)]
    prose = FENCE.sub("", text)
    code += INLINE.findall(prose)
    names = set()
    for piece in code:
        names.update(DOTTED.findall(piece))
    return names


def resolve(name: str) -> object:
    """The object a dotted name denotes, attribute by attribute (a submodule is imported
    where the attribute is missing). Raises AttributeError where the name does not exist."""
    parts = name.split(".")
    obj: object = importlib.import_module(parts[0])
    for i, part in enumerate(parts[1:], start=1):
        if hasattr(obj, part):
            obj = getattr(obj, part)
            continue
        if isinstance(obj, type(importlib)):  # a package: the part may be a submodule
            try:
                obj = importlib.import_module(".".join(parts[: i + 1]))
                continue
            except ModuleNotFoundError:
                pass
        raise AttributeError(f"{name}: {'.'.join(parts[:i])} has no '{part}'")
    return obj


def _expected_pattern(expected: str) -> tuple[re.Pattern, list[tuple[float, float]]]:
    """A regex for a printed line, and (value, tolerance) of each number written with '...'."""
    pattern, checks, pos = "", [], 0
    for match in re.finditer(rf"(?P<num>{NUMBER})\.\.\.|(?P<any>\.\.\.)", expected):
        pattern += re.escape(expected[pos:match.start()])
        if match.group("num"):
            digits = match.group("num")
            decimals = len(digits.partition(".")[2]) if "." in digits else 0
            checks.append((float(digits), 10.0 ** -decimals))
            pattern += f"({NUMBER})"
        else:
            pattern += ".*?"
        pos = match.end()
    pattern += re.escape(expected[pos:])
    return re.compile(pattern + r"\Z", re.S), checks


def output_matches(printed: str, expected: str) -> bool:
    pattern, checks = _expected_pattern(expected.strip())
    match = pattern.match(printed.strip())
    if not match:
        return False
    return all(abs(float(actual) - value) <= tol
               for actual, (value, tol) in zip(match.groups(), checks, strict=True))


def _expectations(code: str) -> dict[int, str]:
    """Line number (1-based, of the statement's last line) -> expected output, for every
    top-level print() with a comment on that line."""
    tree = ast.parse(code)
    lines = code.splitlines()
    out = {}
    for node in tree.body:
        if (isinstance(node, ast.Expr) and isinstance(node.value, ast.Call)
                and isinstance(node.value.func, ast.Name) and node.value.func.id == "print"):
            last = lines[node.end_lineno - 1]
            comment = last[node.end_col_offset:].strip()
            if comment.startswith("#"):
                out[node.end_lineno] = comment[1:].strip()
    return out


def run_block(code: str, namespace: dict, where: str) -> None:
    """Run a block statement by statement, checking the output of each expected print."""
    tree = ast.parse(code, where)
    expected = _expectations(code)
    for node in tree.body:
        module = ast.Module(body=[node], type_ignores=[])
        buffer = io.StringIO()
        with contextlib.redirect_stdout(buffer):
            exec(compile(module, where, "exec"), namespace)  # noqa: S102 - the docs' own code
        want = expected.get(node.end_lineno)
        if want is not None:
            assert output_matches(buffer.getvalue(), want), (
                f"{where}, line {node.end_lineno}: printed {buffer.getvalue().strip()!r}, "
                f"the docs show {want!r}")


@pytest.fixture()
def scratch(tmp_path, monkeypatch):
    """A working folder where ``examples/...`` resolves and written files stay out of the
    repository."""
    import matplotlib

    matplotlib.use("Agg")
    (tmp_path / "examples").symlink_to(ROOT / "examples", target_is_directory=True)
    monkeypatch.chdir(tmp_path)
    yield tmp_path
    import matplotlib.pyplot as plt

    plt.close("all")


@pytest.mark.parametrize("path", DOCS, ids=lambda p: p.name)
def test_every_torvib_name_in_the_docs_resolves(path):
    missing = []
    for name in sorted(dotted_names(path)):
        try:
            resolve(name)
        except (AttributeError, ImportError) as exc:
            missing.append(str(exc))
    assert missing == []


@pytest.mark.parametrize("path", [p for p in DOCS if python_blocks(p)], ids=lambda p: p.name)
def test_python_blocks_run_and_print_what_the_docs_show(path, scratch):
    namespace: dict = {"__name__": "__docs__"}
    for line, code in python_blocks(path):
        run_block(code, namespace, f"{path.name}:{line}")


def test_the_readme_has_checked_outputs():
    # The README's pipeline shows its results; they are compared, not just run.
    checked = [expected for _, code in python_blocks(ROOT / "README.md")
               for expected in _expectations(code).values()]
    assert "[2, 3, 5, 6, 12, 13]" in checked
    assert len(checked) >= 4


def test_expected_output_matching():
    assert output_matches("[('stage_1', 0.44912), ('input', 0.2801), ('x', 0.1)]",
                          "[('stage_1', 0.449...), ('input', 0.28...), ...]")
    assert output_matches("True 0.26359999", "True 0.2636...")  # within one unit of 1e-4
    assert not output_matches("True 0.2638", "True 0.2636...")
    assert not output_matches("[2, 3, 5, 6, 12]", "[2, 3, 5, 6, 12, 13]")
    assert output_matches("{'stage_1': 445.5, 'stage_2': 1}", "{'stage_1': 445.5, ...}")


def test_the_name_check_can_fail():
    with pytest.raises(AttributeError):
        resolve("torvib.resonance.crossings")  # torvib.resonance is a function
    with pytest.raises(AttributeError):
        resolve("torvib.nelson.shape_sensitivity")
    assert resolve("torvib.sensitivities.shape_sensitivity") is resolve(
        "torvib.shape_sensitivity")


def test_blocks_are_found_generically(tmp_path):
    doc = tmp_path / "new.md"
    doc.write_text("text\n\n```python\nx = 1\n```\n\n<!-- no-test -->\n```python\n"
                   "import browser\n```\n\n  ```py\n  y = 2\n  ```\n\n```sh\ntorvib.x.y\n```\n")
    assert python_blocks(doc) == [(3, "x = 1"), (12, "y = 2")]
    assert dotted_names(doc) == {"torvib.x.y"}


@pytest.mark.parametrize("path", DOCS, ids=lambda p: p.name)
def test_the_docs_speak_of_torvib_not_of_its_issue_tracker(path):
    text = path.read_text(encoding="utf-8")
    found = re.findall(r"(?i)\b(?:the|this|that|an?|our)\s+issue(?:'s)?\b|\bissue\s*#?\d+", text)
    assert found == []
