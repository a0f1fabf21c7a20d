"""Every public function of torvib has a numpydoc docstring whose Examples run.

Public: every function named in ``torvib.__all__``. Its docstring must have the numpydoc
sections ``Parameters`` (where it takes any), ``Returns`` and ``Examples``; the Examples are
run as doctests from the repository's root (so ``examples/...`` paths resolve), with
``ELLIPSIS`` and ``NORMALIZE_WHITESPACE``: an example shows a rounded number, not a digit
that depends on one machine's rounding.
"""

from __future__ import annotations

import doctest
import inspect
import re

import pytest

import torvib

from .conftest import ROOT

SECTION = re.compile(r"^\s*(?P<name>[A-Z][a-z]+)\n\s*-{3,}\s*$", re.M)


def public_functions() -> list[str]:
    return sorted(name for name in torvib.__all__ if name != "__version__"
                  and inspect.isfunction(inspect.unwrap(getattr(torvib, name))))


def sections(doc: str) -> set[str]:
    """The numpydoc section headings of a docstring."""
    return {m.group("name") for m in SECTION.finditer(inspect.cleandoc(doc))}


def _takes_arguments(function) -> bool:
    return bool(inspect.signature(function).parameters)


@pytest.mark.parametrize("name", public_functions())
def test_public_function_has_numpydoc_sections(name):
    function = getattr(torvib, name)
    doc = inspect.getdoc(function) or ""
    found = sections(doc)
    wanted = {"Returns", "Examples"} | ({"Parameters"} if _takes_arguments(function) else set())
    assert wanted <= found, f"{name}: missing {sorted(wanted - found)}"


@pytest.mark.parametrize("name", public_functions())
def test_public_function_examples_run(name, monkeypatch, tmp_path):
    function = inspect.unwrap(getattr(torvib, name))
    doc = inspect.getdoc(getattr(torvib, name)) or ""
    tests = doctest.DocTestParser().get_doctest(doc, {"torvib": torvib}, name,
                                                inspect.getsourcefile(function), 0)
    assert tests.examples, f"{name}: its Examples section has no >>> line"
    monkeypatch.chdir(ROOT)
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    out: list[str] = []
    runner.run(tests, out=out.append)
    assert runner.failures == 0, "".join(out)
    # an example writes no file into the repository
    assert not any(p.name.startswith("tmp") for p in ROOT.iterdir())


def test_the_section_check_can_fail():
    doc = """Do a thing.

    Parameters
    ----------
    x : float
        A length [m].

    Returns
    -------
    float
    """
    assert sections(doc) == {"Parameters", "Returns"}
