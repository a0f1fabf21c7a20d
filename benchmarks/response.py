"""Benchmark: forced response and FRF, and openTorsion's ``vibratory_torque`` where installed.

Run:  python benchmarks/response.py [--quick]

Prints:
- the mill example (54 DOF, 6 loads = 16 excitations), 1,000 driver speeds, all loads, with
  the maxima refined (the whole ``torvib.response``) and the grid evaluation alone;
- a 10,000-DOF shaft chain with modal damping (20 modes) and a material loss factor: FRF at
  1,000 frequencies by sparse LU (+ Woodbury for the modal damping) and by modal superposition;
- a 100,000-DOF chain: FRF at 1,000 frequencies by modal superposition (30 modes) and the
  sparse direct solve per frequency;
- a 6-DOF chain referred to the motor speed, three mesh orders at 1,000 speeds: torvib against
  openTorsion's ``Assembly.vibratory_torque`` (one call per speed), with the largest relative
  difference of the shaft torques. openTorsion is looked up in this interpreter, else in the
  Python named by the environment variable ``OPENTORSION_PYTHON`` (e.g. a separate venv),
  else the comparison is skipped. Goal (issue 9): at least 20x faster than openTorsion;
  100,000 DOF in seconds.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _timing import best_of  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
EXAMPLE = ROOT / "examples" / "mill-side-drive.yaml"


def _sections(n: int):
    """A stepped 40 m shaft of n elements, in sections of at most 10,000 elements."""
    import torvib

    count = max(2, -(-n // 10_000))
    sizes = [n // count + (1 if i < n % count else 0) for i in range(count)]
    return tuple(torvib.Section(length=40.0 / count, outer_diameter=0.3 if i % 2 == 0 else 0.25,
                                inner_diameter=0.0 if i % 2 == 0 else 0.1, elements=size)
                 for i, size in enumerate(sizes))


def chain(n_dof: int, *, modal: bool = True):
    import torvib

    n = n_dof - 2
    steel = torvib.Material(shear_modulus=80.8e9, density=7850.0, loss_factor=0.002)
    return torvib.Model(
        name=f"chain {n_dof}",
        materials={"steel": steel},
        shafts={"s": torvib.Shaft(material="steel", sections=_sections(n))},
        disks={"motor": torvib.Disk(inertia=400.0)},
        springs={"coupling": torvib.Spring(between=("motor", "s.0"), stiffness=2.5e6,
                                           relative_damping=0.6)},
        damping=torvib.Damping(modal=0.015 if modal else None),
    )


def example(count: int) -> None:
    import torvib
    from torvib.forced._engine import Engine

    model = torvib.load(EXAMPLE)
    speeds = np.linspace(500.0, 1100.0, count)
    full = best_of(lambda: torvib.response(model, speeds_rpm=speeds), 1)
    engine = Engine(torvib.assemble(model))
    grid = best_of(lambda: engine.combine(engine.torques(speeds)), 2)
    n_exc = len(engine.excitations)
    print(f"mill example, {count} speeds x {n_exc} excitations ({count * n_exc} solves of "
          f"{engine.system.n_dof} DOF, {engine.solver_text}):")
    print(f"  torvib.response, maxima refined: {full:8.3f} s")
    print(f"  grid evaluation only:            {grid:8.3f} s "
          f"({1e6 * grid / (count * n_exc):.1f} us per solve with its element torques)")


def frf_chain(n_dof: int, count: int, *, modal: bool, direct_count: int) -> None:
    import torvib

    system = torvib.assemble(chain(n_dof, modal=modal))
    what = ("modal damping 1.5 % on the 20 computed modes, " if modal else "") + \
        "loss factor 0.002, coupling psi = 0.6"
    print(f"{n_dof}-DOF chain ({what}), FRF at the motor:")
    k = direct_count
    direct_time = best_of(lambda: torvib.frf(system, "motor", (1.0, 500.0, k),
                                             method="sparse"), 1)
    print(f"  direct (exact), {k} frequencies: {direct_time:8.3f} s "
          f"({1e3 * direct_time / k:.2f} ms per frequency; "
          f"{torvib.frf(system, 'motor', [10.0], method='sparse').solver})")
    modal_time = best_of(lambda: torvib.frf(system, "motor", (1.0, 500.0, count),
                                            method="modal", n_modes=30), 1)
    print(f"  modal superposition, 30 modes, {count} frequencies (incl. eigensolve): "
          f"{modal_time:8.3f} s")
    a = torvib.frf(system, "motor", [37.0, 211.0], method="sparse", n_modes=30)
    b = torvib.frf(system, "motor", [37.0, 211.0], method="modal", n_modes=30)
    i = system.nodes.resolve("s.0", path="")
    diff = np.max(np.abs(a.receptance[i] - b.receptance[i]) / np.abs(a.receptance[i]))
    print(f"  modal (30 modes) against direct, receptance at s.0, 37 and 211 Hz: largest "
          f"relative difference {diff:.2e} (the modes left out)")


REFERRED = {"inertias": [420.0, 18.0, 26.0, 9.5, 14.0, 61.0],
            "stiffness": [28e6, 2.5e6, 95e6, 60e6, 40e6],
            "damping": [400.0, 900.0, 300.0, 300.0, 200.0],
            "node": 3, "teeth": 27, "harmonics": [1, 2, 3], "amplitudes": [1e3, 400.0, 150.0]}


def _torvib_referred(speeds, refine=True, synthesis=True):
    import torvib

    r = REFERRED
    names = [f"j{i}" for i in range(6)]
    model = torvib.Model(
        name="referred 6 DOF",
        disks={n: torvib.Disk(inertia=j) for n, j in zip(names, r["inertias"], strict=True)},
        springs={f"k{i}": torvib.Spring(between=(names[i], names[i + 1]), stiffness=k)
                 for i, k in enumerate(r["stiffness"])},
        dampers={f"c{i}": torvib.Damper(between=(names[i], names[i + 1]), coefficient=c)
                 for i, c in enumerate(r["damping"])},
        operation=torvib.Operation(driver="j0", speed_rpm=torvib.SpeedRange(500.0, 1100.0)),
        loads={f"h{h}": torvib.TorqueLoad(at=names[r["node"]], order=r["teeth"] * h,
                                          torque=torvib.SpeedTorque(value=a))
               for h, a in zip(r["harmonics"], r["amplitudes"], strict=True)})
    result = torvib.response(model, speeds_rpm=speeds, refine=refine, synthesis=synthesis)
    return np.array([result.element(f"k{i}").torque_amplitude for i in range(5)]).T


OPENTORSION = r'''
import json, sys, time
import numpy as np
import opentorsion as ot
r = json.loads(sys.argv[1]); speeds = np.array(json.loads(sys.argv[2]))
shafts = [ot.Shaft(i, i + 1, k=k, I=0.0, c=c)
          for i, (k, c) in enumerate(zip(r["stiffness"], r["damping"]))]
disks = [ot.Disk(i, I=j) for i, j in enumerate(r["inertias"])]
assembly = ot.Assembly(shafts, disk_elements=disks)
def run():
    out = []
    for n in speeds:
        omegas = np.array([h * r["teeth"] * n / 60 * 2 * np.pi for h in r["harmonics"]])
        exc = ot.PeriodicExcitation(assembly.dofs, omegas)
        exc.add_sines(r["node"], omegas, r["amplitudes"], [0.0] * len(omegas))
        out.append(np.abs(assembly.vibratory_torque(exc)[1]).ravel())
    return np.array(out)
best = 1e9
for _ in range(2):
    t = time.perf_counter(); torques = run(); best = min(best, time.perf_counter() - t)
print(json.dumps({"time": best, "torques": torques.tolist(), "version": ot.__version__
                  if hasattr(ot, "__version__") else "?"}))
'''


def _opentorsion_python() -> str | None:
    try:
        import opentorsion  # noqa: F401

        return sys.executable
    except ImportError:
        return os.environ.get("OPENTORSION_PYTHON")


def opentorsion(count: int) -> None:
    python = _opentorsion_python()
    print(f"6-DOF referred chain, 3 mesh orders, {count} speeds:")
    if python is None:
        print("  openTorsion not installed (set OPENTORSION_PYTHON to a Python that has it): "
              "comparison skipped")
        return
    speeds = np.linspace(500.0, 1100.0, count)
    run = subprocess.run([python, "-c", OPENTORSION, json.dumps(REFERRED),
                          json.dumps(speeds.tolist())], capture_output=True, text=True,
                         check=False)
    if run.returncode != 0:
        print(f"  openTorsion failed: {run.stderr.strip().splitlines()[-1]}")
        return
    theirs = json.loads(run.stdout)
    ours = best_of(lambda: _torvib_referred(speeds), 2)
    grid = best_of(lambda: _torvib_referred(speeds, refine=False), 2)
    plain = best_of(lambda: _torvib_referred(speeds, refine=False, synthesis=False), 3)
    mine = _torvib_referred(speeds, refine=False)
    ref = np.array(theirs["torques"])
    diff = np.max(np.abs(mine - ref) / np.abs(ref))
    print(f"  openTorsion {theirs['version']} vibratory_torque: {theirs['time']:8.3f} s")
    print(f"  torvib.response, same speeds, amplitude sums only as openTorsion "
          f"(refine=False, synthesis=False): {plain:8.3f} s   speed-up "
          f"{theirs['time'] / plain:.1f}x")
    print(f"  torvib.response, same speeds, with waveform peaks (refine=False): {grid:8.3f} s"
          f"   speed-up {theirs['time'] / grid:.1f}x")
    print(f"  torvib.response, maxima refined between the speeds: {ours:8.3f} s   "
          f"speed-up {theirs['time'] / ours:.1f}x")
    print(f"  shaft torques agree to {diff:.2e} (largest relative difference)")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="smaller cases")
    args = parser.parse_args()
    count = 200 if args.quick else 1000
    example(count)
    frf_chain(10_000 if not args.quick else 2_000, count, modal=True,
              direct_count=count if not args.quick else 100)
    frf_chain(10_000 if not args.quick else 2_000, count, modal=False, direct_count=count)
    frf_chain(100_000 if not args.quick else 10_000, count, modal=False,
              direct_count=count if not args.quick else 100)
    opentorsion(count)


if __name__ == "__main__":
    main()
