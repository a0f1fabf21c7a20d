"""Helpers shared by the sub-commands: output files, JSON, number formats."""

from __future__ import annotations

import json
import sys
from pathlib import Path

from ..errors import ModelError, ModelWarning

#: The warnings recorded while the current command runs (set by :func:`torvib.cli.main.main`).
RECORDED_WARNINGS: list = []


def model_warnings() -> list[dict]:
    """The model warnings issued so far by the current command, in JSON form."""
    return [w.message.as_dict() for w in RECORDED_WARNINGS
            if isinstance(w.message, ModelWarning)]


def percent(share: float) -> str:
    return f"{100 * share:.0f}%"


def write_json(data: dict, target: str) -> None:
    """Write ``data`` as JSON to a file, or to stdout for ``-``, with the model warnings."""
    if "warnings" not in data:
        data = {**data, "warnings": model_warnings()}
    text = json.dumps(data, indent=2, allow_nan=False)
    if target == "-":
        sys.stdout.write(text + "\n")
        return
    try:
        Path(target).write_text(text + "\n", encoding="utf-8")
    except OSError as exc:
        raise ModelError(f"cannot write '{target}': {exc.strerror}") from None


def save_figure(figure, target: str) -> None:
    try:
        figure.savefig(target, dpi=120, bbox_inches="tight")
    except (OSError, ValueError) as exc:
        raise ModelError(f"cannot write the plot '{target}': {exc}") from None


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

    names = page_names(target, len(figures))
    for figure, name in zip(figures, names, strict=True):
        try:
            save_figure(figure, name)
        finally:
            close(figure)
    return names
