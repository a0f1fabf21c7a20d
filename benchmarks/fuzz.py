"""Fuzz the command line: N structured mutants of the examples through check, modal,
resonance and sensitivity, in-process, each run with a time limit, the process with a memory
limit; prints a table of outcomes and every bug found (with its mutant saved for the corpus).

    python benchmarks/fuzz.py --mutants 5000 --seed 1 --save /tmp/fuzz-bugs
    python benchmarks/fuzz.py --dynamics --mutants 500   # response and a short transient
    python benchmarks/fuzz.py --dynamics --scaled --mutants 300   # mostly valid, far-off designs

Outcomes: ok (exit 0/1, finite output), error (ModelError: one line, exit 2), usage, solver
(LinAlgError: one line, exit 2, but a limit should have caught it first), and the bugs:
traceback, non-finite, multi-line, timeout (past the time limit), memory (MemoryError under
the memory limit).
"""

from __future__ import annotations

import argparse
import collections
import os
import resource
import sys
import tempfile
import time
from pathlib import Path

os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")
os.environ.setdefault("OMP_NUM_THREADS", "1")
sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from tests.fuzzing import (  # noqa: E402
    BUGS,
    COMMANDS,
    DYNAMICS_COMMANDS,
    DYNAMICS_EXAMPLES,
    DYNAMICS_SECTIONS,
    SCALED_SECTIONS,
    mutants,
    run_mutant,
)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mutants", type=int, default=200)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--timeout", type=float, default=20.0, help="seconds per run")
    parser.add_argument("--memory-gb", type=float, default=2.0,
                        help="address-space limit of the process beyond its start [GB]")
    parser.add_argument("--save", type=Path, help="folder for the mutants that found bugs")
    parser.add_argument("--dynamics", action="store_true",
                        help="response and a short transient instead, on the examples with "
                             "loads or a transient section, mutated in those sections")
    parser.add_argument("--scaled", action="store_true",
                        help="with --dynamics: numbers scaled by 1e-3..1e4 instead of broken, "
                             "so that most mutants stay valid and the analyses run")
    args = parser.parse_args()
    commands = DYNAMICS_COMMANDS if args.dynamics else COMMANDS
    options: dict = {}
    if args.dynamics:
        options = {"examples": DYNAMICS_EXAMPLES, "under": DYNAMICS_SECTIONS}
        if args.scaled:
            options = {**options, "under": SCALED_SECTIONS, "scaled": True}

    import torvib.analysis._modal  # noqa: F401
    import torvib.cli.main  # noqa: F401 - imported before the memory limit is set
    import torvib.sensitivities._analytic  # noqa: F401
    if args.dynamics:
        import torvib.forced._response  # noqa: F401
        import torvib.transients._run  # noqa: F401

    base = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e6  # GB
    with open("/proc/self/statm") as f:
        vsize = int(f.read().split()[0]) * resource.getpagesize()
    limit = int(vsize + args.memory_gb * 1e9)
    resource.setrlimit(resource.RLIMIT_AS, (limit, limit))
    print(f"fuzz: {args.mutants} mutants, seed {args.seed}, {args.timeout:g} s per run, "
          f"address space limited to {limit / 1e9:.2f} GB ({args.memory_gb:g} GB above the "
          f"start), commands: {', '.join(commands)}", flush=True)
    counts = {c: collections.Counter() for c in commands}
    slowest = {c: 0.0 for c in commands}
    bugs = []
    start = time.time()
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        for i, (name, text, suffix, done) in enumerate(mutants(args.mutants, args.seed, **options)):
            outcomes = run_mutant(folder, name, text, suffix, timeout=args.timeout,
                                  commands=commands)
            for command, outcome in outcomes.items():
                counts[command][outcome.kind] += 1
                slowest[command] = max(slowest[command], outcome.seconds)
                if outcome.kind in BUGS or outcome.seconds > args.timeout:
                    bugs.append((name, command, outcome, done))
                    print(f"BUG {name} {command}: {outcome.kind} {outcome.seconds:.1f}s "
                          f"{outcome.detail} | {'; '.join(done)}", flush=True)
                    if args.save:
                        args.save.mkdir(parents=True, exist_ok=True)
                        (args.save / f"{name}{suffix}").write_text(text, encoding="utf-8")
            for path in folder.iterdir():
                path.unlink()
            if (i + 1) % 250 == 0:
                print(f"  {i + 1} mutants, {time.time() - start:.0f} s", flush=True)
    peak = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1e6
    kinds = ["ok", "error", "usage", "solver", *BUGS]
    print(f"\n{args.mutants} mutants x {len(commands)} commands = "
          f"{args.mutants * len(commands)} runs in {time.time() - start:.0f} s; peak memory "
          f"of the process {peak:.2f} GB (at start {base:.2f} GB)")
    print(f"{'command':<12}" + "".join(f"{k:>11}" for k in kinds) + f"{'slowest [s]':>13}")
    for command in commands:
        print(f"{command:<12}" + "".join(f"{counts[command][k]:>11}" for k in kinds)
              + f"{slowest[command]:>13.2f}")
    total = collections.Counter()
    for c in counts.values():
        total.update(c)
    print(f"{'all':<12}" + "".join(f"{total[k]:>11}" for k in kinds)
          + f"{max(slowest.values()):>13.2f}")
    print(f"bugs: {len(bugs)} (tracebacks {total['traceback']}, runs past "
          f"{args.timeout:g} s {sum(1 for b in bugs if b[2].seconds > args.timeout)}, "
          f"memory {total['memory']})")


if __name__ == "__main__":
    main()
