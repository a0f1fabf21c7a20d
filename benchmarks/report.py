"""Report build: wall and CPU time, size and figure count for every example.

    python benchmarks/report.py

CPU time is printed beside wall time: on a shared machine the wall time mostly measures the
other processes.
"""

from __future__ import annotations

import time
from pathlib import Path

from torvib import html_report

EXAMPLES = Path(__file__).resolve().parent.parent / "examples"


def main() -> None:
    print(f"{'example':<32} {'wall [s]':>9} {'CPU [s]':>8} {'size [MB]':>10} {'figures':>8}")
    for path in sorted(EXAMPLES.glob("*.*")):
        cpu = time.process_time()
        result = html_report(path)
        cpu = time.process_time() - cpu
        size = len(result.html.encode("utf-8")) / 1e6
        print(f"{path.name:<32} {result.build_seconds:>9.1f} {cpu:>8.1f} {size:>10.2f} "
              f"{len(result.figures):>8}")


if __name__ == "__main__":
    main()
