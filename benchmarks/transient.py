"""Benchmark: transient runs (issue 10).

Run:  python benchmarks/transient.py [--quick]

Prints, for the start-up of examples/synchronous-compressor.yaml, its short-circuit and
load-step cases, the mill start-up (examples/mill-side-drive.yaml) and a step response of a
10,000-DOF chain: the wall-clock and CPU time of ``torvib.transient`` on a loaded model, the
modes integrated, the simulated time and the peak torque. Aim: the example start-up in a few
seconds. The machine's load shows in the wall time; CPU time is the process's own.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
COMPRESSOR = ROOT / "examples" / "synchronous-compressor.yaml"
MILL = ROOT / "examples" / "mill-side-drive.yaml"


def chain_model(n_dof: int, duration: float):
    """A free-free steel shaft with a motor on a coupling, a torque step at the motor."""
    import torvib

    n = n_dof - 2
    return torvib.model_from_dict({
        "name": f"chain {n_dof}",
        "materials": {"steel": {"shear_modulus": 80.8e9, "density": 7850.0}},
        "shafts": {"s": {"material": "steel", "sections": [
            {"length": 20.0, "outer_diameter": 0.3, "elements": n // 2},
            {"length": 20.0, "outer_diameter": 0.25, "elements": n - n // 2}]}},
        "disks": {"motor": {"inertia": 500.0}, "hub": {"at": "s.0", "inertia": 20.0},
                  "load": {"at": f"s.{n}", "inertia": 800.0}},
        "springs": {"coupling": {"between": ["motor", "s.0"], "stiffness": 5e6}},
        "damping": {"modal": 0.02},
        "operation": {"driver": "motor", "speed": 1000.0},
        "transient": {"duration": duration, "output_step": 1e-3,
                      "events": {"step": {"at": "motor", "start": 0.0, "torque": 50e3}}},
    })


def timed(label: str, function) -> None:
    wall, cpu = time.perf_counter(), time.process_time()
    run = function()
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    top = max(run.elements, key=lambda e: e.peak_torque)
    print(f"{label:<34} {wall:8.2f} {cpu:8.2f} {run.modes_integrated:4d}/{run.modes_total:<6d} "
          f"{run.final_time_s:7.3f} {top.peak_torque / 1e3:10.2f}  {top.name}", flush=True)


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="shorter runs (a smoke test)")
    args = parser.parse_args()
    import torvib

    compressor = torvib.load(COMPRESSOR)
    mill = torvib.load(MILL)
    torvib.transient(compressor, duration=0.01)  # imports and caches out of the timings
    duration = 0.5 if args.quick else None
    print(f"{'run':<34} {'wall [s]':>8} {'cpu [s]':>8} {'modes':>11} {'t_end [s]':>7} "
          f"{'peak [kN*m]':>10}  element")
    timed("compressor start-up", lambda: torvib.transient(compressor, duration=duration))
    timed("compressor short circuit", lambda: torvib.transient(
        compressor, case="short_circuit", duration=duration))
    timed("compressor load step", lambda: torvib.transient(
        compressor, case="load_step", duration=duration))
    timed("mill start-up", lambda: torvib.transient(mill, duration=duration))
    chain = chain_model(10_000, 0.05 if args.quick else 0.2)
    timed("10,000-DOF chain step", lambda: torvib.transient(chain))
    return 0


if __name__ == "__main__":
    sys.exit(main())
