"""Timing helper shared by the benchmark scripts."""

from __future__ import annotations

import os
import time


def user_environment(**extra: str) -> dict[str, str]:
    """The environment for a timed child process, as a user's shell has it: byte-code caching
    on (a PYTHONDONTWRITEBYTECODE inherited from a sandbox would make every run recompile
    torvib's sources while NumPy's and SciPy's compiled files were written at install)."""
    env = {k: v for k, v in os.environ.items() if k != "PYTHONDONTWRITEBYTECODE"}
    env.update(extra)
    return env


def best_of(function, repeat: int) -> float:
    """The shortest of ``repeat`` wall-clock timings of ``function()`` [s]."""
    best = float("inf")
    for _ in range(repeat):
        start = time.perf_counter()
        function()
        best = min(best, time.perf_counter() - start)
    return best
