"""Hostile files (alias bombs, deep nesting, 50 MB, /dev/zero, a FIFO, binary, UTF-16...)
end in one error line and exit 2, never a traceback, a hang or a memory blow-up.

Their times are measured by benchmarks/hostile.py (each well under 5 s)."""

from __future__ import annotations

import pytest

import torvib
from torvib import ModelError
from torvib.cli import main

from .hostile_files import make_hostile

FRAGMENTS = {
    "bomb-name.yaml": "expands to more than",
    "bomb-values.yaml": "expands to more than",
    "bomb-level6.yaml": "expands to more than",
    "recursive-alias.yaml": "recursive",
    "nested-10000.yaml": "nests",
    "nested-10000.json": "nests",
    "nested-10000.toml": "nests",
    "nested-200.yaml": "nests deeper than 32 levels",
    "block-nested.yaml": "nests",
    "big-50MB.yaml": "larger than 256 kB",
    "binary.yaml": "binary",
    "utf16.yaml": "UTF-16",
    "latin1.yaml": "not UTF-8",
    "complex-key.yaml": "a key must be a name, not a list",
    "huge-integer.yaml": "beyond the range",
    "100000-digits.yaml": "cannot read the file",
    "100000-digits.json": "cannot read the file",
    "digits-in-unit.yaml": "at most 64 characters",
    "power-unit.yaml": "a power of a number",
    "long-key.yaml": "malformed YAML",
    "long-key.json": "a key of 200000 characters",
    "long-text.toml": "a text of 200000 characters",
    "zero.yaml": "a device",
    "fifo.yaml": "a FIFO",
    "folder.yaml": "is a directory",
}


@pytest.fixture(scope="module")
def hostile(tmp_path_factory):
    return make_hostile(tmp_path_factory.mktemp("hostile"))


@pytest.mark.parametrize("name", sorted(FRAGMENTS))
def test_hostile_file_is_one_line_and_exit_2(hostile, name, capsys):
    if name not in hostile:
        pytest.skip("not available on this system")
    path = hostile[name]
    with pytest.raises(ModelError) as info:
        torvib.load(path)
    assert FRAGMENTS[name] in info.value.message
    assert info.value.source == str(path)
    assert main(["check", str(path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and err.startswith("torvib: error: "), err[:500]
    assert len(err) < 600  # nothing echoed verbatim


def test_alias_of_a_small_part_still_works(tmp_path):
    # aliases as the examples use them (a shaft twice) expand to a few values: fine
    from .conftest import MILL

    assert "&output" in MILL.read_text()
    torvib.load(MILL)
