"""Shared test fixtures: paths to the bundled examples."""

from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = ROOT / "examples"
MILL = EXAMPLES / "mill-side-drive.yaml"


@pytest.fixture(scope="session")
def mill_model():
    import torvib

    return torvib.load(MILL)


@pytest.fixture(scope="session")
def mill_modes(mill_model):
    import torvib

    return torvib.modal(torvib.assemble(mill_model))
