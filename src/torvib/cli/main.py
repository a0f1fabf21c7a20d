"""Argument parsing, dispatch, and the exit status of the ``torvib`` command.

Exit status: 0 success, 1 a check failed (``--strict``), 2 bad input (model file or
arguments), with one message on stderr and no traceback.
"""

from __future__ import annotations

import argparse
import sys
import warnings

from ..errors import ModelError, ModelWarning
from . import common
from . import draw as draw_command
from . import modal as modal_command
from . import report as report_command
from . import resonance as resonance_command
from . import sensitivity as sensitivity_command
from . import tune as tune_command

COMMANDS = [modal_command, resonance_command, sensitivity_command, tune_command, draw_command,
            report_command]


def build_parser() -> argparse.ArgumentParser:
    from .. import __version__

    parser = argparse.ArgumentParser(
        prog="torvib",
        description="Torsional vibration of geared drivetrains: modal analysis, resonance, "
        "sensitivity and tuning.",
    )
    parser.add_argument("--version", action="version", version=f"torvib {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    for command in COMMANDS:
        command.add_parsers(subparsers)
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run the command line; return the exit status (also used by the console script)."""
    parser = build_parser()
    args = parser.parse_args(argv)
    try:
        with warnings.catch_warnings(record=True) as recorded:
            warnings.simplefilter("always", ModelWarning)
            common.RECORDED_WARNINGS = recorded
            try:
                return int(args.run(args) or 0)
            finally:
                common.RECORDED_WARNINGS = []
                for w in recorded:
                    if issubclass(w.category, ModelWarning):
                        print(f"torvib: warning: {w.message}", file=sys.stderr)
                    else:  # not the model's fault: pass it on as Python would
                        warnings.showwarning(w.message, w.category, w.filename, w.lineno)
    except ModelError as exc:
        print(f"torvib: error: {exc}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # output piped into `head` and the like
        return 0
