"""``torvib draw``: a drawing of the train (the first figure of every torsional report)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from .common import out, save_figure

FORMATS = (".svg", ".png", ".pdf")


def add_parsers(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "draw", help="draw the train: shafts, disks, couplings, gear meshes, the frame",
        description="Draw a model's topology: shafts as bars with their diameters to scale, "
        "disks as blocks sized by inertia, springs and couplings, gear meshes joining the "
        "shafts they connect, the frame hatched, every element named.")
    p.add_argument("model", metavar="MODEL", help="model file (.yaml, .toml or .json)")
    p.add_argument("-o", "--output", metavar="FILE", required=True,
                   help="drawing to write: .svg, .png or .pdf")
    p.set_defaults(run=run_draw, output_kind=("the drawing", FORMATS))


def run_draw(args: argparse.Namespace) -> int:
    from .. import load
    from ..errors import ModelError
    from ..plot._common import close
    from ..report import train_drawing

    suffix = Path(args.output).suffix.lower()
    if suffix not in FORMATS:
        raise ModelError(f"-o {args.output}: the drawing is written as .svg, .png or .pdf, "
                         f"not '{suffix or 'no suffix'}'")
    fig = train_drawing(load(args.model))
    try:
        save_figure(fig, args.output)
    finally:
        close(fig)
    out(f"drawing of the train written to {args.output}", args)
    return 0
