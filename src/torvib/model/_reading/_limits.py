"""Limits before work: every input is bounded before torvib spends time or memory on it.

A model file is plain data of bounded size and shape, and every number lies in a range that
keeps every matrix entry finite. The limits, checked before anything is allocated:

- a model file of at most :data:`~torvib.model._reading._safe_io.MAX_FILE_BYTES` (256 kB),
  read only if it is a regular file with a model suffix;
- data nested at most :data:`MAX_DEPTH` levels deep, holding at most :data:`MAX_VALUES`
  values once YAML aliases are expanded (an "alias bomb" is refused, never expanded), no list
  or mapping of more than :data:`MAX_ITEMS` entries, no text of more than
  :data:`MAX_TEXT` characters;
- every number finite, and every nonzero magnitude within :data:`HARD_RANGES` of its kind
  (the plausibility warnings lie well inside these ranges), and within :data:`KEY_RANGES`
  where its key has one (``modes_up_to``); whole-number fields whole and within
  :data:`WHOLE_RANGES`; every integer range-checked before its conversion to a float; a
  number written as a unit string at most
  :data:`MAX_UNIT_TEXT` characters, with no power of a plain number (``10 ** 400``);
- at most :data:`MAX_DOF` degrees of freedom, counted from the model before the nodes are
  numbered (the elements of one shaft section are bounded by them alone), and at most
  :data:`MAX_EXCITATION_LINES` excitation lines (counted before they are built).

Every value echoed in a message goes through :func:`short`, so that a huge value (an expanded
alias, a megabyte of text) never ends up verbatim in a message.
"""

from __future__ import annotations

import math
import re
import reprlib

from ...errors import ModelError
from .. import _units as units
from ._lines import line_of

MAX_DEPTH = 32
"""Deepest nesting of mappings and lists in a model file (the schema needs 6)."""

MAX_VALUES = 200_000
"""Most values (scalars, lists and mappings) in a model file, YAML aliases expanded."""

MAX_ITEMS = 10_000
"""Most entries in one list or mapping."""

MAX_TEXT = 1_000
"""Longest text value or key [characters]."""

MAX_UNIT_TEXT = 64
"""Longest value with a unit (``"2.5 MN*m/rad"``) [characters]."""

MAX_NUMBER = 1e300
"""Largest magnitude of any number read, checked before it is converted to a float."""

MAX_DOF = 100_000
"""Most degrees of freedom of a model."""

MAX_SECTION_ELEMENTS = MAX_DOF
"""Most finite elements of one shaft section: the degrees of freedom bound them (a section of
n elements has n + 1 nodes, counted against :data:`MAX_DOF` before the nodes are numbered). A
lower limit of its own refused a chain the DOF limit allows (20,000 elements in one section)."""

MAX_HARMONICS = 100
"""Most harmonics of a mesh frequency or of a fixed excitation."""

MAX_RUNNING_ORDERS = 100
"""Most running orders."""

MAX_EXCITATION_LINES = 5_000
"""Most excitation lines of a resonance check (meshes x harmonics + bodies x orders + ...)."""

MAX_TRANSIENT_SAMPLES = 1_000_000
"""Most output samples of a transient run (duration / output step). The element torques are
kept at every sample, so a million samples of a 100-element train hold 0.8 GB; at the
default step of a 50 Hz train (0.5 ms) it allows 500 s, a long start-up several times over."""

HARD_RANGES: dict[str, tuple[float, float]] = {
    # kind name -> (smallest, largest) nonzero magnitude in SI (rpm for a speed): beyond,
    # the model is refused; a value is not physical there, and products of such values
    # (G Jp / l, rho Jp l, c r^2) would overflow or underflow.
    units.LENGTH.name: (1e-6, 1e4),
    units.TRANSMISSION_ERROR.name: (1e-15, 1e3),  # a plain 15 meant in um: warned, not refused
    units.MODULUS.name: (1e3, 1e13),
    units.DENSITY.name: (1e-6, 1e6),
    units.INERTIA.name: (1e-30, 1e15),
    units.TORSIONAL_STIFFNESS.name: (1e-9, 1e24),
    units.LINEAR_STIFFNESS.name: (1e-6, 1e20),
    units.STIFFNESS_PER_WIDTH.name: (1e-6, 1e20),
    units.FREQUENCY.name: (1e-6, 1e9),
    units.SPEED.name: (1e-6, 1e7),
    # the largest drivetrains carry some 10 MN*m and 1 GW; their products with stiffness
    # and speed overflow the transient equations long before 1e300 (no lower bound of note)
    units.TORQUE.name: (1e-30, 1e12),
    units.POWER.name: (1e-30, 1e13),
    units.STRESS.name: (1e-30, 1e13),
    # angles and fractions: finite only here; validation gives their ranges (0-90 deg...)
}

KEY_RANGES: dict[str, tuple[float, float, str, str]] = {
    # key (the last of its path) -> (smallest, largest) value in SI, the SI unit, and why:
    # refused beyond, as values that no analysis of a drivetrain needs and that only cost time
    "modes_up_to": (0.0, 10e3, "Hz",
                    "a transient integrates the modes up to 10 kHz at most (200 times a 50 Hz "
                    "line frequency; the default is 5 times the highest forcing frequency, at "
                    "least 500 Hz): the modes above respond quasi-statically and are kept as "
                    "the static correction, and every mode integrated shortens the time step "
                    "(the mill's 6 s start takes 7 s with modes up to 1 kHz, 90 s with all "
                    "its modes up to 17 kHz)"),
}

WHOLE_RANGES: dict[str, tuple[int, int]] = {
    "elements": (1, MAX_SECTION_ELEMENTS),
    "teeth": (1, 100_000),
    "stations": (0, MAX_DOF),
    "mesh_harmonics": (1, MAX_HARMONICS),
    "harmonics": (1, MAX_HARMONICS),
    "modes": (1, MAX_DOF),
    # n_sync = 60 f / p: the slowest machines on a line (hydro and direct-drive wind
    # generators, ring motors of gearless mills) have some 20 to 100 pole pairs
    "pole_pairs": (1, 500),
}

PLAIN_RANGES: dict[str, tuple[float, float]] = {
    # plain numbers without a unit: (smallest, largest) nonzero magnitude
    "order": (1e-3, 1e3),
    "running_orders": (1e-3, 1e3),
    "weight": (1e-6, 1e6),
    # counts of a transient's fatigue: events over a life (starts: some 1e5), the reference
    # cycles of an S-N curve (1e6 to 1e8 in practice)
    "events_required": (1.0, 1e12),
    "cycles": (1.0, 1e12),
}

_REPR = reprlib.Repr()
_REPR.maxlevel = 2
_REPR.maxstring = 60
_REPR.maxother = 60
_REPR.maxlist = _REPR.maxtuple = _REPR.maxdict = _REPR.maxset = 4
_REPR.maxlong = 40


def short(value: object) -> str:
    """A bounded ``repr`` for messages: long texts, numbers and nested data are cut."""
    try:
        return _REPR.repr(value)
    except Exception:  # a repr that fails must not hide the real message
        return f"<{type(value).__name__}>"


def short_text(text: str, limit: int = 60) -> str:
    """A text (a key, a node reference) cut to ``limit`` characters for a message."""
    text = str(text) if not isinstance(text, int) or abs(text) < 10**40 else short(text)
    return text if len(text) <= limit else text[:limit - 3] + "..."


def describe(value: object) -> str:
    """A value for a message: its type and a bounded ``repr`` ("nothing" for None)."""
    if value is None:
        return "nothing (an empty value)"
    return f"{type(value).__name__} {short(value)}"


def _where(path: tuple) -> str:
    return ".".join(short_text(p, 40) for p in path)


def check_data(data: object, *, source: str | None = None) -> None:
    """Check the size and shape of data read from a model file, without expanding it.

    Shared sub-objects (YAML aliases) are counted once per reference but visited once, so
    the check costs the size of the file, not of its expansion.

    Raises
    ------
    ModelError
        Nesting deeper than :data:`MAX_DEPTH`, more than :data:`MAX_VALUES` values when
        expanded, a list or mapping of more than :data:`MAX_ITEMS` entries, a text longer
        than :data:`MAX_TEXT`, or data that contains itself.
    """
    def fail(message: str, path: tuple):
        raise ModelError(message, path=_where(path) or None, source=source,
                         line=line_of(data, path))

    sizes: dict[int, int] = {}
    depths: dict[int, int] = {}
    on_path: set[int] = set()
    # iterative depth-first walk: (object, key path, children iterator or None)
    stack: list[list] = [[data, (), None]]
    while stack:
        frame = stack[-1]
        obj, path, children = frame[0], frame[1], frame[2]
        if children is None:
            if len(path) > MAX_DEPTH:
                fail(f"the file nests deeper than {MAX_DEPTH} levels", path)
            if isinstance(obj, str):
                if len(obj) > MAX_TEXT:
                    fail(f"a text of {len(obj)} characters; at most {MAX_TEXT} are read", path)
                stack.pop()
                _add(stack, 1, 0)
                continue
            if not isinstance(obj, dict | list):
                stack.pop()
                _add(stack, 1, 0)
                continue
            key = id(obj)
            if key in sizes:
                stack.pop()
                _add(stack, sizes[key], depths[key])
                continue
            if key in on_path:
                fail("the data contains itself (a recursive YAML alias)", path)
            if len(obj) > MAX_ITEMS:
                fail(f"{len(obj)} entries in one list or mapping; at most {MAX_ITEMS} are read",
                     path)
            if isinstance(obj, dict):
                for k in obj:
                    if isinstance(k, str) and len(k) > MAX_TEXT:
                        fail(f"a key of {len(k)} characters; at most {MAX_TEXT} are read", path)
                items = iter(list(obj.items()))
            else:
                items = iter(list(enumerate(obj)))
            on_path.add(key)
            frame[2] = items
            frame.append([1, 0])  # (size, depth below) accumulated from the children
            continue
        step = next(children, None)
        if step is None:
            stack.pop()
            size, below = frame[3]
            key = id(obj)
            on_path.discard(key)
            sizes[key], depths[key] = size, below + 1
            if size > MAX_VALUES:
                fail(f"the file expands to more than {MAX_VALUES} values (YAML aliases "
                     f"counted at every use); a model file holds a few thousand", path)
            _add(stack, size, below + 1)
            continue
        k, child = step
        stack.append([child, (*path, k), None])


def _add(stack: list, size: int, depth: int) -> None:
    if stack and len(stack[-1]) > 3:
        acc = stack[-1][3]
        acc[0] += size
        acc[1] = max(acc[1], depth)


_POWER = re.compile(r"(\*\*|\^)\s*\(?\s*([-+]?\s*[\d.]+(?:[eE][-+]?\d+)?)")
_POWER_OF_NUMBER = re.compile(r"[\d.]\s*(\*\*|\^)")


def _screen_text(value: str, kind: units.Kind, path: str) -> None:
    """Refuse unit strings that are too long or would make pint compute huge numbers."""
    if len(value) > MAX_UNIT_TEXT:
        raise ModelError(f"a {kind.name} of {len(value)} characters ({short(value)}); a value "
                         f"with a unit is at most {MAX_UNIT_TEXT} characters, e.g. "
                         f"'{kind.example}'", path=path)
    if _POWER_OF_NUMBER.search(value):
        raise ModelError(f"{short(value)}: a power of a number is not read; write the number "
                         f"as 1e3 (e.g. '{kind.example}')", path=path)
    for match in _POWER.finditer(value):
        try:
            exponent = float(match.group(2).replace(" ", ""))
        except ValueError:
            continue
        if abs(exponent) > 12:
            raise ModelError(f"{short(value)}: the power {match.group(2).strip()} of a unit "
                             f"is out of range", path=path)


def check_magnitude(number: float, low: float, high: float, what: str, path: str,
                    written: object = None) -> float:
    """``number`` if it is finite and zero or within [low, high] in magnitude."""
    shown = short(written) if written is not None else f"{number:g}"
    if not math.isfinite(number):
        raise ModelError(f"expected a finite {what}, got {shown}", path=path)
    if number != 0 and not low <= abs(number) <= high:
        side = "small" if abs(number) < low else "large"
        raise ModelError(f"{what} {shown} is too {side} to be physical: torvib reads "
                         f"magnitudes from {low:g} to {high:g} in SI units"
                         + (" (rpm)" if what == units.SPEED.name else ""), path=path)
    return number


def quantity(value: object, kind: units.Kind, *, path: str) -> float:
    """A value with a unit (or a plain SI number) as a checked SI float.

    The bounded front end of :func:`torvib.model._units.parse`: text length and powers are
    screened, integers are range-checked before their conversion to float, and the result
    must be finite and within :data:`HARD_RANGES`.

    Raises
    ------
    ModelError
        As :func:`~torvib.model._units.parse`, and for any value beyond the limits.
    """
    if isinstance(value, int) and not isinstance(value, bool) and abs(value) > MAX_NUMBER:
        raise ModelError(f"the number {short(value)} is beyond the range torvib reads "
                         f"(magnitudes up to {MAX_NUMBER:g})", path=path)
    if isinstance(value, float) and not math.isfinite(value):
        raise ModelError(f"expected a finite {kind.name}, got {value!r}", path=path)
    if isinstance(value, str):
        _screen_text(value, kind, path)
    try:
        number = units.parse(value, kind, path=path)
    except (OverflowError, ZeroDivisionError, RecursionError, MemoryError) as exc:
        raise ModelError(f"cannot read {short(value)} as a {kind.name}: "
                         f"{type(exc).__name__}", path=path) from None
    low, high = HARD_RANGES.get(kind.name, (0.0, MAX_NUMBER))
    return check_magnitude(float(number), low, high, kind.name, path, written=value)


def check_key_range(number: float, key: str, *, path: str) -> float:
    """``number`` where it lies within the range :data:`KEY_RANGES` gives ``key`` (any number
    where it gives none)."""
    if key not in KEY_RANGES:
        return number
    low, high, unit, why = KEY_RANGES[key]
    if not low <= number <= high:
        side = f"at most {high:g} {unit}" if number > high else f"at least {low:g} {unit}"
        raise ModelError(f"{key} {number:g} {unit} is out of range ({side}): {why}", path=path)
    return number


def whole(value: object, field: str, *, path: str) -> int:
    """A whole-number field: an int, or a float that is whole and finite, within its range.

    Raises
    ------
    ModelError
        Not a number, not whole, not finite, or outside :data:`WHOLE_RANGES`.
    """
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ModelError(f"expected a whole number, got {describe(value)}", path=path)
    if isinstance(value, float) and (not math.isfinite(value) or value != int(value)):
        raise ModelError(f"expected a whole number, got {short(value)}", path=path)
    low, high = WHOLE_RANGES.get(field, (-MAX_DOF, MAX_DOF))
    # an int is compared before anything converts it: a 400-digit integer is fine here
    if value > high:
        raise ModelError(f"{field} must be at most {high}, got {short(int(value))}",
                         path=path)
    if value < low:
        raise ModelError(f"{field} must be {low} or more, got {short(int(value))}", path=path)
    return int(value)


def plain(value: object, field: str, *, path: str) -> float:
    """A plain number (an order, a weight): finite, positive range checked, no unit."""
    if isinstance(value, bool) or not isinstance(value, int | float):
        raise ModelError(f"expected a number, got {describe(value)}", path=path)
    if isinstance(value, int) and abs(value) > MAX_NUMBER:
        raise ModelError(f"the number {short(value)} is beyond the range torvib reads",
                         path=path)
    low, high = PLAIN_RANGES.get(field, (0.0, MAX_NUMBER))
    return check_magnitude(float(value), low, high, field.replace("_", " "), path)
