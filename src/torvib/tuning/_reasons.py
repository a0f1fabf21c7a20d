"""Why a chosen mode was left in a band: the words of a tuning's verdict."""

from __future__ import annotations

import numpy as np

from ._setup import Setup

TOUCHED_MIN = 0.2
"""Below this share of a mode's energy in the elements that the allowed parameters touch, the
mode is reported as one that no allowed parameter can move."""


def explain(setup: Setup, number: int) -> str:
    """Why a chosen mode was left in a band: its energy lies elsewhere, the bounds are too
    tight (which ones), or clearing it pushes another mode into a band."""
    problem, variables = setup.problem, setup.variables
    modes = problem.initial_modes
    share = problem.touched_energy(number)
    if share < TOUCHED_MIN:
        holders = ", ".join(f"{name} {100 * x:.0f}%" for name, x in modes.dominant(number))
        return (f"the allowed parameters can hardly move it: the elements they touch hold "
                f"only {100 * share:.0f}% of its energy, which sits in {holders}")
    f0 = float(modes.frequencies_hz[number - 1])
    e = problem.errors.get(number, 0.0)  # its converged estimate f0 / (1 + e) must clear too
    lo, hi = (problem.gaps.interval_containing(f0)
              or problem.gaps.interval_containing(f0 / (1 + e)) or (f0, f0))
    need_down, need_up = lo * min(1.0, 1.0 + e) / f0 - 1, hi * max(1.0, 1.0 + e) / f0 - 1
    least, most = problem.first_order_reach(number)
    if least > need_down and most < need_up:
        row = problem.initial_relative[problem.row_of(number)]
        limiting = []
        for j in np.argsort(-np.abs(row))[:3]:
            parameter, v = variables[j]
            if abs(row[j]) < 1e-3:
                continue
            limiting.append(f"{parameter.path} (relative sensitivity {row[j]:+.3f}, "
                            f"{v.low:g}..{v.high:g} {parameter.unit})")
        return (f"the bounds are too tight: leaving the band needs {100 * need_down:+.1f}% or "
                f"{100 * need_up:+.1f}% of its frequency, the allowed parameters within their "
                f"bounds give {100 * least:+.1f}%..{100 * most:+.1f}% (first order); the "
                f"bounds that limit it: " + "; ".join(limiting))
    return ("it can leave its band only by pushing another checked mode into one (or its "
            "neighbour holds it: modes veer rather than cross)")
