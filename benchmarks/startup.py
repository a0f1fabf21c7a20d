"""Benchmark: whole-process start-up of the ``torvib`` command against a bare SciPy import.

Run:  python benchmarks/startup.py [--repeat N]

Times, as whole processes, ``torvib --version``, ``torvib check`` and ``torvib modal`` on the
bundled example (examples/mill-side-drive.yaml), each beside ``python -c "import
scipy.linalg"`` (the least any dense eigen-solve in Python pays) and ``python -c pass`` (the
bare interpreter). The commands run interleaved, round after round, and the best of N rounds
counts: the machine is shared, so only ratios within one run mean much; the CPU time (user +
system) of each process is printed beside the wall time, as it suffers less from other
processes. Children run with byte-code caching on, as a user's shell has it (see
_timing.user_environment). Also lists which of the heavy modules each torvib command imports.

Goal (issue 14): ``torvib modal`` on the example at most 1.5x ``import scipy.linalg``.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _timing import user_environment  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
ENV = user_environment()
EXAMPLE = ROOT / "examples" / "mill-side-drive.yaml"
HEAVY = ("scipy.sparse", "scipy.sparse.linalg", "scipy.sparse.csgraph", "scipy.optimize",
         "matplotlib", "pint", "yaml")


def torvib_command() -> list[str]:
    """The console script next to this interpreter, as a user runs it (else ``-m torvib``)."""
    script = Path(sys.executable).parent / "torvib"
    return [str(script)] if script.exists() else [sys.executable, "-m", "torvib"]


def commands() -> dict[str, list[str]]:
    torvib = torvib_command()
    return {
        "python -c pass": [sys.executable, "-c", "pass"],
        "python -c 'import scipy.linalg'": [sys.executable, "-c", "import scipy.linalg"],
        "torvib --version": [*torvib, "--version"],
        "torvib check example": [*torvib, "check", str(EXAMPLE)],
        "torvib modal example": [*torvib, "modal", str(EXAMPLE)],
    }


def run_once(command: list[str]) -> tuple[float, float]:
    """(wall time, CPU time user + system) [s] of one whole process (Linux: os.wait4)."""
    start = time.perf_counter()
    process = subprocess.Popen(command, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL,
                               env=ENV)
    _, status, usage = os.wait4(process.pid, 0)
    wall = time.perf_counter() - start
    process.returncode = os.waitstatus_to_exitcode(status)  # reaped: tell Popen
    if process.returncode:
        raise RuntimeError(f"{' '.join(command)} failed")
    return wall, usage.ru_utime + usage.ru_stime


def imported(args: list[str]) -> list[str]:
    """The heavy modules that ``torvib ARGS`` leaves in sys.modules."""
    code = ("import sys, json\nfrom torvib.cli import main\n"
            "try:\n    main(sys.argv[1:])\nexcept SystemExit:\n    pass\n"
            f"print(json.dumps([n for n in {list(HEAVY)!r} if n in sys.modules]))")
    out = subprocess.run([sys.executable, "-c", code, *args], capture_output=True, text=True,
                         check=True, env=ENV)
    return json.loads(out.stdout.strip().splitlines()[-1])


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=15, help="rounds (best counts)")
    args = parser.parse_args()
    cmds = commands()
    for command in cmds.values():  # warm the file cache and write the byte-code
        run_once(command)
    best = dict.fromkeys(cmds, float("inf"))
    cpu = dict.fromkeys(cmds, float("inf"))
    for _ in range(args.repeat):
        for name, command in cmds.items():
            wall, used = run_once(command)
            best[name], cpu[name] = min(best[name], wall), min(cpu[name], used)
    reference = best["python -c 'import scipy.linalg'"]
    cpu_reference = cpu["python -c 'import scipy.linalg'"]
    print(f"best of {args.repeat} interleaved rounds (whole processes; wall clock, and the CPU "
          f"time user + system, which a shared machine disturbs less)")
    print(f"{'command':<34} {'wall':>9} {'ratio':>6} {'CPU':>9} {'ratio':>6}")
    for name, t in best.items():
        print(f"{name:<34} {1e3 * t:>7.0f}ms {t / reference:>6.2f} {1e3 * cpu[name]:>7.0f}ms "
              f"{cpu[name] / cpu_reference:>6.2f}")
    print()
    for name, extra in (("torvib --version", ["--version"]),
                        ("torvib check example", ["check", str(EXAMPLE)]),
                        ("torvib modal example", ["modal", str(EXAMPLE)])):
        mods = imported(extra)
        print(f"{name:<22} imports: {', '.join(mods) if mods else 'none of ' + ', '.join(HEAVY)}")
    ratio = best["torvib modal example"] / reference
    cpu_ratio = cpu["torvib modal example"] / cpu_reference
    print()
    print(f"goal: torvib modal on the example <= 1.5x import scipy.linalg: {ratio:.2f}x wall "
          f"({'met' if ratio <= 1.5 else 'NOT met'}), {cpu_ratio:.2f}x CPU")


if __name__ == "__main__":
    main()
