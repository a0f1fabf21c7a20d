"""Benchmark: assembly + modal analysis against a bare SciPy eigen-solve, and the CLI.

Run:  python benchmarks/modal.py [--quick]

Prints, for the bundled example and for long shaft chains (1,000 / 10,000 / 100,000 DOF,
lowest 20 modes), the time of torvib's assemble + modal on an already loaded model beside
the bare solver call (``scipy.linalg.eigh`` or ``scipy.sparse.linalg.eigsh``) on the same
matrices, their ratio, and the peak memory of each chain run; then the wall time of the whole
``torvib modal examples/mill-side-drive.yaml`` process beside ``python -c "import
scipy.linalg"``. Goals (issue 2): ratio <= 2; CLI within 3x the bare interpreter start;
100,000 DOF in seconds within a few hundred MB.
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _timing import best_of, user_environment  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
EXAMPLE = ROOT / "examples" / "mill-side-drive.yaml"




def chain_model(n_dof: int):
    import torvib

    # A free-free stepped steel shaft with a motor on a coupling: one rigid-body mode.
    n = n_dof - 2
    return torvib.Model(
        name=f"chain {n_dof}",
        materials={"steel": torvib.Material(shear_modulus=80.8e9, density=7850.0)},
        shafts={"s": torvib.Shaft(material="steel", sections=(
            torvib.Section(length=20.0, outer_diameter=0.3, elements=n // 2),
            torvib.Section(length=20.0, outer_diameter=0.25, inner_diameter=0.1,
                           elements=n - n // 2)))},
        disks={"motor": torvib.Disk(inertia=400.0)},
        springs={"coupling": torvib.Spring(between=("motor", "s.0"), stiffness=2.5e6)},
    )


def run_case(n_dof: int, n_modes: int | None, repeat: int) -> dict:
    """One case, in this process: torvib vs bare solve; peak RSS of the process."""
    import resource

    import numpy as np
    import scipy.linalg
    from scipy.sparse.linalg import eigsh

    import torvib

    model = torvib.load(EXAMPLE) if n_dof == 0 else chain_model(n_dof)
    modes = torvib.modal(torvib.assemble(model), n_modes=n_modes)
    system = modes.system

    def ours():
        torvib.modal(torvib.assemble(model), n_modes=n_modes)

    if modes.solver == "dense":
        k, m = system.stiffness.toarray(), system.mass.toarray()
        count = len(modes.eigenvalues)
        if count == system.n_dof:
            def bare():
                scipy.linalg.eigh(k, m)
        else:
            def bare():
                scipy.linalg.eigh(k, m, subset_by_index=(0, count - 1))
    else:
        k, m = system.stiffness.tocsc(), system.mass.tocsc()
        sigma = -1e-12 * float(np.max(system.stiffness.diagonal() / system.mass.diagonal()))

        def bare():
            eigsh(k, k=len(modes.eigenvalues), M=m, sigma=sigma, which="LM")

    t_ours = t_bare = float("inf")
    for _ in range(repeat):  # interleaved, so that both see the same load of a shared machine
        t_ours, t_bare = min(t_ours, best_of(ours, 1)), min(t_bare, best_of(bare, 1))
    return {"name": model.name, "dof": system.n_dof, "modes": len(modes.eigenvalues),
            "solver": modes.solver, "torvib_s": t_ours, "bare_s": t_bare,
            "peak_mb": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
            "f1_hz": float(modes.frequencies_hz[~modes.rigid][0])}


def in_subprocess(n_dof: int, n_modes: int | None, repeat: int) -> dict:
    code = (f"import json, sys; sys.path.insert(0, {str(Path(__file__).parent)!r}); "
            f"import modal as b; print(json.dumps(b.run_case({n_dof}, {n_modes}, {repeat})))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True,
                         check=True)
    return json.loads(out.stdout)


def process_times(commands: list[list[str]], repeat: int) -> list[float]:
    """Best wall time of each command, the commands run in turn, round after round."""
    best = [float("inf")] * len(commands)
    for _ in range(repeat):
        for i, command in enumerate(commands):
            best[i] = min(best[i], best_of(lambda c=command: subprocess.run(
                c, capture_output=True, check=True, env=user_environment()), 1))
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer repeats, no 100k case")
    args = parser.parse_args()
    repeat = 3 if args.quick else 10
    cases = [(0, None, repeat * 10), (1_000, 20, repeat), (10_000, 20, repeat)]
    if not args.quick:
        cases.append((100_000, 20, 3))
    print(f"{'model':<48} {'DOF':>7} {'modes':>5} {'solver':>6} {'torvib':>10} "
          f"{'bare':>10} {'ratio':>6} {'peak RSS':>9}")
    for n_dof, n_modes, reps in cases:
        r = in_subprocess(n_dof, n_modes, reps)
        print(f"{r['name']:<48} {r['dof']:>7} {r['modes']:>5} {r['solver']:>6} "
              f"{1e3 * r['torvib_s']:>8.3f}ms {1e3 * r['bare_s']:>8.3f}ms "
              f"{r['torvib_s'] / r['bare_s']:>6.2f} {r['peak_mb']:>7.0f}MB")
    cli = [sys.executable, "-m", "torvib", "modal", str(EXAMPLE)]
    bare = [sys.executable, "-c", "import scipy.linalg"]
    t_cli, t_bare = process_times([cli, bare], repeat)
    print(f"\ntorvib modal examples/mill-side-drive.yaml: {t_cli:.3f} s;  python -c "
          f"'import scipy.linalg': {t_bare:.3f} s;  ratio {t_cli / t_bare:.2f}")


if __name__ == "__main__":
    main()
