"""The public API: complete, sorted ``__all__`` lists, re-exported names, the version.

Completeness is checked by the types: every torvib class named in the signature or the
fields of a public name is public itself (a user can import what a result holds).
"""

import ast
import dataclasses
import importlib
import importlib.metadata
import subprocess
import sys
import typing
from pathlib import Path

import pytest

import torvib

STAGES = ["model", "fe", "analysis", "sensitivities", "tuning"]


def isort_key(name: str) -> tuple[int, str]:
    """The order of ruff's RUF022: CONSTANTS, then Classes, then everything else."""
    return (0 if name.isupper() else 1 if name[:1].isupper() else 2, name)


LAZY = ["torvib", *(f"torvib.{s}" for s in [*STAGES, "forced", "transients"])]
"""Packages whose names load on first use, from the imports of their stub ``__init__.pyi``."""


def _stub(module: str) -> tuple[set[str], list[str], set[str]]:
    """(names the stub imports, its ``__all__`` as written, the submodules it imports)."""
    path = Path(importlib.import_module(module).__file__).with_suffix(".pyi")
    imported, modules, written = set(), set(), []
    for node in ast.parse(path.read_text()).body:
        if isinstance(node, ast.ImportFrom) and node.module:
            imported |= {a.asname or a.name for a in node.names}
        elif isinstance(node, ast.ImportFrom):
            modules |= {a.name for a in node.names}
        elif isinstance(node, ast.Assign) and node.targets[0].id == "__all__":
            written = ast.literal_eval(node.value)
    return imported, written, modules


@pytest.mark.parametrize("module", [*LAZY, "torvib.plot", "torvib.errors"])
def test_all_is_sorted_and_exists(module):
    mod = importlib.import_module(module)
    names = list(getattr(mod, "__all__", []))
    if module == "torvib.errors":
        assert not names  # errors.py has no __all__: its three classes are public
        return
    if module in LAZY:  # the order is the stub's (type checkers read it), the names agree
        imported, written, modules = _stub(module)
        assert set(names) == imported | modules | ({"__version__"} & set(written))
        assert set(written) == imported | ({"__version__"} & set(written))
        names = written
    assert names == sorted(set(names), key=isort_key)
    for name in names:
        assert hasattr(mod, name), f"{module}.{name}"


def test_import_torvib_loads_no_stage():
    # every public name is looked up on first use: a fresh interpreter shows none loaded
    code = ("import sys, torvib\n"
            "print(sorted(m for m in sys.modules if m.startswith('torvib.')))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.strip() == "[]"
    code = "import torvib\nprint(torvib.analysis.modal is torvib.modal, torvib.fe.__name__)"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    assert out.stdout.split() == ["True", "torvib.fe"]


@pytest.mark.parametrize("stage", STAGES)
def test_stage_names_are_reexported_from_the_top(stage):
    mod = importlib.import_module(f"torvib.{stage}")
    for name in mod.__all__:
        assert name in torvib.__all__, name
        assert getattr(torvib, name) is getattr(mod, name)


def test_error_classes_are_public():
    from torvib import errors

    for name in ("ArgumentError", "ModelError", "ModelWarning"):
        assert getattr(torvib, name) is getattr(errors, name)


def _torvib_classes(tp, out: set) -> None:
    if isinstance(tp, type) and tp.__module__.startswith("torvib"):
        out.add(tp)
    for arg in typing.get_args(tp):
        _torvib_classes(arg, out)


class _Opaque:
    """Stands for a type a module imports only for type checkers (kept lazy)."""

    def __getitem__(self, _item):
        return self

    def __getattr__(self, name):
        if name.startswith("__"):
            raise AttributeError(name)
        return self

    def __or__(self, _other):
        return self

    __ror__ = __or__

    def __call__(self, *_args):
        return self


class _Lenient(dict):
    """Names for the annotations: torvib's public names; anything else (such as scipy's
    csr_matrix, imported lazily) stands opaque."""

    def __missing__(self, key):
        if key.startswith("__"):  # pytest looks for __tracebackhide__ in frame locals
            raise KeyError(key)
        return _Opaque()


def test_every_type_a_public_name_refers_to_is_public():
    todo = [getattr(torvib, n) for n in torvib.__all__]  # loads each name (lazy)
    names = _Lenient({n: getattr(torvib, n) for n in torvib.__all__})
    missing, seen = [], set()
    while todo:
        obj = todo.pop()
        if id(obj) in seen or not (callable(obj) or dataclasses.is_dataclass(obj)):
            continue
        seen.add(id(obj))
        found: set = set()
        for hint in typing.get_type_hints(obj, localns=names).values():
            _torvib_classes(hint, found)
        for cls in found:
            if getattr(torvib, cls.__name__, None) is not cls:
                missing.append(f"{cls.__module__}.{cls.__name__} (in {obj.__name__})")
            todo.append(cls)
    assert sorted(set(missing)) == []


def test_version_comes_from_the_package_metadata():
    assert torvib.__version__ == importlib.metadata.version("torvib")


@pytest.mark.parametrize("name", ["crossings", "separation_margin", "frequency_bands",
                                  "pair_modes", "shape_sensitivity", "step_study", "check",
                                  "with_values"])
def test_documented_functions_are_top_level(name):
    # docs/resonance.md and docs/sensitivity.md use these as torvib.NAME
    assert callable(getattr(torvib, name))
