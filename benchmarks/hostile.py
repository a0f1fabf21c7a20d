"""Hostile model files through the whole command line: every one must exit 2 with one line,
in well under 5 s (alias bombs, 10,000-level nesting, a 50 MB file, /dev/zero, a FIFO,
binary, UTF-16, huge numbers...). Each file runs through `torvib check` and `torvib modal` in
a fresh process.

    python benchmarks/hostile.py
"""

from __future__ import annotations

import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent.parent))

from tests.hostile_files import make_hostile  # noqa: E402


def run(argv: list[str]) -> tuple[int | None, float, str, float]:
    start = time.perf_counter()
    before = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
    try:
        done = subprocess.run([sys.executable, "-m", "torvib", *argv], capture_output=True,
                              text=True, timeout=60)
        status, err = done.returncode, done.stderr
    except subprocess.TimeoutExpired:
        status, err = None, "TIMEOUT"
    peak = max(before, resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss) / 1e3
    return status, time.perf_counter() - start, err, peak


def main() -> None:
    with tempfile.TemporaryDirectory() as tmp:
        files = make_hostile(Path(tmp))
        print(f"{'file':<24} {'command':<7} {'exit':>4} {'time [s]':>9} {'lines':>5}  message")
        worst, bad = 0.0, 0
        for name, path in sorted(files.items()):
            for command in ("check", "modal"):
                status, seconds, err, _ = run([command, str(path)])
                lines = err.count("\n")
                ok = status == 2 and lines == 1 and err.startswith("torvib: error:")
                bad += not ok
                worst = max(worst, seconds)
                message = err.strip().replace(str(path), name)[:70]
                print(f"{name:<24} {command:<7} {status!s:>4} {seconds:>9.2f} {lines:>5}  "
                      f"{message}{'' if ok else '   <-- NOT CLEAN'}")
        print(f"\n{len(files)} files x 2 commands: {bad} not a clean exit 2; slowest "
              f"{worst:.2f} s (process start-up included)")


if __name__ == "__main__":
    main()
