"""Structured mutations of the bundled examples, and an in-process runner that classifies
every outcome of a command (shared by tests/test_fuzz.py and benchmarks/fuzz.py).

A mutant is an example's data with one to three mutations: keys deleted or renamed, values
of wrong types, NaN, +-inf, 0, negatives, 1e+-300, huge integers, wrong and garbage units,
decimal commas, Unicode, huge lists, dangling references, a floating part, a locked loop,
near-massless disks and extreme stiffnesses. Outcomes: ``ok`` (exit 0 or 1 with finite
numbers in the output), ``error`` (a ModelError: one line, exit 2), ``usage`` (argparse),
and the bugs: ``traceback`` (any other exception), ``non-finite`` (nan or inf printed),
``multi-line`` (an error message of several lines), ``timeout``, ``memory``.

The tests' verdict never depends on the speed of the machine: they run without a time limit
(``timeout`` is for benchmarks/fuzz.py, which hunts slow runs and reports their times), with
fixed seeds, on mutants whose work is bounded by their size (:func:`within_work_bound`).
A 20 s limit in the tests failed on a loaded machine: the examples' own forced response takes
some 4 s, a mutant with a 10,000-element section 5-9 s even without other load.
"""

from __future__ import annotations

import contextlib
import copy
import importlib
import io
import json
import math
import random
import re
import signal
import time
import tomllib
from dataclasses import dataclass
from pathlib import Path

import yaml

ROOT = Path(__file__).resolve().parent.parent
EXAMPLES = sorted((ROOT / "examples").glob("*.*"))

NUMBERS = [0, -1, -1e-3, float("nan"), float("inf"), float("-inf"), 1e300, -1e300, 1e-300,
           10**400, 1e20, 1e7, 1e-18, 2.5, 1e15, 1e-15]
UNIT_TEXTS = ["1,5 m", "190,5 mm", "mm", "rpm", "1..2 mm", "10 %", "190 Mm",
              "10 ** 400 kg*m^2", "10 ** 400 mm", "1e999 mm", "1e-999 mm", "NaN mm", "inf mm",
              "-5 mm", "5 kg", "5 Hz", "5 rpm", "20 deg", "0.5 MNm/rad", "3 m/s", "1e999rpm",
              "１２ mm", "² mm", "1e-300 mm", "1e300 mm", "0 mm", "", " ", "abc", "1 / 0 mm",
              "2.5 MN*m/rad", "80 GPa", "7850 kg/m^3", "20 N/(mm*um)", "50 Hz", "990 rpm",
              "(10)**400 mm", "10^10^10 mm", "1e-18 kg*m^2", "1e20 N*m/rad"]
WHOLE = [0, -1, 2.5, 1e20, 1e7, 10_000, 3000, 1e300, float("nan"), float("inf"), 10**400,
         1_000_000, 1, 2, 17]
NAMES = ["", " ", "ground", "Ground", "nonexistent", "nonexistent.3", "a.b.c", "ü", "²",
         123, "x" * 2000, "input.999", "input.-1", "motor", "pinion_a", "intermediate.pinion"]
OTHER = [None, True, "abc", [], {}, [1, 2], {"a": 1}, [None], [[[]]]]
WHOLE_KEYS = {"elements", "teeth", "mesh_harmonics", "harmonics"}


def load_example(path: Path) -> dict:
    text = path.read_text(encoding="utf-8")
    if path.suffix == ".toml":
        return tomllib.loads(text)
    return json.loads(json.dumps(yaml.safe_load(text)))  # aliases become copies


def _paths(data, prefix=()):
    if isinstance(data, dict):
        for key, value in data.items():
            yield (*prefix, key), value
            yield from _paths(value, (*prefix, key))
    elif isinstance(data, list):
        for i, value in enumerate(data):
            yield (*prefix, i), value
            yield from _paths(value, (*prefix, i))


def _parent(data, path):
    node = data
    for key in path[:-1]:
        node = node[key]
    return node


def _replacement(rng: random.Random, key, value):
    if isinstance(key, str) and key in WHOLE_KEYS or key == "stations":
        pool = WHOLE + OTHER[:3]
    elif isinstance(value, bool):
        pool = [False, True, "yes", 1, None]
    elif isinstance(value, int | float):
        pool = NUMBERS + [value * f for f in (1e6, 1e-6, -1)] + OTHER[:3] + UNIT_TEXTS[:8]
    elif isinstance(value, str) and re.match(r"\s*[-+\d.]", value):
        number = float(re.match(r"\s*([-+\d.eE]+)", value).group(1) or 1)
        unit = value.split()[-1] if " " in value else ""
        pool = (UNIT_TEXTS + NUMBERS[:10]
                + [f"{number * f:g} {unit}" for f in (1e6, 1e-6, 1e12, 1e-12, -1)])
    elif isinstance(value, str):
        pool = NAMES + [value + ".99", value.upper(), value + "x"] + OTHER[:2]
    elif isinstance(value, list):
        pool = [[], value * 2, value[:1], [None], value + value[:1], OTHER[0], {},
                [1.0] * 20_000, list(range(200))]
    else:
        pool = OTHER + [{}]
    return copy.deepcopy(rng.choice(pool))


def _structural(rng: random.Random, data: dict) -> str:
    """Mutations of the train's structure: loose parts, locked loops, extreme elements."""
    choice = rng.randrange(7)
    def group(key):  # a group that an earlier mutation left a mapping
        value = data.get(key)
        return value if isinstance(value, dict) else {}

    springs, disks, meshes = group("springs"), group("disks"), group("gear_meshes")
    if choice == 0 and springs:
        name = rng.choice(sorted(springs))
        del springs[name]
        return f"delete spring {name}"
    if choice == 1 and meshes:  # a second mesh between two geared nodes: a locked loop
        name, mesh = rng.choice(sorted(meshes.items()))
        other = copy.deepcopy(mesh)
        if isinstance(other, dict) and isinstance(other.get("wheel"), dict):
            other["wheel"]["teeth"] = (other["wheel"].get("teeth") or 50) + 7
            meshes[name + "_loop"] = other
            return f"locked loop at {name}"
    if choice == 2 and disks:
        name = rng.choice(sorted(disks))
        if isinstance(disks[name], dict):
            disks[name]["inertia"] = rng.choice([1e-18, 1e-12, "1e-18 kg*m^2", 1e-30])
            return f"near-massless disk {name}"
    if choice == 3 and springs:
        name = rng.choice(sorted(springs))
        if isinstance(springs[name], dict):
            springs[name]["stiffness"] = rng.choice([1e15, 1e17, 1e20, "1e20 N*m/rad", 1e24])
            return f"stiff spring {name}"
    if choice == 4 and springs:
        name = rng.choice(sorted(springs))
        if isinstance(springs[name], dict):
            springs[name]["rigid"] = rng.choice([True, False, "yes", 1])
            if rng.random() < 0.5:
                springs[name].pop("stiffness", None)
            return f"rigid spring {name}"
    if choice == 5:
        data.setdefault("resonance", {})
        if isinstance(data["resonance"], dict):
            data["resonance"]["ranges"] = {rng.choice(["stiffness", "face_width", "length",
                                                       "inner_diameter", "nonexistent"]):
                                           rng.choice([["1 mm", "900 mm"], [1, 2], [0, 1e300],
                                                       ["1e20 N*m/rad", "1e21 N*m/rad"]])}
            return "resonance range"
    data[rng.choice(["name", "shafts", "disks", "operation", "resonance"])] = rng.choice(
        OTHER + NAMES[:4])
    return "top-level value"


RISES = ["1 ms", "20 ms", "0.1 ms", "1 us", 0.004, 1e-9, 0, "0 s", "-1 ms", "1e300 s", "5 s"]
"""Ramp times of a transient's events, drawn for the events moved into the fuzz's short run."""


def _ramped(data: dict, rng: random.Random) -> str | None:
    """The transient's events moved into the first 50 ms (the fuzz runs 0.05 s), each with a
    ramp: the event shapes (step, ramp, ramp beside a sample) that a short run would miss."""
    spec = data.get("transient")
    events = spec.get("events") if isinstance(spec, dict) else None
    if not isinstance(events, dict) or not events:
        return None
    for event in events.values():
        if isinstance(event, dict):
            event["start"] = rng.choice(["0 s", "1 ms", "13 ms", "25 ms", 0.0125, "49.9 ms"])
            event["rise"] = rng.choice(RISES)
    return "events ramped inside the run"


def mutate(data: dict, rng: random.Random, count: int | None = None, *,
           under: tuple[str, ...] | None = None) -> tuple[dict, list]:
    """A mutated deep copy of ``data`` and the list of mutations made; with ``under``, only
    values in those top-level sections change (where the model has any)."""
    data = copy.deepcopy(data)
    done = []
    if under is not None and "transient" in under and rng.random() < 0.3:
        ramped = _ramped(data, rng)
        if ramped:
            done.append(ramped)
    for _ in range(count or rng.choice([1, 1, 1, 2, 3])):
        paths = list(_paths(data))
        if under is not None:
            paths = [p for p in paths if p[0] in under and len(p) > 1] or paths
        kind = rng.random()
        if under is not None and paths and kind < 0.15:
            kind = 0.5  # a section's values, not the train's structure
        if not paths or kind < 0.15:
            done.append(_structural(rng, data))
            continue
        path, value = rng.choice(paths)
        parent = _parent(data, path)
        key = path[-1]
        where = ".".join(map(str, path))
        if kind < 0.25 and isinstance(parent, dict):
            del parent[key]
            done.append(f"delete {where}")
        elif kind < 0.33 and isinstance(parent, dict):
            new = rng.choice([str(key) + "x", str(key).upper(), "²", str(key)[:-1] or "k",
                              "colour"])
            parent[new] = parent.pop(key)
            done.append(f"rename {where} -> {new}")
        else:
            parent[key] = _replacement(rng, key, value)
            done.append(f"set {where} = {_short(parent[key])}")
    return data, done


SCALE_FACTORS = (1e-3, 0.01, 0.1, 0.5, 2.0, 10.0, 100.0, 1e3, 1e4)
_LEADING_NUMBER = re.compile(r"\s*([-+]?[\d.]+(?:[eE][-+]?\d+)?)\s*(.*)$")


def _scaled(value, factor: float):
    if isinstance(value, int | float) and not isinstance(value, bool):
        return value * factor
    match = _LEADING_NUMBER.match(str(value))
    if not match:
        return value
    return f"{float(match.group(1)) * factor:g} {match.group(2)}".strip()


def scale(data: dict, rng: random.Random, count: int | None = None, *,
          under: tuple[str, ...] | None = None) -> tuple[dict, list]:
    """A deep copy of ``data`` with one to three of its numbers (plain or with a unit)
    multiplied by a factor of :data:`SCALE_FACTORS`: mostly still a valid model, so that the
    analyses themselves run on far-off designs (``under`` as for :func:`mutate`)."""
    data = copy.deepcopy(data)
    done = []
    for _ in range(count or rng.choice([1, 2, 3])):
        paths = [(p, v) for p, v in _paths(data)
                 if (under is None or p[0] in under) and not isinstance(v, bool | dict | list)
                 and _LEADING_NUMBER.match(str(v))]
        if not paths:
            break
        path, value = rng.choice(paths)
        factor = rng.choice(SCALE_FACTORS)
        _parent(data, path)[path[-1]] = _scaled(value, factor)
        done.append(f"{'.'.join(map(str, path))} x {factor:g}")
    return data, done


def _short(value) -> str:
    text = repr(value)
    return text if len(text) < 60 else text[:57] + "..."


def dump(data: dict, suffix: str) -> tuple[str, str]:
    """(text, suffix) of a mutant; TOML falls back to YAML where tomli_w cannot write it."""
    if suffix == ".toml":
        try:
            import tomli_w

            return tomli_w.dumps(data), ".toml"
        except Exception:  # None or mixed values TOML has no syntax for
            suffix = ".yaml"
    if suffix == ".json":
        return json.dumps(data, allow_nan=True), ".json"
    return yaml.safe_dump(data, allow_unicode=True, sort_keys=False, width=10_000), ".yaml"


def mutants(n: int, seed: int = 0, *, examples: list[Path] | None = None,
            under: tuple[str, ...] | None = None, scaled: bool = False):
    """``n`` mutants as (name, text, suffix, mutations), cycling over the examples (all, or
    ``examples``) and the three file formats; ``under`` as for :func:`mutate`; ``scaled``:
    by :func:`scale` instead of :func:`mutate`."""
    rng = random.Random(seed)
    bases = [(p, load_example(p)) for p in (examples or EXAMPLES)]
    formats = [None, None, ".json"]  # mostly the example's own format
    for i in range(n):
        path, data = bases[i % len(bases)]
        mutated, done = (scale if scaled else mutate)(data, rng, under=under)
        fmt = formats[(i // len(bases)) % len(formats)] or path.suffix
        text, suffix = dump(mutated, fmt)
        yield f"{i:05d}-{path.stem}", text, suffix, done


@dataclass
class Outcome:
    kind: str
    detail: str
    seconds: float
    status: int | None = None


class Timeout(BaseException):
    """Raised by the alarm when a run takes too long (a BaseException: nothing catches it)."""


def _alarm(signum, frame):
    raise Timeout


_NON_FINITE = re.compile(r"(?<![A-Za-z_'])(nan|inf|-inf)(?![A-Za-z_'])", re.IGNORECASE)


def run_command(argv: list[str], *, timeout: float | None = None) -> Outcome:
    """Run ``torvib argv`` in-process through the unguarded core; classify what happens.

    ``timeout`` [s]: a run still going then ends as ``timeout`` (benchmarks/fuzz.py); None,
    as in the tests, sets no limit, so that the outcome is the same on any machine.
    """
    import numpy as np

    from torvib.errors import ArgumentError, ModelError
    cli = importlib.import_module("torvib.cli.main")

    stdout, stderr = io.StringIO(), io.StringIO()
    start = time.perf_counter()
    previous = signal.getsignal(signal.SIGALRM)
    if timeout is not None:
        signal.signal(signal.SIGALRM, _alarm)
        signal.setitimer(signal.ITIMER_REAL, timeout)
    try:
        with contextlib.redirect_stdout(stdout), contextlib.redirect_stderr(stderr):
            try:
                args = cli.build_parser().parse_args(argv)
            except SystemExit as exc:
                return Outcome("usage", "", time.perf_counter() - start, int(exc.code or 0))
            status = cli.run(args)
        text = stdout.getvalue()
        found = _NON_FINITE.search(text)
        if found:
            line = next(x for x in text.splitlines() if _NON_FINITE.search(x))
            return Outcome("non-finite", line.strip()[:200], time.perf_counter() - start,
                           status)
        return Outcome("ok", "", time.perf_counter() - start, status)
    except Timeout:
        return Outcome("timeout", "", time.perf_counter() - start)
    except MemoryError:
        return Outcome("memory", "", time.perf_counter() - start)
    except (ModelError, ArgumentError) as exc:
        message = str(exc)
        kind = "multi-line" if "\n" in message or len(message) > 2000 else "error"
        return Outcome(kind, message[:300], time.perf_counter() - start, 2)
    except np.linalg.LinAlgError as exc:
        return Outcome("solver", f"LinAlgError: {exc}"[:300], time.perf_counter() - start, 2)
    except Exception as exc:  # noqa: BLE001 - every other exception is a bug
        import traceback

        frames = traceback.extract_tb(exc.__traceback__)
        where = f"{Path(frames[-1].filename).name}:{frames[-1].lineno}" if frames else "?"
        return Outcome("traceback", f"{type(exc).__name__} at {where}: {exc}"[:300],
                       time.perf_counter() - start)
    finally:
        if timeout is not None:
            signal.setitimer(signal.ITIMER_REAL, 0)
            signal.signal(signal.SIGALRM, previous)


COMMANDS = {
    "check": ["check", "{m}"],
    "modal": ["modal", "{m}", "--json", "{j}", "--force"],
    "resonance": ["resonance", "{m}", "--json", "{j}", "--force"],
    "sensitivity": ["sensitivity", "{m}"],
}

BUGS = ("traceback", "non-finite", "multi-line", "timeout", "memory")

# The dynamic analyses, on the examples that have their sections, with mutations there: a
# short run of the transient (its set-up and checks are the point, not a long integration).
DYNAMICS_COMMANDS = {
    "response": ["response", "{m}", "--json", "{j}", "--force"],
    "transient": ["transient", "{m}", "--duration", "0.05 s", "--json", "{j}", "--force"],
}
DYNAMICS_SECTIONS = ("transient", "loads", "damping", "dampers", "materials", "springs",
                     "operation")
SCALED_SECTIONS = (*DYNAMICS_SECTIONS, "shafts", "disks", "gear_meshes")
DYNAMICS_EXAMPLES = [p for p in EXAMPLES
                     if {"transient", "loads"} & set(load_example(p))]


def run_mutant(folder: Path, name: str, text: str, suffix: str, *,
               timeout: float | None = None, commands=COMMANDS) -> dict[str, Outcome]:
    """Write a mutant into ``folder`` and run it through every command (``timeout`` as for
    :func:`run_command`)."""
    model = folder / f"{name}{suffix}"
    model.write_text(text, encoding="utf-8")
    out = {}
    for command, argv in commands.items():
        args = [a.format(m=model, j=folder / f"{name}.out.json") for a in argv]
        out[command] = run_command(args, timeout=timeout)
    return out


def finite(value) -> bool:
    return not isinstance(value, float) or math.isfinite(value)



MAX_FUZZ_ELEMENTS = 1_000
"""The tests' bound on the work of a mutant: at most this many shaft finite elements (the
examples have some 50). Every analysis costs with the size of the train, and the library
accepts 10,000 elements per section and 100,000 degrees of freedom: such trains are
benchmarks/fuzz.py's to run. A mutant that the library refuses does no work. The bound also
keeps every mutant below the dense eigensolver's limit (1,500 degrees of freedom): the sparse
one starts from a random vector (SciPy's ``eigsh`` without ``v0``), so its round-off differs
from run to run."""


def finite_elements(text: str, suffix: str) -> int:
    """The shaft finite elements of the model a mutant file holds, read as the command line
    reads it (0 where it is not a valid model: it ends in its error before any analysis)."""
    import warnings

    import torvib

    try:
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            model = torvib.loads(text, format=suffix.lstrip("."))
    except Exception:  # noqa: BLE001 - a mutant that does not load does no work
        return 0
    return sum(shaft.n_elements for shaft in model.shafts.values())


def within_work_bound(text: str, suffix: str) -> bool:
    """Whether a mutant's work lies within the tests' bound (:data:`MAX_FUZZ_ELEMENTS`)."""
    return finite_elements(text, suffix) <= MAX_FUZZ_ELEMENTS
