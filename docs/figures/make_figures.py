"""Regenerate the reference figures of docs/figures (for a reviewer's eye, not pixel tests).

    python docs/figures/make_figures.py

Small PNGs (80 dpi) of every figure family on the bundled examples.
"""

from __future__ import annotations

from pathlib import Path

import torvib
from torvib.plot import (
    campbell_diagram,
    frequency_chart,
    mode_shape_pages,
    sensitivity_pages,
    tuning_chart,
)
from torvib.plot._common import close

HERE = Path(__file__).resolve().parent
EXAMPLES = HERE.parent.parent / "examples"
DPI = 80


def save(fig, name: str) -> None:
    fig.savefig(HERE / name, dpi=DPI)
    close(fig)
    print(HERE / name)


def main() -> None:
    mill = torvib.load(EXAMPLES / "mill-side-drive.yaml")
    conveyor = torvib.load(EXAMPLES / "variable-speed-conveyor.yaml")
    save(torvib.train_drawing(mill), "train-mill.png")
    save(torvib.train_drawing(conveyor), "train-conveyor.png")
    check = torvib.resonance(mill)
    speeds = torvib.kinematics(check.modes.system)
    save(mode_shape_pages(check.modes, numbers=[2, 3, 4, 5, 6, 7], speeds=speeds)[0],
         "modes-mill.png")
    save(frequency_chart(check), "interference-mill.png")
    save(campbell_diagram(check), "campbell-mill.png")
    save(campbell_diagram(torvib.resonance(conveyor)), "campbell-conveyor.png")
    violating = [c.mode for c in check.violations]
    result = torvib.sensitivity(check.modes, numbers=violating)
    save(sensitivity_pages(result, numbers=violating, top=6)[0], "sensitivity-mill.png")
    tuned = torvib.tune(mill, modes=[13], vary={"gear_meshes.stage_1.face_width":
                                                torvib.Variable(0.15, 0.32)})
    save(tuning_chart(tuned), "tuning-mill.png")


if __name__ == "__main__":
    main()
