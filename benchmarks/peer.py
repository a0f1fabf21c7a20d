"""Benchmark: the whole-process race against openTorsion on one free-free chain.

Run:  python benchmarks/peer.py [--sizes 200 1000 3000] [--repeat N] [--peer-python PATH]

The chain: a uniform steel shaft (diameter 200 mm, 10 m long) of n - 1 finite elements
(consistent mass, the same element matrices in both programs) with a 400 kg m^2 disk on its
first node and a 50 kg m^2 disk on its last; free-free, n DOF. torvib runs as a user runs it,
``torvib modal chain.yaml`` (a model file in plain SI numbers; the default solution: every
mode of a model up to 500 DOF, the lowest 20 above: torvib.cli.modal.LIST_ALL_UP_TO), and
openTorsion as a script that builds the same ``Assembly`` and calls ``modal_analysis()`` (its
usual undamped modal entry, every mode). Because the two defaults differ in work above 500
DOF, torvib also runs with ``--modes N`` (every mode, dense LAPACK: the same work as
openTorsion), printed as the second ratio. Both are whole processes with one BLAS thread
(OMP/OPENBLAS/MKL_NUM_THREADS=1) and byte-code caching on; times are the best of N
interleaved rounds (openTorsion and torvib's every-mode run at 3,000 DOF once: it takes
minutes), peak memory is each process's maximum resident set. The lowest flexible
eigenfrequency of each is printed as a check that both solve the same model.

Beside the race, the import floor: a process that imports only the third-party modules
(NumPy, SciPy's parts, PyYAML) that torvib's run imported, found by running it. What torvib
spends beyond it is its own; openTorsion's time over the floor is the ceiling, the speed-up
a torvib costing nothing beyond its dependencies' import would reach.

openTorsion lives in its own environment: ``python3 -m venv /tmp/ot && /tmp/ot/bin/pip
install opentorsion`` (``--peer-python`` names its interpreter). Where it cannot be run, the
script says so and prints torvib's times alone.

Goals (issue 14): torvib at least 25x faster at 1,000 DOF and 250x at 3,000 DOF (each
program's default job).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _timing import user_environment  # noqa: E402

GOALS = {1000: 25.0, 3000: 250.0}
SHEAR_MODULUS, DENSITY, DIAMETER, LENGTH = 80.8e9, 7850.0, 0.2, 10.0
ONE_THREAD = {name: "1" for name in ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS",
                                     "MKL_NUM_THREADS", "BLIS_NUM_THREADS",
                                     "VECLIB_MAXIMUM_THREADS")}

PEER_SCRIPT = f"""\
import sys
import numpy as np
import opentorsion as ot
n = int(sys.argv[1])
length_mm = 1e3 * {LENGTH!r} / (n - 1)
shafts = [ot.Shaft(i, i + 1, L=length_mm, odl=1e3 * {DIAMETER!r}, G={SHEAR_MODULUS!r},
                   rho={DENSITY!r}) for i in range(n - 1)]
disks = [ot.Disk(0, I=400.0), ot.Disk(n - 1, I=50.0)]
assembly = ot.Assembly(shafts, disk_elements=disks)
with np.errstate(all="ignore"):
    wn, wd, zeta = assembly.modal_analysis()
f = np.sort(np.asarray(wn)) / (2 * np.pi)
print(float(f[2]))  # each frequency comes twice (state space); the first pair is rigid
"""


def chain_yaml(n: int) -> str:
    return (f"name: free-free chain {n} DOF\n"
            f"materials:\n  steel: {{shear_modulus: {SHEAR_MODULUS!r}, density: {DENSITY!r}}}\n"
            f"shafts:\n  s:\n    material: steel\n    sections:\n"
            f"      - {{length: {LENGTH!r}, outer_diameter: {DIAMETER!r}, elements: {n - 1}}}\n"
            f"disks:\n  motor: {{at: s.0, inertia: 400.0}}\n"
            f"  load: {{at: s.{n - 1}, inertia: 50.0}}\n")


def run_measured(command: list[str], env: dict) -> tuple[float, float, str]:
    """(wall time [s], peak RSS [MB], stdout) of one whole process (Linux: os.wait4)."""
    with tempfile.TemporaryFile(mode="w+") as out, tempfile.TemporaryFile(mode="w+") as err:
        start = time.perf_counter()
        process = subprocess.Popen(command, stdout=out, stderr=err, env=env)
        _, status, usage = os.wait4(process.pid, 0)
        elapsed = time.perf_counter() - start
        process.returncode = code = os.waitstatus_to_exitcode(status)  # reaped: tell Popen
        out.seek(0)
        err.seek(0)
        if code:
            raise RuntimeError(f"{' '.join(command)} failed:\n{err.read()}")
        return elapsed, usage.ru_maxrss / 1024, out.read()


def torvib_command() -> list[str]:
    script = Path(sys.executable).parent / "torvib"
    return [str(script)] if script.exists() else [sys.executable, "-m", "torvib"]


def torvib_f1(path: Path) -> float:
    import torvib

    modes = torvib.modal(torvib.assemble(torvib.load(path)))
    return float(modes.frequencies_hz[~modes.rigid][0])


# The third-party modules whose import bounds torvib's time from below: a process that
# imports those of them that torvib's run imported, and nothing else, is its floor.
FLOOR_CANDIDATES = ("numpy", "scipy.linalg", "scipy.sparse", "scipy.sparse.linalg", "yaml")
IMPORTED_BY_RUN = """\
import contextlib, io, sys
from torvib.cli.main import main
with contextlib.redirect_stdout(io.StringIO()), contextlib.redirect_stderr(io.StringIO()):
    try:
        main(["modal", sys.argv[1]])
    except SystemExit:
        pass
print(" ".join(m for m in sys.argv[2:] if m in sys.modules))
"""


def floor_command(path: Path, env: dict) -> tuple[list[str], str]:
    """The import floor of ``torvib modal path``: a process importing what the run imported
    of :data:`FLOOR_CANDIDATES` (found by running it), and those modules' names."""
    done = subprocess.run([sys.executable, "-c", IMPORTED_BY_RUN, str(path),
                           *FLOOR_CANDIDATES], capture_output=True, text=True, env=env,
                          check=True)
    names = done.stdout.split()
    return [sys.executable, "-c", f"import {', '.join(names)}"], ", ".join(names)


def peer_available(python: str, env: dict) -> str | None:
    """None if ``python`` imports opentorsion, else why not."""
    try:
        done = subprocess.run([python, "-c", "import opentorsion"], capture_output=True,
                              text=True, env=env, timeout=120)
    except (OSError, subprocess.TimeoutExpired) as exc:
        return str(exc)
    return None if done.returncode == 0 else done.stderr.strip().splitlines()[-1]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--sizes", type=int, nargs="+", default=[200, 1000, 3000])
    parser.add_argument("--repeat", type=int, default=5, help="rounds (best counts)")
    parser.add_argument("--peer-python", default="/tmp/ot/bin/python",
                        help="interpreter with openTorsion installed")
    parser.add_argument("--peer-once-from", type=int, default=2000,
                        help="from this size on, run openTorsion once (it takes minutes)")
    args = parser.parse_args()
    env = user_environment(**ONE_THREAD)
    why = peer_available(args.peer_python, env)
    if why:
        print(f"openTorsion is unavailable ({args.peer_python}: {why}); torvib's times only")
    torvib = torvib_command()
    rows = []
    with tempfile.TemporaryDirectory() as folder:
        for n in args.sizes:
            path = Path(folder) / f"chain-{n}.yaml"
            path.write_text(chain_yaml(n), encoding="utf-8")
            ours = [*torvib, "modal", str(path)]
            every = [*ours, "--modes", str(n)]
            peer = [args.peer_python, "-c", PEER_SCRIPT, str(n)]
            floor, floor_names = floor_command(path, env)
            run_measured(ours, env)  # warm-up
            t_ours = t_every = t_peer = t_floor = float("inf")
            mb_ours = mb_every = mb_peer = 0.0
            f_peer = None
            for round_ in range(args.repeat):
                once = round_ == 0 or n < args.peer_once_from
                t, mb, _ = run_measured(ours, env)
                t_ours, mb_ours = min(t_ours, t), max(mb_ours, mb)
                t_floor = min(t_floor, run_measured(floor, env)[0])
                if once:
                    t, mb, _ = run_measured(every, env)
                    t_every, mb_every = min(t_every, t), max(mb_every, mb)
                if why is None and once:
                    t, mb, text = run_measured(peer, env)
                    t_peer, mb_peer = min(t_peer, t), max(mb_peer, mb)
                    f_peer = float(text.strip().splitlines()[-1])
            rows.append((n, t_ours, mb_ours, t_every, mb_every, torvib_f1(path), t_peer,
                         mb_peer, f_peer, t_floor, floor_names))
            print(f"  done: {n} DOF", file=sys.stderr, flush=True)
    print("whole processes, one BLAS thread, best of "
          f"{args.repeat} interleaved rounds (openTorsion and torvib --modes N once from "
          f"{args.peer_once_from} DOF)")
    print("torvib: its default job (every mode up to 500 DOF, the 20 lowest above); "
          "every mode: torvib --modes N, the same work as openTorsion")
    print(f"{'DOF':>6} {'torvib':>9} {'RSS':>7} {'every mode':>11} {'RSS':>7} "
          f"{'openTorsion':>12} {'RSS':>8} {'speed-up':>9} {'goal':>8} {'every mode':>11} "
          f"{'f1 torvib [Hz]':>15} {'f1 openTorsion':>15}")
    for n, t_ours, mb_ours, t_every, mb_every, f_ours, t_peer, mb_peer, f_peer, *_ in rows:
        head = (f"{n:>6} {t_ours:>8.3f}s {mb_ours:>5.0f}MB {t_every:>10.3f}s "
                f"{mb_every:>5.0f}MB")
        if f_peer is None:
            print(f"{head} {'-':>12} {'-':>8} {'-':>9} {'-':>8} {'-':>11} {f_ours:>15.6g} "
                  f"{'-':>15}")
            continue
        ratio = t_peer / t_ours
        goal = GOALS.get(n)
        verdict = "" if goal is None else f"{goal:>3.0f}x " + ("met" if ratio >= goal else "NOT")
        print(f"{head} {t_peer:>11.2f}s {mb_peer:>6.0f}MB {ratio:>8.1f}x {verdict:>8} "
              f"{t_peer / t_every:>10.1f}x {f_ours:>15.6g} {f_peer:>15.6g}")
    print()
    print("import floor: a process importing only the third-party modules torvib's run "
          "imported; ceiling: the speed-up a torvib that cost nothing beyond them would reach")
    print(f"{'DOF':>6} {'floor':>8} {'torvib beyond it':>17} {'ceiling':>8}  imports")
    for n, t_ours, *_, t_peer, _mb, f_peer, t_floor, names in rows:
        ceiling = f"{t_peer / t_floor:>7.1f}x" if f_peer is not None else f"{'-':>8}"
        print(f"{n:>6} {t_floor:>7.3f}s {1e3 * (t_ours - t_floor):>14.0f} ms {ceiling}  {names}")
    print()
    print("goals: at least 25x at 1,000 DOF and 250x at 3,000 DOF")
    print(json.dumps([{"dof": r[0], "torvib_s": r[1], "torvib_mb": r[2],
                       "torvib_every_mode_s": r[3], "torvib_every_mode_mb": r[4],
                       "peer_s": r[6] if r[8] is not None else None,
                       "peer_mb": r[7] if r[8] is not None else None, "floor_s": r[9]}
                      for r in rows]))


if __name__ == "__main__":
    main()
