"""``torvib report``: one self-contained HTML report of a model (and a PDF of it)."""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from .common import out, positive_int


def add_parsers(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "report", help="a self-contained HTML report: drawing, data, modes, margins...",
        description="Build one self-contained HTML file (inline SVG figures and CSS, nothing "
        "loaded from the network): the train's drawing, the mass-elastic data, speeds and mesh "
        "frequencies, natural frequencies with energy shares, mode shapes, the interference "
        "and Campbell diagrams, the margin table, the sensitivities of each violating mode and "
        "the tuning result where the model has a tuning section.")
    p.add_argument("model", metavar="MODEL", help="model file (.yaml, .toml or .json)")
    p.add_argument("-o", "--output", metavar="REPORT.html", required=True,
                   help="the HTML file to write")
    p.add_argument("--pdf", nargs="?", const="", metavar="REPORT.pdf",
                   help="also print it to PDF with headless Chromium (default name: the HTML "
                   "file's with .pdf)")
    p.add_argument("--max-mode-shapes", type=positive_int, metavar="N",
                   help="draw at most N mode shapes (default: every checked mode)")
    p.add_argument("--raw-angles", action="store_true",
                   help="mode shapes in raw angles, not referred to the driver's speed")
    p.add_argument("--top", type=positive_int, default=5, metavar="N",
                   help="sensitivities listed per violating mode (default 5)")
    p.set_defaults(run=run_report, output_kind=("the report", (".html", ".htm")))


def run_report(args: argparse.Namespace) -> int:
    from ..report import html_report
    from ._files import approved, check_output, write_atomic

    target = approved(args.output)
    pdf = None
    if args.pdf is not None:  # checked before the work, like every output
        pdf = check_output(args.pdf or str(Path(args.output).with_suffix(".pdf")),
                           flag="--pdf", what="the PDF", suffixes=(".pdf",),
                           inputs=[args.model], others=[("-o/--output", target.path)],
                           force=target.force, stdout=False)
    result = html_report(args.model, max_mode_shapes=args.max_mode_shapes,
                         referred=not args.raw_angles, top=args.top)
    assert target.path is not None  # '-' (stdout) is no report file
    write_atomic(target.path, result.html)
    size = len(result.html.encode("utf-8"))
    out(f"report written to {args.output}: {len(result.sections)} sections, "
        f"{len(result.figures)} figures, {size / 1e6:.2f} MB, built in "
        f"{result.build_seconds:.1f} s", args)
    for note in result.notes:
        out(f"  note: {note}", args)
    if pdf is not None and pdf.path is not None:
        _print_pdf(target.path, pdf.path)
        out(f"PDF written to {pdf.path}", args)
    return 0


def _print_pdf(html: Path, pdf: Path) -> None:
    """Chromium prints into a folder of its own; the PDF then takes its name as every output
    does (atomically; a file that appeared since the check is kept without --force)."""
    import shutil
    import tempfile

    from ..report import print_pdf
    from ._files import write_atomic

    with tempfile.TemporaryDirectory(prefix="torvib-pdf-") as folder:
        printed = Path(folder) / pdf.name
        print_pdf(html, printed)
        with printed.open("rb") as source:
            write_atomic(pdf, lambda stream: shutil.copyfileobj(source, stream), binary=True)
