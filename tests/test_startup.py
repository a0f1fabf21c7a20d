"""Start-up: what ``import torvib`` and ``torvib modal`` import, and the fast paths they take.

The speed itself is measured by benchmarks/startup.py (no timed tests); these tests check
the invariants the speed rests on: heavy modules stay out of the small-model path, and each
fast path gives exactly what the general one gives.
"""

from __future__ import annotations

import json
import subprocess
import sys

import numpy as np
import pytest

from tests.conftest import EXAMPLES, MILL
from torvib.errors import ModelError
from torvib.model._reading import _files as files

NEVER = ("scipy.sparse.linalg", "scipy.optimize", "matplotlib")
"""Never imported by ``import torvib`` or ``torvib modal`` on a small model (issue 14)."""

DENSE_PATH_SPARES = ("scipy.sparse", "scipy.sparse.csgraph")
"""Not needed by the dense path either (achieved, so kept)."""

CHAIN = """\
name: plain-number chain
materials:
  steel: {shear_modulus: 80800000000.0, density: 7850.0}
shafts:
  s:
    material: steel
    sections:
      - {length: 2.0, outer_diameter: 0.2, elements: 6}
disks:
  motor: {inertia: 400.0}
springs:
  coupling: {between: [motor, s.0], stiffness: 2500000.0}
"""


def _modules_after(code: str) -> set[str]:
    """sys.modules of a fresh interpreter after running ``code``."""
    script = f"{code}\nimport sys, json\nprint(json.dumps(sorted(sys.modules)))"
    done = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                          check=True)
    return set(json.loads(done.stdout.strip().splitlines()[-1]))


def _cli(*args: str) -> str:
    return ("from torvib.cli import main\n"
            f"status = main({list(args)!r})\n"
            "assert status == 0, status")


def test_import_torvib_is_light():
    loaded = _modules_after("import torvib")
    assert sorted(loaded & set(NEVER + DENSE_PATH_SPARES + ("pint", "yaml"))) == []
    # every name loads on first use: no stage, not even numpy or scipy
    assert sorted(m for m in loaded if m.startswith(("torvib.", "numpy", "scipy"))) == []


def test_modal_loads_only_the_stages_it_runs():
    loaded = _modules_after(_cli("modal", str(MILL)))
    stages = {m.split(".")[1] for m in loaded if m.startswith("torvib.")}
    assert stages == {"cli", "errors", "model", "fe", "analysis"}
    assert "torvib.analysis._resonance" not in loaded  # nor the analyses it does not run


def test_modal_on_the_example_takes_the_dense_path_only():
    loaded = _modules_after(_cli("modal", str(MILL)))  # (the CLI's status 0 is asserted)
    # a small model is solved through NumPy's LAPACK: no SciPy at all
    assert sorted(m for m in loaded if m.startswith("scipy")) == []
    # the example's unit strings are all common spellings (model/_units.COMMON_UNITS)
    assert sorted(loaded & set(NEVER + DENSE_PATH_SPARES + ("pint",))) == []


def test_modal_on_a_plain_number_model_never_imports_pint(tmp_path):
    model = tmp_path / "chain.yaml"
    model.write_text(CHAIN)
    loaded = _modules_after(_cli("modal", str(model)))
    assert sorted(loaded & set(NEVER + DENSE_PATH_SPARES + ("pint",))) == []


def test_check_and_version_stay_light():
    loaded = _modules_after(_cli("check", str(MILL)))
    assert sorted(loaded & set(NEVER + ("scipy.sparse",))) == []
    assert "scipy" not in loaded  # its few checked modes come from the small-model solver
    version = subprocess.run([sys.executable, "-m", "torvib", "--version"],
                             capture_output=True, text=True, check=True)
    loaded = _modules_after("from torvib.cli import main\ntry:\n    main(['--version'])\n"
                            "except SystemExit:\n    pass")
    assert "torvib.cli.sensitivity" in loaded and "scipy" not in loaded  # every parser built
    import torvib

    assert version.stdout.strip() == f"torvib {torvib.__version__}"


@pytest.mark.parametrize("path", sorted(EXAMPLES.glob("*.*")), ids=lambda p: p.name)
def test_the_small_model_solver_agrees_with_scipy(path):
    """Cholesky + syevd through NumPy against scipy.linalg.eigh (sygvd), an independent
    driver: the eigenvalues to round-off of lambda_max, the vectors M-orthonormal."""
    import scipy.linalg

    import torvib
    from torvib.analysis._modal import _eigh_small

    system = torvib.assemble(torvib.load(path))
    k, m = system.dense()
    if system.constrained:
        k, m = system.reduce(k), system.reduce(m)
    ours, vectors = _eigh_small(k, m)
    theirs = scipy.linalg.eigh(k, m, eigvals_only=True)
    assert np.max(np.abs(ours - theirs)) <= 1e-13 * np.max(np.abs(theirs))
    gram = vectors.T @ m @ vectors
    assert np.max(np.abs(gram - np.eye(len(ours)))) < 1e-13
    assert np.max(np.abs(k @ vectors - m @ vectors * ours)) <= 1e-12 * np.max(np.abs(ours))


def test_bodies_union_find_matches_csgraph():
    """The small-graph union-find numbers bodies exactly as scipy's connected_components."""
    from scipy.sparse import coo_matrix
    from scipy.sparse.csgraph import connected_components

    from torvib.fe._graph import _union_find

    rng = np.random.default_rng(14)
    for _ in range(200):
        n, e = int(rng.integers(1, 40)), int(rng.integers(0, 60))
        rows, cols = rng.integers(0, n, e), rng.integers(0, n, e)
        count, labels = connected_components(
            coo_matrix((np.ones(e), (rows, cols)), shape=(n, n)), directed=False)
        ours = _union_find(n, rows, cols)
        assert ours[0] == count
        np.testing.assert_array_equal(ours[1], labels)


# --- YAML: the C loader gives the same data, lines and error lines as the Python one ------

def _both(text: str):
    out = []
    for c_parser in (True, False):
        try:
            out.append(("data", files._read_yaml(text, c_parser=c_parser)))
        except ModelError as exc:
            out.append(("error", exc.line))
    return out


def _lines(data):
    """Every remembered line, recursively, as comparable plain data."""
    if isinstance(data, files.Mapping):
        return {k: (data.lines[k], _lines(v)) for k, v in data.items()}
    if isinstance(data, files.Sequence):
        return [(line, _lines(v)) for line, v in zip(data.lines, data, strict=True)]
    return data


def test_c_loader_is_used_where_available():
    import yaml

    if getattr(yaml, "CSafeLoader", None) is None:
        pytest.skip("PyYAML built without libyaml")
    assert issubclass(files._loader(), yaml.CSafeLoader)


@pytest.mark.parametrize("example", sorted(EXAMPLES.glob("*.yaml")), ids=lambda p: p.name)
def test_c_and_python_loaders_agree_on_examples(example):
    (kind_c, c), (kind_py, py) = _both(example.read_text())
    assert kind_c == kind_py == "data"
    assert _lines(c) == _lines(py)


@pytest.mark.parametrize("text", [
    "name: x\nshafts: {a: [1, 2}\n",
    "name: x\n  bad indent: 1\n",
    "a: 1\nb: 2\na: 3\n",
    "base: &b {x: 1}\nother:\n  <<: *b\n  y: 2\n",
    "list:\n  - 1\n  -\n    - 2\n    - 3\n",
    "a: [1, 2\nb: 3\n",
    "a: 'unterminated\n",
    "\tname: tab\n",
])
def test_c_and_python_loaders_agree_on_odd_input(text):
    (kind_c, c), (kind_py, py) = _both(text)
    assert kind_c == kind_py
    assert (_lines(c) if kind_c == "data" else c) == (_lines(py) if kind_py == "data" else py)
