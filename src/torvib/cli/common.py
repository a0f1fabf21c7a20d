"""Helpers shared by the sub-commands: output files, JSON, number formats."""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Sequence
from typing import TYPE_CHECKING, Any

from ..errors import ArgumentError, ModelWarning
from ._files import approved, write_atomic

if TYPE_CHECKING:
    from matplotlib.figure import Figure

    from ..model._units import Kind

#: The warnings recorded while the current command runs (set by :func:`torvib.cli.main.main`).
RECORDED_WARNINGS: list = []


def model_warnings() -> list[dict]:
    """The model warnings issued so far by the current command, in JSON form."""
    out, seen = [], set()
    for w in RECORDED_WARNINGS:
        if isinstance(w.message, ModelWarning) and str(w.message) not in seen:
            seen.add(str(w.message))
            out.append(w.message.as_dict())
    return out


def percent(share: float) -> str:
    """An energy share as a whole percentage: 0.449 -> '45%'."""
    return f"{100 * share:.0f}%"


def finite_json(data: Any) -> Any:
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


def margin_percent(fraction: float) -> str:
    """A separation margin as written in the model file: 0.1 -> '10 %'."""
    return f"{100 * fraction:g} %"


def signed_percent(fraction: float) -> str:
    """A signed margin of a mode from an excitation: -0.0153 -> '-1.53%'."""
    return f"{100 * fraction:+.2f}%"


def unit_option(text: str, kind: Kind, flag: str) -> float:
    """A command-line value with a unit (``--margin 10%``, ``--speed 990rpm``) in SI.

    Raises
    ------
    ArgumentError
        The text is no value of ``kind``; the message names the option.
    """
    from ..errors import ModelError
    from ..model._reading import _limits as limits

    try:  # finite and within the magnitude range of its kind (1e999rpm is refused)
        return limits.quantity(text, kind, path=flag)
    except ModelError as exc:
        raise ArgumentError(f"{flag} {text}: {exc.message}") from None


def mode_list(text: str) -> list[int]:
    """``--modes``: 1-based mode numbers, '3,10' or '2-5,13' -> [3, 10] or [2, 3, 4, 5, 13]."""
    import argparse

    numbers: list[int] = []
    for part in text.split(","):
        low, dash, high = part.strip().partition("-")
        try:
            first, last = int(low), int(high) if dash else int(low)
        except ValueError:
            raise argparse.ArgumentTypeError(
                f"expected mode numbers such as '3,10' or '2-5', got {text!r}") from None
        if first < 1 or last < first:
            raise argparse.ArgumentTypeError(f"mode numbers start at 1, got {part.strip()!r}")
        numbers.extend(range(first, last + 1))
    return numbers


def write_json(data: dict, target: str) -> None:
    """Write ``data`` as JSON to a file, or to stdout for ``-``, with the model warnings.

    The file is written atomically (a temporary file, then a rename) to a target checked
    before the command's work (:func:`torvib.cli._files.check_outputs`).
    """
    if "warnings" not in data:
        data = {**data, "warnings": model_warnings()}
    import json  # here, not at the top: only a command writing JSON pays its import

    text = json.dumps(finite_json(data), indent=2, allow_nan=False) + "\n"
    output = approved(target)
    if output.path is None:
        sys.stdout.write(text)
        return
    write_atomic(output.path, text)


def save_figure(figure: Figure, target: str) -> None:
    """Save a figure atomically to a checked target (format from the suffix)."""
    output = approved(target)
    if output.path is None:
        raise ArgumentError(f"a plot goes to a file, not to '{target}'")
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


def out(text: str, args: argparse.Namespace) -> None:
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


def save_pages(figures: Sequence[Any], target: str) -> list[str]:
    """Save the pages of a plot (FILE.png, FILE-2.png, ...); return the file names."""
    from ..plot._common import close
    from ._files import check_output

    names = page_names(target, len(figures))
    first = approved(target)
    for name in names[1:]:  # the further pages get the first page's checks (and --force)
        check_output(name, flag="--plot", what="a page of the plot", suffixes=None,
                     force=first.force, stdout=False)
    for figure, name in zip(figures, names, strict=True):
        try:
            save_figure(figure, name)
        finally:
            close(figure)
    return names
