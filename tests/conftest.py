"""Shared test fixtures: paths to the bundled examples."""

import os
from pathlib import Path

import pytest

# One BLAS thread for the suite (and the commands it starts): its matrices are small, where
# a second thread only adds hand-over costs, and on a busy machine a spinning thread that
# waits for a core made single solves 60 times slower. Set before NumPy loads; a value the
# caller set is kept.
for _name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_name, "1")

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


@pytest.fixture(scope="session")
def example_report():
    """The HTML report of an example, built once per session: ``example_report(path)``."""
    from torvib.report import html_report

    built: dict = {}

    def get(path):
        if path not in built:
            # six mode shapes (one page) keep the build short; the report is otherwise whole
            built[path] = html_report(path, date="2026-01-01T00:00:00+00:00",
                                      max_mode_shapes=6)
        return built[path]

    return get
