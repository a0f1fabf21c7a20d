"""Argument parsing, dispatch, and the exit status of the ``torvib`` command.

Exit status: 0 success, 1 a check failed (``--strict``), 2 bad input (a
:class:`~torvib.errors.ModelError` in the model file, an
:class:`~torvib.errors.ArgumentError` in the arguments, an output file that cannot be
written, a solver that does not converge on the model), with one message on stderr and no
traceback; 130 interrupted (Ctrl-C), 143 terminated (SIGTERM), 129 hung up (SIGHUP), each
with its temporary files removed (:mod:`torvib.cli._signals`). Any other exception is a bug
of torvib and keeps its traceback.

Every output file is checked before the command's work starts, and is written only where no
file has appeared since, unless ``--force`` (:mod:`torvib.cli._files`).
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
import warnings

from ..errors import ArgumentError, ModelError, ModelWarning
from . import _files, _signals, common

OWNER = {"modal": "modal", "check": "modal", "resonance": "resonance",
         "sensitivity": "sensitivity", "tune": "tune", "response": "response",
         "transient": "transient", "draw": "draw", "report": "report"}
"""The module of :mod:`torvib.cli` that defines each sub-command, in the order of --help."""

COMMANDS = list(dict.fromkeys(OWNER.values()))
"""The modules that define the sub-commands, each once."""

MAX_MESSAGE = 2000
"""Longest message printed [characters]; the middle of a longer one is cut out."""


class _Parser(argparse.ArgumentParser):
    """argparse with a one-line error message (and exit status 2, as argparse has)."""

    def error(self, message: str):
        self.exit(2, f"torvib: error: {self.prog}: {shorten(message)} (see '{self.prog} "
                     f"--help')\n")


class _Version(argparse.Action):
    """``--version``: the version looked up only when asked for (it costs an import)."""

    def __init__(self, option_strings, dest=argparse.SUPPRESS, **kwargs) -> None:
        super().__init__(option_strings, dest, nargs=0, default=argparse.SUPPRESS,
                         help="show program's version number and exit")

    def __call__(self, parser, namespace, values, option_string=None) -> None:
        from .. import __version__

        print(f"torvib {__version__}")
        parser.exit()


def build_parser(argv: list[str] | None = None) -> argparse.ArgumentParser:
    """The parser of the ``torvib`` command: every sub-command, or, where ``argv`` names one,
    that sub-command alone (building the others' arguments would cost start-up time, and
    some of their defaults come from library modules the command never needs)."""
    parser = _Parser(
        prog="torvib",
        description="Torsional vibration of geared drivetrains: modal analysis, resonance, "
        "sensitivity, tuning and forced response.",
    )
    parser.add_argument("--version", action=_Version)
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", required=True)
    name = next((a for a in argv or [] if not a.startswith("-")), None)
    for module in [OWNER[name]] if name in OWNER else COMMANDS:
        importlib.import_module(f"{__package__}.{module}").add_parsers(subparsers)
    for sub in subparsers.choices.values():
        _add_force(sub)
    return parser


def _add_force(parser: argparse.ArgumentParser) -> None:
    """``--force`` on every command that writes a file (has --json, --plot or -o)."""
    dests = {action.dest for action in parser._actions}  # noqa: SLF001
    if dests & set(_files.OUTPUT_OPTIONS) and "force" not in dests:
        parser.add_argument("--force", action="store_true",
                            help="replace output files that exist (never the input model)")


def shorten(text: str, limit: int = MAX_MESSAGE) -> str:
    """``text`` with its middle cut out where it is longer than ``limit`` characters."""
    if len(text) <= limit:
        return text
    keep = (limit - 20) // 2
    return f"{text[:keep]} [... {len(text) - 2 * keep} characters ...] {text[-keep:]}"


def expected_errors() -> tuple[type[BaseException], ...]:
    """Exceptions that are the input's fault, not torvib's: one line and exit 2.

    Model errors; argument errors of the library (ArgumentError, a ValueError); files that
    cannot be read or written (OSError); a solver that fails on the model (numpy's
    LinAlgError, ARPACK's ArpackNoConvergence, imported only where the solver module is
    already loaded).
    """
    import numpy as np

    kinds: list[type[BaseException]] = [ModelError, ArgumentError, OSError,
                                        np.linalg.LinAlgError]
    arpack = sys.modules.get("scipy.sparse.linalg")
    if arpack is not None:
        kinds += [arpack.ArpackNoConvergence, arpack.ArpackError]
    return tuple(kinds)


def _describe_error(exc: BaseException) -> str:
    if isinstance(exc, ModelError):
        return str(exc)
    name = type(exc).__name__
    if name in ("LinAlgError", "ArpackNoConvergence", "ArpackError"):
        return (f"the eigen-solver failed on this model ({name}: {exc}); the model is "
                f"numerically singular or too ill-conditioned (see any warning above)")
    if isinstance(exc, OSError):
        if exc.filename:
            return f"cannot read or write '{exc.filename}': {exc.strerror or exc}"
        return f"cannot write the output: {exc.strerror or exc}"
    return str(exc) or name


def _silence_stdout() -> None:
    """Point stdout at /dev/null, so that Python's final flush does not fail again."""
    try:
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())
        os.close(devnull)
    except (OSError, ValueError, AttributeError):
        pass


def _print_warnings(recorded) -> None:
    seen = set()
    for w in recorded:
        if issubclass(w.category, ModelWarning):
            text = shorten(str(w.message))
            if text not in seen:  # a warning repeated by a sweep (tuning, bands) once
                seen.add(text)
                print(f"torvib: warning: {text}", file=sys.stderr)
        else:  # not the model's fault: pass it on as Python would
            warnings.showwarning(w.message, w.category, w.filename, w.lineno)


def _say(line: str) -> None:
    """A last line on stderr, which may be gone (SIGHUP: the terminal was closed)."""
    try:
        print(line, file=sys.stderr)
    except (OSError, ValueError):
        pass


def run(args: argparse.Namespace) -> int:
    """Check the outputs, run the command, print its warnings; exceptions propagate.

    The unguarded core of :func:`main` (the fuzz tests call it to tell expected errors from
    bugs).
    """
    recorded: list[warnings.WarningMessage] = []
    try:
        with warnings.catch_warnings(record=True) as recorded:
            warnings.simplefilter("always", ModelWarning)
            common.RECORDED_WARNINGS = recorded
            _files.check_outputs(args)
            status = int(args.run(args) or 0)
            try:
                sys.stdout.flush()
            except BrokenPipeError:
                raise
            except OSError as exc:
                _silence_stdout()
                raise ModelError(f"cannot write the output to stdout: {exc.strerror}") from None
            return status
    finally:
        # Printed once the recording has ended: inside it, passing a warning on to Python
        # would record it again, behind the loop that prints them (a loop without end).
        common.RECORDED_WARNINGS = []
        _print_warnings(recorded)


def main(argv: list[str] | None = None) -> int:
    """Run the command line; return the exit status (also used by the console script)."""
    try:
        with _signals.handled():  # SIGTERM and SIGHUP as Ctrl-C: temporary files removed
            argv = sys.argv[1:] if argv is None else argv
            parser = build_parser(argv)
            args = parser.parse_args(argv)  # a usage error: one line, SystemExit(2)
            return run(args)
    except KeyboardInterrupt:
        _say("torvib: interrupted")
        return 130
    except _signals.Terminated as stop:
        _say(f"torvib: terminated ({stop.name})")
        return stop.status
    except BrokenPipeError:  # output piped into `head` and the like
        _silence_stdout()
        return 0
    except Exception as exc:  # noqa: BLE001 - sorted below: expected ones, then bugs
        if not isinstance(exc, expected_errors()):
            raise
        if isinstance(exc, OSError) and not isinstance(exc, ModelError):
            _silence_stdout()  # e.g. stdout on a full disk: `torvib check > /dev/full`
        try:
            print(f"torvib: error: {shorten(_describe_error(exc))}", file=sys.stderr)
        except OSError:
            pass
        return 2
