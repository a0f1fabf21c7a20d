"""Output files of the command line: checked before any work, written atomically.

Files are sacred:

- every output path (``--json``, ``--plot``, ``-o``) is checked before the command starts
  its work: not empty, not a directory, a folder that exists and is writable, a suffix that
  says the format, not the input model, not another output of the same command;
- an existing file is replaced only with ``--force``, also one that appears after the check
  (another program, or a second torvib writing the same new file): without ``--force`` the
  name is taken at the moment of writing only where no file has it, and the command that
  finds it taken stops with exit 2 naming the file;
- a file is written to a temporary file in the same folder, flushed to disk, then renamed
  over the target (:func:`os.replace`) or linked to its free name, so that an interrupted
  or failed write leaves the old file (or none) and never a half-written one.
"""

from __future__ import annotations

import argparse
import os
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path

from ..errors import ModelError
from ..model._reading import _safe_io

__all__ = ["Output", "approved", "check_output", "check_outputs", "write_atomic"]

#: Suffixes of the plot files matplotlib writes without extra packages.
PLOT_SUFFIXES = (".png", ".pdf", ".svg", ".svgz", ".eps", ".ps", ".jpg", ".jpeg", ".tif",
                 ".tiff", ".webp", ".pgf", ".raw", ".rgba")

#: Suffixes of a written model file (``torvib tune -o``).
MODEL_SUFFIXES = (".yaml", ".yml", ".toml", ".json")

#: Options that name an output file, with (what, allowed suffixes or None for any).
OUTPUT_OPTIONS = {
    "json": ("--json", "the JSON output", None),
    "plot": ("--plot", "the plot", PLOT_SUFFIXES),
    "output": ("-o/--output", "the tuned model", MODEL_SUFFIXES),
    # outputs of commands still to come (reports, tables): checked the same way
    "html": ("--html", "the HTML report", (".html", ".htm")),
    "report": ("--report", "the report", None),
    "csv": ("--csv", "the table", (".csv",)),
    "history": ("--history", "the history", (".csv",)),
}


@dataclass(frozen=True)
class Output:
    """A checked output target: ``path`` (None for stdout) and whether it may be replaced."""

    flag: str
    path: Path | None
    force: bool


_APPROVED: dict[str, Output] = {}


def _same_file(a: Path, b: Path) -> bool:
    try:
        if os.path.samefile(a, b):
            return True
    except OSError:
        pass
    return os.path.realpath(a) == os.path.realpath(b)


def check_output(text: str | None, *, flag: str, what: str,
                 suffixes: Sequence[str] | None,
                 inputs: Iterable[str | None] = (),
                 others: Iterable[tuple[str, Path | None]] = (),
                 force: bool = False, stdout: bool = True) -> Output | None:
    """Check one output target before any work; return it (None where not asked for).

    The target is remembered: :func:`write_atomic` to its path takes its flag and ``force``.

    Raises
    ------
    ModelError
        An empty name, a directory, a missing or unwritable folder, a wrong suffix, the input
        model or another output, or an existing file without ``force``.
    """
    if text is None:
        return None
    if text == "-" and stdout:
        target = Output(flag, None, force)
    else:
        target = Output(flag, _checked_path(text, flag=flag, what=what, suffixes=suffixes,
                                            inputs=inputs, others=others, force=force,
                                            stdout=stdout), force)
    _APPROVED[text] = target  # its write finds it: the flag for messages, --force
    return target


def _checked_path(text: str, *, flag: str, what: str, suffixes: Sequence[str] | None,
                  inputs: Iterable[str | None], others: Iterable[tuple[str, Path | None]],
                  force: bool, stdout: bool) -> Path:
    if not text.strip():
        raise ModelError(f"{flag}: an empty file name; give a file for {what}"
                         + (" or '-' for stdout" if stdout else ""))
    path = Path(text)
    if path.is_dir() or text.endswith(("/", os.sep)):
        raise ModelError(f"{flag} {text}: is a directory; give a file name for {what}")
    suffix = path.suffix.lower()
    if suffixes is not None and suffix not in suffixes:
        raise ModelError(f"{flag} {text}: unknown file type '{suffix or '(none)'}' for {what}; "
                         f"use {', '.join(suffixes[:4])}" + (" ..." if len(suffixes) > 4 else ""))
    folder = path.parent if str(path.parent) else Path(".")
    if not folder.is_dir():
        raise ModelError(f"{flag} {text}: the folder '{folder}' does not exist")
    if not os.access(folder, os.W_OK | os.X_OK):
        raise ModelError(f"{flag} {text}: the folder '{folder}' is not writable")
    for source in inputs:
        if source is not None and _same_file(path, Path(source)):
            raise ModelError(f"{flag} {text}: is the input model; torvib never overwrites "
                             f"its input (write {what} to another file)")
    for other_flag, other in others:
        if other is not None and _same_file(path, other):
            raise ModelError(f"{flag} {text}: is also the file of {other_flag}; give each "
                             f"output a file of its own")
    if path.exists() or path.is_symlink():
        if not path.is_file():
            raise ModelError(f"{flag} {text}: exists and is not a regular file")
        if not force:
            raise ModelError(f"{flag} {text}: the file exists; add --force to replace it")
    return path


def check_outputs(args: argparse.Namespace) -> None:
    """Check every output option of parsed arguments (``args.model`` is the input)."""
    _APPROVED.clear()
    force = bool(getattr(args, "force", False))
    inputs = [getattr(args, "model", None)]
    seen: list[tuple[str, Path]] = []
    for dest, (flag, what, suffixes) in OUTPUT_OPTIONS.items():
        if dest == "output" and getattr(args, "output_kind", None) is not None:
            what, suffixes = args.output_kind  # a command whose -o is not a model file
        text = getattr(args, dest, None)
        if not isinstance(text, str | type(None)):
            continue
        target = check_output(text, flag=flag, what=what, suffixes=suffixes, inputs=inputs,
                              others=seen, force=force, stdout=(dest == "json"))
        if target is not None and target.path is not None:
            seen.append((flag, target.path))


def approved(text: str) -> Output:
    """The checked target of an output option; checked now if the command did not say it.

    A library user of the CLI helpers (or a command added later) still gets the checks:
    no empty name, no directory, no existing file without ``--force``.
    """
    if text in _APPROVED:
        return _APPROVED[text]
    target = check_output(text, flag="output", what="the output", suffixes=None)
    assert target is not None
    return target


def _checked(path: str | Path) -> tuple[str, Output]:
    """The checked target that writes to ``path``, with its name as the user gave it (checked
    now if no target does)."""
    for text, output in _APPROVED.items():
        if output.path is not None and output.path == Path(path):
            return text, output
    return str(path), approved(str(path))


def write_atomic(path: str | Path, write: _safe_io.Writer, *, binary: bool = False) -> None:
    """Write an output file of the command atomically; replace a file only with --force.

    The write of :func:`torvib.model._reading._safe_io.write_atomic`, with ``replace`` from
    the target's check: without ``--force`` a file that has appeared since the check (made
    by another program or another torvib) is kept.

    Raises
    ------
    ModelError
        The file exists now and --force was not given, or the write failed.
    """
    text, output = _checked(path)
    try:
        _safe_io.write_atomic(path, write, binary=binary, replace=output.force)
    except FileExistsError:
        raise ModelError(f"{output.flag} {text}: the file exists now (another program made it "
                         f"after torvib checked the name) and is kept; add --force to replace "
                         f"it") from None
