"""Every reproducer found by the audit of issue 13 and by the fuzzing (tests/corpus/) ends
cleanly in every command: exit 0 with finite numbers, or exit 2 with one line."""

from __future__ import annotations

from pathlib import Path

import pytest

from .fuzzing import BUGS, run_mutant

CORPUS = sorted((Path(__file__).parent / "corpus").glob("*.*"))

# The outcome each reproducer must now have in `check` (ok: accepted, with any warning).
EXPECTED_CHECK = {"rigid-coupling": "ok", "near-massless-disk": "ok",
                  "stiff-coupling-1e20": "ok"}


@pytest.mark.parametrize("path", CORPUS, ids=[p.name for p in CORPUS])
def test_reproducer_ends_cleanly(path, tmp_path):
    text = path.read_text(encoding="utf-8")
    outcomes = run_mutant(tmp_path, path.stem, text, path.suffix)
    for command, outcome in outcomes.items():
        assert outcome.kind not in BUGS, (command, outcome)
    assert outcomes["check"].kind == EXPECTED_CHECK.get(path.stem, "error"), outcomes["check"]


def test_the_corpus_is_not_empty():
    assert len(CORPUS) >= 25
