"""A changed value as the model file writes it: in the unit the file wrote it in, rounded to
the variable's step or to 6 significant digits."""

from __future__ import annotations

import math
from pathlib import Path

from .. import _units as units
from .._parameters import FIELD_KINDS
from .._reading._files import read


def _unit_of(written: object) -> str:
    """The unit of a value as the file wrote it ("" for a plain number)."""
    if not isinstance(written, str):
        return ""
    return units.written_unit(written)[1]


def _number(value: float, digits: int) -> str:
    text = f"{value:.{digits}g}"
    mantissa, e, exponent = text.partition("e")
    if e and "." not in mantissa:
        text = f"{mantissa}.0e{exponent}"  # a YAML 1.1 float needs a dot
    return text


def format_value(value: float, kind: units.Kind, written: object,
                 step: float | None = None) -> tuple[str, bool]:
    """``value`` [SI] as the file writes it: (text, whether it carries a unit).

    In the unit of ``written`` (the value as the file had it: ``"190 mm"`` or a plain
    number), rounded to ``step``'s decimals where given, else to 6 significant digits. A
    value that has 6 significant digits in SI (as tuning rounds them) is kept exactly, with
    more digits where the unit is no power of ten of SI: the file holds the model judged.
    """
    unit = _unit_of(written)
    factor = 1.0
    if unit:
        try:
            factor = float(units.registry().Quantity(1.0, unit).to(kind.si_unit).magnitude)
        except Exception:  # a unit pint reads only with the kind's rules: write SI
            unit = ""
    shown = value / factor
    text = None
    if step is not None and step > 0:
        step_shown = step / factor
        decimals = max(0, -math.floor(math.log10(step_shown) + 1e-9)) if step_shown < 1 else 0
        candidate = f"{shown:.{decimals}f}"
        if abs(float(candidate) * factor - value) <= 1e-9 * abs(value):
            text = candidate
    if text is None:
        text = _number(shown, 6)
        if value == float(f"{value:.6g}"):
            # a value tuning already rounded in SI (and judged so): keep it exactly, where
            # the file's unit is no power of ten of SI (deg) with more digits
            for digits in range(6, 18):
                text = _number(shown, digits)
                if abs(float(text) * factor - value) <= 1e-12 * abs(value):
                    break
    return (f"{text} {unit}" if unit else text), bool(unit)


def split_path(path: str) -> tuple:
    """A dotted parameter path as keys: ``"shafts.input.sections.2.length"`` -> (..., 2, ...)."""
    return tuple(int(p) if p.isdigit() else p for p in path.split("."))


def written_values(source: str | Path, values: dict[str, float],
                   steps: dict[str, float] | None = None) -> dict[str, tuple[str, str]]:
    """Path -> (value as the file has it, tuned value as it will be written)."""
    steps = steps or {}
    data = read(source)
    out = {}
    for path, value in values.items():
        node = data
        for key in split_path(path)[:-1]:
            node = node[key]
        written = node[split_path(path)[-1]]
        old = written if isinstance(written, str) else f"{written:g}"
        out[path] = (old, format_value(value, FIELD_KINDS[split_path(path)[-1]], written,
                                       steps.get(path))[0])
    return out
