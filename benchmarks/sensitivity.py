"""Benchmark: analytic eigenfrequency sensitivities against numerical ones and the eigen-solve.

Run:  python benchmarks/sensitivity.py [--quick]

Prints, for the bundled example (all modes x all parameters) and for two 10,000-DOF chains
(lowest 20 modes x all parameters: a finite-element shaft with a few sections, and a
spring-mass chain with 20,000 parameters), the time of

- the eigen-solve (``torvib.modal`` on the assembled model),
- the analytic sensitivities (``torvib.sensitivity``: parameter catalogue, element-level
  derivative matrices and the sparse products, everything after the eigen-solve),
- forward differences and the complex step (all parameters of the example; on the chains a
  sample of parameters, extrapolated per parameter),

their ratios, and the largest relative difference of the numerical from the analytic
relative sensitivities. Goals: analytic sensitivities of all modes to all parameters cost
at most two eigen-solves of the same model on the example (issue 14; issue 3 asked for less
than two) and less than one on the 10,000-DOF chains. Repeated calls reuse the layout-level
caches (parameter catalogue, derivative-matrix plan, cluster bookkeeping), as tuning and
sweeps do; the machine is shared, so the example is timed many times (best of N) and the
ratio taken within one run.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

import torvib
from torvib.model._parameters import parameters
from torvib.sensitivities._analytic import sensitivity
from torvib.sensitivities._compare import relative_difference
from torvib.sensitivities._derivatives import parameter_derivatives

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _timing import best_of  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
EXAMPLE = ROOT / "examples" / "mill-side-drive.yaml"




def shaft_chain(n_dof: int) -> torvib.Model:
    """A free stepped steel shaft (a few sections, many elements) with a motor on a coupling."""
    n = n_dof - 2  # shaft elements: n + 1 shaft nodes and the motor
    counts = [n // 5] * 4 + [n - 4 * (n // 5)]
    return torvib.Model(
        name=f"shaft chain {n_dof}",
        materials={"steel": torvib.Material(shear_modulus=80.8e9, density=7850.0)},
        shafts={"s": torvib.Shaft(material="steel", sections=tuple(
            torvib.Section(length=8.0, outer_diameter=0.3 - 0.02 * i,
                           inner_diameter=0.1 if i % 2 else 0.0, elements=count)
            for i, count in enumerate(counts)))},
        disks={"motor": torvib.Disk(inertia=400.0),
               "end": torvib.Disk(inertia=50.0, at=(f"s.{n}",))},
        springs={"coupling": torvib.Spring(between=("motor", "s.0"), stiffness=2.5e6)},
    )


def spring_chain(n_dof: int, seed: int = 1) -> torvib.Model:
    """Random inertias on random springs, the first on a spring to the frame."""
    rng = np.random.default_rng(seed)
    disks = {f"d{i}": torvib.Disk(inertia=float(rng.uniform(0.5, 2.0))) for i in range(n_dof)}
    springs = {f"k{i}": torvib.Spring(between=(f"d{i}", f"d{i + 1}"),
                                      stiffness=float(rng.uniform(1e5, 2e5)))
               for i in range(n_dof - 1)}
    springs["base"] = torvib.Spring(between=("d0", "ground"), stiffness=1e5)
    # no running orders: 10,000 rigid bodies would exceed the resonance check's line limit
    # (issue 13), and this benchmark checks no resonance
    return torvib.Model(name=f"spring chain {n_dof}", disks=disks, springs=springs,
                        resonance=torvib.ResonanceSpec(running_orders=()))


def case(model: torvib.Model, *, n_modes: int | None, sample: int | None, repeat: int) -> dict:
    system = torvib.assemble(model)
    solve = lambda: torvib.modal(system, n_modes=n_modes)  # noqa: E731
    modes = solve()
    analytic = sensitivity(modes)
    chosen = parameters(model)
    row = {"name": model.name, "dof": system.n_dof, "modes": len(analytic.numbers),
           "parameters": len(analytic.parameters), "modal": best_of(solve, repeat),
           "analytic": best_of(lambda: sensitivity(modes), repeat),
           "catalogue": best_of(lambda: parameters(model), repeat),
           "derivatives": best_of(lambda: parameter_derivatives(system, chosen), repeat)}
    names = analytic.names
    if sample is not None:
        # the largest sensitivities of the lowest mode, and a spread over the list
        largest = np.argsort(-np.abs(analytic.relative[0]))[:sample // 2]
        picks = sorted(set(largest) | set(np.linspace(0, len(names) - 1, sample // 2,
                                                      dtype=int)))
        names = [names[j] for j in picks]
    columns = [analytic.names.index(n) for n in names]
    for method in ("forward", "complex-step"):
        start = time.perf_counter()
        numeric = sensitivity(modes, parameters=names, method=method)
        elapsed = time.perf_counter() - start
        row[method] = elapsed * len(analytic.names) / len(names)  # all parameters
        diff = relative_difference(numeric.relative, analytic.relative[:, columns])
        simple = ~analytic.clustered
        large = simple[:, None] & (np.abs(analytic.relative[:, columns]) >= 0.01)
        row[f"{method} diff"] = float(diff[simple].max())
        row[f"{method} diff large"] = float(diff[large].max(initial=0.0))
        row[f"{method} diff clustered"] = (float(diff[~simple].max()) if (~simple).any()
                                           else None)
        row[f"{method} sampled"] = len(names)
    return row


def report(rows: list[dict]) -> None:
    print(f"{'model':<22} {'DOF':>6} {'modes':>5} {'params':>6} {'modal':>9} "
          f"{'analytic':>9} {'an/modal':>8} {'forward':>9} {'fw/an':>7} {'complex':>9} "
          f"{'cs/an':>7}")
    for r in rows:
        print(f"{r['name'][:22]:<22} {r['dof']:>6} {r['modes']:>5} {r['parameters']:>6} "
              f"{1e3 * r['modal']:>7.2f}ms {1e3 * r['analytic']:>7.2f}ms "
              f"{r['analytic'] / r['modal']:>8.2f} {r['forward']:>8.3g}s "
              f"{r['forward'] / r['analytic']:>7.0f} {r['complex-step']:>8.3g}s "
              f"{r['complex-step'] / r['analytic']:>7.0f}")
    print()
    print("analytic = parameter catalogue + derivative matrices + sparse products + clusters:")
    for r in rows:
        print(f"  {r['name'][:22]:<22} catalogue {1e3 * r['catalogue']:.2f} ms, derivative "
              f"matrices {1e3 * r['derivatives']:.2f} ms, the rest "
              f"{1e3 * (r['analytic'] - r['catalogue'] - r['derivatives']):.2f} ms")
    print()
    print("largest relative difference from the analytic relative sensitivities, "
          "|S - S_an| / max(|S_an|, 1e-6), simple modes (where |S| >= 0.01):")
    for r in rows:
        sampled = "" if r["forward sampled"] == r["parameters"] else (
            f" [{r['forward sampled']} parameters sampled; times extrapolated]")
        text = (f"  {r['name'][:22]:<22} forward (step 1e-6) {r['forward diff']:.1e} "
                f"({r['forward diff large']:.1e}), complex step {r['complex-step diff']:.1e} "
                f"({r['complex-step diff large']:.1e})")
        if r["forward diff clustered"] is not None:
            text += (f"; clustered modes: forward {r['forward diff clustered']:.1e}, complex "
                     f"step {r['complex-step diff clustered']:.1e}")
        print(text + sampled)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="fewer repeats, smaller chains")
    args = parser.parse_args()
    repeat = 3 if args.quick else 7
    n_dof = 2000 if args.quick else 10_000
    rows = [case(torvib.load(EXAMPLE), n_modes=None, sample=None, repeat=repeat * 40),
            case(shaft_chain(n_dof), n_modes=21, sample=4, repeat=repeat),
            case(spring_chain(n_dof), n_modes=21, sample=4, repeat=repeat)]
    report(rows)
    print()
    print("analytic = parameter catalogue + element-level derivative matrices + one sparse "
          "product (everything after the eigen-solve)")
    for r, goal in zip(rows, (2.0, 1.0, 1.0), strict=True):
        ratio = r["analytic"] / r["modal"]
        print(f"goal: {r['name'][:22]:<22} all modes x all parameters <= {goal:g} eigen-solves: "
              f"{ratio:.2f} ({'met' if ratio <= goal else 'NOT met'})")


if __name__ == "__main__":
    main()
