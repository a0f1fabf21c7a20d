"""Helpers shared by the sub-commands: output files, JSON, number formats."""

from __future__ import annotations

import json
import math
import sys

from ..errors import ArgumentError, ModelWarning
from ._files import approved, write_atomic

#: The warnings recorded while the current command runs (set by :func:`torvib.cli.main.main`).
RECORDED_WARNINGS: list = []


def model_warnings() -> list[dict]:
    """The model warnings issued so far by the current command, in JSON form."""
    return [w.message.as_dict() for w in RECORDED_WARNINGS
            if isinstance(w.message, ModelWarning)]


def percent(share: float) -> str:
    return f"{100 * share:.0f}%"


def finite_json(data):
    """``data`` with every non-finite float (NaN, +-inf) as None (JSON ``null``).

    JSON has no NaN or infinity; a value that is not a number (a margin "above the cut-off")
    is written as null rather than making the whole file fail.
    """
    if isinstance(data, float):
        return data if math.isfinite(data) else None
    if isinstance(data, dict):
        return {k: finite_json(v) for k, v in data.items()}
    if isinstance(data, list | tuple):
        return [finite_json(v) for v in data]
    return data


def write_json(data: dict, target: str) -> None:
    """Write ``data`` as JSON to a file, or to stdout for ``-``, with the model warnings.

    The file is written atomically (a temporary file, then a rename) to a target checked
    before the command's work (:func:`torvib.cli._files.check_outputs`).
    """
    if "warnings" not in data:
        data = {**data, "warnings": model_warnings()}
    text = json.dumps(finite_json(data), indent=2, allow_nan=False) + "\n"
    output = approved(target)
    if output.path is None:
        sys.stdout.write(text)
        return
    write_atomic(output.path, text)


def save_figure(figure, target: str) -> None:
    """Save a figure atomically to a checked target (format from the suffix)."""
    output = approved(target)
    fmt = output.path.suffix.lower().lstrip(".")
    try:
        write_atomic(output.path, lambda stream: figure.savefig(stream, format=fmt, dpi=120,
                                                                bbox_inches="tight"),
                     binary=True)
    except ValueError as exc:
        raise ArgumentError(f"cannot write the plot '{target}': {exc}") from None
    finally:
        import matplotlib.pyplot as plt

        plt.close(figure)


def out(text: str, args) -> None:
    """Print the human-readable table, to stderr when stdout carries JSON."""
    stream = sys.stderr if getattr(args, "json", None) == "-" else sys.stdout
    print(text, file=stream)


def note(text: str) -> None:
    """A line about files written (plot pages and the like), on stderr: stdout keeps the
    table or the JSON."""
    print(f"torvib: {text}", file=sys.stderr)


def positive_int(text: str) -> int:
    import argparse

    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected 1 or more, got {value}")
    return value


def page_names(target: str, count: int) -> list[str]:
    """FILE.png, FILE-2.png, ... for ``count`` pages of one plot."""
    from pathlib import Path

    path = Path(target)
    return [target] + [str(path.with_name(f"{path.stem}-{k}{path.suffix}"))
                       for k in range(2, count + 1)]


def save_pages(figures, target: str) -> list[str]:
    """Save the pages of a plot (FILE.png, FILE-2.png, ...); return the file names."""
    from ..plot._common import close
    from ._files import _APPROVED, check_output

    names = page_names(target, len(figures))
    first = approved(target)
    for name in names[1:]:  # the further pages get the first page's checks (and --force)
        checked = check_output(name, flag="--plot", what="a page of the plot", suffixes=None,
                               force=first.force, stdout=False)
        _APPROVED[name] = checked
    for figure, name in zip(figures, names, strict=True):
        try:
            save_figure(figure, name)
        finally:
            close(figure)
    return names
