"""Property-based tests: model files generated from the schema, and mutated as a robustness
audit does (keys deleted and renamed, wrong types, NaN, +-inf, 0, negatives, 1e+-300, huge
integers, garbage units, Unicode, dangling references), run through check, modal, resonance
and sensitivity. Every outcome is exit 0 with finite numbers, or exit 2 with one line.

A bounded number of examples runs here, the same on every run and machine: drawn from a
fixed seed (derandomize), each mutant within a bound on its work (its size, at most
fuzzing.MAX_FUZZ_ELEMENTS shaft elements) and judged by its outcome alone, never by the time
it took (a time limit failed on a loaded machine). benchmarks/fuzz.py runs thousands, with a
time limit. Every reproducer found goes into tests/corpus/ (test_corpus.py).
"""

from __future__ import annotations

import json
import random

from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from .fuzzing import (
    BUGS,
    DYNAMICS_COMMANDS,
    DYNAMICS_EXAMPLES,
    DYNAMICS_SECTIONS,
    EXAMPLES,
    NAMES,
    NUMBERS,
    OTHER,
    SCALED_SECTIONS,
    UNIT_TEXTS,
    WHOLE,
    dump,
    load_example,
    mutate,
    run_mutant,
    scale,
    within_work_bound,
)

# derandomize: the examples come from a seed fixed by the test itself (no database, no clock)
FAST = settings(max_examples=12, deadline=None, derandomize=True,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.function_scoped_fixture])

lengths = st.sampled_from(["150 mm", "0.4 m", "250 mm", 0.3, "1.2 m"])
diameters = st.sampled_from(["60 mm", "110 mm", 0.18, "240 mm"])
inertias = st.sampled_from(["0.5 kg*m^2", "12 kg*m^2", 40.0, "420 kg*m^2"])
stiffness = st.sampled_from(["0.8 MN*m/rad", "25 MN*m/rad", 4.5e6, "900 MN*m/rad"])


@st.composite
def drivetrains(draw) -> dict:
    """A valid model from the schema: a motor on a spring, 1-3 shafts in a gear train."""
    n_shafts = draw(st.integers(1, 3))
    shafts, disks, meshes = {}, {"motor": {"inertia": draw(inertias)}}, {}
    for i in range(n_shafts):
        sections = [{"length": draw(lengths), "outer_diameter": draw(diameters),
                     "elements": draw(st.integers(1, 4))}
                    for _ in range(draw(st.integers(1, 3)))]
        shafts[f"s{i}"] = {"material": "steel", "sections": sections}
        disks[f"d{i}"] = {"at": f"s{i}.0", "inertia": draw(inertias)}
        if i:
            last = sum(s["elements"] for s in shafts[f"s{i - 1}"]["sections"])
            meshes[f"m{i}"] = {
                "pinion": {"at": f"s{i - 1}.{last}", "teeth": draw(st.integers(15, 40))},
                "wheel": {"at": f"s{i}.0", "teeth": draw(st.integers(41, 120))},
                "normal_module": draw(st.sampled_from(["4 mm", "8 mm", 0.012])),
                "face_width": draw(st.sampled_from(["60 mm", "150 mm"])),
                "stiffness_per_width": "18 N/(mm*um)",
                "helix_angle": draw(st.sampled_from(["0 deg", "10 deg"]))}
    model = {"name": "generated", "materials": {"steel": {"shear_modulus": "80 GPa",
                                                          "density": "7850 kg/m^3"}},
             "shafts": shafts, "disks": disks,
             "springs": {"coupling": {"between": ["motor", "s0.0"], "stiffness": draw(stiffness)}},
             "gear_meshes": meshes,
             "operation": {"driver": "motor", "speed": draw(st.sampled_from(
                 ["990 rpm", "1490 rpm", {"min": "600 rpm", "max": "1200 rpm"}]))},
             "resonance": {"mesh_harmonics": draw(st.integers(1, 3))}}
    if draw(st.booleans()):
        model["springs"]["base"] = {"between": [f"s{n_shafts - 1}.0", "ground"],
                                    "stiffness": draw(stiffness)}
    return model


def _paths(data, prefix=()):
    if isinstance(data, dict):
        for key, value in data.items():
            yield (*prefix, key)
            yield from _paths(value, (*prefix, key))
    elif isinstance(data, list):
        for i, value in enumerate(data):
            yield (*prefix, i)
            yield from _paths(value, (*prefix, i))


VALUES = st.sampled_from(NUMBERS + UNIT_TEXTS + WHOLE + NAMES + OTHER + [10**400, "1" * 500])


@st.composite
def mutated(draw) -> dict:
    data = json.loads(json.dumps(draw(drivetrains())))
    for _ in range(draw(st.integers(0, 2))):
        paths = list(_paths(data))
        path = draw(st.sampled_from(paths))
        node = data
        for key in path[:-1]:
            node = node[key]
        action = draw(st.sampled_from(["delete", "rename", "replace", "replace"]))
        if action == "delete" and isinstance(node, dict):
            del node[path[-1]]
        elif action == "rename" and isinstance(node, dict):
            node[draw(st.sampled_from(["x", "²", "Stiffness", "at "]))] = node.pop(path[-1])
        else:
            node[path[-1]] = draw(VALUES)
    return data


def assert_clean(outcomes: dict, text: str) -> None:
    for command, outcome in outcomes.items():
        assert outcome.kind not in BUGS, (command, outcome, text[:2000])


@FAST
@given(data=drivetrains(), suffix=st.sampled_from([".yaml", ".json", ".toml"]))
def test_generated_models_run_cleanly(tmp_path_factory, data, suffix):
    folder = tmp_path_factory.mktemp("gen")
    text, suffix = dump(data, suffix)
    assume(within_work_bound(text, suffix))
    outcomes = run_mutant(folder, "model", text, suffix)
    assert_clean(outcomes, text)
    assert outcomes["check"].kind == "ok", outcomes["check"]  # a valid model is valid


@FAST
@given(data=mutated(), suffix=st.sampled_from([".yaml", ".json", ".toml"]))
def test_mutated_models_end_cleanly(tmp_path_factory, data, suffix):
    folder = tmp_path_factory.mktemp("mut")
    text, suffix = dump(data, suffix)
    assume(within_work_bound(text, suffix))
    assert_clean(run_mutant(folder, "model", text, suffix), text)


@FAST
@given(seed=st.integers(0, 10**9), example=st.sampled_from(EXAMPLES))
def test_mutated_examples_end_cleanly(tmp_path_factory, seed, example):
    folder = tmp_path_factory.mktemp("ex")
    data, _ = mutate(load_example(example), random.Random(seed))
    text, suffix = dump(data, example.suffix)
    assume(within_work_bound(text, suffix))
    assert_clean(run_mutant(folder, "model", text, suffix), text)


# Broken values (mutate) in the loads, damping and transient sections, or numbers scaled by
# 1e-3..1e4 (scale) there and in the train: mostly valid models, so that the analyses
# themselves run on far-off designs (a 452-DOF response took 25 s before its state-space
# solve was redone). benchmarks/fuzz.py --dynamics [--scaled] runs hundreds.
MUTATORS = {"broken": (mutate, DYNAMICS_SECTIONS), "scaled": (scale, SCALED_SECTIONS)}


@settings(FAST, max_examples=12)
@given(seed=st.integers(0, 10**9), example=st.sampled_from(DYNAMICS_EXAMPLES),
       how=st.sampled_from(sorted(MUTATORS)))
def test_mutated_dynamics_end_cleanly(tmp_path_factory, seed, example, how):
    mutator, under = MUTATORS[how]
    folder = tmp_path_factory.mktemp("dyn")
    data, _ = mutator(load_example(example), random.Random(seed), under=under)
    text, suffix = dump(data, example.suffix)
    assume(within_work_bound(text, suffix))
    assert_clean(run_mutant(folder, "model", text, suffix, commands=DYNAMICS_COMMANDS), text)
